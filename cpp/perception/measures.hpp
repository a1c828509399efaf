// Measures of a segmented object (thesis §3.3.1): the bearing theta from the surface normal at the dot, the
// cloud rotated by pi/2 - theta about the vertical so every object is seen from the same angle, then width,
// height, depth, centre and a colour name; the normalised view used for re-recognition.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "perception/segmentation.hpp"
#include "perception/types.hpp"

namespace knowbot {
namespace perception {

/** \brief Parameters of the measures. */
struct MeasureParams {
  double trim = 0.01;              ///< share of the points trimmed at each end of an extent (flying pixels), 0..0.2
  double vertical_normal = 0.85;   ///< |n_z| above this (a top face): the bearing is the direction to the robot
  double support_gap = 0.05;       ///< metres: an object whose lowest point is this close above a horizontal
                                   ///<   discarded plane stands on it, and its height reaches down to it
  int dot_exclusion = 6;           ///< pixels around the dot left out of the colour (the dot's own light)
  double front_only = 0.3;         ///< visible depth below this share of the width: only the front was seen
  double max_assumed_depth = 1.2;  ///< metres: then the depth is the gap to the wall behind, at most this (or W)
  double cylinder_rms = 0.008;     ///< metres: a horizontal profile this close to a circle (or 3 % of its radius),
  double cylinder_min_arc = 100;   ///<   seen over at least this many degrees, with a diameter between 0.6 and
  double cylinder_width_error = 0.25;  ///<   (1 + this) x the profile's extent, is a vertical cylinder
  double view_resolution = 0.003;  ///< metres per pixel of the normalised view
  int view_border = 16;            ///< pixels of border around the normalised view
};

/** \brief The ten colour names, in index order: red, orange, yellow, green, blue, purple, brown, black, white, grey. */
const std::array<const char*, 10>& colourNames();

/** \brief Index into colourNames() of one RGB colour (HSV thresholds). */
int colourIndex(uint8_t r, uint8_t g, uint8_t b);

/** \brief What the measures found. Robot frame: x forward, y left, z up, metres; angles in radians. */
struct ObjectMeasures {
  double width = 0;      ///< W: extent across the front (after the rotation by pi/2 - theta)
  double height = 0;     ///< H: vertical extent (down to the support plane when the object stands on one)
  double depth = 0;      ///< D: extent along the front's normal (seen, or assumed when only the front is seen)
  double visible_depth = 0;            ///< the extent along the normal actually seen
  bool depth_observed = true;          ///< false: only the front was seen, depth is the gap to the wall behind or W
  std::string shape = "box";           ///< "box" or "cylinder" (a circular horizontal profile: W = D = its diameter,
                                       ///<   the centre its centre)
  double theta = 0;      ///< bearing of the object's front (outward normal), robot frame
  std::string theta_source;            ///< "normal" (the surface at the dot), "view" (a top face: towards the robot)
                                       ///<   or "axis" (a cylinder: from its axis towards the dot)
  Eigen::Vector3d centre = Eigen::Vector3d::Zero();   ///< centre of the box W x H x D, robot frame
  Eigen::Vector3d normal = Eigen::Vector3d::UnitX();  ///< normal at the dot, robot frame
  Eigen::Vector3d dot = Eigen::Vector3d::Zero();      ///< the dot's 3-D point, robot frame
  bool on_support = false;             ///< stands on a floor or table plane
  std::string colour;                  ///< one of colourNames()
  double colour_share = 0;             ///< share of the object's pixels with that colour
  std::array<double, 10> colour_histogram{};  ///< share of the pixels per colour name
  int points = 0;                      ///< points measured
};

/** \brief Measures the segmented object. Throws PerceptionError when the segmentation has no points. */
ObjectMeasures measureObject(const Frame& frame, const SegmentResult& seg, const Eigen::Isometry3d& sensor_to_robot,
                             const MeasureParams& params = {});

/** \brief The object seen from its front at a fixed metric resolution (the "same angle of view"). */
struct NormalisedView {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;   ///< 3 x width x height; black outside the object
  std::vector<uint8_t> mask;  ///< width x height, 255 where the object was seen
  double resolution = 0;      ///< metres per pixel
};

/** \brief Renders the masked points orthographically from the front (rotated by pi/2 - theta about z). */
NormalisedView normalisedView(const Frame& frame, const std::vector<uint8_t>& mask, const Eigen::Isometry3d& sensor_to_robot,
                              double theta, const MeasureParams& params = {}, double fx = 525.0);

}  // namespace perception
}  // namespace knowbot
