#include "gridmap/objects.hpp"

#include <algorithm>
#include <cmath>

namespace knowbot {
namespace gridmap {

namespace {
using Pt = std::array<double, 2>;

std::vector<Pt> clip(const std::vector<Pt>& in, int axis, double bound, bool keep_greater) {
  std::vector<Pt> out;
  const size_t n = in.size();
  for (size_t k = 0; k < n; ++k) {
    const Pt& a = in[k];
    const Pt& b = in[(k + 1) % n];
    const bool ina = keep_greater ? a[axis] >= bound : a[axis] <= bound;
    const bool inb = keep_greater ? b[axis] >= bound : b[axis] <= bound;
    if (ina) out.push_back(a);
    if (ina != inb) {
      const double t = (bound - a[axis]) / (b[axis] - a[axis]);
      out.push_back({a[0] + t * (b[0] - a[0]), a[1] + t * (b[1] - a[1])});
    }
  }
  return out;
}

double area(const std::vector<Pt>& p) {
  double s = 0;
  for (size_t k = 0; k < p.size(); ++k) {
    const Pt& a = p[k];
    const Pt& b = p[(k + 1) % p.size()];
    s += a[0] * b[1] - a[1] * b[0];
  }
  return std::fabs(s) * 0.5;
}
}  // namespace

double clippedArea(const std::vector<Pt>& poly, double x0, double x1, double y0, double y1) {
  std::vector<Pt> p = clip(poly, 0, x0, true);
  if (p.empty()) return 0;
  p = clip(p, 0, x1, false);
  if (p.empty()) return 0;
  p = clip(p, 1, y0, true);
  if (p.empty()) return 0;
  p = clip(p, 1, y1, false);
  return p.size() < 3 ? 0 : area(p);
}

std::vector<Pt> footprint(const MapFrame& frame, const ObjectSpec& o) {
  // Directions in the pixel frame: the map frame has y up and may be rotated by origin_theta.
  const double a = o.theta - frame.origin_theta;
  const double fc = std::cos(a), fr = -std::sin(a);  // front normal (depth axis)
  const double lc = -fr, lr = fc;                    // width axis
  const double hw = o.width / 2, hd = o.depth / 2;
  return {Pt{o.col + fc * hd + lc * hw, o.row + fr * hd + lr * hw}, Pt{o.col + fc * hd - lc * hw, o.row + fr * hd - lr * hw},
          Pt{o.col - fc * hd - lc * hw, o.row - fr * hd - lr * hw}, Pt{o.col - fc * hd + lc * hw, o.row - fr * hd + lr * hw}};
}

std::vector<ObjectPlacement> placeObjects(const MapFrame& frame, const CellGrid& g, const std::vector<ObjectSpec>& objects,
                                          const ObjectParams& p) {
  if (!(p.min_overlap_fraction >= 0 && p.min_overlap_fraction < 1))
    throw GridMapError("objects: min_overlap_fraction must be in [0, 1)");
  std::vector<ObjectPlacement> out;
  const double ct = std::cos(g.theta), st = std::sin(g.theta);
  for (size_t k = 0; k < objects.size(); ++k) {
    const ObjectSpec& o = objects[k];
    if (!(o.width > 0 && o.depth > 0)) throw GridMapError("object " + std::to_string(k) + ": width and depth must be > 0");
    ObjectPlacement pl;
    pl.centre_cell = g.cellAt(o.col, o.row);
    // Footprint in the grid frame.
    std::vector<Pt> poly;
    double umin = 1e300, umax = -1e300, vmin = 1e300, vmax = -1e300;
    for (const Pt& q : footprint(frame, o)) {
      const double u = q[0] * ct + q[1] * st, v = -q[0] * st + q[1] * ct;
      poly.push_back({u, v});
      umin = std::min(umin, u); umax = std::max(umax, u);
      vmin = std::min(vmin, v); vmax = std::max(vmax, v);
    }
    const double total = o.width * o.depth;
    const int i0 = std::max(0, static_cast<int>(std::upper_bound(g.us.begin(), g.us.end(), umin) - g.us.begin()) - 1);
    const int i1 = std::min(g.ni() - 1, static_cast<int>(std::upper_bound(g.us.begin(), g.us.end(), umax) - g.us.begin()) - 1);
    const int j0 = std::max(0, static_cast<int>(std::upper_bound(g.vs.begin(), g.vs.end(), vmin) - g.vs.begin()) - 1);
    const int j1 = std::min(g.nj() - 1, static_cast<int>(std::upper_bound(g.vs.begin(), g.vs.end(), vmax) - g.vs.begin()) - 1);
    for (int i = i0; i <= i1; ++i)
      for (int j = j0; j <= j1; ++j) {
        const int id = g.index[static_cast<size_t>(i) * g.nj() + j];
        if (id < 0) continue;
        const double a = clippedArea(poly, g.us[i], g.us[i + 1], g.vs[j], g.vs[j + 1]);
        if ((a > 0 && a >= p.min_overlap_fraction * total) || id == pl.centre_cell) {
          pl.cells.push_back(id);
          pl.overlap.push_back(a);
        }
      }
    // Extent of the covered cells along the object's axes (cells are rectangles in the grid frame).
    const double a = o.theta - frame.origin_theta;
    const double fc = std::cos(a), fr = -std::sin(a);
    const double axes[2][2] = {{-fr, fc}, {fc, fr}};  // width axis, depth axis (pixel frame)
    double lo[2] = {1e300, 1e300}, hi[2] = {-1e300, -1e300};
    for (int id : pl.cells) {
      const Cell& c = g.cells[id];
      pl.area_sgm += (c.u1 - c.u0) * (c.v1 - c.v0);
      const double us[2] = {c.u0, c.u1}, vs[2] = {c.v0, c.v1};
      for (double u : us)
        for (double v : vs) {
          const double pc = u * ct - v * st, pr = u * st + v * ct;  // back to the pixel frame
          for (int ax = 0; ax < 2; ++ax) {
            const double d = pc * axes[ax][0] + pr * axes[ax][1];
            lo[ax] = std::min(lo[ax], d);
            hi[ax] = std::max(hi[ax], d);
          }
        }
    }
    if (!pl.cells.empty()) {
      pl.width_sgm = hi[0] - lo[0];
      pl.depth_sgm = hi[1] - lo[1];
    }
    out.push_back(std::move(pl));
  }
  return out;
}

}  // namespace gridmap
}  // namespace knowbot
