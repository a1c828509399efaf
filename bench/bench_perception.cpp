// Benchmark: laser-dot detection (foreground + detection) and seeded segmentation on 640x480 frames, one core,
// JSON on stdout. The frames: a rendered cabinet scene (always) and the PCD clouds given on the command line.
//   bench_perception [--repeat N] [CLOUD.pcd ...]
#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <ctime>
#include <string>
#include <thread>
#include <vector>

#include "perception/background.hpp"
#include "perception/dot.hpp"
#include "perception/frame.hpp"
#include "perception/segmentation.hpp"
#include "perception/tagger.hpp"
#include "sim/camera.hpp"

using namespace knowbot::perception;
using namespace knowbot::sim;
using Clock = std::chrono::steady_clock;

namespace {

struct Stats {
  double median_ms = 0, min_ms = 0, cpu_median_ms = 0, fps = 0;
};

double threadCpuMs() {
  timespec ts;
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &ts);
  return ts.tv_sec * 1e3 + ts.tv_nsec / 1e6;
}

/** Wall and thread CPU time per call; fps from the CPU time (the machine is shared: the wall clock also counts
 *  the time other processes had the core). */
template <class F>
Stats time(int repeat, F&& f) {
  std::vector<double> ms, cpu;
  for (int k = 0; k < repeat; ++k) {
    const auto t0 = Clock::now();
    const double c0 = threadCpuMs();
    f();
    cpu.push_back(threadCpuMs() - c0);
    ms.push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
  }
  std::sort(ms.begin(), ms.end());
  std::sort(cpu.begin(), cpu.end());
  Stats s;
  s.median_ms = ms[ms.size() / 2];
  s.min_ms = ms.front();
  s.cpu_median_ms = cpu[cpu.size() / 2];
  s.fps = 1000.0 / s.cpu_median_ms;
  return s;
}

void print(const char* name, const Stats& s, bool last = false) {
  std::printf("    \"%s\": {\"median_ms\": %.3f, \"min_ms\": %.3f, \"cpu_median_ms\": %.3f, \"fps\": %.1f}%s\n", name,
              s.median_ms, s.min_ms, s.cpu_median_ms, s.fps, last ? "" : ",");
}

}  // namespace

int main(int argc, char** argv) {
  int repeat = 30;
  std::vector<std::string> clouds;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--repeat") && k + 1 < argc) repeat = std::max(1, std::atoi(argv[++k]));
    else clouds.push_back(argv[k]);
  }
  // The rendered scene: a cabinet against a wall, the dot on its front; the background from still frames.
  SimScene sc;
  SimObject wall, cab;
  wall.x = 3.0;
  wall.theta = cab.theta = 3.14159265358979323846;
  wall.width = 4.0;
  wall.depth = 0.1;
  wall.height = 2.5;
  cab.x = 2.7;
  cab.y = 0.1;
  cab.width = 1.0;
  cab.depth = 0.5;
  cab.height = 1.2;
  cab.colour = {{120, 70, 30}};
  sc.objects = {wall, cab};
  CameraModel cam;
  cam.sensor_to_robot = opticalToRobot(1.0, 0.2);
  LaserPointer lp;
  lp.on = true;
  lp.origin = Eigen::Vector3d(0.3, -0.8, 1.3);
  lp.target = Eigen::Vector3d(2.45, 0.3, 0.6);
  NoiseModel nz;
  BackgroundModel bg(cam.width, cam.height);
  for (unsigned s = 0; s < 8; ++s) {
    nz.seed = 100 + s;
    bg.add(render(sc, cam, Pose2D{}, {}, nz).rgb, Pose2D{});
  }
  nz.seed = 7;
  SimFrame shot;
  const Stats render_s = time(std::max(3, repeat / 5), [&] { shot = render(sc, cam, Pose2D{}, lp, nz); });
  const Frame frame = shot.frame(cam.K);

  std::printf("{\"benchmark\": \"perception\", \"repeat\": %d, \"hardware_threads\": %u, \"width\": %d, \"height\": %d,\n",
              repeat, std::thread::hardware_concurrency(), frame.width, frame.height);
  std::printf("  \"frames\": [\n  {\"name\": \"rendered cabinet\",\n");
  DotResult dots;
  const Stats dot_s = time(repeat, [&] {
    std::vector<uint8_t> ref;
    const std::vector<uint8_t> fg = bg.foreground(frame.rgb, &ref);
    dots = detectDots(frame, fg, cam.sensor_to_robot, DotParams{}, ref);
  });
  const Stats dot_nobg = time(repeat, [&] { detectDots(frame, {}, cam.sensor_to_robot); });
  SegmentResult seg;
  const Stats seg_s = time(repeat, [&] { seg = segmentSeeded(frame, shot.dot_row, shot.dot_col); });
  TagResult tr;
  const Stats tag_s = time(repeat, [&] { tr = Tagger().tag(frame, {shot.dot_row, shot.dot_col}, {}, Pose2D{}, cam.sensor_to_robot); });
  print("render", render_s);
  print("dot_detection", dot_s);
  print("dot_detection_without_background", dot_nobg);
  print("segmentation", seg_s);
  print("tag", tag_s);
  std::printf("    \"dot_outcome\": \"%s\", \"segment_points\": %d, \"tag_outcome\": \"%s\"}", outcomeName(dots.outcome),
              seg.points, outcomeName(tr.outcome));
  for (const std::string& path : clouds) {
    Cloud c;
    try {
      c = readPcd(path);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    std::vector<uint32_t> labels = c.label;
    const Frame f = c.height > 1 ? frameFromCloud(c) : organiseCloud(c, Intrinsics{}, 640, 480, &labels);
    // The dot: the mean pixel of the first object's points (labels 20-29), else the image centre.
    double row = f.height / 2.0, col = f.width / 2.0;
    if (!labels.empty()) {
      double sr = 0, sc2 = 0;
      int n = 0;
      for (int k = 0; k < f.size(); ++k)
        if (labels[k] >= 20 && labels[k] < 30 && f.valid(k)) {
          sr += k / f.width;
          sc2 += k % f.width;
          ++n;
        }
      if (n) row = sr / n, col = sc2 / n;
    }
    SegmentResult s;
    const Stats ss = time(repeat, [&] { s = segmentSeeded(f, row, col); });
    const Stats ds = time(repeat, [&] { detectDots(f, {}, opticalToRobot()); });
    std::printf(",\n  {\"name\": \"%s\",\n", path.c_str());
    print("dot_detection_without_background", ds);
    print("segmentation", ss);
    std::printf("    \"segment_points\": %d, \"segment_outcome\": \"%s\"}", s.points, outcomeName(s.outcome));
  }
  std::printf("\n  ]\n}\n");
  return 0;
}
