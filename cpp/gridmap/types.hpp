#pragma once
/** \file types.hpp
 *  \brief Plain value types shared by the gridmap stages (no OpenCV or PCL types cross this boundary).
 *
 *  Pixel convention: images are row-major, row 0 at the top, as in ROS map_server images. A pixel
 *  (col c, row r) has its centre at (c + 0.5, r + 0.5) in pixel coordinates. The map frame (metres)
 *  has y up: see MapFrame.
 */
#include <array>
#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

namespace knowbot {
namespace gridmap {

/** \brief Error for invalid arguments to a gridmap stage (the bindings turn it into ValueError). */
class GridMapError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/** \brief The classification of one pixel of the metric map. */
enum class CellState : uint8_t { Free = 0, Occupied = 1, Unknown = 2 };

/** \brief Placement of the image in the map frame (ROS map_server semantics). */
struct MapFrame {
  int width = 0;            ///< pixels
  int height = 0;           ///< pixels
  double resolution = 0.05; ///< metres per pixel
  double origin_x = 0.0;    ///< map-frame position of the lower-left corner of the image
  double origin_y = 0.0;
  double origin_theta = 0.0;///< yaw of the image in the map frame (radians)

  /** \brief Map-frame metres of a point given in pixel coordinates (col, row; 0.5 = pixel centre). */
  std::array<double, 2> toWorld(double col, double row) const;
  /** \brief Pixel coordinates (col, row) of a map-frame point; the inverse of toWorld. */
  std::array<double, 2> toPixel(double x, double y) const;
};

/** \brief A classified occupancy grid: one CellState per pixel, row-major. */
struct OccupancyGrid {
  MapFrame frame;
  std::vector<uint8_t> data;  ///< CellState values
  CellState at(int col, int row) const { return static_cast<CellState>(data[static_cast<size_t>(row) * frame.width + col]); }
  bool inside(int col, int row) const { return col >= 0 && row >= 0 && col < frame.width && row < frame.height; }
  bool isFree(int col, int row) const { return inside(col, row) && at(col, row) == CellState::Free; }
};

/** \brief A room tag: a labelled point inside a room, as a user gives it on the tour (pixel coords). */
struct RoomTag {
  double col = 0, row = 0;
};

/** \brief A door: a segment across an opening, separating two areas (pixel coords). */
struct DoorSpec {
  double col = 0, row = 0;  ///< centre of the opening
  double theta = 0;         ///< direction of passage through the door, map frame, radians
  double width = 0;         ///< opening width, pixels
};

/** \brief An object footprint: pose and size in pixel units, theta = intrinsic front in the map frame. */
struct ObjectSpec {
  double col = 0, row = 0;
  double theta = 0;         ///< radians, map frame (y up)
  double width = 0;         ///< W, across the front, pixels
  double depth = 0;         ///< D, along the front normal, pixels
};

}  // namespace gridmap
}  // namespace knowbot
