// The tagging facade: dot (given or detected on the foreground) -> seeded segmentation -> measures -> pose in
// the map frame -> normalised view. Each stage is usable alone (dot.hpp, segmentation.hpp, measures.hpp).
#pragma once

#include <string>
#include <vector>

#include "perception/dot.hpp"
#include "perception/measures.hpp"
#include "perception/segmentation.hpp"

namespace knowbot {
namespace perception {

/** \brief Parameters of every stage. */
struct TagParams {
  DotParams dot;
  SegmentParams segment;
  MeasureParams measure;
  double fx = 525.0;   ///< focal length of the frame (for the normalised view's splats)
};

/** \brief Outcome of one tagging. */
enum class TagOutcome {
  Tagged,       ///< an object was segmented, measured and placed
  NoDot,        ///< no laser dot was found
  SeveralDots,  ///< more than one dot candidate: the user must point with one
  NoDepth,      ///< no depth at the dot
  OnStructure,  ///< the dot is on a floor, wall or table top
  TooSmall,     ///< too few points reached from the dot
};

/** \brief "tagged", "no_dot", "several_dots", "no_depth", "on_structure", "too_small". */
const char* outcomeName(TagOutcome o);

/** \brief Everything a tagging produced. */
struct TagResult {
  TagOutcome outcome = TagOutcome::NoDot;
  std::string message;
  bool detected = false;          ///< the dot was detected (not given)
  DotResult dots;                 ///< the detection, when detected
  double dot_row = -1, dot_col = -1;
  SegmentResult segment;
  ObjectMeasures measures;
  double x = 0, y = 0, theta = 0; ///< the object's pose in the map frame (theta = its front)
  NormalisedView view;
};

/** \brief Runs the pipeline on one frame. */
class Tagger {
 public:
  explicit Tagger(const TagParams& params = {}) : p_(params) {}
  /** \brief Tags the object under the dot. dot: {row, col} or empty to detect it (on `foreground` when not
   *  empty, with the background model's colours when `background` is not empty). robot: the robot's pose in
   *  the map; sensor_to_robot: the camera's extrinsics. */
  TagResult tag(const Frame& frame, const std::vector<double>& dot, const std::vector<uint8_t>& foreground,
                const Pose2D& robot, const Eigen::Isometry3d& sensor_to_robot,
                const std::vector<uint8_t>& background = {}) const;
  const TagParams& params() const { return p_; }

 private:
  TagParams p_;
};

}  // namespace perception
}  // namespace knowbot
