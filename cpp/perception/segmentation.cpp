// Seeded region growing on an organised cloud, stopped by depth jumps, concave creases and discarded planes.
#include "perception/segmentation.hpp"

#include "perception/frame.hpp"

#include <algorithm>
#include <cmath>
#include <deque>

#include <Eigen/Eigenvalues>

namespace knowbot {
namespace perception {

const char* outcomeName(SegmentOutcome o) {
  switch (o) {
    case SegmentOutcome::Object: return "object";
    case SegmentOutcome::NoDepth: return "no_depth";
    case SegmentOutcome::OnStructure: return "on_structure";
    case SegmentOutcome::TooSmall: return "too_small";
  }
  return "?";
}

namespace {

/** Lazily computed normals and crease flags of an organised frame. */
class Surface {
 public:
  Surface(const Frame& f, const SegmentParams& p) : f_(f), p_(p), W_(f.width), H_(f.height) {
    normal_.assign(size_t(3) * W_ * H_, 0.f);
    state_.assign(size_t(W_) * H_, 0);
  }

  /** Normal of pixel k, or false when undefined. */
  bool normal(int k, Eigen::Vector3f& n) {
    uint8_t& st = state_[k];
    if (!(st & 1)) {
      st |= 1;
      Eigen::Vector3f m;
      if (compute(k, m)) {
        st |= 2;
        normal_[3 * k] = m.x();
        normal_[3 * k + 1] = m.y();
        normal_[3 * k + 2] = m.z();
      }
    }
    if (!(st & 2)) return false;
    n = Eigen::Vector3f(normal_[3 * k], normal_[3 * k + 1], normal_[3 * k + 2]);
    return true;
  }

  /** True when pixel k sits in a concave crease (two surfaces meeting inwards, as an object on a support). */
  bool crease(int k) {
    uint8_t& st = state_[k];
    if (st & 4) return st & 8;
    st |= 4;
    const int r = k / W_, c = k % W_, t = p_.crease_step;
    static const int dirs[4][2] = {{0, 1}, {1, 0}, {1, 1}, {1, -1}};
    for (const auto& d : dirs) {
      const int r1 = r - t * d[0], c1 = c - t * d[1], r2 = r + t * d[0], c2 = c + t * d[1];
      if (r1 < 0 || r2 >= H_ || c1 < 0 || c1 >= W_ || c2 < 0 || c2 >= W_) continue;
      const int k1 = r1 * W_ + c1, k2 = r2 * W_ + c2;
      if (!f_.valid(k1) || !f_.valid(k2)) continue;
      const Eigen::Vector3f x1 = f_.point(k1), x2 = f_.point(k2);
      const Eigen::Vector3f dx = x1 - x2;
      const float len = dx.norm();
      const float z = x1.z();
      if (len <= 0 || len > 2 * t * (p_.jump_abs + p_.jump_rel * z * z)) continue;  // a jump, not a crease
      Eigen::Vector3f n1, n2;
      if (!normal(k1, n1) || !normal(k2, n2)) continue;
      if ((n1 - n2).dot(dx) / len < -p_.concave_tolerance) {
        st |= 8;
        return true;
      }
    }
    return false;
  }

  bool compute(int k, Eigen::Vector3f& n) const {
    return normalAt(f_, k, p_.normal_step, p_.jump_abs, p_.jump_rel, n);
  }

  std::vector<float> normal_;

 private:
  const Frame& f_;
  const SegmentParams& p_;
  int W_, H_;
  std::vector<uint8_t> state_;  // bit 0 normal computed, 1 normal valid, 2 crease computed, 3 crease
};

/** Least-squares plane through points (PCA), normal towards the sensor. */
bool fitPlane(const Frame& f, const std::vector<int>& idx, Plane& out) {
  if (idx.size() < 3) return false;
  Eigen::Vector3d mean = Eigen::Vector3d::Zero();
  for (int k : idx) mean += f.point(k).cast<double>();
  mean /= double(idx.size());
  Eigen::Matrix3d C = Eigen::Matrix3d::Zero();
  for (int k : idx) {
    const Eigen::Vector3d d = f.point(k).cast<double>() - mean;
    C += d * d.transpose();
  }
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(C);
  Eigen::Vector3d n = es.eigenvectors().col(0);
  if (!n.allFinite() || n.norm() == 0) return false;
  n.normalize();
  if (n.dot(mean) > 0) n = -n;
  out.normal = n.cast<float>();
  out.d = static_cast<float>(-n.dot(mean));
  out.inliers = static_cast<int>(idx.size());
  return true;
}

Plane fitTangentPlane(const Frame& f, Surface& surf, int seed, const SegmentParams& p, std::vector<int>& face_out) {
  const int W = f.width, H = f.height, r0 = seed / W, c0 = seed % W;
  const Eigen::Vector3f s = f.point(seed);
  // Start: the points in a small window around the seed, close to it in 3-D.
  std::vector<int> idx;
  const int w = p.tangent_window;
  const float near = static_cast<float>(3 * (p.jump_abs + p.jump_rel * s.z() * s.z()) * w);
  for (int r = std::max(0, r0 - w); r <= std::min(H - 1, r0 + w); ++r)
    for (int c = std::max(0, c0 - w); c <= std::min(W - 1, c0 + w); ++c) {
      const int k = r * W + c;
      if (f.valid(k) && (f.point(k) - s).norm() <= near) idx.push_back(k);
    }
  Plane pl;
  Eigen::Vector3f n0;
  if (!fitPlane(f, idx, pl)) {
    if (!surf.normal(seed, n0)) n0 = -s.normalized();
    pl.normal = n0;
    pl.d = -n0.dot(s);
    return pl;
  }
  // Refine over the face: the pixels connected to the seed that lie on the plane and face its way.
  const float pd = static_cast<float>(p.planes.distance);
  const float cos_face = static_cast<float>(std::cos(p.same_face_angle * 3.14159265358979323846 / 180.0));
  std::vector<int> mark(size_t(W) * H, -1);
  const int dr[4] = {-1, 1, 0, 0}, dc[4] = {0, 0, -1, 1};
  for (int it = 0; it < 3; ++it) {
    std::vector<int> face{seed};
    mark[seed] = it;
    for (size_t h = 0; h < face.size() && face.size() < size_t(p.tangent_max_pixels); ++h) {
      const int k = face[h], r = k / W, c = k % W;
      for (int e = 0; e < 4; ++e) {
        const int rr = r + dr[e], cc = c + dc[e];
        if (rr < 0 || rr >= H || cc < 0 || cc >= W) continue;
        const int q = rr * W + cc;
        if (mark[q] == it || !f.valid(q)) continue;
        mark[q] = it;
        if (std::abs(pl.signedDistance(f.point(q))) > pd) continue;
        Eigen::Vector3f n;
        if (!surf.normal(q, n) || n.dot(pl.normal) < cos_face) continue;
        face.push_back(q);
      }
    }
    face_out = face;
    if (face.size() < idx.size()) break;  // curved: keep the local fit
    Plane refined;
    if (!fitPlane(f, face, refined)) break;
    pl = refined;
  }
  // Through the seed itself (the dot is on the surface by definition).
  pl.d = -pl.normal.dot(s);
  return pl;
}

}  // namespace

double depthNoise(const Frame& f) {
  const int W = f.width, H = f.height;
  std::vector<float> e;
  e.reserve(size_t(W) * H / 2);
  for (int r = 0; r < H; r += 2)
    for (int c = 1; c + 1 < W; ++c) {
      const int k = r * W + c;
      if (!f.valid(k - 1) || !f.valid(k) || !f.valid(k + 1)) continue;
      const float a = f.xyz[3 * (k - 1) + 2], b = f.xyz[3 * k + 2], d = f.xyz[3 * (k + 1) + 2];
      if (std::abs(a - b) > 0.05f || std::abs(d - b) > 0.05f) continue;
      e.push_back(std::abs(a - 2 * b + d) / (b * b));
    }
  if (e.size() < 100) return 0;
  const size_t keep = e.size() * 95 / 100;
  std::nth_element(e.begin(), e.begin() + keep, e.end());
  double sum = 0;
  for (size_t q = 0; q < keep; ++q) sum += e[q];
  // E|x1 - 2 x2 + x3| = sqrt(6) sigma sqrt(2 / pi) for white noise.
  return sum / keep * std::sqrt(3.14159265358979323846 / 2) / std::sqrt(6.0);
}

Frame smoothDepth(const Frame& f, int max_radius, double target, double jump_abs, double jump_rel, double* k_out) {
  Frame out = f;
  const double kappa = max_radius > 0 && target > 0 ? depthNoise(f) : 0.0;
  if (k_out) *k_out = kappa;
  if (kappa <= 0) return out;
  const int W = f.width, H = f.height;
  std::vector<float> z(f.size()), tmp(f.size());
  for (int k = 0; k < f.size(); ++k) z[k] = f.valid(k) ? f.xyz[3 * k + 2] : kNaN;
  bool any = false;
  auto pass = [&](const std::vector<float>& in, std::vector<float>& res, bool rows) {
    for (int k = 0; k < W * H; ++k) {
      const float zc = in[k];
      res[k] = zc;
      if (!std::isfinite(zc)) continue;
      const int radius = std::min(max_radius, static_cast<int>(kappa * zc * zc / target));
      if (radius <= 0) continue;
      any = true;
      const int r = k / W, c = k % W;
      const float tol = static_cast<float>(jump_abs + jump_rel * zc * zc);
      double sum = zc;
      int n = 1;
      for (int dir = -1; dir <= 1; dir += 2) {  // outwards from the centre, up to the first gap or jump
        float prev = zc;
        for (int d = 1; d <= radius; ++d) {
          const int rr = rows ? r : r + dir * d, cc = rows ? c + dir * d : c;
          if (rr < 0 || rr >= H || cc < 0 || cc >= W) break;
          const float zq = in[rr * W + cc];
          if (!std::isfinite(zq) || std::abs(zq - prev) > tol) break;
          sum += zq;
          ++n;
          prev = zq;
        }
      }
      res[k] = static_cast<float>(sum / n);
    }
  };
  pass(z, tmp, true);
  if (!any) return out;
  pass(tmp, z, false);
  for (int k = 0; k < W * H; ++k) {
    if (!f.valid(k)) continue;
    const float s = z[k] / f.xyz[3 * k + 2];
    out.xyz[3 * k] *= s;
    out.xyz[3 * k + 1] *= s;
    out.xyz[3 * k + 2] = z[k];
  }
  return out;
}

std::vector<float> pixelNormals(const Frame& f, int step) {
  SegmentParams p;
  p.normal_step = step;
  Surface s(f, p);
  std::vector<float> out(size_t(3) * f.size(), kNaN);
  for (int k = 0; k < f.size(); ++k) {
    Eigen::Vector3f n;
    if (f.valid(k) && s.normal(k, n)) {
      out[3 * k] = n.x();
      out[3 * k + 1] = n.y();
      out[3 * k + 2] = n.z();
    }
  }
  return out;
}

SegmentResult segmentSeeded(const Frame& raw, double dot_row, double dot_col, const SegmentParams& p) {
  if (!raw.consistent()) throw PerceptionError("frame buffers do not match its size", "", "frame");
  if (p.normal_step < 1 || p.normal_step > 10 || p.crease_step < 1 || p.crease_step > 10)
    throw PerceptionError("normal_step and crease_step must be in 1..10", "", "segment");
  const int W = raw.width, H = raw.height, N = W * H;
  if (!(std::isfinite(dot_row) && std::isfinite(dot_col)) || dot_row < -0.5 || dot_col < -0.5 || dot_row >= H - 0.5 ||
      dot_col >= W - 0.5)
    throw PerceptionError("the dot (" + std::to_string(dot_row) + ", " + std::to_string(dot_col) + ") is outside the " +
                              std::to_string(H) + " x " + std::to_string(W) + " image (row, col are 0-based)",
                          "", "dot");
  SegmentResult res;
  res.mask.assign(N, 0);
  const Frame f = smoothDepth(raw, p.smooth_max_radius, p.smooth_target, p.jump_abs, p.jump_rel, &res.depth_noise);
  const int r0 = static_cast<int>(std::lround(dot_row)), c0 = static_cast<int>(std::lround(dot_col));

  // 1. The seed: the valid pixel nearest the dot.
  int seed = -1, bestd = 1 << 30;
  for (int r = std::max(0, r0 - p.seed_radius); r <= std::min(H - 1, r0 + p.seed_radius); ++r)
    for (int c = std::max(0, c0 - p.seed_radius); c <= std::min(W - 1, c0 + p.seed_radius); ++c) {
      const int k = r * W + c, d = (r - r0) * (r - r0) + (c - c0) * (c - c0);
      if (f.valid(k) && d < bestd) {
        bestd = d;
        seed = k;
      }
    }
  if (seed < 0) {
    res.outcome = SegmentOutcome::NoDepth;
    res.message = "no depth at the dot (NaN or zero within " + std::to_string(p.seed_radius) +
                  " pixels): point at a surface the depth sensor sees";
    return res;
  }
  res.seed_index = seed;
  res.seed_point = f.point(seed);

  Surface surf(f, p);
  // 2. Planes; the dot lies on them, behind them (faces of the pointed object), or in front (discarded).
  res.planes = extractPlanes(f, p.planes);
  const float pd = static_cast<float>(p.planes.distance);
  std::vector<char> discard(res.planes.planes.size(), 0);
  float best_abs = pd + 1;
  for (size_t q = 0; q < res.planes.planes.size(); ++q) {
    const float sd = res.planes.planes[q].signedDistance(res.seed_point);
    int role = 2;
    if (std::abs(sd) <= pd) {
      role = 1;
      if (std::abs(sd) < best_abs) {
        best_abs = std::abs(sd);
        res.seed_plane = static_cast<int>(q);
      }
    } else if (sd > pd) {
      role = 0;
      discard[q] = 1;
    }
    res.plane_role.push_back(role);
  }

  // 3. Region growing from the seed.
  std::vector<uint8_t> state(N, 0);  // 1 in region, 2 stopped by a crease (band candidate)
  const float cos_plane = static_cast<float>(std::cos(p.plane_normal_angle * 3.14159265358979323846 / 180.0));
  // The tangent plane at the dot, fitted over the face around it. A convex object lies wholly behind it, and no
  // other part of it faces the same way from farther back: things in front of it (lying on the pointed
  // surface, occluders) and parallel surfaces behind it (the support under a box lying flat, the box below in a
  // stack) are not the pointed object.
  std::vector<int> face;
  res.tangent = fitTangentPlane(f, surf, seed, p, face);
  // The face around the dot is the pointed object's whatever planes pass near it.
  std::vector<uint8_t> on_face(N, 0);
  for (int k : face) on_face[k] = 1;
  const float cos_same = static_cast<float>(std::cos(p.same_face_angle * 3.14159265358979323846 / 180.0));
  const float behind = static_cast<float>(p.behind_margin);
  auto allowed = [&](int k) {
    if (!f.valid(k)) return false;
    const Eigen::Vector3f x = f.point(k);
    const float sd = res.tangent.signedDistance(x);
    if (sd > pd) return false;
    if (sd < -behind) {
      Eigen::Vector3f n;
      if (surf.normal(k, n) && n.dot(res.tangent.normal) >= cos_same) return false;
    }
    const int q = res.planes.pixel_plane[k];
    if (q < 0 || !discard[q] || on_face[k]) return true;
    // Near a discarded plane but not along it (the foot of an object standing on it): not the plane.
    Eigen::Vector3f n;
    return surf.normal(k, n) && std::abs(n.dot(res.planes.planes[q].normal)) < cos_plane;
  };
  const float max_d2 = static_cast<float>(p.max_object_size * p.max_object_size);
  bool hit_limit = false;
  std::deque<int> queue;
  state[seed] = 1;
  queue.push_back(seed);
  std::vector<int> region;
  region.reserve(4096);
  const int dr[8] = {-1, 1, 0, 0, -1, -1, 1, 1}, dc[8] = {0, 0, -1, 1, -1, 1, -1, 1};
  while (!queue.empty()) {
    const int k = queue.front();
    queue.pop_front();
    region.push_back(k);
    const int r = k / W, c = k % W;
    const Eigen::Vector3f x = f.point(k);
    const float lim = static_cast<float>(p.jump_abs + p.jump_rel * x.z() * x.z());
    for (int e = 0; e < 8; ++e) {
      const int rr = r + dr[e], cc = c + dc[e];
      if (rr < 0 || rr >= H || cc < 0 || cc >= W) continue;
      const int q = rr * W + cc;
      if (state[q] & 1 || !allowed(q)) continue;
      const Eigen::Vector3f y = f.point(q);
      if ((y - x).norm() > lim * (e < 4 ? 1.f : 1.415f)) continue;
      if ((y - res.seed_point).squaredNorm() > max_d2) {
        hit_limit = true;
        continue;
      }
      if (surf.crease(q)) {
        state[q] |= 2;
        continue;
      }
      state[q] = 1;
      queue.push_back(q);
    }
  }
  // 4. Give back the near half of the crease bands the region stopped at.
  std::vector<int> frontier;
  for (int k : region) frontier.push_back(k);
  const int band = p.crease_step + (p.normal_step + 1) / 2;
  for (int it = 0; it < band && !frontier.empty(); ++it) {
    std::vector<int> next;
    for (int k : frontier) {
      const int r = k / W, c = k % W;
      const Eigen::Vector3f x = f.point(k);
      const float lim = static_cast<float>(p.jump_abs + p.jump_rel * x.z() * x.z());
      for (int e = 0; e < 4; ++e) {
        const int rr = r + dr[e], cc = c + dc[e];
        if (rr < 0 || rr >= H || cc < 0 || cc >= W) continue;
        const int q = rr * W + cc;
        if (state[q] & 1 || !allowed(q) || !surf.crease(q)) continue;
        if ((f.point(q) - x).norm() > lim) continue;
        state[q] |= 1;
        next.push_back(q);
        region.push_back(q);
      }
    }
    frontier.swap(next);
  }

  // 5. The mask and the outcome.
  int on_seed_plane = 0;
  for (int k : region) {
    res.mask[k] = 255;
    const int r = k / W, c = k % W;
    if (r == 0) res.borders |= 1;
    if (r == H - 1) res.borders |= 2;
    if (c == 0) res.borders |= 4;
    if (c == W - 1) res.borders |= 8;
    if (res.seed_plane >= 0 && res.planes.pixel_plane[k] == res.seed_plane) ++on_seed_plane;
  }
  res.points = static_cast<int>(region.size());
  const bool spans = (res.borders & 3) == 3 || (res.borders & 12) == 12;
  const bool planar = res.seed_plane >= 0 && on_seed_plane >= p.structure_plane_fraction * res.points;
  if (res.points < p.min_points) {
    res.outcome = SegmentOutcome::TooSmall;
    res.message = "only " + std::to_string(res.points) + " points could be reached from the dot: point at the middle of the object";
  } else if (planar && (spans || hit_limit)) {
    res.outcome = SegmentOutcome::OnStructure;
    res.message = "the dot is on a large plane that leaves the image (a floor, a wall or a table top), not on an object";
  } else {
    res.outcome = SegmentOutcome::Object;
    res.message = "segmented " + std::to_string(res.points) + " points";
  }
  return res;
}

}  // namespace perception
}  // namespace knowbot
