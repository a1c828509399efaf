#pragma once
/** \file cells.hpp
 *  \brief The variable-size cell grid bounded by the extended wall lines (thesis §3.3.2).
 *
 *  x_min and y_min are the smallest spacings between consecutive extended wall lines; every interval
 *  between two lines is split into equal parts of size in [x_min, 2 x_min) (resp. y), so each cell is
 *  between x_min * y_min and 2 x_min * 2 y_min.
 */
#include <utility>
#include <vector>

#include "gridmap/types.hpp"
#include "gridmap/walls.hpp"

namespace knowbot {
namespace gridmap {

/** \brief Parameters of the cell grid. */
struct CellParams {
  int min_connect_pixels = 2;  ///< free pixel pairs across a shared border for Connect, >= 1
};

/** \brief One cell: a rectangle [u0, u1) x [v0, v1) in the grid frame. */
struct Cell {
  int id = 0;
  int i = 0, j = 0;                ///< column (along u) and row (along v) of the cell in the grid
  double u0 = 0, u1 = 0, v0 = 0, v1 = 0;
  int pixels = 0, free = 0, occupied = 0, unknown = 0;
};

/** \brief The cell grid with its Connect relation. */
struct CellGrid {
  double theta = 0;               ///< grid orientation (from WallResult)
  std::vector<double> us, vs;     ///< cell boundaries along u and v, ascending
  double x_min = 0, y_min = 0;    ///< smallest wall-line spacings (pixels)
  std::vector<Cell> cells;        ///< only cells that contain at least one image pixel
  std::vector<int> index;         ///< (i * (vs.size()-1) + j) -> cell id, or -1
  std::vector<int> pixel_cell;    ///< per image pixel, the id of its cell
  std::vector<std::pair<int, int>> connect;  ///< (a, b), a < b: adjacent cells joined by free space
  std::vector<int> connect_width;            ///< free pixel pairs across each connected border

  int ni() const { return static_cast<int>(us.size()) - 1; }
  int nj() const { return static_cast<int>(vs.size()) - 1; }
  /** \brief The id of the cell that contains the pixel-frame point, or -1 outside the grid. */
  int cellAt(double col, double row) const;
};

/** \brief Builds the cells from the wall lines. \throws GridMapError on invalid parameters. */
CellGrid buildCells(const OccupancyGrid& grid, const WallResult& walls, const CellParams& params);

}  // namespace gridmap
}  // namespace knowbot
