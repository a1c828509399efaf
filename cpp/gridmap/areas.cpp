#include "gridmap/areas.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <numeric>
#include <tuple>
#include <utility>
#include <opencv2/imgproc.hpp>

namespace knowbot {
namespace gridmap {

namespace {

constexpr int kQuant = 4;  // distance quantisation: levels per pixel
constexpr double kPi = 3.14159265358979323846;

struct Flood {
  int W, H;
  const std::vector<int>& q;          // quantised distance per pixel
  const std::vector<uint8_t>& allow;  // pixels the flood may enter
  std::vector<int32_t>& label;

  /** Widest-path flood from seeds (already labelled) over allowed, unlabelled pixels, 4-connected. */
  void run(const std::vector<int>& seeds, int qmax) {
    std::vector<std::vector<int>> buckets(static_cast<size_t>(qmax) + 2);
    for (int s : seeds) buckets[qmax + 1].push_back(s);
    for (int cur = qmax + 1; cur >= 0; --cur) {
      std::vector<int>& b = buckets[cur];
      for (size_t k = 0; k < b.size(); ++k) {
        const int p = b[k];
        const int c = p % W, r = p / W;
        const int nb[4] = {c > 0 ? p - 1 : -1, c + 1 < W ? p + 1 : -1, r > 0 ? p - W : -1, r + 1 < H ? p + W : -1};
        for (int n : nb) {
          if (n < 0 || !allow[n] || label[n] != 0) continue;
          label[n] = label[p];
          buckets[std::min(cur, q[n])].push_back(n);
        }
      }
      std::vector<int>().swap(b);
    }
  }
};

int findRoot(std::vector<int>& parent, int x) {
  while (parent[x] != x) {
    parent[x] = parent[parent[x]];
    x = parent[x];
  }
  return x;
}

/** Automatic markers on the allowed pixels: the peaks of the maxima that survive as rooms. */
std::vector<int> persistentPeaks(int W, int H, const std::vector<int>& q, const std::vector<uint8_t>& allow,
                                 int qmax, const AreaParams& p) {
  const size_t N = q.size();
  std::vector<int> count(static_cast<size_t>(qmax) + 2, 0);
  for (size_t i = 0; i < N; ++i)
    if (allow[i]) ++count[q[i]];
  std::vector<int> start(count.size(), 0);  // descending order of q
  for (int v = qmax - 1; v >= 0; --v) start[v] = start[v + 1] + count[v + 1];
  std::vector<int> order(std::accumulate(count.begin(), count.end(), 0));
  for (size_t i = 0; i < N; ++i)
    if (allow[i]) order[start[q[i]]++] = static_cast<int>(i);

  std::vector<int> parent(N, -1), peak(N, -1);
  const double ratio = p.door_ratio, pers = p.min_persistence * kQuant;
  auto separated = [&](int ha, int hb, int s) {
    const double h = std::min(ha, hb);
    return s <= ratio * h && (h - s) >= pers;
  };
  for (int pix : order) {
    const int c = pix % W, r = pix / W;
    const int nb[4] = {c > 0 ? pix - 1 : -1, c + 1 < W ? pix + 1 : -1, r > 0 ? pix - W : -1, r + 1 < H ? pix + W : -1};
    int roots[4], nr = 0;
    for (int n : nb) {
      if (n < 0 || parent[n] < 0) continue;
      const int rt = findRoot(parent, n);
      bool seen = false;
      for (int k = 0; k < nr; ++k) seen |= roots[k] == rt;
      if (!seen) roots[nr++] = rt;
    }
    if (nr == 0) {
      parent[pix] = pix;
      peak[pix] = pix;
      continue;
    }
    std::sort(roots, roots + nr, [&](int a, int b) { return q[peak[a]] != q[peak[b]] ? q[peak[a]] > q[peak[b]] : a < b; });
    const int main = roots[0];
    parent[pix] = main;
    for (int k = 1; k < nr; ++k)
      if (!separated(q[peak[main]], q[peak[roots[k]]], q[pix])) parent[roots[k]] = main;
  }
  std::vector<int> peaks;
  for (size_t i = 0; i < N; ++i)
    if (parent[i] == static_cast<int>(i)) peaks.push_back(peak[i]);
  return peaks;
}

}  // namespace

std::vector<uint8_t> wallOpenings(const OccupancyGrid& grid, const WallResult& walls, const AreaParams& p) {
  const int W = grid.frame.width, H = grid.frame.height;
  cv::Mat mask(H, W, CV_8UC1, cv::Scalar(0));
  if (p.max_opening > 0) {
    const double c = std::cos(walls.theta), s = std::sin(walls.theta);
    const int band = static_cast<int>(std::lround(p.opening_band));
    auto state = [&](double col, double row) -> int {  // -1 outside, else CellState
      const int ci = static_cast<int>(std::floor(col)), ri = static_cast<int>(std::floor(row));
      return grid.inside(ci, ri) ? static_cast<int>(grid.at(ci, ri)) : -1;
    };
    for (const WallLine& L : walls.lines) {
      // Points of the line: axis 0 is u = offset (runs along v), axis 1 is v = offset (runs along u).
      const double t0 = L.axis == 0 ? walls.v_min : walls.u_min, t1 = L.axis == 0 ? walls.v_max : walls.u_max;
      auto point = [&](double t, double off, double& col, double& row) {  // off: across the line
        const double u = L.axis == 0 ? L.offset + off : t, v = L.axis == 0 ? t : L.offset + off;
        col = u * c - v * s;
        row = u * s + v * c;
      };
      const int n = static_cast<int>(std::ceil(t1 - t0)) + 1;
      // Per step along the line: 'O' a wall piece within the band, 'F' free on the line, 'X' else.
      std::vector<char> seq(n, 'X');
      std::vector<double> wall_off(n, 0.0);  // the wall pixel nearest the line, across it
      for (int k = 0; k < n; ++k) {
        const double t = t0 + k + 0.5;
        double col, row;
        point(t, 0.0, col, row);
        const int on = state(col, row);
        bool occ = false;
        for (int d = 0; d <= band && !occ; ++d)
          for (int sg : {1, -1}) {
            double cc, rr;
            point(t, sg * d, cc, rr);
            if (state(cc, rr) == static_cast<int>(CellState::Occupied)) {
              occ = true;
              wall_off[k] = sg * d;
              break;
            }
          }
        seq[k] = occ ? 'O' : on == static_cast<int>(CellState::Free) ? 'F' : 'X';
      }
      // A run of wall pixels supports an opening when it is a wall piece along the line (at least
      // min_wall_piece long) or a wall that ends on the line: beyond the band it goes on at least
      // min_wall_piece on one side and less than half that on the other (the far face of the wall the
      // line runs along). A wall the line merely crosses (a perpendicular or slanted one, going on both
      // sides) does not. Both lengths are min_wall_piece's, so the probe is metric.
      const int reach = std::max(1, static_cast<int>(std::ceil(p.min_wall_piece)));
      std::vector<uint8_t> support(n, 0);
      for (int a = 0; a < n;) {
        if (seq[a] != 'O') { ++a; continue; }
        int b = a;
        while (b < n && seq[b] == 'O') ++b;
        bool ok = b - a >= p.min_wall_piece;
        if (!ok) {
          // How far the wall goes on each side: the first distance beyond the band with no wall pixel
          // across the run (widened by one step each way, for slanted ends).
          int ext[2] = {0, 0};
          for (int sd = 0; sd < 2; ++sd)
            for (int d = band + 1; d <= band + reach; ++d) {
              bool any = false;
              for (int k = std::max(0, a - 1); k < std::min(n, b + 1) && !any; ++k) {
                double cc, rr;
                point(t0 + k + 0.5, (sd ? -1 : 1) * d, cc, rr);
                any = state(cc, rr) == static_cast<int>(CellState::Occupied);
              }
              if (!any) break;
              ext[sd] = d - band;
            }
          const int lo = std::min(ext[0], ext[1]), hi = std::max(ext[0], ext[1]);
          ok = hi >= reach && 2 * lo < reach;
        }
        for (int k = a; k < b; ++k) support[k] = ok;
        a = b;
      }
      for (int k = 0; k < n;) {
        if (seq[k] != 'F') { ++k; continue; }
        int e = k;
        while (e < n && seq[e] == 'F') ++e;
        if (k > 0 && e < n && support[k - 1] && support[e] && e - k <= p.max_opening) {
          double c0, r0, c1, r1, ca, ra, cb, rb;
          point(t0 + k - 0.5, 0.0, c0, r0);
          point(t0 + e + 0.5, 0.0, c1, r1);
          point(t0 + k - 0.5, wall_off[k - 1], ca, ra);
          point(t0 + e + 0.5, wall_off[e], cb, rb);
          auto P = [](double x, double y) { return cv::Point(static_cast<int>(std::floor(x)), static_cast<int>(std::floor(y))); };
          cv::line(mask, P(c0, r0), P(c1, r1), cv::Scalar(1), 1, cv::LINE_8);
          cv::line(mask, P(ca, ra), P(c0, r0), cv::Scalar(1), 1, cv::LINE_8);  // joined to the wall pieces
          cv::line(mask, P(cb, rb), P(c1, r1), cv::Scalar(1), 1, cv::LINE_8);
        }
        k = e;
      }
    }
  }
  const size_t N = static_cast<size_t>(W) * H;
  std::vector<uint8_t> out(N, 0);
  for (size_t i = 0; i < N; ++i) out[i] = mask.data[i] && grid.data[i] == static_cast<uint8_t>(CellState::Free);
  return out;
}

AreaResult segmentAreas(const OccupancyGrid& grid, const std::vector<RoomTag>& tags, const std::vector<DoorSpec>& doors,
                        bool automatic, const AreaParams& p, const WallResult* walls) {
  if (!(p.door_ratio > 0 && p.door_ratio <= 1)) throw GridMapError("areas: door_ratio must be in (0, 1]");
  if (!(p.min_persistence >= 0)) throw GridMapError("areas: min_persistence must be >= 0");
  if (!(p.min_area >= 0) || !(p.speck_area >= 0) || !(p.min_width >= 0) || !(p.furniture_size >= 0))
    throw GridMapError("areas: min_area, min_width, speck_area and furniture_size must be >= 0");
  if (!(p.door_thickness >= 1) || !(p.door_extension >= 0)) throw GridMapError("areas: door_thickness >= 1, door_extension >= 0");
  if (!(p.passage_side_weight > 0 && p.passage_side_weight <= 1)) throw GridMapError("areas: passage_side_weight must be in (0, 1]");
  if (!(p.max_opening >= 0) || !(p.opening_band >= 0) || !(p.min_wall_piece >= 0))
    throw GridMapError("areas: max_opening, opening_band and min_wall_piece must be >= 0");
  // lengths in pixels are rounded to int: a finite bound keeps the casts defined
  const double kMaxLength = 1e7;
  for (double v : {p.max_opening, p.opening_band, p.min_wall_piece, p.furniture_size, p.min_width,
                   p.door_thickness, p.door_extension, p.min_area, p.speck_area})
    if (!std::isfinite(v) || v > kMaxLength * kMaxLength)
      throw GridMapError("areas: lengths and areas must be finite (and lengths at most 1e7 pixels)");
  for (double v : {p.max_opening, p.opening_band, p.min_wall_piece, p.furniture_size, p.min_width,
                   p.door_thickness, p.door_extension})
    if (v > kMaxLength) throw GridMapError("areas: lengths must be at most 1e7 pixels");
  const int W = grid.frame.width, H = grid.frame.height;
  if (W <= 0 || H <= 0) throw GridMapError("areas: the grid is empty");
  const size_t N = static_cast<size_t>(W) * H;
  AreaResult res;

  // Door barriers.
  cv::Mat barrier(H, W, CV_8UC1, cv::Scalar(0));
  for (size_t k = 0; k < doors.size(); ++k) {
    const DoorSpec& d = doors[k];
    if (!(d.width > 0)) throw GridMapError("door " + std::to_string(k) + ": width must be > 0");
    const double a = d.theta - grid.frame.origin_theta;
    const double ac = std::sin(a), ar = std::cos(a);  // across the opening: perpendicular to the passage (pixel frame)
    const double h = d.width / 2 + p.door_extension;
    // cv::line takes integer pixel indices; our pixel centres are at +0.5.
    cv::Point p0(static_cast<int>(std::floor(d.col - ac * h)), static_cast<int>(std::floor(d.row - ar * h)));
    cv::Point p1(static_cast<int>(std::floor(d.col + ac * h)), static_cast<int>(std::floor(d.row + ar * h)));
    cv::line(barrier, p0, p1, cv::Scalar(1), static_cast<int>(std::lround(p.door_thickness)), cv::LINE_8);
  }
  res.barrier.assign(barrier.data, barrier.data + N);

  std::vector<uint8_t> allow(N, 0);
  for (size_t i = 0; i < N; ++i) allow[i] = grid.data[i] == static_cast<uint8_t>(CellState::Free) && !res.barrier[i];

  // Distance transform; small obstacle specks and furniture (not door barriers) do not shape it.
  cv::Mat dtin(H, W, CV_8UC1);
  for (size_t i = 0; i < N; ++i) dtin.data[i] = allow[i] ? 255 : 0;
  if (p.speck_area > 0 || p.furniture_size > 0) {
    cv::Mat obst(H, W, CV_8UC1);
    for (size_t i = 0; i < N; ++i) obst.data[i] = (!allow[i] && !res.barrier[i]) ? 255 : 0;
    cv::Mat lab, stats, cent;
    const int n = cv::connectedComponentsWithStats(obst, lab, stats, cent, 8, CV_32S);
    const int* L = lab.ptr<int>(0);
    // The extent of each blob: its largest width over four directions (0, 45, 90, 135 degrees), so the
    // test does not depend on how the map is rotated.
    std::vector<int> lo(4 * static_cast<size_t>(n), 1 << 30), hi(4 * static_cast<size_t>(n), -(1 << 30));
    if (p.furniture_size > 0)
      for (int r = 0; r < H; ++r)
        for (int c = 0; c < W; ++c) {
          const int k = L[static_cast<size_t>(r) * W + c];
          if (!k) continue;
          const int v[4] = {c, r, c + r, c - r};
          for (int d = 0; d < 4; ++d) {
            lo[4 * k + d] = std::min(lo[4 * k + d], v[d]);
            hi[4 * k + d] = std::max(hi[4 * k + d], v[d]);
          }
        }
    std::vector<uint8_t> speck(n, 0);
    for (int k = 1; k < n; ++k) {
      const int x = stats.at<int>(k, cv::CC_STAT_LEFT), y = stats.at<int>(k, cv::CC_STAT_TOP);
      const int w = stats.at<int>(k, cv::CC_STAT_WIDTH), hh = stats.at<int>(k, cv::CC_STAT_HEIGHT);
      const bool border = x == 0 || y == 0 || x + w == W || y + hh == H;
      if (border) continue;
      double extent = 0;
      for (int d = 0; d < 4; ++d)
        extent = std::max(extent, (hi[4 * k + d] - lo[4 * k + d] + 1) / (d < 2 ? 1.0 : std::sqrt(2.0)));
      speck[k] = stats.at<int>(k, cv::CC_STAT_AREA) < p.speck_area || (p.furniture_size > 0 && extent <= p.furniture_size);
    }
    for (size_t i = 0; i < N; ++i)
      if (speck[L[i]]) dtin.data[i] = 255;
  }
  cv::Mat dist;
  cv::distanceTransform(dtin, dist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
  res.distance.assign(dist.ptr<float>(0), dist.ptr<float>(0) + N);
  std::vector<int> q(N, 0);
  int qmax = 0;
  for (size_t i = 0; i < N; ++i)
    if (allow[i]) {
      q[i] = static_cast<int>(res.distance[i] * kQuant);
      qmax = std::max(qmax, q[i]);
    }

  res.labels.assign(N, 0);
  Flood flood{W, H, q, allow, res.labels};
  std::vector<int> tag_of_label(1, -1);  // label -> tag index

  if (!automatic && !tags.empty()) {
    const bool compartments = walls != nullptr && p.max_opening > 0;
    if (compartments) res.opening = wallOpenings(grid, *walls, p);
    auto on_opening = [&](int n) { return compartments && res.opening[n] != 0; };
    std::vector<int> seeds, stack, visit(N, 0);
    for (size_t k = 0; k < tags.size(); ++k) {
      const int c = static_cast<int>(std::floor(tags[k].col)), r = static_cast<int>(std::floor(tags[k].row));
      if (c < 0 || r < 0 || c >= W || r >= H) throw GridMapError("room tag " + std::to_string(k) + " is outside the map");
      int pix = r * W + c;
      if (!allow[pix]) throw GridMapError("room tag " + std::to_string(k) + " is not in free space (inside a wall, unknown space or on a door)");
      // The marker is the largest free disk around the tag (the open space the user stands in), so the
      // flood starts from the room's body and not from a point that may sit next to a wall; only the part
      // of the disk on the tag's side of the wall openings (a disk may reach through a room's mouth).
      const double radius = std::max(0.0, res.distance[pix] - 1.0);
      const int label = static_cast<int>(tag_of_label.size());
      bool placed = false;
      auto in_disk = [&](int n) {
        const int dc = n % W - c, dr = n / W - r;
        return dc * dc + dr * dr <= radius * radius;
      };
      // The disk's pixels reached from the tag without crossing an opening; those another tag's marker
      // already holds stay its.
      auto claim = [&](int n) {
        if (res.labels[n] != 0) return;
        res.labels[n] = label;
        seeds.push_back(n);
        placed = true;
      };
      visit[pix] = static_cast<int>(k) + 1;
      claim(pix);
      stack.assign(1, pix);
      while (!stack.empty()) {
        const int x = stack.back();
        stack.pop_back();
        const int cx = x % W, rx = x / W;
        const int nb[4] = {cx > 0 ? x - 1 : -1, cx + 1 < W ? x + 1 : -1, rx > 0 ? x - W : -1, rx + 1 < H ? x + W : -1};
        for (int n : nb) {
          if (n < 0 || visit[n] == static_cast<int>(k) + 1 || !allow[n] || on_opening(n) || !in_disk(n)) continue;
          visit[n] = static_cast<int>(k) + 1;
          claim(n);
          stack.push_back(n);
        }
      }
      if (!placed) continue;  // on another tag's marker: that tag names the area
      tag_of_label.push_back(static_cast<int>(k));
    }
    if (!compartments) {
      flood.run(seeds, qmax);
    } else {
      // Regions: free space with the wall openings closed (compartments), split further where a door-like
      // bottleneck separates two maxima of the distance (the automatic markers' rule); each tag's marker
      // seeds the region it is in. Then the regions are merged along their widest connections first (a
      // passage's width is the distance at its saddle; an opening's, the largest distance on it), never
      // two tags into one area: each untagged region joins the tag it reaches through the widest
      // bottleneck (a watershed on the graph of regions, seeded by the tags), so a corridor piece cut off
      // by a line of aligned walls goes back to the corridor across that line, not to a room through its
      // door. Regions that reach no tag stay areas of their own.
      std::vector<uint8_t> closed(N);
      for (size_t i = 0; i < N; ++i) closed[i] = allow[i] && !res.opening[i];
      for (int s : seeds)
        if (res.opening[s]) closed[s] = 1;  // a marker on an opening still floods
      const int ntag_labels = static_cast<int>(tag_of_label.size());
      // Within the compartments, distances are to walls and openings alike: the body of each compartment
      // (near a room's mouth, the distance through the mouth is not the corridor's width).
      cv::Mat cin = dtin.clone(), cdist;
      for (size_t i = 0; i < N; ++i)
        if (res.opening[i]) cin.data[i] = 0;
      cv::distanceTransform(cin, cdist, cv::DIST_L2, cv::DIST_MASK_PRECISE, CV_32F);
      std::vector<int> qc(N, 0);
      const float* CD = cdist.ptr<float>(0);
      for (size_t i = 0; i < N; ++i)
        if (closed[i]) qc[i] = static_cast<int>(CD[i] * kQuant);
      for (int s : persistentPeaks(W, H, qc, closed, qmax, p)) {
        if (res.labels[s] != 0) continue;  // on a tag's marker
        res.labels[s] = static_cast<int32_t>(tag_of_label.size());
        tag_of_label.push_back(-1);
        seeds.push_back(s);
      }
      Flood f1{W, H, qc, closed, res.labels};
      f1.run(seeds, qmax);
      const int nl = static_cast<int>(tag_of_label.size());
      // Edges between regions: the widest point of their border (within free space, the saddle: the lower
      // distance of two neighbouring pixels; across an opening, the distance on the opening's pixels that
      // touch both, 8-neighbours, so two openings that meet at a wall corner do not lend one's width to
      // the other) and the border's shape (moments of its pixels).
      struct Moments {
        double n = 0, x = 0, y = 0, xx = 0, xy = 0, yy = 0;
        void add(double px, double py) { n += 1, x += px, y += py, xx += px * px, xy += px * py, yy += py * py; }
        void add(const Moments& o) { n += o.n, x += o.x, y += o.y, xx += o.xx, xy += o.xy, yy += o.yy; }
        /** Principal direction (radians) and elongation (major / minor variance). */
        void axis(double& angle, double& elong) const {
          const double mx = x / n, my = y / n;
          const double a = xx / n - mx * mx, b = xy / n - mx * my, c = yy / n - my * my;
          angle = 0.5 * std::atan2(2 * b, a - c);
          const double tr = a + c, det = a * c - b * b, disc = std::sqrt(std::max(0.0, tr * tr / 4 - det));
          const double l1 = tr / 2 + disc, l2 = std::max(1e-9, tr / 2 - disc);
          elong = l1 / l2;
        }
      };
      struct Edge {
        int width = 0;
        Moments border;
      };
      std::map<std::pair<int, int>, Edge> edge;
      auto add = [&](int a, int b, int w, int pix) {
        if (a == b || a == 0 || b == 0) return;
        Edge& e = edge[std::minmax(a, b)];
        e.width = std::max(e.width, w);
        e.border.add(pix % W, pix / W);
      };
      std::vector<Moments> shape(nl);
      std::vector<int> rpeak(nl, 0);
      std::vector<uint8_t> gap(N, 0);  // free pixels no flood reached: the openings
      for (int r = 0; r < H; ++r)
        for (int c = 0; c < W; ++c) {
          const int i = r * W + c;
          if (!allow[i]) continue;
          const int a = res.labels[i];
          if (!a) {
            gap[i] = 1;
            int seen[8], ns = 0;
            for (int dr = -1; dr <= 1; ++dr)
              for (int dc = -1; dc <= 1; ++dc) {
                const int cc = c + dc, rr = r + dr;
                if ((dr == 0 && dc == 0) || cc < 0 || rr < 0 || cc >= W || rr >= H) continue;
                const int b = res.labels[rr * W + cc];
                if (b && std::find(seen, seen + ns, b) == seen + ns) seen[ns++] = b;
              }
            for (int x = 0; x < ns; ++x)
              for (int y = x + 1; y < ns; ++y) add(seen[x], seen[y], q[i], i);
            continue;
          }
          shape[a].add(c, r);
          rpeak[a] = std::max(rpeak[a], qc[i]);
          const int nb[2] = {c + 1 < W ? i + 1 : -1, r + 1 < H ? i + W : -1};
          for (int n : nb)
            if (n >= 0 && allow[n] && res.labels[n]) add(a, res.labels[n], std::min(qc[i], qc[n]), i);
        }
      // How open an edge is: its width against the wider region's (a passage can be no wider than the
      // narrower region it joins), so 1 is no bottleneck at all and door_ratio or less is a door.
      auto ratio = [&](int w, int pa, int pb) {
        return static_cast<double>(std::min({w, pa, pb})) / std::max(1, std::max(pa, pb));
      };
      std::vector<int> parent(nl), owner(nl, 0);  // owner: the tag label of a root's group, 0 none
      std::iota(parent.begin(), parent.end(), 0);
      for (int a = 1; a < ntag_labels; ++a) owner[a] = a;
      // 1. Untagged regions that meet without a door are one piece of space (a corridor cut by lines of
      //    aligned walls, the bumps of a room).
      for (const auto& kv : edge) {
        const int a = kv.first.first, b = kv.first.second;
        if (owner[a] || owner[b] || ratio(kv.second.width, rpeak[a], rpeak[b]) <= p.door_ratio) continue;
        parent[findRoot(parent, b)] = findRoot(parent, a);
      }
      // 2. The pieces, as wholes, join along their most open connections first (a watershed on the graph
      //    of pieces seeded by the tags; never two tags into one area). A passage goes on through its ends:
      //    an elongated untagged piece's connections along its sides (the mouths of the rooms beside a
      //    corridor) count passage_side_weight of their openness.
      std::vector<Moments> gshape(nl);
      std::vector<int> gpeak(nl, 0);
      for (int a = 1; a < nl; ++a) {
        const int g = findRoot(parent, a);
        gshape[g].add(shape[a]);
        gpeak[g] = std::max(gpeak[g], rpeak[a]);
      }
      std::map<std::pair<int, int>, Edge> gedge;
      for (const auto& kv : edge) {
        const int ga = findRoot(parent, kv.first.first), gb = findRoot(parent, kv.first.second);
        if (ga == gb) continue;
        Edge& e = gedge[std::minmax(ga, gb)];
        e.width = std::max(e.width, kv.second.width);
        e.border.add(kv.second.border);
      }
      auto along_side = [&](int g, const Moments& border) {
        if (owner[g] || gshape[g].n < 2 || border.n < 2) return false;
        double ga, ge, ba, be;
        gshape[g].axis(ga, ge);
        border.axis(ba, be);
        double d = std::fabs(std::remainder(ga - ba, kPi));
        return ge >= 4.0 && d < kPi / 4;  // elongated (2:1) and the border runs along its length
      };
      std::vector<std::tuple<double, int, int>> order;
      order.reserve(gedge.size());
      for (const auto& kv : gedge) {
        const int a = kv.first.first, b = kv.first.second;
        double s = ratio(kv.second.width, gpeak[a], gpeak[b]);
        if (along_side(a, kv.second.border) || along_side(b, kv.second.border)) s *= p.passage_side_weight;
        order.emplace_back(s, a, b);
      }
      std::sort(order.begin(), order.end(), [](const auto& x, const auto& y) {
        return std::get<0>(x) != std::get<0>(y) ? std::get<0>(x) > std::get<0>(y) : x < y;
      });
      for (const auto& e : order) {
        const int ra = findRoot(parent, std::get<1>(e)), rb = findRoot(parent, std::get<2>(e));
        if (ra == rb || (owner[ra] && owner[rb])) continue;
        parent[rb] = ra;
        owner[ra] = owner[ra] ? owner[ra] : owner[rb];
      }
      // Pieces that reach no tag stay areas of their own.
      std::vector<int32_t> to(nl, 0);
      for (int a = 1; a < nl; ++a) {
        const int o = owner[findRoot(parent, a)];
        to[a] = o ? o : a;
      }
      for (size_t i = 0; i < N; ++i) res.labels[i] = to[res.labels[i]];
      // The openings' own pixels go to the areas beside them (widest path from their sides).
      std::vector<int> edge_seeds;
      for (size_t i = 0; i < N; ++i) {
        if (!gap[i]) continue;
        const int c = static_cast<int>(i % W), r = static_cast<int>(i / W), ii = static_cast<int>(i);
        const int nb[4] = {c > 0 ? ii - 1 : -1, c + 1 < W ? ii + 1 : -1, r > 0 ? ii - W : -1, r + 1 < H ? ii + W : -1};
        for (int n : nb)
          if (n >= 0 && res.labels[n] != 0) edge_seeds.push_back(n);
      }
      std::sort(edge_seeds.begin(), edge_seeds.end());
      edge_seeds.erase(std::unique(edge_seeds.begin(), edge_seeds.end()), edge_seeds.end());
      Flood f2{W, H, q, allow, res.labels};
      f2.run(edge_seeds, qmax);
    }
  }
  // Automatic markers on whatever the tags did not reach (everything in automatic mode).
  {
    std::vector<uint8_t> rest(N, 0);
    bool any = false;
    for (size_t i = 0; i < N; ++i) {
      rest[i] = allow[i] && res.labels[i] == 0;
      any |= rest[i] != 0;
    }
    if (any) {
      std::vector<int> seeds = persistentPeaks(W, H, q, rest, qmax, p);
      for (int s : seeds) {
        res.labels[s] = static_cast<int32_t>(tag_of_label.size());
        tag_of_label.push_back(-1);
      }
      Flood f2{W, H, q, rest, res.labels};
      f2.run(seeds, qmax);
    }
  }

  // Merge small segments into the neighbour with the longest shared border (tagged areas always stay).
  const int L = static_cast<int>(tag_of_label.size());
  std::vector<long long> size(L, 0);
  std::vector<float> peak(L, 0.f);
  for (size_t i = 0; i < N; ++i) {
    size[res.labels[i]]++;
    peak[res.labels[i]] = std::max(peak[res.labels[i]], res.distance[i]);
  }
  // Too small, or too narrow for a robot to stand in: not an area of its own.
  auto minor = [&](int a) { return size[a] < p.min_area || 2.0 * peak[a] < p.min_width; };
  std::vector<std::map<int, long long>> border(L);
  for (int r = 0; r < H; ++r)
    for (int c = 0; c < W; ++c) {
      const int a = res.labels[static_cast<size_t>(r) * W + c];
      if (!a) continue;
      if (c + 1 < W) {
        const int b = res.labels[static_cast<size_t>(r) * W + c + 1];
        if (b && b != a) { border[a][b]++; border[b][a]++; }
      }
      if (r + 1 < H) {
        const int b = res.labels[static_cast<size_t>(r + 1) * W + c];
        if (b && b != a) { border[a][b]++; border[b][a]++; }
      }
    }
  std::vector<int> target(L);
  std::iota(target.begin(), target.end(), 0);
  auto resolve = [&](int x) {
    while (target[x] != x) x = target[x];
    return x;
  };
  while (true) {
    int small = -1;
    for (int a = 1; a < L; ++a)
      if (target[a] == a && tag_of_label[a] < 0 && size[a] > 0 && minor(a) && (small < 0 || size[a] < size[small]))
        small = a;
    if (small < 0) break;
    int best = -1;
    long long best_len = 0;
    for (const auto& kv : border[small])
      if (kv.second > best_len || (kv.second == best_len && kv.first < best)) { best = kv.first; best_len = kv.second; }
    if (best < 0) {  // isolated speck or sliver of free space
      target[small] = 0;
      res.unassigned_free += size[small];
      size[small] = 0;
      continue;
    }
    target[small] = best;
    size[best] += size[small];
    peak[best] = std::max(peak[best], peak[small]);
    size[small] = 0;
    for (const auto& kv : border[small]) {
      if (kv.first == best) continue;
      border[best][kv.first] += kv.second;
      border[kv.first][best] += kv.second;
      border[kv.first].erase(small);
    }
    border[best].erase(small);
    border[small].clear();
  }
  // Compact ids: tagged areas first in tag order, then automatic ones in order of discovery.
  std::vector<int> newid(L, 0);
  std::vector<int> finals;
  for (int a = 1; a < L; ++a)
    if (target[a] == a && size[a] > 0) finals.push_back(a);
  std::stable_sort(finals.begin(), finals.end(), [&](int a, int b) {
    const int ta = tag_of_label[a] < 0 ? 1 << 30 : tag_of_label[a], tb = tag_of_label[b] < 0 ? 1 << 30 : tag_of_label[b];
    return ta < tb;
  });
  for (size_t k = 0; k < finals.size(); ++k) newid[finals[k]] = static_cast<int>(k) + 1;
  res.areas.resize(finals.size());
  for (size_t k = 0; k < finals.size(); ++k) {
    res.areas[k].id = static_cast<int>(k) + 1;
    res.areas[k].tag = tag_of_label[finals[k]];
    res.areas[k].peak_distance = -1;
  }
  for (size_t i = 0; i < N; ++i) {
    int a = res.labels[i];
    if (!a) continue;
    a = newid[resolve(a)];
    res.labels[i] = a;
    if (!a) continue;
    AreaInfo& info = res.areas[a - 1];
    ++info.pixels;
    if (res.distance[i] > info.peak_distance) {
      info.peak_distance = res.distance[i];
      info.peak_col = static_cast<double>(i % W) + 0.5;
      info.peak_row = static_cast<double>(i / W) + 0.5;
    }
  }
  return res;
}

}  // namespace gridmap
}  // namespace knowbot
