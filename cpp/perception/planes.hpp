// Dominant planes of an organised frame by RANSAC (PCL's SACSegmentation on a subsample), then every pixel
// classified against them at full resolution.
#pragma once

#include <vector>

#include "perception/types.hpp"

namespace knowbot {
namespace perception {

/** \brief Parameters of the plane extraction. */
struct PlaneParams {
  int max_planes = 4;               ///< planes extracted at most, 0..16
  double distance = 0.015;          ///< metres from the plane for an inlier
  double min_fraction = 0.08;       ///< a plane holds at least this share of the valid sampled points, (0, 1]
  int iterations = 200;             ///< RANSAC iterations per plane
  int stride = 6;                   ///< subsample every stride-th pixel in rows and columns, 1..16
  double normal_agreement = 0.6;    ///< a plane is real when this share of its sampled inliers have a local
  double normal_angle = 25;         ///<   normal within normal_angle degrees of the plane's (not a slice
                                    ///<   through several objects)
  int normal_step = 3;              ///< pixels for the local normals (see normalAt)
};

/** \brief A plane n.p + d = 0 with n pointing towards the sensor (sensor frame). */
struct Plane {
  Eigen::Vector3f normal = Eigen::Vector3f::UnitZ();
  float d = 0;
  int inliers = 0;       ///< full-resolution pixels within distance of the plane (first plane wins)
  /** \brief Signed distance of a point (positive on the sensor's side). */
  float signedDistance(const Eigen::Vector3f& p) const { return normal.dot(p) + d; }
};

/** \brief The planes, largest first, and per pixel the index of its plane (-1 = none or no depth). */
struct PlaneSet {
  std::vector<Plane> planes;
  std::vector<int8_t> pixel_plane;
};

/** \brief Extracts the dominant planes (deterministic: PCL's RANSAC with a fixed seed). */
PlaneSet extractPlanes(const Frame& frame, const PlaneParams& params = {});

}  // namespace perception
}  // namespace knowbot
