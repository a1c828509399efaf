// Ray casting of boxes, cylinders and a floor; Kinect-like depth noise; the laser dot.
#include "sim/camera.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <random>

#include "perception/frame.hpp"

namespace knowbot {
namespace sim {

using perception::PerceptionError;

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kPi = 3.14159265358979323846;

/** The object's frame: u along the front normal, v across the front (to the viewer's right), w up. */
struct Local {
  Eigen::Vector3d o, u, v, w;
};

Local localFrame(const SimObject& ob) {
  Local L;
  L.o = Eigen::Vector3d(ob.x, ob.y, ob.z);
  L.u = Eigen::Vector3d(std::cos(ob.theta), std::sin(ob.theta), 0);
  L.v = Eigen::Vector3d(std::sin(ob.theta), -std::cos(ob.theta), 0);  // the right hand of one facing the front
  L.w = Eigen::Vector3d::UnitZ();
  return L;
}

struct Hit {
  double t = kInf;
  Eigen::Vector3d n;
  double s = 0, q = 0;  // texture coordinates (0..1) when on a textured face
  bool textured = false;
};

bool hitBox(const SimObject& ob, const Local& L, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Hit& h) {
  const Eigen::Vector3d rel = o - L.o;
  const double lo[3] = {-ob.depth / 2, -ob.width / 2, 0}, hi[3] = {ob.depth / 2, ob.width / 2, ob.height};
  const double po[3] = {rel.dot(L.u), rel.dot(L.v), rel.dot(L.w)};
  const double pd[3] = {d.dot(L.u), d.dot(L.v), d.dot(L.w)};
  double t0 = -kInf, t1 = kInf;
  int axis = -1, sign = 0;
  for (int a = 0; a < 3; ++a) {
    if (std::abs(pd[a]) < 1e-12) {
      if (po[a] < lo[a] || po[a] > hi[a]) return false;
      continue;
    }
    double ta = (lo[a] - po[a]) / pd[a], tb = (hi[a] - po[a]) / pd[a];
    int s = -1;
    if (ta > tb) {
      std::swap(ta, tb);
      s = 1;
    }
    if (ta > t0) {
      t0 = ta;
      axis = a;
      sign = s;
    }
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  if (t0 <= 1e-9 || axis < 0 || t0 >= h.t) return false;
  h.t = t0;
  const Eigen::Vector3d* ax[3] = {&L.u, &L.v, &L.w};
  h.n = *ax[axis] * double(sign);
  h.textured = axis == 0 && sign == 1 && !ob.texture.empty();
  if (h.textured) {
    h.s = (po[1] + t0 * pd[1] + ob.width / 2) / ob.width;
    h.q = (ob.height - (po[2] + t0 * pd[2])) / ob.height;
  }
  return true;
}

bool hitCylinder(const SimObject& ob, const Local& L, const Eigen::Vector3d& o, const Eigen::Vector3d& d, Hit& h) {
  const double R = ob.width / 2;
  const Eigen::Vector3d rel = o - L.o;
  const double px = rel.dot(L.u), py = rel.dot(L.v), pz = rel.z();
  const double dx = d.dot(L.u), dy = d.dot(L.v), dz = d.z();
  double best = kInf;
  Eigen::Vector3d n = Eigen::Vector3d::UnitZ();
  double s = 0, q = 0;
  bool side = false;
  const double a = dx * dx + dy * dy, b = 2 * (px * dx + py * dy), c = px * px + py * py - R * R;
  if (a > 1e-12) {
    const double disc = b * b - 4 * a * c;
    if (disc >= 0) {
      const double sq = std::sqrt(disc);
      for (double t : {(-b - sq) / (2 * a), (-b + sq) / (2 * a)}) {
        if (t <= 1e-9 || t >= best) continue;
        const double z = pz + t * dz;
        if (z < 0 || z > ob.height) continue;
        best = t;
        const double hx = px + t * dx, hy = py + t * dy;
        n = (L.u * hx + L.v * hy).normalized();
        s = (std::atan2(hy, hx) + kPi) / (2 * kPi);
        q = (ob.height - z) / ob.height;
        side = true;
        break;
      }
    }
  }
  if (std::abs(dz) > 1e-12) {
    for (double zc : {0.0, ob.height}) {
      const double t = (zc - pz) / dz;
      if (t <= 1e-9 || t >= best) continue;
      const double hx = px + t * dx, hy = py + t * dy;
      if (hx * hx + hy * hy > R * R) continue;
      best = t;
      n = Eigen::Vector3d(0, 0, zc > 0 ? 1.0 : -1.0);
      side = false;
    }
  }
  if (best >= h.t) return false;
  h.t = best;
  h.n = n;
  h.textured = side && !ob.texture.empty();
  h.s = s;
  h.q = q;
  return true;
}

void checkScene(const SimScene& sc) {
  for (size_t k = 0; k < sc.objects.size(); ++k) {
    const SimObject& o = sc.objects[k];
    const std::string f = "objects[" + std::to_string(k) + "]";
    const double v[7] = {o.x, o.y, o.z, o.theta, o.width, o.depth, o.height};
    for (double x : v)
      if (!std::isfinite(x)) throw PerceptionError("pose and size must be finite numbers", "", f);
    if (o.width <= 0 || o.height <= 0 || (o.shape == Shape::Box && o.depth <= 0))
      throw PerceptionError("width, depth and height must be positive", "", f);
    if (!o.texture.empty() && (o.texture_width <= 0 || o.texture_height <= 0 ||
                               o.texture.size() != size_t(3) * o.texture_width * o.texture_height))
      throw PerceptionError("texture is not texture_width x texture_height x 3", "", f + ".texture");
  }
}

bool castInto(const SimScene& sc, const std::vector<Local>& frames, const Eigen::Vector3d& o, const Eigen::Vector3d& d,
              Hit& h, int& object) {
  object = -1;
  for (size_t k = 0; k < sc.objects.size(); ++k) {
    const SimObject& ob = sc.objects[k];
    const bool hit = ob.shape == Shape::Box ? hitBox(ob, frames[k], o, d, h) : hitCylinder(ob, frames[k], o, d, h);
    if (hit) object = static_cast<int>(k);
  }
  if (sc.floor && d.z() < -1e-12) {
    const double t = -o.z() / d.z();
    if (t > 1e-9 && t < h.t) {
      h.t = t;
      h.n = Eigen::Vector3d::UnitZ();
      h.textured = false;
      object = -2;
    }
  }
  return object != -1;
}

}  // namespace

perception::Frame SimFrame::frame(const perception::Intrinsics& K) const {
  return perception::frameFromDepth(rgb, width, height, depth, K);
}

Eigen::Isometry3d cameraToMap(const CameraModel& cam, const perception::Pose2D& robot) {
  return perception::robotToMap(robot) * cam.sensor_to_robot;
}

bool castRay(const SimScene& sc, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double& t, int& object,
             Eigen::Vector3d& normal) {
  checkScene(sc);
  std::vector<Local> frames;
  for (const auto& o : sc.objects) frames.push_back(localFrame(o));
  Hit h;
  if (!castInto(sc, frames, origin, dir, h, object)) return false;
  t = h.t;
  normal = h.n;
  return true;
}

void drawLaserDot(std::vector<uint8_t>& rgb, int W, int H, double row, double col, const LaserDotStyle& st) {
  if (rgb.size() != size_t(3) * W * H) throw PerceptionError("image is not width x height x 3", "", "rgb");
  if (!(st.radius > 0) || !(st.brightness > 0)) throw PerceptionError("radius and brightness must be positive", "", "laser");
  double L[3];
  if (st.colour == "red") L[0] = 1.0, L[1] = 0.12, L[2] = 0.08;
  else if (st.colour == "green") L[0] = 0.15, L[1] = 1.0, L[2] = 0.15;
  else throw PerceptionError("laser colour must be red or green, not '" + st.colour + "'", "", "laser.colour");
  const double s2 = 2 * st.radius * st.radius;
  const int reach = static_cast<int>(std::ceil(st.radius * std::sqrt(2 * std::log(std::max(2.0, st.brightness / 0.02)))));
  for (int r = static_cast<int>(std::floor(row)) - reach; r <= static_cast<int>(std::ceil(row)) + reach; ++r)
    for (int c = static_cast<int>(std::floor(col)) - reach; c <= static_cast<int>(std::ceil(col)) + reach; ++c) {
      if (r < 0 || r >= H || c < 0 || c >= W) continue;
      double I = 0;  // 3 x 3 supersampled intensity over the pixel
      for (int a = -1; a <= 1; ++a)
        for (int b = -1; b <= 1; ++b) {
          const double dr = r + a / 3.0 - row, dc = c + b / 3.0 - col;
          I += std::exp(-(dr * dr + dc * dc) / s2);
        }
      I *= st.brightness / 9.0;
      if (I < 0.01) continue;
      for (int q = 0; q < 3; ++q) {
        const double v = rgb[3 * (r * W + c) + q] + 255.0 * (I * L[q] + std::max(0.0, I - 1.0));
        rgb[3 * (r * W + c) + q] = static_cast<uint8_t>(std::min(255.0, v));
      }
    }
}

SimFrame render(const SimScene& sc, const CameraModel& cam, const perception::Pose2D& robot, const LaserPointer& laser,
                const NoiseModel& nz) {
  checkScene(sc);
  perception::checkIntrinsics(cam.K);
  if (cam.width <= 0 || cam.height <= 0 || cam.width > 8192 || cam.height > 8192)
    throw PerceptionError("image size must be in 1..8192", "", "camera");
  const int W = cam.width, H = cam.height, N = W * H;
  SimFrame out;
  out.width = W;
  out.height = H;
  out.rgb.assign(size_t(3) * N, 0);
  out.depth.assign(N, perception::kNaN);
  out.labels.assign(N, -1);
  std::vector<Local> frames;
  for (const auto& o : sc.objects) frames.push_back(localFrame(o));
  const Eigen::Isometry3d Tcw = cameraToMap(cam, robot);  // camera -> map
  const Eigen::Matrix3d R = Tcw.linear();
  const Eigen::Vector3d C = Tcw.translation();
  const Eigen::Isometry3d Twc = Tcw.inverse();

  // Screen-space bounds of each object (all of the screen when it reaches behind the camera).
  struct Box2 {
    int r0, r1, c0, c1;
  };
  std::vector<Box2> bounds;
  for (const auto& o : sc.objects) {
    const double ext = o.shape == Shape::Box ? 0.5 * std::hypot(o.width, o.depth) : o.width / 2;
    Box2 b{H, -1, W, -1};
    int behind = 0;  // corners behind the camera: all 8, the object is out of view; some, it spans the screen
    for (int k = 0; k < 8; ++k) {
      const Eigen::Vector3d pw(o.x + ((k & 1) ? ext : -ext), o.y + ((k & 2) ? ext : -ext), o.z + ((k & 4) ? o.height : 0));
      const Eigen::Vector3d pc = Twc * pw;
      if (pc.z() < 0.05) {
        ++behind;
        continue;
      }
      const double u = cam.K.fx * pc.x() / pc.z() + cam.K.cx, v = cam.K.fy * pc.y() / pc.z() + cam.K.cy;
      b.c0 = std::min(b.c0, static_cast<int>(std::floor(u)) - 1);
      b.c1 = std::max(b.c1, static_cast<int>(std::ceil(u)) + 1);
      b.r0 = std::min(b.r0, static_cast<int>(std::floor(v)) - 1);
      b.r1 = std::max(b.r1, static_cast<int>(std::ceil(v)) + 1);
    }
    if (behind == 8) b = {H, -1, W, -1};
    else if (behind > 0) b = {0, H - 1, 0, W - 1};
    b.r0 = std::max(0, b.r0);
    b.c0 = std::max(0, b.c0);
    b.r1 = std::min(H - 1, b.r1);
    b.c1 = std::min(W - 1, b.c1);
    bounds.push_back(b);
  }
  std::vector<double> tbuf(N, kInf);
  std::vector<Eigen::Vector3d> nbuf(N, Eigen::Vector3d::UnitZ());
  std::vector<std::array<float, 3>> colour(N, {0.f, 0.f, 0.f});
  auto dirOf = [&](int r, int c) {
    return Eigen::Vector3d(R * Eigen::Vector3d((c - cam.K.cx) / cam.K.fx, (r - cam.K.cy) / cam.K.fy, 1.0));
  };
  // Floor first (everywhere), then objects in their bounds.
  if (sc.floor)
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) {
        const Eigen::Vector3d d = dirOf(r, c);
        if (d.z() >= -1e-12) continue;
        const double t = -C.z() / d.z();
        if (t <= 1e-9) continue;
        const int k = r * W + c;
        tbuf[k] = t;
        nbuf[k] = Eigen::Vector3d::UnitZ();
        out.labels[k] = -2;
        for (int q = 0; q < 3; ++q) colour[k][q] = sc.floor_colour[q];
      }
  for (size_t o = 0; o < sc.objects.size(); ++o) {
    const SimObject& ob = sc.objects[o];
    const Box2& b = bounds[o];
    for (int r = b.r0; r <= b.r1; ++r)
      for (int c = b.c0; c <= b.c1; ++c) {
        const int k = r * W + c;
        Hit h;
        h.t = tbuf[k];
        const Eigen::Vector3d d = dirOf(r, c);
        const bool hit = ob.shape == Shape::Box ? hitBox(ob, frames[o], C, d, h) : hitCylinder(ob, frames[o], C, d, h);
        if (!hit) continue;
        tbuf[k] = h.t;
        nbuf[k] = h.n;
        out.labels[k] = static_cast<int32_t>(o);
        if (h.textured) {
          const int tx = std::clamp(static_cast<int>(h.s * ob.texture_width), 0, ob.texture_width - 1);
          const int ty = std::clamp(static_cast<int>(h.q * ob.texture_height), 0, ob.texture_height - 1);
          for (int q = 0; q < 3; ++q) colour[k][q] = ob.texture[3 * (ty * ob.texture_width + tx) + q];
        } else {
          for (int q = 0; q < 3; ++q) colour[k][q] = ob.colour[q];
        }
      }
  }
  // Shading, depth with its noise and holes.
  std::mt19937 rng(nz.seed);
  std::normal_distribution<double> gauss(0.0, 1.0);
  std::uniform_real_distribution<double> unif(0.0, 1.0);
  const double cos_graze = std::cos(nz.grazing_deg * kPi / 180.0);
  std::vector<float> truth(N, perception::kNaN);
  for (int k = 0; k < N; ++k) {
    if (!std::isfinite(tbuf[k])) continue;
    const int r = k / W, c = k % W;
    const Eigen::Vector3d d = dirOf(r, c);
    const Eigen::Vector3d view = -d.normalized();
    const double facing = std::abs(nbuf[k].dot(view));
    const double shade = sc.ambient + (1 - sc.ambient) * (0.6 * std::max(0.0, nbuf[k].dot(sc.light)) + 0.4 * facing);
    for (int q = 0; q < 3; ++q) {
      double v = colour[k][q] * shade;
      if (nz.enabled && nz.rgb_sigma > 0) v += nz.rgb_sigma * gauss(rng);
      out.rgb[3 * k + q] = static_cast<uint8_t>(std::clamp(std::lround(v), 0L, 255L));
    }
    const double z = tbuf[k];  // the optical z, since the ray's camera-frame z component is 1
    if (z < cam.min_range || z > cam.max_range) continue;
    if (nz.enabled && facing < cos_graze) continue;
    truth[k] = static_cast<float>(z);
  }
  // The nearest surface within edge_band pixels of each pixel (a separable minimum filter).
  std::vector<double> near_t;
  const bool edges = nz.enabled && nz.edge_missing > 0 && nz.edge_band > 0;
  if (edges) {
    std::vector<double> rows(N, kInf);
    near_t.assign(N, kInf);
    const int e = nz.edge_band;
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) {
        double m = kInf;
        for (int cc = std::max(0, c - e); cc <= std::min(W - 1, c + e); ++cc) m = std::min(m, tbuf[r * W + cc]);
        rows[r * W + c] = m;
      }
    for (int r = 0; r < H; ++r)
      for (int c = 0; c < W; ++c) {
        double m = kInf;
        for (int rr = std::max(0, r - e); rr <= std::min(H - 1, r + e); ++rr) m = std::min(m, rows[rr * W + c]);
        near_t[r * W + c] = m;
      }
  }
  for (int k = 0; k < N; ++k) {
    if (!std::isfinite(truth[k])) continue;
    double z = truth[k];
    if (nz.enabled) {
      if (nz.dropout > 0 && unif(rng) < nz.dropout) continue;
      // Far side of a depth edge: the projector's shadow and mixed pixels leave holes.
      if (edges && near_t[k] < z - nz.edge_jump && unif(rng) < nz.edge_missing) continue;
      z += (nz.sigma0 + nz.sigma2 * (z - 0.4) * (z - 0.4)) * gauss(rng);
    }
    out.depth[k] = static_cast<float>(z);
  }
  // The laser dot.
  if (laser.on) {
    const Eigen::Vector3d dir = laser.target - laser.origin;
    Hit h;
    int obj = -1;
    if (dir.norm() > 0 && castInto(sc, frames, laser.origin, dir.normalized(), h, obj)) {
      out.dot_object = obj;
      out.dot_point = laser.origin + h.t * dir.normalized();
      const Eigen::Vector3d pc = Twc * out.dot_point;
      if (pc.z() > 1e-6) {
        const double u = cam.K.fx * pc.x() / pc.z() + cam.K.cx, v = cam.K.fy * pc.y() / pc.z() + cam.K.cy;
        if (u >= -0.5 && u < W - 0.5 && v >= -0.5 && v < H - 0.5) {
          // Visible when nothing is between the camera and the dot.
          const Eigen::Vector3d to = out.dot_point - C;
          Hit hc;
          int oc = -1;
          const bool seen = castInto(sc, frames, C, to, hc, oc) && hc.t > 1 - 0.01 / to.norm();
          if (seen) {
            out.dot_visible = true;
            out.dot_row = v;
            out.dot_col = u;
            drawLaserDot(out.rgb, W, H, v, u, laser.style);
          }
        }
      }
    }
  }
  return out;
}

}  // namespace sim
}  // namespace knowbot
