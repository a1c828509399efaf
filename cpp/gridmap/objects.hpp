#pragma once
/** \file objects.hpp
 *  \brief Object positioning: the cells an object's footprint covers (thesis §3.3.2, §3.6.1).
 */
#include <vector>

#include "gridmap/cells.hpp"
#include "gridmap/types.hpp"

namespace knowbot {
namespace gridmap {

/** \brief Parameters of the object positioning. */
struct ObjectParams {
  /** A cell is covered when the footprint's overlap with it is at least this fraction of the footprint
   *  (the cell holding the object's centre is always covered), [0, 1). */
  double min_overlap_fraction = 0.2;
};

/** \brief Where one object lands in the grid. */
struct ObjectPlacement {
  std::vector<int> cells;        ///< covered cells, ascending id
  std::vector<double> overlap;   ///< footprint area inside each covered cell (pixels^2)
  int centre_cell = -1;          ///< the cell of the object's centre (-1: outside the map)
  double width_sgm = 0;          ///< extent of the covered cells along the object's width axis (pixels)
  double depth_sgm = 0;          ///< ... along its depth axis (the front normal)
  double area_sgm = 0;           ///< total area of the covered cells (pixels^2)
};

/** \brief The four corners (col, row) of an object's footprint, pixel frame. */
std::vector<std::array<double, 2>> footprint(const MapFrame& frame, const ObjectSpec& object);

/** \brief Places the objects. \throws GridMapError on a non-positive size. */
std::vector<ObjectPlacement> placeObjects(const MapFrame& frame, const CellGrid& cells,
                                          const std::vector<ObjectSpec>& objects, const ObjectParams& params);

/** \brief Area of the intersection of a convex polygon with an axis-aligned rectangle. */
double clippedArea(const std::vector<std::array<double, 2>>& poly, double x0, double x1, double y0, double y1);

}  // namespace gridmap
}  // namespace knowbot
