// Laser-dot detection: candidates are connected bright/laser-coloured foreground blobs that hold both a bright
// core and a halo in a laser band, are compact and brighter than their surroundings; depth filters follow.
#include "perception/dot.hpp"

#include <algorithm>
#include <cmath>

#include <opencv2/imgproc.hpp>

namespace knowbot {
namespace perception {

const char* outcomeName(DotOutcome o) {
  switch (o) {
    case DotOutcome::None: return "none";
    case DotOutcome::One: return "one";
    case DotOutcome::Several: return "several";
  }
  return "?";
}

namespace {

inline bool inRed(double hue, const DotParams& p) { return hue >= p.red_hue_low || hue <= p.red_hue_high; }
inline bool inGreen(double hue, const DotParams& p) { return hue >= p.green_hue_low && hue <= p.green_hue_high; }

}  // namespace

DotResult detectDots(const Frame& f, const std::vector<uint8_t>& fg, const Eigen::Isometry3d& s2r, const DotParams& p,
                     const std::vector<uint8_t>& bg) {
  if (!f.consistent()) throw PerceptionError("frame buffers do not match its size", "", "frame");
  const int W = f.width, H = f.height, N = W * H;
  if (!fg.empty() && fg.size() != size_t(N))
    throw PerceptionError("foreground mask is not " + std::to_string(W) + " x " + std::to_string(H), "", "foreground");
  if (!bg.empty() && bg.size() != size_t(3) * N)
    throw PerceptionError("background image is not " + std::to_string(W) + " x " + std::to_string(H) + " RGB", "", "background");
  DotResult res;
  if (!p.red && !p.green) return res;
  const bool diff = !bg.empty();
  const int gain_min = static_cast<int>(std::lround(255 * p.halo_gain));

  // HSV of the frame (OpenCV: H 0..180, S and V 0..255).
  cv::Mat rgb(H, W, CV_8UC3, const_cast<uint8_t*>(f.rgb.data()));
  cv::Mat hsv;
  cv::cvtColor(rgb, hsv, cv::COLOR_RGB2HSV);
  const uint8_t core_v = static_cast<uint8_t>(std::lround(255 * p.core_value));
  const uint8_t core_s = static_cast<uint8_t>(std::lround(255 * p.core_saturation));
  const uint8_t core_tint = static_cast<uint8_t>(std::lround(255 * p.core_tint));
  const uint8_t halo_s = static_cast<uint8_t>(std::lround(255 * p.halo_saturation));
  const uint8_t halo_v = static_cast<uint8_t>(std::lround(255 * p.halo_value));
  // Per-hue lookup: 1 = red band, 2 = green band.
  uint8_t band[181];
  for (int h = 0; h <= 180; ++h) {
    const double deg = 2.0 * h;
    band[h] = (p.red && inRed(deg, p)) ? 1 : (p.green && inGreen(deg, p)) ? 2 : 0;
  }
  // Candidate pixels: 1 = core, 2 = red halo, 3 = green halo.
  cv::Mat cls(H, W, CV_8U, cv::Scalar(0));
  for (int r = 0; r < H; ++r) {
    const uint8_t* px = hsv.ptr<uint8_t>(r);
    uint8_t* out = cls.ptr<uint8_t>(r);
    for (int c = 0; c < W; ++c, px += 3) {
      if (!fg.empty() && !fg[r * W + c]) continue;
      const uint8_t h = px[0], s = px[1], v = px[2];
      if (diff) {  // the light added to the background: its colour is the laser's
        const int k = 3 * (r * W + c);
        const int dr = f.rgb[k] - bg[k], dg = f.rgb[k + 1] - bg[k + 1], db = f.rgb[k + 2] - bg[k + 2];
        const int gain = std::max({dr, dg, db});
        if (gain < gain_min) continue;
        if (p.red && dr >= gain_min && dr >= p.band_ratio * std::max({dg, db, 0})) out[c] = 2;
        else if (p.green && dg >= gain_min && dg >= p.band_ratio * std::max({dr, db, 0})) out[c] = 3;
        else if (v >= core_v) out[c] = 1;
        continue;
      }
      const uint8_t b = band[h];
      if (v >= core_v && (s <= core_s || b)) out[c] = 1;
      else if (b && s >= halo_s && v >= halo_v) out[c] = b == 1 ? 2 : 3;
    }
  }
  cv::Mat cand = cls > 0, labels, stats, centroids;
  const int n = cv::connectedComponentsWithStats(cand, labels, stats, centroids, 8, CV_32S);
  if (n <= 1) return res;
  // Per component: core, red-halo and green-halo counts, the brightest value.
  std::vector<int> ncore(n, 0), nred(n, 0), ngreen(n, 0), vmax(n, 0), gmax(n, 0);
  for (int r = 0; r < H; ++r) {
    const int* lab = labels.ptr<int>(r);
    const uint8_t* k = cls.ptr<uint8_t>(r);
    const uint8_t* px = hsv.ptr<uint8_t>(r);
    for (int c = 0; c < W; ++c) {
      const int l = lab[c];
      if (!l) continue;
      if (k[c] == 1) ++ncore[l];
      else if (k[c] == 2) ++nred[l];
      else ++ngreen[l];
      // Tinted core pixels count for their band too (a saturated core still has the laser's hue).
      if (!diff && k[c] == 1 && px[3 * c + 1] >= core_tint) {
        if (band[px[3 * c]] == 1) ++nred[l];
        else if (band[px[3 * c]] == 2) ++ngreen[l];
      }
      vmax[l] = std::max<int>(vmax[l], px[3 * c + 2]);
      if (diff) {
        const int q = 3 * (r * W + c);
        gmax[l] = std::max({gmax[l], f.rgb[q] - bg[q], f.rgb[q + 1] - bg[q + 1], f.rgb[q + 2] - bg[q + 2]});
      }
    }
  }
  for (int l = 1; l < n; ++l) {
    DotCandidate d;
    const int x0 = stats.at<int>(l, cv::CC_STAT_LEFT), y0 = stats.at<int>(l, cv::CC_STAT_TOP);
    const int bw = stats.at<int>(l, cv::CC_STAT_WIDTH), bh = stats.at<int>(l, cv::CC_STAT_HEIGHT);
    d.area = stats.at<int>(l, cv::CC_STAT_AREA);
    d.row = centroids.at<double>(l, 1);
    d.col = centroids.at<double>(l, 0);
    d.colour = nred[l] >= ngreen[l] ? "red" : "green";
    auto reject = [&](const char* why) { res.rejected.emplace_back(d, why); };
    if (d.area < p.min_area) { reject("area"); continue; }
    if (d.area > p.max_area) { reject("area"); continue; }
    if (std::max(bw, bh) > p.max_elongation * std::min(bw, bh)) { reject("shape"); continue; }
    if (ncore[l] == 0 && !diff) { reject("no_core"); continue; }
    if (nred[l] + ngreen[l] == 0) { reject("no_halo"); continue; }
    // Ring around the bounding box: mean value of the pixels that are not part of this component.
    const int R = p.ring;
    const int rx0 = std::max(0, x0 - R), ry0 = std::max(0, y0 - R);
    const int rx1 = std::min(W - 1, x0 + bw - 1 + R), ry1 = std::min(H - 1, y0 + bh - 1 + R);
    double ring_sum = 0;
    int ring_n = 0;
    for (int r = ry0; r <= ry1; ++r) {
      const int* lab = labels.ptr<int>(r);
      const uint8_t* px = hsv.ptr<uint8_t>(r);
      for (int c = rx0; c <= rx1; ++c) {
        const bool inside = r >= y0 && r < y0 + bh && c >= x0 && c < x0 + bw;
        if (inside || lab[c] == l) continue;
        ring_sum += px[3 * c + 2];
        ++ring_n;
      }
    }
    const double ring_v = ring_n ? ring_sum / ring_n : 0.0;
    d.contrast = (diff ? gmax[l] : vmax[l] - ring_v) / 255.0;
    if (d.contrast < p.min_contrast) { reject("contrast"); continue; }
    // Sub-pixel centre: centroid weighted by the value above the ring, over the component and a 1-px border.
    double sw = 0, sr = 0, sc = 0;
    for (int r = std::max(0, y0 - 1); r <= std::min(H - 1, y0 + bh); ++r) {
      const uint8_t* px = hsv.ptr<uint8_t>(r);
      for (int c = std::max(0, x0 - 1); c <= std::min(W - 1, x0 + bw); ++c) {
        double w;
        if (diff) {
          const int q = 3 * (r * W + c);
          w = std::max({0, f.rgb[q] - bg[q], f.rgb[q + 1] - bg[q + 1], f.rgb[q + 2] - bg[q + 2]});
        } else {
          w = std::max(0.0, px[3 * c + 2] - ring_v);
        }
        sw += w;
        sr += w * r;
        sc += w * c;
      }
    }
    if (sw > 0) {
      d.row = sr / sw;
      d.col = sc / sw;
    }
    // Depth: the valid point nearest the centre, within depth_search pixels.
    const int cr = static_cast<int>(std::lround(d.row)), cc = static_cast<int>(std::lround(d.col));
    int best = -1, bestd = 1 << 30;
    for (int r = std::max(0, cr - p.depth_search); r <= std::min(H - 1, cr + p.depth_search); ++r)
      for (int c = std::max(0, cc - p.depth_search); c <= std::min(W - 1, cc + p.depth_search); ++c) {
        const int k = r * W + c, dd = (r - cr) * (r - cr) + (c - cc) * (c - cc);
        if (f.valid(k) && dd < bestd) {
          bestd = dd;
          best = k;
        }
      }
    if (best >= 0) {
      const Eigen::Vector3d ps = f.point(best).cast<double>();
      d.has_depth = true;
      d.range = ps.norm();
      d.height = (s2r * ps).z();
      if (d.range > p.max_range) { reject("range"); continue; }
      if (d.height > p.max_height) { reject("height"); continue; }
    }
    const double halo = double(nred[l] + ngreen[l]) / d.area;
    d.score = d.contrast * (0.5 + 0.5 * std::min(1.0, halo)) * std::min(1.0, d.area / 8.0);
    res.candidates.push_back(d);
  }
  if (res.rejected.size() > 64) res.rejected.resize(64);  // a cluttered frame without foreground: keep the first
  std::sort(res.candidates.begin(), res.candidates.end(),
            [](const DotCandidate& a, const DotCandidate& b) { return a.score > b.score; });
  res.outcome = res.candidates.empty() ? DotOutcome::None
                : res.candidates.size() == 1 ? DotOutcome::One : DotOutcome::Several;
  return res;
}

}  // namespace perception
}  // namespace knowbot
