// Frames from depth images and organised clouds (no PCL here: the PCD reader is pcd_io.cpp).
#include "perception/frame.hpp"

#include <algorithm>
#include <cmath>

namespace knowbot {
namespace perception {

void checkIntrinsics(const Intrinsics& K) {
  const double v[4] = {K.fx, K.fy, K.cx, K.cy};
  for (double x : v)
    if (!std::isfinite(x)) throw PerceptionError("intrinsics must be finite numbers", "", "intrinsics");
  if (K.fx <= 0 || K.fy <= 0) throw PerceptionError("focal lengths fx, fy must be positive", "", "intrinsics");
}

Frame frameFromCloud(const Cloud& c, const std::string& path) {
  if (c.height <= 1)
    throw PerceptionError("the cloud is not organised (height " + std::to_string(c.height) +
                              "): tagging needs an organised RGB-D cloud, one point per pixel",
                          path, "HEIGHT");
  Frame f;
  f.width = c.width;
  f.height = c.height;
  f.xyz = c.xyz;
  if (c.rgb.empty()) f.rgb.assign(size_t(3) * f.size(), 128);
  else f.rgb = c.rgb;
  // Normalise invalid points: any non-finite coordinate or z <= 0 makes the whole point NaN.
  for (int k = 0; k < f.size(); ++k)
    if (!f.valid(k)) f.xyz[3 * k] = f.xyz[3 * k + 1] = f.xyz[3 * k + 2] = kNaN;
  return f;
}

Frame organiseCloud(const Cloud& c, const Intrinsics& K, int width, int height, std::vector<uint32_t>* labels) {
  checkIntrinsics(K);
  if (width <= 0 || height <= 0 || width > 8192 || height > 8192)
    throw PerceptionError("image size must be in 1..8192", "", "intrinsics");
  const size_t n = static_cast<size_t>(c.width) * c.height;
  if (c.xyz.size() != 3 * n) throw PerceptionError("cloud xyz does not match its size", "", "cloud");
  Frame f;
  f.width = width;
  f.height = height;
  f.rgb.assign(size_t(3) * width * height, 128);
  f.xyz.assign(size_t(3) * width * height, kNaN);
  if (labels) labels->assign(size_t(width) * height, 0);
  for (size_t i = 0; i < n; ++i) {
    const float x = c.xyz[3 * i], y = c.xyz[3 * i + 1], z = c.xyz[3 * i + 2];
    if (!(std::isfinite(x) && std::isfinite(y) && std::isfinite(z) && z > 0)) continue;
    const long u = std::lround(K.fx * x / z + K.cx), v = std::lround(K.fy * y / z + K.cy);
    if (u < 0 || v < 0 || u >= width || v >= height) continue;
    const size_t k = size_t(v) * width + u;
    const float old = f.xyz[3 * k + 2];
    if (std::isfinite(old) && old <= z) continue;
    f.xyz[3 * k] = x;
    f.xyz[3 * k + 1] = y;
    f.xyz[3 * k + 2] = z;
    if (c.rgb.size() == 3 * n)
      for (int q = 0; q < 3; ++q) f.rgb[3 * k + q] = c.rgb[3 * i + q];
    if (labels && c.label.size() == n) (*labels)[k] = c.label[i];
  }
  return f;
}

Frame frameFromDepth(const std::vector<uint8_t>& rgb, int width, int height, const std::vector<float>& depth,
                     const Intrinsics& K) {
  checkIntrinsics(K);
  if (width <= 0 || height <= 0) throw PerceptionError("empty image", "", "rgb");
  if (rgb.size() != size_t(3) * width * height)
    throw PerceptionError("colour image is not width x height x 3", "", "rgb");
  if (depth.size() != size_t(width) * height)
    throw PerceptionError("depth image is not width x height", "", "depth");
  Frame f;
  f.width = width;
  f.height = height;
  f.rgb = rgb;
  f.xyz.resize(size_t(3) * width * height);
  for (int r = 0; r < height; ++r)
    for (int c = 0; c < width; ++c) {
      const int k = r * width + c;
      const float z = depth[k];
      if (!(std::isfinite(z) && z > 0.f)) {
        f.xyz[3 * k] = f.xyz[3 * k + 1] = f.xyz[3 * k + 2] = kNaN;
        continue;
      }
      f.xyz[3 * k] = static_cast<float>((c - K.cx) * z / K.fx);
      f.xyz[3 * k + 1] = static_cast<float>((r - K.cy) * z / K.fy);
      f.xyz[3 * k + 2] = z;
    }
  return f;
}

bool normalAt(const Frame& f, int k, int step, double jump_abs, double jump_rel, Eigen::Vector3f& n) {
  const int W = f.width, H = f.height, r = k / W, c = k % W;
  if (!f.valid(k)) return false;
  const float z = f.xyz[3 * k + 2];
  const float per_px = static_cast<float>(jump_abs + jump_rel * z * z);
  for (int s = std::max(1, step);; s /= 2) {
    const bool inside = r - s >= 0 && r + s < H && c - s >= 0 && c + s < W;
    if (inside) {
      const int kl = k - s, kr = k + s, ku = k - s * W, kd = k + s * W;
      if (f.valid(kl) && f.valid(kr) && f.valid(ku) && f.valid(kd)) {
        const Eigen::Vector3f a = f.point(kr) - f.point(kl), b = f.point(kd) - f.point(ku);
        const float lim = 2 * s * per_px;
        if (a.norm() <= lim && b.norm() <= lim) {
          n = a.cross(b);
          const float len = n.norm();
          if (!(len > 0)) return false;
          n /= len;
          if (n.dot(f.point(k)) > 0) n = -n;
          return true;
        }
      }
    }
    if (s == 1) return false;
  }
}

std::vector<float> depthOf(const Frame& f) {
  std::vector<float> d(f.size());
  for (int k = 0; k < f.size(); ++k) d[k] = f.valid(k) ? f.xyz[3 * k + 2] : kNaN;
  return d;
}

}  // namespace perception
}  // namespace knowbot
