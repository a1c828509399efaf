// Benchmark: the whole Semantic Grid Map build per stage on map images, one core, JSON on stdout.
//   bench_gridmap [--repeat N] MAP.png [MAP.png ...]
#include <algorithm>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <map>
#include <string>
#include <thread>
#include <vector>

#include "gridmap/builder.hpp"

using namespace knowbot::gridmap;

int main(int argc, char** argv) {
  int repeat = 5;
  std::vector<std::string> maps;
  for (int k = 1; k < argc; ++k) {
    if (!std::strcmp(argv[k], "--repeat") && k + 1 < argc) repeat = std::max(1, std::atoi(argv[++k]));
    else maps.push_back(argv[k]);
  }
  if (maps.empty()) {
    std::fprintf(stderr, "usage: bench_gridmap [--repeat N] MAP.png [MAP.png ...]\n");
    return 2;
  }
  std::printf("{\"benchmark\": \"gridmap_build\", \"repeat\": %d, \"hardware_threads\": %u, \"maps\": [\n", repeat,
              std::thread::hardware_concurrency());
  for (size_t m = 0; m < maps.size(); ++m) {
    BuildInput in;
    try {
      in.image = readGrayImage(maps[m]);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s\n", e.what());
      return 2;
    }
    in.frame.resolution = 0.05;
    in.automatic = true;
    std::map<std::string, std::vector<double>> stage;
    std::vector<double> total;
    size_t cells = 0, areas = 0;
    for (int r = 0; r < repeat; ++r) {
      SemanticMapResult res = GridMapBuilder().build(in);
      double t = 0;
      for (const auto& [name, s] : res.seconds) {
        stage[name].push_back(s);
        t += s;
      }
      total.push_back(t);
      cells = res.cells.cells.size();
      areas = res.areas.areas.size();
    }
    auto median = [](std::vector<double> v) {
      std::sort(v.begin(), v.end());
      return v[v.size() / 2];
    };
    std::printf("  {\"map\": \"%s\", \"pixels\": %d, \"cells\": %zu, \"areas\": %zu, \"median_seconds\": %.6f, \"min_seconds\": %.6f, \"stages\": {",
                maps[m].c_str(), in.image.width * in.image.height, cells, areas, median(total),
                *std::min_element(total.begin(), total.end()));
    bool first = true;
    for (const char* name : {"classify", "walls", "cells", "objects", "areas", "graph"}) {
      std::printf("%s\"%s\": %.6f", first ? "" : ", ", name, median(stage[name]));
      first = false;
    }
    std::printf("}}%s\n", m + 1 < maps.size() ? "," : "");
  }
  std::printf("]}\n");
  return 0;
}
