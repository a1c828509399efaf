#pragma once
/** \file topology.hpp
 *  \brief The Topological Graph (thesis §3.2.2): variable locations (one per area) and static locations
 *  (doors, passages between areas, room entrances), with edges that carry the navigation behaviour.
 */
#include <string>
#include <vector>

#include "gridmap/areas.hpp"
#include "gridmap/cells.hpp"
#include "gridmap/types.hpp"

namespace knowbot {
namespace gridmap {

/** \brief Parameters of the graph (lengths in pixels). */
struct GraphParams {
  double entrance_offset = 12.0;   ///< how far inside an area its entrance lies from the door (px), > 0
  double door_search = 12.0;       ///< how far along a door's normal to look for the areas it joins (px), > 0
  int min_passage_pixels = 3;      ///< border pixels two areas must share to make a passage, >= 1
};

/** \brief A node: kind is "area" (variable location), "door", "passage" or "entrance" (static locations).
 *  A door spec is a node only when it joins two areas: within door_search of its centre along its normal,
 *  free space of one area on one side and of another area on the other. */
struct TopoNode {
  int id = 0;
  std::string kind;
  int area = 0;       ///< area / entrance: its area; door / passage: the first area it joins
  int area_b = 0;     ///< door / passage: the second area
  int door = -1;      ///< door: index of the door spec
  double col = 0, row = 0;
  int cell = -1;      ///< the cell the location lies in
};

/** \brief An edge with the behaviour that traverses it: "navigate", "cross_door" or "cross_passage". */
struct TopoEdge {
  int a = 0, b = 0;
  std::string behaviour;
  double length = 0;  ///< pixels
};

/** \brief The graph. */
struct TopoGraph {
  std::vector<TopoNode> nodes;
  std::vector<TopoEdge> edges;
  std::vector<int> area_node;  ///< area id -> node id of its variable location (index 0 unused)

  /** \brief Shortest path between two nodes (Dijkstra); empty when unreachable. \param length out, pixels. */
  std::vector<int> shortestPath(int from, int to, double* length = nullptr) const;
};

/** \brief Builds the graph from the areas; \p doors that join no two areas get no node.
 *  \throws GridMapError on invalid parameters. */
TopoGraph buildGraph(const OccupancyGrid& grid, const AreaResult& areas, const CellGrid& cells,
                     const std::vector<DoorSpec>& doors, const GraphParams& params);

}  // namespace gridmap
}  // namespace knowbot
