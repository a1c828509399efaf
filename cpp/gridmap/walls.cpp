#include "gridmap/walls.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <opencv2/imgproc.hpp>

namespace knowbot {
namespace gridmap {

namespace {
constexpr double kPi = 3.14159265358979323846;

double wrap(double a, double period) {
  a = std::fmod(a, period);
  return a < 0 ? a + period : a;
}

/** Occupied pixels as a 0/255 mask. */
cv::Mat occupiedMask(const OccupancyGrid& g) {
  cv::Mat m(g.frame.height, g.frame.width, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < g.frame.height; ++r) {
    uint8_t* row = m.ptr<uint8_t>(r);
    for (int c = 0; c < g.frame.width; ++c)
      if (g.at(c, r) == CellState::Occupied) row[c] = 255;
  }
  return m;
}

/** The outline of the occupied pixels: those with a 4-neighbour that is not occupied (or off the image).
 *  A wall of any thickness becomes its two 1-px sides, so a line crossing it at an angle a meets at most
 *  about 1 / sin(a) pixels of each side instead of thickness / sin(a) occupied ones. */
cv::Mat outlineMask(const cv::Mat& occ) {
  cv::Mat inner;
  cv::erode(occ, inner, cv::getStructuringElement(cv::MORPH_CROSS, cv::Size(3, 3)), cv::Point(-1, -1), 1,
            cv::BORDER_CONSTANT, cv::Scalar(0));
  return occ - inner;
}

/** Max-pooling by s: pooled pixel (r, c) is set when any of its s x s full-resolution pixels is. */
cv::Mat pooled(const cv::Mat& m, int s) {
  if (s == 1) return m;
  const int w = (m.cols + s - 1) / s, h = (m.rows + s - 1) / s;
  cv::Mat p(h, w, CV_8UC1, cv::Scalar(0));
  for (int r = 0; r < m.rows; ++r) {
    const uint8_t* row = m.ptr<uint8_t>(r);
    uint8_t* prow = p.ptr<uint8_t>(r / s);
    for (int c = 0; c < m.cols; ++c)
      if (row[c]) prow[c / s] = 255;
  }
  return p;
}

/** The support of the line x cos(t) + y sin(t) = rho (pixel indices of \p mask) that no stronger line has
 *  taken: the pixels of its runs of at least \p min_run untaken set pixels along the line (gaps of up to
 *  \p gap pixels bridged and counted), which it then takes in \p taken. The line is walked one pixel at a
 *  time along its major axis, as the Hough transform counts its votes, within \p box (the set pixels'
 *  bounding box). */
double claimSupport(const cv::Mat& mask, cv::Mat& taken, const cv::Rect& box, double rho, double t, int min_run,
                    int gap, std::vector<int>& run_px) {
  const double ct = std::cos(t), st = std::sin(t);
  // Walk k along the major axis of the line's direction (-sin t, cos t); the other coordinate is
  // o(k) = a + b k, rounded to the nearest pixel.
  const bool along_x = std::fabs(st) >= std::fabs(ct);
  const int k_lo = along_x ? box.x : box.y, k_hi = along_x ? box.x + box.width - 1 : box.y + box.height - 1;
  const int o_lo = along_x ? box.y : box.x, o_hi = along_x ? box.y + box.height - 1 : box.x + box.width - 1;
  const int stride_k = along_x ? 1 : mask.cols, stride_o = along_x ? mask.cols : 1;
  const double a = along_x ? rho / st : rho / ct, b = along_x ? -ct / st : -st / ct;
  int k0 = k_lo, k1 = k_hi;  // the k for which o(k) rounds into [o_lo, o_hi]
  if (std::fabs(b) > 1e-12) {
    double lo = (o_lo - 0.5 - a) / b, hi = (o_hi + 0.5 - a) / b;
    if (lo > hi) std::swap(lo, hi);
    k0 = std::max(k0, static_cast<int>(std::floor(lo)));
    k1 = std::min(k1, static_cast<int>(std::ceil(hi)));
  }
  double support = 0;
  int count = 0, misses = 0;  // pixels of the current run (set and bridged), trailing unset pixels
  run_px.clear();
  auto close = [&]() {
    const int len = count - misses;
    if (len >= min_run) {
      support += len;
      for (int idx : run_px) taken.data[idx] = 1;
    }
    count = misses = 0;
    run_px.clear();
  };
  const uint8_t* m = mask.data;
  const uint8_t* tk = taken.data;
  for (int k = k0; k <= k1; ++k) {
    const double of = a + b * k;
    bool on = false;
    if (of >= o_lo - 0.5 && of < o_hi + 0.5) {
      const int o = static_cast<int>(of + 0.5);  // of + 0.5 >= 0: truncation rounds
      const int idx = k * stride_k + o * stride_o;
      on = m[idx] && !tk[idx];
      if (on) run_px.push_back(idx);
    }
    if (on) {
      ++count;
      misses = 0;
    } else if (count) {
      if (++misses > gap) close();
      else ++count;
    }
  }
  if (count) close();
  return support;
}

struct HoughLine {
  double rho, theta;  // rho in full-resolution pixels (pixel-centre convention)
  double votes;       // Hough votes (pixels on the line), in full-resolution pixels
  double support;     // outline lines: pixels of the runs they hold (claimSupport), full-resolution pixels
  int scale;
};
}  // namespace

void gridFrame(double theta, double col, double row, double& u, double& v) {
  const double c = std::cos(theta), s = std::sin(theta);
  u = col * c + row * s;
  v = -col * s + row * c;
}

WallResult detectWalls(const OccupancyGrid& grid, const WallParams& p) {
  if (p.scales.empty()) throw GridMapError("walls: scales must not be empty");
  for (int s : p.scales)
    if (s < 1 || s > 16) throw GridMapError("walls: every scale must be in [1, 16]");
  if (!(p.theta_step_deg > 0 && p.theta_step_deg <= 5)) throw GridMapError("walls: theta_step_deg must be in (0, 5]");
  if (!(p.min_wall_length > 0)) throw GridMapError("walls: min_wall_length must be > 0");
  if (!(p.direction_tolerance_deg > 0 && p.direction_tolerance_deg <= 20))
    throw GridMapError("walls: direction_tolerance_deg must be in (0, 20]");
  if (!(p.min_line_spacing >= 2)) throw GridMapError("walls: min_line_spacing must be >= 2 pixels");

  long long occupied = 0;
  for (uint8_t v : grid.data) occupied += v == static_cast<uint8_t>(CellState::Occupied);
  if (occupied == 0) throw GridMapError("the map has no occupied pixels, so no walls to build cells on");

  // Two Hough transforms:
  // - on the occupied pixels at every resolution, the candidate wall lines (their offsets bound the cells);
  // - on the outline of the occupied pixels, the evidence for the wall direction. Each outline line
  //   weighs by its support: the pixels of its runs of at least min_wall_length that it holds on its
  //   own, the lines taking their pixels strongest first, so that every outline pixel supports one line.
  //   A pixel votes for every line through it: weighted by votes, the many lines that cross a thick wall
  //   at a shallow angle (thickness / sin(angle) pixels each) or cross several walls (a few pixels from
  //   each) together outweigh the few lines along the walls, and the grid turns away from them.
  //   This evidence only picks the direction to within the tolerance (the projections at full
  //   resolution refine it below), so it comes from the reduced resolutions (scale >= 2), where it is
  //   cheaper and as good; from full resolution only when no reduced one is configured.
  const double step = p.theta_step_deg * kPi / 180.0;
  const cv::Mat occ = occupiedMask(grid), outline = outlineMask(occ);
  const bool reduced = std::any_of(p.scales.begin(), p.scales.end(), [](int s) { return s >= 2; });
  std::vector<HoughLine> all, dir;
  std::vector<int> run_px;
  // Pooled pixel index c covers full-resolution pixels [c*s, c*s + s), whose centre is at c*s + s/2 in
  // this module's convention (pixel k has its centre at k + 0.5).
  auto fullRho = [](const cv::Vec3f& l, int s) { return l[0] * s + 0.5 * s * (std::cos(l[1]) + std::sin(l[1])); };
  for (int s : p.scales) {
    const int threshold = std::max(3, static_cast<int>(std::lround(p.min_wall_length / s)));
    std::vector<cv::Vec3f> lines;
    cv::HoughLines(pooled(occ, s), lines, 1.0, step, threshold);
    if (static_cast<int>(lines.size()) > p.max_lines_per_scale) {
      std::partial_sort(lines.begin(), lines.begin() + p.max_lines_per_scale, lines.end(),
                        [](const cv::Vec3f& a, const cv::Vec3f& b) { return a[2] > b[2]; });
      lines.resize(p.max_lines_per_scale);
    }
    for (const auto& l : lines)
      all.push_back({fullRho(l, s), static_cast<double>(l[1]), static_cast<double>(l[2]) * s, 0.0, s});

    if (reduced && s < 2) continue;
    const cv::Mat mask = pooled(outline, s);
    lines.clear();
    cv::HoughLines(mask, lines, 1.0, step, threshold);
    // Strongest first (ties in the accumulator's order), at most max_lines_per_scale.
    std::stable_sort(lines.begin(), lines.end(), [](const cv::Vec3f& a, const cv::Vec3f& b) { return a[2] > b[2]; });
    if (static_cast<int>(lines.size()) > p.max_lines_per_scale) lines.resize(p.max_lines_per_scale);
    cv::Mat taken(mask.size(), CV_8UC1, cv::Scalar(0));
    const cv::Rect box = cv::boundingRect(mask);
    for (const auto& l : lines) {
      const double support = claimSupport(mask, taken, box, l[0], l[1], threshold, 1, run_px);
      dir.push_back({fullRho(l, s), static_cast<double>(l[1]), static_cast<double>(l[2]) * s, support * s, s});
    }
  }
  if (all.empty())
    throw GridMapError("no wall found: no straight run of occupied pixels of at least min_wall_length");
  // Without an outline line that holds a run of min_wall_length (only scattered pixels), the outline
  // lines weigh by their votes; without any outline line, the occupied lines do.
  bool any_support = false;
  for (const auto& l : dir) any_support |= l.support > 0;
  if (dir.empty()) dir = all;
  auto weight = [any_support](const HoughLine& l) { return any_support ? l.support : l.votes; };

  // Dominant direction modulo pi/2, from a support-weighted angle histogram smoothed over the tolerance.
  const int nbins = std::max(8, static_cast<int>(std::lround((kPi / 2) / step)));
  std::vector<double> hist(nbins, 0.0);
  for (const auto& l : dir) hist[static_cast<int>(wrap(l.theta, kPi / 2) / (kPi / 2) * nbins) % nbins] += weight(l);
  const int half = std::max(1, static_cast<int>(std::lround(p.direction_tolerance_deg * kPi / 180.0 / step)));
  int best = 0;
  double best_w = -1;
  for (int b = 0; b < nbins; ++b) {
    double w = 0;
    for (int k = -half; k <= half; ++k) w += hist[(b + k + nbins) % nbins];
    if (w > best_w) { best_w = w; best = b; }
  }
  // Refine: the Hough accumulator keeps one angle of a plateau of equally strong ones, so instead take
  // the angle, within the tolerance of the peak, at which the occupied pixels' projections onto both grid
  // axes are sharpest (largest sum of squared 1-px bin counts), to a tenth of the Hough step, with a
  // parabolic fit around the best.
  const double centre = (best + 0.5) * (kPi / 2) / nbins;
  const double tol = p.direction_tolerance_deg * kPi / 180.0;
  std::vector<std::array<float, 2>> pts;
  for (int r = 0; r < grid.frame.height; ++r)
    for (int c = 0; c < grid.frame.width; ++c)
      if (grid.at(c, r) == CellState::Occupied) pts.push_back({c + 0.5f, r + 0.5f});
  const double fine = step / 10.0;
  const int nsteps = static_cast<int>(std::ceil(tol / fine));
  const int span = grid.frame.width + grid.frame.height + 2;
  std::vector<double> energy(2 * nsteps + 1, 0.0);
  std::vector<int> hist_u(2 * span + 1), hist_v(2 * span + 1);
  for (int k = -nsteps; k <= nsteps; ++k) {
    const double a = centre + k * fine, ca = std::cos(a), sa = std::sin(a);
    std::fill(hist_u.begin(), hist_u.end(), 0);
    std::fill(hist_v.begin(), hist_v.end(), 0);
    for (const auto& q : pts) {
      ++hist_u[static_cast<int>(std::floor(q[0] * ca + q[1] * sa)) + span];
      ++hist_v[static_cast<int>(std::floor(-q[0] * sa + q[1] * ca)) + span];
    }
    double e = 0;
    for (int h : hist_u) e += static_cast<double>(h) * h;
    for (int h : hist_v) e += static_cast<double>(h) * h;
    energy[k + nsteps] = e;
  }
  int kbest = 0;
  for (int k = 1; k < static_cast<int>(energy.size()); ++k)
    if (energy[k] > energy[kbest]) kbest = k;
  // The projections stay exactly as sharp while no pixel changes bin: a plateau of equal energies
  // (sums of squared counts, exact in double) around the best angle, whose middle is the estimate.
  int klast = kbest;
  while (klast + 1 < static_cast<int>(energy.size()) && energy[klast + 1] == energy[kbest]) ++klast;
  double offset = 0;
  if (klast > kbest) {
    offset = 0.5 * (klast - kbest);
  } else if (kbest > 0 && kbest + 1 < static_cast<int>(energy.size())) {
    const double em = energy[kbest - 1], e0 = energy[kbest], ep = energy[kbest + 1];
    const double den = em - 2 * e0 + ep;
    if (den < 0) offset = 0.5 * (em - ep) / den;
  }
  const double refined = centre + (kbest - nsteps + offset) * fine;
  WallResult res;
  // Canonical orientation in [-pi/4, pi/4): the u axis is the one closest to the image columns' axis.
  res.theta = wrap(refined + kPi / 4, kPi / 2) - kPi / 4;

  // Strong directions modulo pi, for the report.
  {
    const int nb = 2 * nbins;
    std::vector<double> h(nb, 0.0), sm(nb, 0.0);
    for (const auto& l : dir) h[static_cast<int>(wrap(l.theta, kPi) / kPi * nb) % nb] += weight(l);
    for (int b = 0; b < nb; ++b)
      for (int k = -half; k <= half; ++k) sm[b] += h[(b + k + nb) % nb];
    std::vector<std::pair<double, int>> peaks;
    for (int b = 0; b < nb; ++b) {
      bool is_max = sm[b] > 0;
      for (int k = -2 * half; k <= 2 * half && is_max; ++k)
        if (k != 0) {
          const double o = sm[(b + k + nb) % nb];
          if (o > sm[b] || (o == sm[b] && k < 0)) is_max = false;
        }
      if (is_max) peaks.push_back({sm[b], b});
    }
    std::sort(peaks.rbegin(), peaks.rend());
    for (const auto& pk : peaks) {
      if (pk.first < p.secondary_fraction * peaks.front().first) break;
      // The weighted mean angle of the window (a peak bin is the first of a plateau of equal sums).
      double mean = 0;
      for (int k = -half; k <= half; ++k) mean += k * h[(pk.second + k + nb) % nb];
      mean /= pk.first;
      res.directions.push_back(wrap((pk.second + 0.5 + mean) * kPi / nb, kPi));
      res.direction_weights.push_back(pk.first / peaks.front().first);
    }
  }

  // Image extent in the grid frame.
  {
    const double W = grid.frame.width, H = grid.frame.height;
    const double cx[4] = {0, W, 0, W}, cy[4] = {0, 0, H, H};
    res.u_min = res.v_min = 1e300;
    res.u_max = res.v_max = -1e300;
    for (int k = 0; k < 4; ++k) {
      double u, v;
      gridFrame(res.theta, cx[k], cy[k], u, v);
      res.u_min = std::min(res.u_min, u); res.u_max = std::max(res.u_max, u);
      res.v_min = std::min(res.v_min, v); res.v_max = std::max(res.v_max, v);
    }
  }

  // Lines along the grid axes: finest resolution first, then by votes; non-maximum suppression by spacing.
  struct Cand { int axis; double offset, votes; int scale; };
  std::vector<Cand> cands;
  const double mc = grid.frame.width * 0.5, mr = grid.frame.height * 0.5;
  for (const auto& l : all) {
    for (int axis = 0; axis < 2; ++axis) {
      const double target = res.theta + axis * kPi / 2;
      double d = l.theta - target;
      d -= std::round(d / kPi) * kPi;  // lines are undirected: compare modulo pi
      if (std::fabs(d) > tol) continue;
      // The line's point nearest to the image centre, expressed in the grid frame.
      const double ct = std::cos(l.theta), st = std::sin(l.theta);
      const double t = l.rho - (mc * ct + mr * st);
      const double pc = mc + t * ct, pr = mr + t * st;
      double u, v;
      gridFrame(res.theta, pc, pr, u, v);
      cands.push_back({axis, axis == 0 ? u : v, l.votes, l.scale});
    }
  }
  std::sort(cands.begin(), cands.end(), [](const Cand& a, const Cand& b) {
    return a.scale != b.scale ? a.scale < b.scale : a.votes > b.votes;
  });
  for (const auto& c : cands) {
    bool near = false;
    for (const auto& k : res.lines)
      if (k.axis == c.axis && std::fabs(k.offset - c.offset) < p.min_line_spacing) { near = true; break; }
    const double lo = c.axis == 0 ? res.u_min : res.v_min, hi = c.axis == 0 ? res.u_max : res.v_max;
    if (!near && c.offset > lo && c.offset < hi) res.lines.push_back({c.axis, c.offset, c.votes, c.scale});
  }
  if (res.lines.empty())
    throw GridMapError("no wall found along the dominant direction (the map has no straight walls)");
  std::sort(res.lines.begin(), res.lines.end(), [](const WallLine& a, const WallLine& b) {
    return a.axis != b.axis ? a.axis < b.axis : a.offset < b.offset;
  });
  return res;
}

}  // namespace gridmap
}  // namespace knowbot
