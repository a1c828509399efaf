// Unit tests of cpp/perception and cpp/sim on rendered scenes whose objects, dots and poses are known, and on
// small PCD files written here (valid, truncated and corrupted).
#include <cmath>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <random>
#include <string>
#include <vector>

#include "perception/background.hpp"
#include "perception/dot.hpp"
#include "perception/frame.hpp"
#include "perception/measures.hpp"
#include "perception/recognition.hpp"
#include "perception/segmentation.hpp"
#include "perception/tagger.hpp"
#include "sim/camera.hpp"

using namespace knowbot::perception;
using namespace knowbot::sim;

static int failures = 0;
static int checks = 0;
#define CHECK(cond)                                                              \
  do {                                                                           \
    ++checks;                                                                    \
    if (!(cond)) {                                                               \
      ++failures;                                                                \
      std::fprintf(stderr, "%s:%d: CHECK failed: %s\n", __FILE__, __LINE__, #cond); \
    }                                                                            \
  } while (0)

constexpr double kPi = 3.14159265358979323846;

template <class F>
bool throwsPerception(F&& f, const std::string& must_contain = "") {
  try {
    f();
  } catch (const PerceptionError& e) {
    if (!must_contain.empty() && std::string(e.what()).find(must_contain) == std::string::npos) {
      std::fprintf(stderr, "  message without '%s': %s\n", must_contain.c_str(), e.what());
      return false;
    }
    return true;
  } catch (...) {
    return false;
  }
  return false;
}

// ---- scenes ----------------------------------------------------------------------------------------------
CameraModel camera(double tilt = 0.25) {
  CameraModel c;
  c.sensor_to_robot = opticalToRobot(1.0, tilt);
  return c;
}

SimObject box(double x, double y, double theta, double w, double d, double h, std::array<uint8_t, 3> col) {
  SimObject o;
  o.shape = Shape::Box;
  o.x = x;
  o.y = y;
  o.theta = theta;
  o.width = w;
  o.depth = d;
  o.height = h;
  o.colour = col;
  return o;
}

std::vector<uint8_t> pattern(int w, int h, unsigned seed) {
  std::mt19937 rng(seed);
  std::vector<uint8_t> t(size_t(3) * w * h, 235);
  for (int n = 0; n < 60; ++n) {  // random dark rectangles and bars: corners for ORB
    const int x0 = rng() % w, y0 = rng() % h, bw = 4 + rng() % (w / 6), bh = 4 + rng() % (h / 6);
    const uint8_t col[3] = {static_cast<uint8_t>(rng() % 160), static_cast<uint8_t>(rng() % 160), static_cast<uint8_t>(rng() % 160)};
    for (int y = y0; y < std::min(h, y0 + bh); ++y)
      for (int x = x0; x < std::min(w, x0 + bw); ++x)
        for (int q = 0; q < 3; ++q) t[3 * (y * w + x) + q] = col[q];
  }
  return t;
}

/** A 1 m cabinet standing against a 4 m wall, 2.45 m in front of the robot, facing it. */
SimScene cabinetScene() {
  SimScene sc;
  sc.objects.push_back(box(3.0, 0.0, kPi, 4.0, 0.1, 2.5, {{210, 210, 200}}));   // wall, with posters
  sc.objects[0].texture_width = 400;
  sc.objects[0].texture_height = 250;
  sc.objects[0].texture = pattern(400, 250, 77);
  sc.objects.push_back(box(2.7, 0.1, kPi, 1.0, 0.5, 1.2, {{120, 70, 30}}));     // cabinet (brown)
  return sc;
}

LaserPointer pointAt(const Eigen::Vector3d& target, const std::string& colour = "red") {
  LaserPointer l;
  l.on = true;
  l.origin = Eigen::Vector3d(0.3, -0.8, 1.3);  // the user's hand, beside the robot
  l.target = target;
  l.style.colour = colour;
  return l;
}

NoiseModel noise(unsigned seed) {
  NoiseModel n;
  n.seed = seed;
  return n;
}

double dr(const SegmentResult& s, const SimFrame& f, int obj) {
  long tp = 0, fn = 0;
  for (int k = 0; k < f.width * f.height; ++k) {
    if (!std::isfinite(f.depth[k]) || f.labels[k] != obj) continue;
    (s.mask[k] ? tp : fn)++;
  }
  return tp + fn ? double(tp) / (tp + fn) : 0;
}

double far(const SegmentResult& s, const SimFrame& f, int obj) {
  long tp = 0, fp = 0;
  for (int k = 0; k < f.width * f.height; ++k) {
    if (!s.mask[k]) continue;
    (f.labels[k] == obj ? tp : fp)++;
  }
  return tp + fp ? double(fp) / (tp + fp) : 0;
}

// ---- PCD files -------------------------------------------------------------------------------------------
Cloud smallCloud(int w, int h) {
  Cloud c;
  c.width = w;
  c.height = h;
  for (int r = 0; r < h; ++r)
    for (int q = 0; q < w; ++q) {
      const bool hole = (r * w + q) % 7 == 3;
      c.xyz.push_back(hole ? kNaN : 0.01f * q - 0.1f);
      c.xyz.push_back(hole ? kNaN : 0.01f * r - 0.05f);
      c.xyz.push_back(hole ? kNaN : 1.0f + 0.001f * (r + q));
      c.rgb.push_back(static_cast<uint8_t>(q * 9));
      c.rgb.push_back(static_cast<uint8_t>(r * 11));
      c.rgb.push_back(77);
      c.label.push_back(static_cast<uint32_t>(r < h / 2 ? 1 : 20));
    }
  return c;
}

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return std::string((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
}

void writeAll(const std::string& path, const std::string& data) {
  std::ofstream out(path, std::ios::binary);
  out << data;
}

void testPcd() {
  const Cloud c = smallCloud(24, 16);
  for (const std::string enc : {"ascii", "binary", "binary_compressed"}) {
    const std::string path = "test_perception_" + enc + ".pcd";
    writePcd(path, c, enc);
    const Cloud r = readPcd(path);
    CHECK(r.width == 24 && r.height == 16 && r.encoding == enc);
    CHECK(r.rgb == c.rgb && r.label == c.label);
    bool same = r.xyz.size() == c.xyz.size();
    for (size_t k = 0; same && k < c.xyz.size(); ++k)
      same = std::isnan(c.xyz[k]) ? std::isnan(r.xyz[k]) : std::abs(c.xyz[k] - r.xyz[k]) < 1e-6f;
    CHECK(same);
    const Frame f = frameFromCloud(r);
    CHECK(f.width == 24 && f.height == 16 && !f.valid(3) && f.valid(0));
    // Truncated anywhere in the header or the body: a PerceptionError naming the file, never a crash. (PCL pads
    // binary files to a page: cutting the padding is no truncation.)
    const std::string data = readAll(path);
    const size_t start = data.find("\nDATA ") + 1, body = data.find('\n', start) + 1;
    size_t end = data.size();
    if (enc == "binary") end = body + 24 * 16 * 20;  // x y z rgba label: 20 bytes a point
    if (enc == "binary_compressed") {
      uint32_t csize;
      std::memcpy(&csize, data.data() + body, 4);
      end = body + 8 + csize;
    }
    for (double cut : {0.02, 0.3, 0.6, 0.9, 0.99}) {
      const std::string tpath = "test_perception_trunc.pcd";
      writeAll(tpath, data.substr(0, static_cast<size_t>(cut * end)));
      CHECK(throwsPerception([&] { readPcd(tpath); }, tpath));
    }
    std::remove(path.c_str());
  }
  // Corrupted compressed bodies: an error or a cloud of the announced size, never a crash.
  writePcd("test_perception_c.pcd", smallCloud(64, 48), "binary_compressed");
  const std::string good = readAll("test_perception_c.pcd");
  const size_t body = good.find("DATA binary_compressed\n") + 23;
  std::mt19937 rng(7);
  int errors = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::string bad = good;
    for (int k = 0; k < 1 + trial % 5; ++k) bad[body + 8 + rng() % (bad.size() - body - 8)] ^= static_cast<char>(1 + rng() % 255);
    if (trial % 10 == 9) bad[body + 1] ^= 0x40;  // the compressed size itself
    writeAll("test_perception_bad.pcd", bad);
    try {
      const Cloud r = readPcd("test_perception_bad.pcd");
      CHECK(r.xyz.size() == size_t(3) * 64 * 48);
    } catch (const PerceptionError&) {
      ++errors;
    }
  }
  CHECK(errors > 0);
  writeAll("test_perception_bad.pcd", "VERSION 0.7\nFIELDS x y z\nSIZE 4 4 4\nTYPE F F F\nCOUNT 1 1 1\nWIDTH 1000000000\n"
                                      "HEIGHT 1000\nPOINTS 1000000000000\nDATA binary\n");
  CHECK(throwsPerception([] { readPcd("test_perception_bad.pcd"); }, "POINTS"));
  writeAll("test_perception_bad.pcd", "this is not a point cloud\n");
  CHECK(throwsPerception([] { readPcd("test_perception_bad.pcd"); }, "not a PCD"));
  CHECK(throwsPerception([] { readPcd("no_such_file.pcd"); }, "no_such_file.pcd"));
  // Unorganised: not a frame, unless projected.
  Cloud u = smallCloud(30, 1);
  CHECK(throwsPerception([&] { frameFromCloud(u); }, "not organised"));
  std::vector<uint32_t> labels;
  const Frame o = organiseCloud(u, Intrinsics{100, 100, 15.5, 10.5}, 32, 22, &labels);
  int valid = 0;
  for (int k = 0; k < o.size(); ++k) valid += o.valid(k);
  CHECK(valid > 20 && valid <= 30);
  std::remove("test_perception_c.pcd");
  std::remove("test_perception_bad.pcd");
  std::remove("test_perception_trunc.pcd");
}

void testFrames() {
  std::vector<uint8_t> rgb(3 * 4 * 3, 10);
  std::vector<float> depth = {1, 1, 1, 1, 0, 2, kNaN, 1, 1, 1, 1, 1};
  const Frame f = frameFromDepth(rgb, 4, 3, depth, Intrinsics{2, 2, 1.5, 1});
  CHECK(!f.valid(4) && !f.valid(6) && f.valid(5));
  CHECK(std::abs(f.xyz[3 * 5] - (1 - 1.5) * 2 / 2) < 1e-6 && std::abs(f.xyz[3 * 5 + 2] - 2) < 1e-6);
  CHECK(throwsPerception([&] { frameFromDepth(rgb, 4, 3, std::vector<float>(11, 1.f), Intrinsics{}); }, "depth"));
  CHECK(throwsPerception([&] { frameFromDepth(rgb, 5, 3, depth, Intrinsics{}); }, "colour"));
  CHECK(throwsPerception([&] { frameFromDepth(rgb, 4, 3, depth, Intrinsics{0, 1, 1, 1}); }, "intrinsics"));
  CHECK(throwsPerception([&] { frameFromDepth(rgb, 4, 3, depth, Intrinsics{NAN, 1, 1, 1}); }, "intrinsics"));
}

// ---- the simulated camera ----------------------------------------------------------------------------------
void testSim() {
  SimScene sc;
  sc.objects.push_back(box(2.0, 0.0, kPi, 0.6, 0.4, 0.8, {{200, 30, 30}}));
  CameraModel cam = camera(0.0);
  const SimFrame f = render(sc, cam, Pose2D{0, 0, 0}, {}, NoiseModel{false});
  // The centre ray (level, 1 m high) hits the front face at x = 1.8.
  CHECK(f.labels[200 * 640 + 320] == -1);  // above the horizon: nothing
  const int k = 300 * 640 + 320;  // below the centre: on the box front (z < 0.8)
  CHECK(f.labels[k] == 0 && std::abs(f.depth[k] - 1.8) < 1e-3);
  CHECK(f.labels[479 * 640 + 5] == -2);  // the floor
  // A pose turned away: the box is not seen.
  const SimFrame g = render(sc, cam, Pose2D{0, 0, kPi}, {}, NoiseModel{false});
  int seen = 0;
  for (int v : g.labels) seen += v == 0;
  CHECK(seen == 0);
  // The laser dot where it hits, at the projected pixel; hidden behind the box it is not visible.
  const SimFrame d = render(sc, cam, Pose2D{0, 0, 0}, pointAt({1.8, 0.1, 0.5}), NoiseModel{false});
  CHECK(d.dot_visible && d.dot_object == 0);
  const double u = 525 * (-0.1) / 1.8 + 319.5, v = 525 * (0.5) / 1.8 + 239.5;
  CHECK(std::abs(d.dot_col - u) < 1e-6 && std::abs(d.dot_row - v) < 1e-6);
  CHECK(d.rgb[3 * (std::lround(v) * 640 + std::lround(u))] == 255);
  LaserPointer behind = pointAt({2.5, 0.0, 0.0});
  behind.origin = Eigen::Vector3d(2.5, 0.0, 1.5);  // from behind the box, onto the floor behind it
  const SimFrame h = render(sc, cam, Pose2D{0, 0, 0}, behind, NoiseModel{false});
  CHECK(h.dot_object == -2 && !h.dot_visible);
  // Noise: deterministic per seed, holes at the box's edges, sigma as the model at 1.8 m.
  const SimFrame n1 = render(sc, cam, Pose2D{0, 0, 0}, {}, noise(3)), n2 = render(sc, cam, Pose2D{0, 0, 0}, {}, noise(3));
  CHECK(n1.depth.size() == n2.depth.size());
  bool same = true;
  for (size_t q = 0; q < n1.depth.size(); ++q)
    same = same && ((std::isnan(n1.depth[q]) && std::isnan(n2.depth[q])) || n1.depth[q] == n2.depth[q]);
  CHECK(same && n1.rgb == n2.rgb);
  double s2 = 0;
  int n = 0, holes_edge = 0;
  for (int q = 0; q < 640 * 480; ++q) {
    if (f.labels[q] == 0 && std::isfinite(n1.depth[q]) && std::isfinite(f.depth[q])) {
      s2 += (n1.depth[q] - f.depth[q]) * (n1.depth[q] - f.depth[q]);
      ++n;
    }
    // Floor pixels just beside the box (far side of the edge) lose depth often.
    const int r = q / 640, col = q % 640;
    if (f.labels[q] == -2 && col > 0 && col < 639 && (f.labels[q - 1] == 0 || f.labels[q + 1] == 0) && r > 250)
      holes_edge += std::isnan(n1.depth[q]);
  }
  const double sigma = std::sqrt(s2 / n), model = 0.0012 + 0.0019 * 1.4 * 1.4;
  CHECK(sigma > 0.7 * model && sigma < 1.3 * model);
  CHECK(holes_edge > 20);
  // Invalid objects are errors naming the object.
  SimScene bad = sc;
  bad.objects[0].width = -1;
  CHECK(throwsPerception([&] { render(bad, cam, Pose2D{}, {}, {}); }, "objects[0]"));
}

// ---- background ----------------------------------------------------------------------------------------
void testBackground() {
  SimScene sc = cabinetScene();
  CameraModel cam = camera(0.2);
  BackgroundModel bg(640, 480);
  CHECK(bg.status() == BackgroundStatus::TooFewFrames);
  for (unsigned s = 0; s < 8; ++s) bg.add(render(sc, cam, Pose2D{}, {}, noise(10 + s)).rgb, Pose2D{0.001 * s, 0, 0});
  CHECK(bg.status() == BackgroundStatus::Ready);
  CHECK(throwsPerception([&] { bg.foreground(std::vector<uint8_t>(10)); }, "background"));
  // The same scene with the dot: the foreground is the dot's light, nothing else.
  const SimFrame d = render(sc, cam, Pose2D{}, pointAt({2.45, 0.2, 0.7}), noise(99));
  const std::vector<uint8_t> fg = bg.foreground(d.rgb);
  int inside = 0, outside = 0;
  for (int k = 0; k < 640 * 480; ++k) {
    if (!fg[k]) continue;
    const double rr = k / 640 - d.dot_row, cc = k % 640 - d.dot_col;
    (rr * rr + cc * cc <= 100 ? inside : outside)++;
  }
  CHECK(inside >= 5 && outside <= 20);
  // Two alternating colours at every pixel: both are background (multimodal).
  BackgroundModel flicker(4, 4);
  std::vector<uint8_t> a(48, 40), b(48, 200), c(48, 120);
  for (int k = 0; k < 10; ++k) flicker.add(k % 2 ? a : b, Pose2D{});
  CHECK(flicker.status() == BackgroundStatus::Ready);
  const auto fa = flicker.foreground(a), fb = flicker.foreground(b), fc = flicker.foreground(c);
  CHECK(fa[0] == 0 && fb[5] == 0 && fc[3] == 255);
  // The robot moved while gathering: a clear outcome, and no foreground.
  BackgroundModel moved(640, 480);
  for (int s = 0; s < 8; ++s) moved.add(render(sc, cam, Pose2D{0.03 * s, 0, 0}, {}, noise(s)).rgb, Pose2D{0.03 * s, 0, 0});
  CHECK(moved.status() == BackgroundStatus::RobotMoved);
  CHECK(moved.explain().find("moved") != std::string::npos);
  CHECK(throwsPerception([&] { moved.foreground(d.rgb); }, "moved"));
  // The odometry said still, the images disagree (camera turning): scene changed.
  BackgroundModel turning(640, 480);
  for (int s = 0; s < 8; ++s) turning.add(render(sc, cam, Pose2D{0, 0, 0.05 * s}, {}, noise(s)).rgb, Pose2D{});
  CHECK(turning.status() == BackgroundStatus::SceneChanged);
}

// ---- dot detection -------------------------------------------------------------------------------------
void testDots() {
  SimScene sc = cabinetScene();
  CameraModel cam = camera(0.2);
  BackgroundModel bg(640, 480);
  for (unsigned s = 0; s < 6; ++s) bg.add(render(sc, cam, Pose2D{}, {}, noise(20 + s)).rgb, Pose2D{});
  for (const std::string colour : {"red", "green"}) {
    const SimFrame d = render(sc, cam, Pose2D{}, pointAt({2.45, 0.3, 0.6}, colour), noise(5));
    const Frame f = d.frame(cam.K);
    const DotResult r = detectDots(f, bg.foreground(d.rgb), cam.sensor_to_robot);
    CHECK(r.outcome == DotOutcome::One);
    if (r.outcome == DotOutcome::One) {
      CHECK(r.candidates[0].colour == colour);
      CHECK(std::hypot(r.candidates[0].row - d.dot_row, r.candidates[0].col - d.dot_col) < 0.5);
      CHECK(r.candidates[0].has_depth && std::abs(r.candidates[0].range - 2.5) < 0.3);
    }
    std::vector<uint8_t> ref;
    const std::vector<uint8_t> fgr = bg.foreground(d.rgb, &ref);
    const DotResult rb = detectDots(f, fgr, cam.sensor_to_robot, DotParams{}, ref);
    CHECK(rb.outcome == DotOutcome::One && rb.candidates[0].colour == colour &&
          std::hypot(rb.candidates[0].row - d.dot_row, rb.candidates[0].col - d.dot_col) < 0.5);
    // Without the background model (every pixel searched) the dot is still found on this scene.
    const DotResult all = detectDots(f, {}, cam.sensor_to_robot);
    CHECK(all.outcome == DotOutcome::One);
  }
  // No dot, two dots.
  const SimFrame none = render(sc, cam, Pose2D{}, {}, noise(6));
  CHECK(detectDots(none.frame(cam.K), bg.foreground(none.rgb), cam.sensor_to_robot).outcome == DotOutcome::None);
  SimFrame two = render(sc, cam, Pose2D{}, pointAt({2.45, 0.3, 0.6}), noise(7));
  drawLaserDot(two.rgb, 640, 480, two.dot_row + 40, two.dot_col - 60, LaserDotStyle{});
  const DotResult r2 = detectDots(two.frame(cam.K), bg.foreground(two.rgb), cam.sensor_to_robot);
  CHECK(r2.outcome == DotOutcome::Several && r2.candidates.size() == 2);
  // Depth filters: the same dot is dropped when the range or height limit is below it.
  const SimFrame d = render(sc, cam, Pose2D{}, pointAt({2.45, 0.3, 0.6}), noise(8));
  DotParams near;
  near.max_range = 2.0;
  const DotResult rn = detectDots(d.frame(cam.K), bg.foreground(d.rgb), cam.sensor_to_robot, near);
  CHECK(rn.outcome == DotOutcome::None && !rn.rejected.empty() && rn.rejected[0].second == "range");
  DotParams low;
  low.max_height = 0.5;
  const DotResult rl = detectDots(d.frame(cam.K), bg.foreground(d.rgb), cam.sensor_to_robot, low);
  CHECK(rl.outcome == DotOutcome::None && !rl.rejected.empty() && rl.rejected[0].second == "height");
  DotParams greenOnly;
  greenOnly.red = false;
  CHECK(detectDots(d.frame(cam.K), bg.foreground(d.rgb), cam.sensor_to_robot, greenOnly).outcome == DotOutcome::None);
  CHECK(throwsPerception([&] { detectDots(d.frame(cam.K), std::vector<uint8_t>(5), cam.sensor_to_robot); }, "foreground"));
}

// ---- segmentation, measures, pose ----------------------------------------------------------------------
void testSegmentation() {
  SimScene sc = cabinetScene();
  CameraModel cam = camera(0.2);
  // The dot on the cabinet's large front: the whole cabinet, not the wall behind.
  const SimFrame d = render(sc, cam, Pose2D{}, pointAt({2.45, 0.3, 0.6}), noise(11));
  const Frame f = d.frame(cam.K);
  const SegmentResult s = segmentSeeded(f, d.dot_row, d.dot_col);
  CHECK(s.outcome == SegmentOutcome::Object);
  CHECK(dr(s, d, 1) > 0.95 && far(s, d, 1) < 0.03);
  bool wall_discarded = false, front_holds = false;
  for (size_t q = 0; q < s.planes.planes.size(); ++q) {
    wall_discarded = wall_discarded || s.plane_role[q] == 0;
    front_holds = front_holds || s.plane_role[q] == 1;
  }
  CHECK(wall_discarded && front_holds);
  // Seen obliquely: front and side together.
  const Pose2D oblique{0.6, -1.6, 0.9};
  const SimFrame o = render(sc, cam, oblique, pointAt({2.45, 0.2, 0.6}), noise(12));
  CHECK(o.dot_visible);
  const SegmentResult so = segmentSeeded(o.frame(cam.K), o.dot_row, o.dot_col);
  CHECK(so.outcome == SegmentOutcome::Object && dr(so, o, 1) > 0.9 && far(so, o, 1) < 0.05);
  // The dot on the wall, on the floor: a clear outcome.
  const SimFrame w = render(sc, cam, Pose2D{}, pointAt({2.95, -1.2, 1.5}), noise(13));
  CHECK(w.dot_object == 0 && w.dot_visible);
  CHECK(segmentSeeded(w.frame(cam.K), w.dot_row, w.dot_col).outcome == SegmentOutcome::OnStructure);
  const SimFrame fl = render(sc, cam, Pose2D{}, pointAt({1.5, -0.4, 0.0}), noise(14));
  CHECK(fl.dot_object == -2 && fl.dot_visible);
  CHECK(segmentSeeded(fl.frame(cam.K), fl.dot_row, fl.dot_col).outcome == SegmentOutcome::OnStructure);
  // No depth at the dot (a hole larger than the search radius).
  Frame holed = f;
  for (int r = -6; r <= 6; ++r)
    for (int c = -6; c <= 6; ++c) {
      const int k = (static_cast<int>(d.dot_row) + r) * 640 + static_cast<int>(d.dot_col) + c;
      holed.xyz[3 * k] = holed.xyz[3 * k + 1] = holed.xyz[3 * k + 2] = kNaN;
    }
  CHECK(segmentSeeded(holed, d.dot_row, d.dot_col).outcome == SegmentOutcome::NoDepth);
  CHECK(throwsPerception([&] { segmentSeeded(f, 480.0, 10.0); }, "outside"));
  CHECK(throwsPerception([&] { segmentSeeded(f, -3.0, 10.0); }, "outside"));
  // A box standing on a small box: the top one alone (the concave crease and the parallel face stop it).
  SimScene stack;
  stack.objects.push_back(box(2.0, 0.0, kPi, 0.6, 0.6, 0.4, {{40, 90, 200}}));
  SimObject top = box(2.0, 0.05, kPi - 0.3, 0.3, 0.3, 0.3, {{40, 180, 60}});
  top.z = 0.4;
  stack.objects.push_back(top);
  // (The top face is seen at a grazing angle, without depth: point at the front.)
  const SimFrame st = render(stack, cam, Pose2D{},
                             pointAt({2.0 + 0.15 * std::cos(kPi - 0.3), 0.05 + 0.15 * std::sin(kPi - 0.3), 0.55}), noise(15));
  CHECK(st.dot_object == 1);
  const SegmentResult ss = segmentSeeded(st.frame(cam.K), st.dot_row, st.dot_col);
  CHECK(ss.outcome == SegmentOutcome::Object && dr(ss, st, 1) > 0.9 && far(ss, st, 1) < 0.05);
}

void testMeasures() {
  // Colour names of canonical colours, and of the same colours in shade.
  const uint8_t canon[10][3] = {{200, 30, 30}, {240, 130, 20}, {230, 210, 40}, {40, 170, 60}, {40, 80, 200},
                                {130, 50, 170}, {120, 70, 30}, {20, 20, 20}, {240, 240, 235}, {128, 128, 128}};
  for (int q = 0; q < 10; ++q) {
    CHECK(colourIndex(canon[q][0], canon[q][1], canon[q][2]) == q);
    if (q < 6 || q == 9) CHECK(colourIndex(canon[q][0] * 0.8, canon[q][1] * 0.8, canon[q][2] * 0.8) == q);
  }
  // A box seen obliquely: W, H, D, the bearing of the pointed face and the centre, in the robot frame.
  SimScene sc;
  sc.objects.push_back(box(2.2, 0.3, kPi + 0.7, 0.8, 0.5, 0.9, {{40, 80, 200}}));
  CameraModel cam = camera(0.25);
  const Eigen::Vector3d front(2.2 + 0.25 * std::cos(kPi + 0.7), 0.3 + 0.25 * std::sin(kPi + 0.7), 0.5);
  const SimFrame d = render(sc, cam, Pose2D{}, pointAt(front), noise(21));
  const Frame f = d.frame(cam.K);
  const SegmentResult s = segmentSeeded(f, d.dot_row, d.dot_col);
  CHECK(s.outcome == SegmentOutcome::Object);
  const ObjectMeasures m = measureObject(f, s, cam.sensor_to_robot);
  CHECK(std::abs(m.width - 0.8) < 0.05 && std::abs(m.depth - 0.5) < 0.05 && std::abs(m.height - 0.9) < 0.05);
  CHECK(m.theta_source == "normal" && std::abs(wrapAngle(m.theta - (kPi + 0.7))) < 3 * kPi / 180);
  CHECK(std::hypot(m.centre.x() - 2.2, m.centre.y() - 0.3) < 0.05 && m.on_support);
  CHECK(m.depth_observed && m.shape == "box");
  CHECK(m.colour == "blue" && m.colour_share > 0.8);
  // The whole pipeline with a robot pose: the map-frame pose of the object.
  const Pose2D robot{3.0, -1.0, 0.5};
  const Eigen::Isometry3d r2m = robotToMap(robot);
  SimScene world = sc;
  const Eigen::Vector3d c_map = r2m * Eigen::Vector3d(2.2, 0.3, 0);
  world.objects[0].x = c_map.x();
  world.objects[0].y = c_map.y();
  world.objects[0].theta = kPi + 0.7 + 0.5;
  LaserPointer lp = pointAt(r2m * front);
  lp.origin = r2m * lp.origin;
  const SimFrame dm = render(world, cam, robot, lp, noise(22));
  const TagResult t = Tagger().tag(dm.frame(cam.K), {dm.dot_row, dm.dot_col}, {}, robot, cam.sensor_to_robot);
  CHECK(t.outcome == TagOutcome::Tagged);
  CHECK(std::hypot(t.x - c_map.x(), t.y - c_map.y()) < 0.05);
  CHECK(std::abs(wrapAngle(t.theta - (kPi + 1.2))) < 3 * kPi / 180);
  CHECK(t.view.width > 100 && t.view.height > 100);
  // A cylinder: its diameter and centre.
  SimScene cyl;
  SimObject bin;
  bin.shape = Shape::Cylinder;
  bin.x = 2.0;
  bin.y = -0.2;
  bin.width = 0.38;
  bin.height = 0.6;
  bin.colour = {{40, 170, 60}};
  cyl.objects.push_back(bin);
  const SimFrame dc = render(cyl, cam, Pose2D{}, pointAt({2.0 - 0.19, -0.2, 0.4}), noise(23));
  const TagResult tc = Tagger().tag(dc.frame(cam.K), {dc.dot_row, dc.dot_col}, {}, Pose2D{}, cam.sensor_to_robot);
  CHECK(tc.outcome == TagOutcome::Tagged);
  CHECK(std::abs(tc.measures.width - 0.38) < 0.05 && std::abs(tc.measures.height - 0.6) < 0.05);
  CHECK(tc.measures.shape == "cylinder" && std::abs(tc.measures.depth - 0.38) < 0.05);
  CHECK(std::hypot(tc.x - 2.0, tc.y + 0.2) < 0.05 && tc.measures.colour == "green");
  // A cabinet seen head-on: only its front is seen; its depth is the gap to the wall behind it.
  SimScene cab = cabinetScene();
  const SimFrame dh = render(cab, cam, Pose2D{}, pointAt({2.45, 0.3, 0.6}), noise(24));
  const TagResult th = Tagger().tag(dh.frame(cam.K), {dh.dot_row, dh.dot_col}, {}, Pose2D{}, cam.sensor_to_robot);
  CHECK(th.outcome == TagOutcome::Tagged && !th.measures.depth_observed && th.measures.shape == "box");
  CHECK(std::abs(th.measures.depth - 0.5) < 0.05 && std::hypot(th.x - 2.7, th.y - 0.1) < 0.05);
  CHECK(std::abs(th.measures.width - 1.0) < 0.05 && std::abs(th.measures.height - 1.2) < 0.05);
  // Outcomes of the facade: no dot, several dots.
  BackgroundModel bg(640, 480);
  for (unsigned q = 0; q < 6; ++q) bg.add(render(sc, cam, Pose2D{}, {}, noise(30 + q)).rgb, Pose2D{});
  const SimFrame nd = render(sc, cam, Pose2D{}, {}, noise(40));
  const std::vector<uint8_t> bgi = bg.backgroundImage();
  CHECK(Tagger().tag(nd.frame(cam.K), {}, bg.foreground(nd.rgb), Pose2D{}, cam.sensor_to_robot, bgi).outcome ==
        TagOutcome::NoDot);
  SimFrame two = render(sc, cam, Pose2D{}, pointAt(front), noise(41));
  drawLaserDot(two.rgb, 640, 480, two.dot_row - 30, two.dot_col + 30, LaserDotStyle{});
  CHECK(Tagger().tag(two.frame(cam.K), {}, bg.foreground(two.rgb), Pose2D{}, cam.sensor_to_robot, bgi).outcome ==
        TagOutcome::SeveralDots);
  const SimFrame one = render(sc, cam, Pose2D{}, pointAt(front), noise(42));
  const TagResult td = Tagger().tag(one.frame(cam.K), {}, bg.foreground(one.rgb), Pose2D{}, cam.sensor_to_robot, bgi);
  CHECK(td.detected && std::hypot(td.dot_row - one.dot_row, td.dot_col - one.dot_col) < 0.5);
  CHECK(td.outcome == TagOutcome::Tagged && td.detected && std::abs(td.measures.width - 0.8) < 0.05);
}

// ---- re-recognition ------------------------------------------------------------------------------------
void testRecognition() {
  CameraModel cam = camera(0.25);
  auto viewOf = [&](unsigned tex_seed, const Pose2D& robot, double x, double y, double theta, unsigned seed) {
    SimScene sc;
    SimObject o = box(x, y, theta, 0.5, 0.3, 0.5, {{200, 200, 200}});
    o.texture_width = 200;
    o.texture_height = 200;
    o.texture = pattern(200, 200, tex_seed);
    sc.objects.push_back(o);
    const Eigen::Vector3d front(x + 0.15 * std::cos(theta), y + 0.15 * std::sin(theta), 0.3);
    const SimFrame d = render(sc, cam, robot, pointAt(front), noise(seed));
    const TagResult t = Tagger().tag(d.frame(cam.K), {d.dot_row, d.dot_col}, {}, robot, cam.sensor_to_robot);
    CHECK(t.outcome == TagOutcome::Tagged);
    return t.view;
  };
  Recogniser rec;
  rec.add("plug1", "Plug", viewOf(1, Pose2D{}, 1.6, 0.0, kPi, 50));
  rec.add("poster1", "Poster", viewOf(2, Pose2D{}, 1.6, 0.0, kPi, 51));
  CHECK(rec.size() == 2);
  // Another plug (same pattern) elsewhere, seen from another pose and angle.
  const NormalisedView q = viewOf(1, Pose2D{0.5, 0.3, 0.2}, 2.3, 0.9, kPi + 0.5, 52);
  const std::vector<RecognitionMatch> ms = rec.match(q);
  CHECK(ms.size() == 2 && ms[0].concept == "Plug" && ms[0].score > 0.1 && ms[0].inliers >= 8);
  CHECK(ms[1].score < 0.5 * ms[0].score);
  // A view without texture has no match.
  NormalisedView flat;
  flat.width = flat.height = 120;
  flat.rgb.assign(3 * 120 * 120, 90);
  flat.mask.assign(120 * 120, 255);
  const auto mf = rec.match(flat);
  CHECK(mf.size() == 2 && mf[0].score == 0);
}

int main() {
  testPcd();
  testFrames();
  testSim();
  testBackground();
  testDots();
  testSegmentation();
  testMeasures();
  testRecognition();
  std::printf("%d checks, %d failures\n", checks, failures);
  return failures ? 1 : 0;
}
