// Seeded object segmentation (thesis §3.3.1, Fig. 3.4c-e): the dot is projected into the organised cloud, the
// dominant planes are extracted, the planes the dot lies in front of (floor, table, the wall behind) are
// discarded, and a region grows from the dot until depth discontinuities and concave creases (where one
// object stands on or against another) stop it.
#pragma once

#include <string>
#include <vector>

#include "perception/planes.hpp"
#include "perception/types.hpp"

namespace knowbot {
namespace perception {

/** \brief Parameters of the seeded segmentation (metres, pixels). */
struct SegmentParams {
  PlaneParams planes;              ///< plane extraction
  int smooth_max_radius = 4;       ///< pixels: depth is averaged along rows then columns over continuous
  double smooth_target = 0.002;    ///<   neighbours, over radius = noise(z) / smooth_target pixels (at most
                                   ///<   smooth_max_radius), noise(z) = k z^2 estimated on the frame; 0 = off
  int seed_radius = 3;             ///< pixels searched around the dot for a valid depth
  double jump_abs = 0.01;          ///< depth discontinuity: neighbours farther apart than
  double jump_rel = 0.015;         ///<   jump_abs + jump_rel * z^2 metres are not connected
  int normal_step = 3;             ///< pixels between the points whose cross product gives a normal, 1..10
  int crease_step = 3;             ///< pixels either side of a pixel compared for concavity, 1..10
  double concave_tolerance = 0.4;  ///< (n1 - n2).(p1 - p2)/|p1 - p2| below minus this is a concave crease
  double plane_normal_angle = 30;  ///< degrees: a pixel near a discarded plane whose normal is farther from the
                                   ///<   plane's is not on it (the foot of an object standing on the plane)
  int tangent_window = 6;          ///< pixels around the dot for the first fit of its tangent plane
  int tangent_max_pixels = 60000;  ///< pixels of the face used to refine it, at most
  double same_face_angle = 20;     ///< degrees: a surface behind the tangent plane facing the same way within
                                   ///<   this angle is not the pointed (convex) object
  double behind_margin = 0.03;     ///< metres behind the tangent plane before that rule applies
  double max_object_size = 3.0;    ///< metres from the dot: the region never grows farther
  int min_points = 30;             ///< fewer points reached from the dot is "too small"
  double structure_plane_fraction = 0.8;  ///< a region this much on one large plane that spans the image
                                   ///<   (left to right or top to bottom) is a floor, wall or table top
};

/** \brief Outcome of a seeded segmentation. */
enum class SegmentOutcome {
  Object,       ///< the pointed object
  NoDepth,      ///< no valid depth at or near the dot
  OnStructure,  ///< the dot is on a floor, wall or table top, not on an object
  TooSmall,     ///< too few points could be reached from the dot
};

/** \brief "object", "no_depth", "on_structure", "too_small". */
const char* outcomeName(SegmentOutcome o);

/** \brief The segmentation: outcome, mask, seed, planes. */
struct SegmentResult {
  SegmentOutcome outcome = SegmentOutcome::NoDepth;
  std::string message;                   ///< what happened, for the user
  std::vector<uint8_t> mask;             ///< w x h, 255 = object (valid points only)
  int points = 0;                        ///< points in the mask
  int seed_index = -1;                   ///< pixel index of the seed (row * w + col)
  Eigen::Vector3f seed_point = Eigen::Vector3f::Zero();  ///< sensor frame
  PlaneSet planes;                       ///< the extracted planes
  std::vector<int> plane_role;           ///< per plane: 0 discarded (the dot is in front), 1 holds the dot, 2 kept
  int seed_plane = -1;                   ///< the extracted plane the dot lies on, or -1
  Plane tangent;                         ///< the tangent plane at the dot (fitted over its face)
  double depth_noise = 0;                ///< k of the depth noise sigma(z) = k z^2 estimated on the frame
  int borders = 0;                       ///< image borders the region touches (bit mask: 1 top 2 bottom 4 left 8 right)
};

/** \brief Segments the object under the dot (row, col: 0-based, sub-pixel). Throws PerceptionError when the dot
 *  is outside the image or the frame is inconsistent. */
SegmentResult segmentSeeded(const Frame& frame, double dot_row, double dot_col, const SegmentParams& params = {});

/** \brief The depth noise of a frame as k in sigma(z) = k z^2, from the second differences of depth along rows
 *  (the 5 % largest, at edges, left out). */
double depthNoise(const Frame& frame);

/** \brief The frame with its depth averaged over +-r(z) pixels along rows, then columns, up to the first missing
 *  depth or jump of more than jump_abs + jump_rel z^2 (depth edges stay sharp), r(z) = min(max_radius,
 *  floor(k z^2 / target)) with k = depthNoise(frame); points stay on their rays. Returns the k used. */
Frame smoothDepth(const Frame& frame, int max_radius, double target, double jump_abs, double jump_rel, double* k = nullptr);

/** \brief Per-pixel normals (3 x w x h, sensor frame, towards the sensor; NaN where undefined). */
std::vector<float> pixelNormals(const Frame& frame, int step);

}  // namespace perception
}  // namespace knowbot
