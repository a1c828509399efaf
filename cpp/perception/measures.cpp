// Size, bearing, centre and colour of a segmented object; its normalised front view.
#include "perception/measures.hpp"

#include <algorithm>
#include <cmath>

namespace knowbot {
namespace perception {

namespace {
constexpr double kPi = 3.14159265358979323846;

double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(std::lround(q * (v.size() - 1))));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

/** Rotation about z by pi/2 - theta: the direction theta goes to +y. */
Eigen::Matrix3d normaliser(double theta) {
  return Eigen::AngleAxisd(kPi / 2 - theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
}
}  // namespace

const std::array<const char*, 10>& colourNames() {
  static const std::array<const char*, 10> names = {"red", "orange", "yellow", "green", "blue",
                                                     "purple", "brown", "black", "white", "grey"};
  return names;
}

int colourIndex(uint8_t r8, uint8_t g8, uint8_t b8) {
  const double r = r8 / 255.0, g = g8 / 255.0, b = b8 / 255.0;
  const double mx = std::max({r, g, b}), mn = std::min({r, g, b});
  const double v = mx, s = mx > 0 ? (mx - mn) / mx : 0;
  if (v < 0.2) return 7;  // black
  if (s < 0.25) return v > 0.75 ? 8 : (v < 0.3 ? 7 : 9);  // white, black, grey
  double h;
  const double d = mx - mn;
  if (mx == r) h = 60 * std::fmod((g - b) / d + 6, 6.0);
  else if (mx == g) h = 60 * ((b - r) / d + 2);
  else h = 60 * ((r - g) / d + 4);
  if (h >= 8 && h < 50 && v < 0.6) return 6;  // brown: dark orange or dark yellow
  if (h < 12 || h >= 340) return 0;
  if (h < 40) return 1;
  if (h < 70) return 2;
  if (h < 165) return 3;
  if (h < 255) return 4;
  return 5;
}

ObjectMeasures measureObject(const Frame& f, const SegmentResult& seg, const Eigen::Isometry3d& s2r,
                             const MeasureParams& p) {
  if (seg.points <= 0 || seg.mask.size() != size_t(f.size()))
    throw PerceptionError("nothing was segmented at the dot: no object to measure", "", "segment");
  const int W = f.width;
  ObjectMeasures m;
  const Eigen::Matrix3d R = s2r.linear();
  m.normal = (R * seg.tangent.normal.cast<double>()).normalized();
  m.dot = s2r * seg.seed_point.cast<double>();
  std::vector<Eigen::Vector3d> pts;
  pts.reserve(seg.points);
  for (int k = 0; k < f.size(); ++k)
    if (seg.mask[k] && f.valid(k)) pts.push_back(s2r * f.point(k).cast<double>());
  m.points = static_cast<int>(pts.size());
  if (pts.empty()) throw PerceptionError("the segmented object has no valid points", "", "segment");

  // Bearing: the horizontal part of the normal, unless the dot is on a top face.
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (const auto& q : pts) mean += q;
  mean /= double(pts.size());
  if (std::abs(m.normal.z()) <= p.vertical_normal && std::hypot(m.normal.x(), m.normal.y()) > 1e-6) {
    m.theta = std::atan2(m.normal.y(), m.normal.x());
    m.theta_source = "normal";
  } else {
    const Eigen::Vector3d to_sensor = s2r.translation() - mean;
    m.theta = std::atan2(to_sensor.y(), to_sensor.x());
    m.theta_source = "view";
  }

  // Extents in the normalised frame (front along +y).
  const Eigen::Matrix3d N = normaliser(m.theta);
  std::vector<double> xs, ys, zs;
  xs.reserve(pts.size());
  ys.reserve(pts.size());
  zs.reserve(pts.size());
  for (const auto& q : pts) {
    const Eigen::Vector3d r = N * q;
    xs.push_back(r.x());
    ys.push_back(r.y());
    zs.push_back(r.z());
  }
  const double t = std::clamp(p.trim, 0.0, 0.2);
  const double x0 = quantile(xs, t), x1 = quantile(xs, 1 - t);
  const double y0 = quantile(ys, t), y1 = quantile(ys, 1 - t);
  double z0 = quantile(zs, t);
  const double z1 = quantile(zs, 1 - t);
  // Standing on a horizontal plane that was discarded (floor, table): the height reaches down to it.
  Eigen::Vector3d centre_n((x0 + x1) / 2, (y0 + y1) / 2, 0);
  const Eigen::Vector3d c_robot_xy = N.transpose() * centre_n;
  for (size_t q = 0; q < seg.planes.planes.size(); ++q) {
    if (q >= seg.plane_role.size() || seg.plane_role[q] != 0) continue;
    const Plane& pl = seg.planes.planes[q];
    const Eigen::Vector3d n = R * pl.normal.cast<double>();
    if (std::abs(n.z()) < 0.95) continue;
    // The plane in the robot frame: n . x + d' = 0 with d' = d - n . t (t = sensor origin in the robot frame).
    const double dr = pl.d - n.dot(s2r.translation());
    const double zp = -(n.x() * c_robot_xy.x() + n.y() * c_robot_xy.y() + dr) / n.z();
    if (z0 - zp >= -0.01 && z0 - zp <= p.support_gap) {
      z0 = zp;
      m.on_support = true;
      break;
    }
  }
  m.width = x1 - x0;
  m.visible_depth = y1 - y0;
  m.depth = m.visible_depth;
  m.height = z1 - z0;
  centre_n.z() = (z0 + z1) / 2;
  // A vertical cylinder: its horizontal profile is an arc of a circle about W wide; the centre is the circle's.
  {
    const size_t step = std::max<size_t>(1, pts.size() / 4000);
    Eigen::Matrix3d A = Eigen::Matrix3d::Zero();
    Eigen::Vector3d b = Eigen::Vector3d::Zero();
    std::vector<Eigen::Vector2d> prof;
    const double below_top = z1 - std::max(0.02, 0.05 * (z1 - z0));  // a visible top cap is no part of the profile
    for (size_t k = 0; k < pts.size(); k += step) {
      const Eigen::Vector3d r = N * pts[k];
      if (r.z() > below_top) continue;
      const Eigen::Vector3d row(r.x(), r.y(), 1.0);
      A += row * row.transpose();
      b += row * -(r.x() * r.x() + r.y() * r.y());
      prof.emplace_back(r.x(), r.y());
    }
    const Eigen::Vector3d sol = A.ldlt().solve(b);
    const double cx = -sol(0) / 2, cy = -sol(1) / 2, rr = sol(0) * sol(0) / 4 + sol(1) * sol(1) / 4 - sol(2);
    if (prof.size() >= 20 && sol.allFinite() && rr > 0) {
      const double R = std::sqrt(rr);
      double e2 = 0;
      for (const auto& q : prof) {
        const double e = std::hypot(q.x() - cx, q.y() - cy) - R;
        e2 += e * e;
      }
      const double rms = std::sqrt(e2 / prof.size());
      // The arc seen must span a good part of the circle (a flat face fits a huge circle over a tiny angle).
      Eigen::Vector2d mid = Eigen::Vector2d::Zero();
      for (const auto& q : prof) mid += q;
      mid /= double(prof.size());
      const double a0 = std::atan2(mid.y() - cy, mid.x() - cx);
      double amin = 0, amax = 0;
      for (const auto& q : prof) {
        const double a = wrapAngle(std::atan2(q.y() - cy, q.x() - cx) - a0);
        amin = std::min(amin, a);
        amax = std::max(amax, a);
      }
      const double chord = std::hypot(m.width, m.visible_depth);
      if (rms < std::max(p.cylinder_rms, 0.03 * R) && amax - amin >= p.cylinder_min_arc * kPi / 180 &&
          2 * R <= (1 + p.cylinder_width_error) * chord && 2 * R >= 0.6 * chord && cy < y1) {
        m.shape = "cylinder";
        m.width = m.depth = 2 * R;
        centre_n.x() = cx;
        centre_n.y() = cy;
        // Its front is where it was pointed: the direction from the axis to the dot (the normal there, without
        // the noise of a normal fitted on a small curved patch).
        const Eigen::Vector3d dn = N * m.dot;
        m.theta = wrapAngle(std::atan2(dn.y() - cy, dn.x() - cx) - (kPi / 2 - m.theta));
        m.theta_source = "axis";
      }
    }
  }
  // Only the front seen: the depth is the gap to a wall behind, parallel to the front, else W (at most the cap).
  if (m.shape == "box" && m.visible_depth < p.front_only * m.width) {
    m.depth_observed = false;
    double wall_gap = -1;
    const Eigen::Vector3d front_n = N.transpose() * Eigen::Vector3d::UnitY();  // the front normal, robot frame
    const Eigen::Vector3d front_pt = N.transpose() * Eigen::Vector3d(centre_n.x(), y1, centre_n.z());
    for (size_t q = 0; q < seg.planes.planes.size(); ++q) {
      if (q >= seg.plane_role.size() || seg.plane_role[q] != 0) continue;
      const Plane& pl = seg.planes.planes[q];
      const Eigen::Vector3d n = R * pl.normal.cast<double>();
      if (n.dot(front_n) < 0.9) continue;
      const double dr = pl.d - n.dot(s2r.translation());
      const double gap = n.dot(front_pt) + dr;  // the front's height above the wall plane
      if (gap > m.visible_depth && gap <= p.max_assumed_depth && (wall_gap < 0 || gap < wall_gap)) wall_gap = gap;
    }
    const double assumed = wall_gap > 0 ? wall_gap : std::min(m.width, p.max_assumed_depth);
    m.depth = std::max(m.visible_depth, assumed);
    centre_n.y() = y1 - m.depth / 2;
  }
  m.centre = N.transpose() * centre_n;

  // Colour: the majority name over the object's pixels, the dot's own light left out.
  const int dr0 = seg.seed_index / W, dc0 = seg.seed_index % W, ex2 = p.dot_exclusion * p.dot_exclusion;
  std::array<long, 10> hist{};
  long total = 0;
  for (int k = 0; k < f.size(); ++k) {
    if (!seg.mask[k]) continue;
    const int r = k / W, c = k % W;
    if ((r - dr0) * (r - dr0) + (c - dc0) * (c - dc0) <= ex2) continue;
    ++hist[colourIndex(f.rgb[3 * k], f.rgb[3 * k + 1], f.rgb[3 * k + 2])];
    ++total;
  }
  int best = 0;
  for (int q = 1; q < 10; ++q)
    if (hist[q] > hist[best]) best = q;
  m.colour = colourNames()[best];
  for (int q = 0; q < 10; ++q) m.colour_histogram[q] = total ? double(hist[q]) / total : 0.0;
  m.colour_share = m.colour_histogram[best];
  return m;
}

NormalisedView normalisedView(const Frame& f, const std::vector<uint8_t>& mask, const Eigen::Isometry3d& s2r,
                              double theta, const MeasureParams& p, double fx) {
  if (mask.size() != size_t(f.size())) throw PerceptionError("mask is not the frame's size", "", "mask");
  if (!(p.view_resolution > 0)) throw PerceptionError("view_resolution must be positive", "", "measure.view_resolution");
  const Eigen::Matrix3d N = normaliser(theta);
  struct P {
    double x, y, z;
    int k;
    float zs;
  };
  std::vector<P> pts;
  double x0 = 1e9, x1 = -1e9, z0 = 1e9, z1 = -1e9;
  for (int k = 0; k < f.size(); ++k) {
    if (!mask[k] || !f.valid(k)) continue;
    const Eigen::Vector3d r = N * (s2r * f.point(k).cast<double>());
    pts.push_back({r.x(), r.y(), r.z(), k, f.xyz[3 * k + 2]});
    x0 = std::min(x0, r.x());
    x1 = std::max(x1, r.x());
    z0 = std::min(z0, r.z());
    z1 = std::max(z1, r.z());
  }
  NormalisedView v;
  v.resolution = p.view_resolution;
  if (pts.empty()) return v;
  const double res = p.view_resolution;
  const int B = std::max(0, p.view_border);
  v.width = std::min(4000, static_cast<int>(std::ceil((x1 - x0) / res)) + 1 + 2 * B);
  v.height = std::min(4000, static_cast<int>(std::ceil((z1 - z0) / res)) + 1 + 2 * B);
  v.rgb.assign(size_t(3) * v.width * v.height, 0);
  v.mask.assign(size_t(v.width) * v.height, 0);
  std::vector<double> front(size_t(v.width) * v.height, -1e9);
  for (const P& q : pts) {
    // Seen from +y looking towards -y: the viewer's right is -x.
    const int u = B + static_cast<int>(std::lround((x1 - q.x) / res));
    const int w = B + static_cast<int>(std::lround((z1 - q.z) / res));
    const int half = std::max(0, static_cast<int>(std::ceil(q.zs / fx / res / 2)));
    for (int a = w - half; a <= w + half; ++a)
      for (int b = u - half; b <= u + half; ++b) {
        if (a < 0 || a >= v.height || b < 0 || b >= v.width) continue;
        const size_t i = size_t(a) * v.width + b;
        if (q.y <= front[i]) continue;
        front[i] = q.y;
        v.mask[i] = 255;
        for (int c = 0; c < 3; ++c) v.rgb[3 * i + c] = f.rgb[3 * q.k + c];
      }
  }
  return v;
}

}  // namespace perception
}  // namespace knowbot
