// Frames from their sources: depth images with intrinsics, organised point clouds, PCD files.
#pragma once

#include <string>
#include <vector>

#include "perception/types.hpp"

namespace knowbot {
namespace perception {

/** \brief A point cloud as read from a PCD file: organised when height > 1. Missing points are NaN. */
struct Cloud {
  int width = 0;                 ///< points per row (all points when height == 1)
  int height = 0;                ///< rows (1 = unorganised)
  std::vector<float> xyz;        ///< 3 per point
  std::vector<uint8_t> rgb;      ///< 3 per point, empty when the file has no rgb/rgba field
  std::vector<uint32_t> label;   ///< 1 per point, empty when the file has no label field
  std::vector<std::string> fields;  ///< the file's field names, in order
  std::string encoding;          ///< ascii, binary or binary_compressed
};

/** \brief Reads a PCD file (ascii, binary, binary_compressed) with PCL's reader. The file is read into memory
 *  and its sizes are checked before PCL parses the body, so truncated or corrupted files are a
 *  PerceptionError naming the file, never a crash. Needs fields x y z; rgb/rgba and label are optional. */
Cloud readPcd(const std::string& path);

/** \brief Writes a cloud as PCD with fields x y z [rgba] [label]; encoding ascii, binary or binary_compressed. */
void writePcd(const std::string& path, const Cloud& cloud, const std::string& encoding = "binary_compressed");

/** \brief An organised frame from a cloud (the cloud's x y z are taken as the optical frame). Throws a
 *  PerceptionError when the cloud is not organised. A cloud without colour gets grey pixels. */
Frame frameFromCloud(const Cloud& cloud, const std::string& path = "");

/** \brief An organised frame from an unorganised cloud, by projecting every point with the intrinsics onto a
 *  width x height image (the nearest point wins a pixel). Points behind the camera or outside are dropped.
 *  `labels` (optional, one per point) are projected the same way into `pixel_labels`. */
Frame organiseCloud(const Cloud& cloud, const Intrinsics& K, int width, int height,
                    std::vector<uint32_t>* pixel_labels = nullptr);

/** \brief A frame from a colour image (3 x w x h) and a depth image (w x h, metres; 0 or NaN = missing),
 *  back-projected with the intrinsics. Throws a PerceptionError when the sizes disagree. */
Frame frameFromDepth(const std::vector<uint8_t>& rgb, int width, int height, const std::vector<float>& depth,
                     const Intrinsics& K);

/** \brief The depth (z, metres; NaN = missing) of every pixel of a frame. */
std::vector<float> depthOf(const Frame& f);

/** \brief The surface normal at pixel k from the cross product of the points `step` pixels left/right and
 *  up/down (halving the step when a neighbour is missing or across a depth jump of more than
 *  jump_abs + jump_rel z^2 per pixel). Oriented towards the sensor. False when undefined. */
bool normalAt(const Frame& f, int k, int step, double jump_abs, double jump_rel, Eigen::Vector3f& n);

/** \brief Checks intrinsics: finite, positive focal lengths. Throws PerceptionError(field="intrinsics"). */
void checkIntrinsics(const Intrinsics& K);

}  // namespace perception
}  // namespace knowbot
