#include "gridmap/builder.hpp"

#include <chrono>
#include <unordered_map>

namespace knowbot {
namespace gridmap {

std::vector<int> SemanticMapResult::pathBetweenCells(int a, int b, double* length) const {
  const int n = static_cast<int>(cells.cells.size());
  if (a < 0 || b < 0 || a >= n || b >= n) throw GridMapError("pathBetweenCells: cell id out of range");
  const int aa = cell_area[a], ab = cell_area[b];
  if (!aa || !ab) {
    if (length) *length = -1;
    return {};
  }
  return graph.shortestPath(graph.area_node[aa], graph.area_node[ab], length);
}

SemanticMapResult GridMapBuilder::build(const BuildInput& in, const std::function<void(const std::string&)>& progress) const {
  using Clock = std::chrono::steady_clock;
  SemanticMapResult r;
  auto t0 = Clock::now();
  auto stage = [&](const char* name) {
    const auto t1 = Clock::now();
    r.seconds.push_back({name, std::chrono::duration<double>(t1 - t0).count()});
    t0 = t1;
    if (progress) progress(name);
  };
  if (in.image.width <= 0 || in.image.height <= 0) throw GridMapError("the map image is empty");
  MapFrame frame = in.frame;
  frame.width = in.image.width;
  frame.height = in.image.height;
  if (!(frame.resolution > 0)) throw GridMapError("resolution must be > 0");

  r.grid = classify(in.image, frame, params_.classify, &r.classification);
  if (r.classification.free == 0) throw GridMapError("the map has no free space (all unknown or occupied)");
  stage("classify");
  r.walls = detectWalls(r.grid, params_.walls);
  stage("walls");
  r.cells = buildCells(r.grid, r.walls, params_.cells);
  stage("cells");
  r.objects = placeObjects(frame, r.cells, in.objects, params_.objects);
  stage("objects");
  r.areas = segmentAreas(r.grid, in.tags, in.doors, in.automatic, params_.areas, &r.walls);
  stage("areas");
  // Cell -> area by majority of its free pixels.
  {
    const size_t nc = r.cells.cells.size();
    const long long na = static_cast<long long>(r.areas.areas.size()) + 1;
    std::unordered_map<long long, int> votes;
    for (size_t i = 0; i < r.areas.labels.size(); ++i)
      if (r.areas.labels[i]) ++votes[r.cells.pixel_cell[i] * na + r.areas.labels[i]];
    r.cell_area.assign(nc, 0);
    std::vector<int> best_votes(nc, 0);
    for (const auto& kv : votes) {
      const size_t c = static_cast<size_t>(kv.first / na);
      const int a = static_cast<int>(kv.first % na);
      if (kv.second > best_votes[c] || (kv.second == best_votes[c] && a < r.cell_area[c])) {
        best_votes[c] = kv.second;
        r.cell_area[c] = a;
      }
    }
  }
  r.graph = buildGraph(r.grid, r.areas, r.cells, in.doors, params_.graph);
  stage("graph");
  return r;
}

}  // namespace gridmap
}  // namespace knowbot
