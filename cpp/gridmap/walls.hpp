#pragma once
/** \file walls.hpp
 *  \brief Wall lines by a Hough transform at several resolutions on the occupied pixels.
 *
 *  The dominant wall direction phi (any angle, not only horizontal/vertical) defines the grid frame:
 *  u = col cos(phi) + row sin(phi), v = -col sin(phi) + row cos(phi). It comes from a second Hough
 *  transform on the outline of the occupied pixels (those next to a pixel that is not occupied, so a
 *  thick wall is its two sides) at the reduced resolutions (scales >= 2), each line weighted by its
 *  support: the pixels of its own runs of at least min_wall_length, the lines taking their pixels
 *  strongest first; then refined at full resolution by the sharpness of the occupied pixels'
 *  projections. Raw votes would let the many lines that cross thick walls at a shallow angle, or cross
 *  several walls, outweigh the walls.
 *  Wall lines are kept along the two grid axes and extended across the whole map; other strong
 *  directions are reported.
 */
#include <vector>

#include "gridmap/types.hpp"

namespace knowbot {
namespace gridmap {

/** \brief Parameters of the wall detection (lengths in pixels of the full-resolution map). */
struct WallParams {
  std::vector<int> scales{1, 2, 4};     ///< Hough resolutions: occupied mask max-pooled by these factors
  double theta_step_deg = 0.5;          ///< Hough angular resolution, (0, 5]
  double min_wall_length = 20.0;        ///< votes (pixels on the line) a wall needs, and the shortest run
                                        ///< that supports a direction, > 0
  double direction_tolerance_deg = 3.0; ///< lines within this of a grid axis are walls of that axis, (0, 20]
  double min_line_spacing = 9.0;        ///< parallel walls closer than this are one wall, >= 2
  double secondary_fraction = 0.25;     ///< report a direction whose weight is at least this x the dominant
  int max_lines_per_scale = 4000;       ///< strongest Hough lines considered per resolution
};

/** \brief One wall line in the grid frame. */
struct WallLine {
  int axis = 0;         ///< 0: u = offset (the line runs along v), 1: v = offset
  double offset = 0.0;  ///< pixels, grid frame
  double votes = 0.0;   ///< occupied pixels on the line (full-resolution pixels)
  int scale = 1;        ///< the Hough resolution that found it
};

/** \brief Result of the wall detection. */
struct WallResult {
  double theta = 0.0;                    ///< grid orientation phi, pixel frame, [-pi/4, pi/4)
  std::vector<double> directions;        ///< strong wall directions, pixel frame, [0, pi), strongest first
  std::vector<double> direction_weights; ///< their support relative to the strongest
  std::vector<WallLine> lines;           ///< wall lines along the grid axes, merged across resolutions
  double u_min = 0, u_max = 0, v_min = 0, v_max = 0;  ///< extent of the image in the grid frame
};

/** \brief Detects the wall lines. \throws GridMapError when the map has no occupied pixel or no wall. */
WallResult detectWalls(const OccupancyGrid& grid, const WallParams& params);

/** \brief Grid-frame coordinates (u, v) of the pixel-frame point (col, row). */
void gridFrame(double theta, double col, double row, double& u, double& v);

}  // namespace gridmap
}  // namespace knowbot
