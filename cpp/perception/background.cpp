// Multimodal per-pixel background model: clustering of each pixel's samples into colour modes.
#include "perception/background.hpp"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include <opencv2/imgproc.hpp>

namespace knowbot {
namespace perception {

const char* statusName(BackgroundStatus s) {
  switch (s) {
    case BackgroundStatus::Ready: return "ready";
    case BackgroundStatus::TooFewFrames: return "too_few_frames";
    case BackgroundStatus::RobotMoved: return "robot_moved";
    case BackgroundStatus::SceneChanged: return "scene_changed";
  }
  return "?";
}

BackgroundModel::BackgroundModel(int width, int height, const BackgroundParams& params)
    : w_(width), h_(height), p_(params) {
  if (width <= 0 || height <= 0) throw PerceptionError("background model: empty frame size", "", "background");
  if (p_.max_modes < 1 || p_.max_modes > 8) throw PerceptionError("max_modes must be in 1..8", "", "background.max_modes");
  if (p_.mode_tolerance < 1 || p_.match_tolerance < 1)
    throw PerceptionError("tolerances must be positive", "", "background.mode_tolerance");
  if (!(p_.min_mode_fraction > 0 && p_.min_mode_fraction <= 1))
    throw PerceptionError("min_mode_fraction must be in (0, 1]", "", "background.min_mode_fraction");
  const size_t n = size_t(w_) * h_;
  sum_.assign(n * p_.max_modes * 3, 0.f);
  count_.assign(n * p_.max_modes, 0);
}

void BackgroundModel::add(const std::vector<uint8_t>& rgb, const Pose2D& odo) {
  const size_t n = size_t(w_) * h_;
  if (rgb.size() != 3 * n)
    throw PerceptionError("background frame is not " + std::to_string(w_) + " x " + std::to_string(h_) + " RGB", "",
                          "background");
  if (frames_ == 0) first_ = odo;
  max_dt_ = std::max(max_dt_, std::hypot(odo.x - first_.x, odo.y - first_.y));
  max_dr_ = std::max(max_dr_, std::abs(wrapAngle(odo.theta - first_.theta)));
  if (frames_ >= 65535) return;
  // The camera's own motion: the shift of this frame against the first (half resolution, phase correlation).
  {
    cv::Mat rgbm(h_, w_, CV_8UC3, const_cast<uint8_t*>(rgb.data())), grey, small, f32;
    cv::cvtColor(rgbm, grey, cv::COLOR_RGB2GRAY);
    cv::resize(grey, small, cv::Size(std::max(1, w_ / 2), std::max(1, h_ / 2)), 0, 0, cv::INTER_AREA);
    small.convertTo(f32, CV_32F);
    if (frames_ == 0) {
      first_grey_.assign(f32.begin<float>(), f32.end<float>());
    } else if (f32.cols >= 8 && f32.rows >= 8) {
      cv::Mat first(f32.rows, f32.cols, CV_32F, first_grey_.data());
      cv::Mat win;
      cv::createHanningWindow(win, f32.size(), CV_32F);
      const cv::Point2d sh = cv::phaseCorrelate(first, f32, win);
      max_shift_ = std::max(max_shift_, 2.0 * std::hypot(sh.x, sh.y));
    }
  }
  ++frames_;
  final_ = false;
  const int K = p_.max_modes;
  const float tol = static_cast<float>(p_.mode_tolerance);
  for (size_t k = 0; k < n; ++k) {
    const float r = rgb[3 * k], g = rgb[3 * k + 1], b = rgb[3 * k + 2];
    float* s = &sum_[k * K * 3];
    uint16_t* c = &count_[k * K];
    int best = -1;
    float bestd = tol + 1;
    for (int m = 0; m < K; ++m) {
      if (c[m] == 0) continue;
      const float inv = 1.f / c[m];
      const float d = std::max({std::abs(s[3 * m] * inv - r), std::abs(s[3 * m + 1] * inv - g), std::abs(s[3 * m + 2] * inv - b)});
      if (d < bestd) {
        bestd = d;
        best = m;
      }
    }
    if (best >= 0 && bestd <= tol) {
      s[3 * best] += r;
      s[3 * best + 1] += g;
      s[3 * best + 2] += b;
      ++c[best];
      continue;
    }
    // No mode matches: take an empty slot, else replace the weakest mode.
    int slot = -1;
    for (int m = 0; m < K; ++m)
      if (c[m] == 0) {
        slot = m;
        break;
      }
    if (slot < 0) {
      slot = 0;
      for (int m = 1; m < K; ++m)
        if (c[m] < c[slot]) slot = m;
    }
    s[3 * slot] = r;
    s[3 * slot + 1] = g;
    s[3 * slot + 2] = b;
    c[slot] = 1;
  }
}

void BackgroundModel::finalise() const {
  if (final_) return;
  const size_t n = size_t(w_) * h_;
  const int K = p_.max_modes;
  bg_.assign(n * K * 3, 0);
  nbg_.assign(n, 0);
  const double need = std::max(1.0, p_.min_mode_fraction * frames_);
  const double stable = p_.stable_fraction * frames_;
  size_t unstable = 0;
  for (size_t k = 0; k < n; ++k) {
    const float* s = &sum_[k * K * 3];
    const uint16_t* c = &count_[k * K];
    int kept = 0, strongest = 0;
    for (int m = 0; m < K; ++m) {
      strongest = std::max<int>(strongest, c[m]);
      if (c[m] == 0 || c[m] < need) continue;
      for (int q = 0; q < 3; ++q) bg_[(k * K + kept) * 3 + q] = static_cast<uint8_t>(std::lround(s[3 * m + q] / c[m]));
      ++kept;
    }
    nbg_[k] = static_cast<uint8_t>(kept);
    if (strongest < stable) ++unstable;
  }
  unstable_ = frames_ ? double(unstable) / n : 1.0;
  final_ = true;
}

double BackgroundModel::unstableFraction() const {
  finalise();
  return unstable_;
}

BackgroundStatus BackgroundModel::status() const {
  if (max_dt_ > p_.max_translation || max_dr_ > p_.max_rotation) return BackgroundStatus::RobotMoved;
  if (frames_ < p_.min_frames) return BackgroundStatus::TooFewFrames;
  if (max_shift_ > p_.max_image_shift || unstableFraction() > p_.max_unstable) return BackgroundStatus::SceneChanged;
  return BackgroundStatus::Ready;
}

std::string BackgroundModel::explain() const {
  char buf[256];
  switch (status()) {
    case BackgroundStatus::Ready:
      std::snprintf(buf, sizeof buf, "background ready from %d frames (%.0f%% of pixels unstable)", frames_, 100 * unstableFraction());
      break;
    case BackgroundStatus::TooFewFrames:
      std::snprintf(buf, sizeof buf, "%d frames gathered, %d needed: keep the robot still a little longer", frames_, p_.min_frames);
      break;
    case BackgroundStatus::RobotMoved:
      std::snprintf(buf, sizeof buf,
                    "the robot moved while the background was gathered (%.3f m, %.3f rad; allowed %.3f m, %.3f rad): "
                    "stop the robot and gather again",
                    max_dt_, max_dr_, p_.max_translation, p_.max_rotation);
      break;
    case BackgroundStatus::SceneChanged:
      if (max_shift_ > p_.max_image_shift)
        std::snprintf(buf, sizeof buf,
                      "the image shifted by %.1f pixels while the background was gathered (allowed %.1f): the camera "
                      "moved; keep the robot still and gather again",
                      max_shift_, p_.max_image_shift);
      else
        std::snprintf(buf, sizeof buf,
                      "%.0f%% of the pixels had no steady colour while the background was gathered (allowed %.0f%%): "
                      "the scene moved; gather again",
                      100 * unstableFraction(), 100 * p_.max_unstable);
      break;
  }
  return buf;
}

std::vector<uint8_t> BackgroundModel::backgroundImage() const {
  if (status() != BackgroundStatus::Ready) throw PerceptionError("background model not usable: " + explain(), "", "background");
  finalise();
  // Kept modes are stored in slot order; the strongest is the one with the largest count among them.
  const size_t n = size_t(w_) * h_;
  const int K = p_.max_modes;
  std::vector<uint8_t> img(3 * n, 0);
  for (size_t k = 0; k < n; ++k) {
    const uint16_t* c = &count_[k * K];
    const float* s = &sum_[k * K * 3];
    int best = -1;
    for (int m = 0; m < K; ++m)
      if (c[m] > 0 && (best < 0 || c[m] > c[best])) best = m;
    if (best < 0) continue;
    for (int q = 0; q < 3; ++q) img[3 * k + q] = static_cast<uint8_t>(std::lround(s[3 * best + q] / c[best]));
  }
  return img;
}

std::vector<uint8_t> BackgroundModel::foreground(const std::vector<uint8_t>& rgb, std::vector<uint8_t>* reference) const {
  const size_t n = size_t(w_) * h_;
  if (rgb.size() != 3 * n)
    throw PerceptionError("frame is not " + std::to_string(w_) + " x " + std::to_string(h_) + " RGB like the background",
                          "", "background");
  const BackgroundStatus st = status();
  if (st != BackgroundStatus::Ready) throw PerceptionError("background model not usable: " + explain(), "", "background");
  finalise();
  const int K = p_.max_modes, tol = p_.match_tolerance, R = std::clamp(p_.neighbourhood, 0, 3);
  std::vector<uint8_t> fg(n, 255);
  if (reference) reference->assign(3 * n, 0);
  for (int r = 0; r < h_; ++r)
    for (int c = 0; c < w_; ++c) {
      const size_t k = size_t(r) * w_ + c;
      const int cr = rgb[3 * k], cg = rgb[3 * k + 1], cb = rgb[3 * k + 2];
      int best = 1 << 30;
      const uint8_t* bestm = nullptr;
      // The pixel's own modes first (the common case ends here), then its neighbours'.
      for (int ring = 0; ring <= R && best > tol; ++ring)
        for (int dr = -ring; dr <= ring; ++dr)
          for (int dc = -ring; dc <= ring; ++dc) {
            if (std::max(std::abs(dr), std::abs(dc)) != ring) continue;
            const int rr = r + dr, cc = c + dc;
            if (rr < 0 || rr >= h_ || cc < 0 || cc >= w_) continue;
            const size_t q = size_t(rr) * w_ + cc;
            const uint8_t* m = &bg_[q * K * 3];
            for (int j = 0; j < nbg_[q]; ++j, m += 3) {
              const int d = std::max({std::abs(m[0] - cr), std::abs(m[1] - cg), std::abs(m[2] - cb)});
              if (d < best) {
                best = d;
                bestm = m;
              }
            }
          }
      if (best <= tol) fg[k] = 0;
      if (reference && bestm)
        for (int j = 0; j < 3; ++j) (*reference)[3 * k + j] = bestm[j];
      else if (reference)
        for (int j = 0; j < 3; ++j) (*reference)[3 * k + j] = rgb[3 * k + j];
    }
  return fg;
}

}  // namespace perception
}  // namespace knowbot
