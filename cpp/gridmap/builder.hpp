#pragma once
/** \file builder.hpp
 *  \brief GridMapBuilder: the whole pipeline from a map image to the Semantic Grid Map and the
 *  Topological Graph (thesis §3.3.2). Each stage is also usable on its own (its own header).
 */
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "gridmap/areas.hpp"
#include "gridmap/cells.hpp"
#include "gridmap/image_io.hpp"
#include "gridmap/objects.hpp"
#include "gridmap/occupancy.hpp"
#include "gridmap/topology.hpp"
#include "gridmap/walls.hpp"

namespace knowbot {
namespace gridmap {

/** \brief All parameters, by stage. */
struct BuildParams {
  ClassifyParams classify;
  WallParams walls;
  CellParams cells;
  ObjectParams objects;
  AreaParams areas;
  GraphParams graph;
};

/** \brief What the user gives: the map image, its frame, and the tour's tags (all in pixels). */
struct BuildInput {
  GrayImage image;
  MapFrame frame;
  std::vector<RoomTag> tags;
  std::vector<DoorSpec> doors;
  std::vector<ObjectSpec> objects;
  bool automatic = false;  ///< segment areas without the room tags
};

/** \brief Everything the pipeline produced. */
struct SemanticMapResult {
  ClassifyReport classification;
  OccupancyGrid grid;
  WallResult walls;
  CellGrid cells;
  std::vector<ObjectPlacement> objects;
  AreaResult areas;
  TopoGraph graph;
  std::vector<int> cell_area;  ///< per cell: the area holding most of its free pixels (0: none)
  std::vector<std::pair<std::string, double>> seconds;  ///< wall-clock seconds per stage, in order

  /** \brief Node path between two cells: from the first cell's area location to the second's. */
  std::vector<int> pathBetweenCells(int cell_a, int cell_b, double* length = nullptr) const;
};

/** \brief Runs the pipeline. \throws GridMapError with the stage and the problem. */
class GridMapBuilder {
 public:
  explicit GridMapBuilder(BuildParams params = {}) : params_(std::move(params)) {}
  /** \brief The parameters in use. */
  const BuildParams& params() const { return params_; }
  /** \brief Builds the semantic map; \p progress (may be empty) is called with each stage's name. */
  SemanticMapResult build(const BuildInput& input, const std::function<void(const std::string&)>& progress = {}) const;

 private:
  BuildParams params_;
};

}  // namespace gridmap
}  // namespace knowbot
