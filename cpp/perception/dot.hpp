// Laser-dot detection on the foreground of an RGB-D frame: HSV thresholds for red and green dots, shape and
// contrast checks, depth filters (height, range), sub-pixel centre (thesis §3.3.1, Fig. 3.4b).
#pragma once

#include <string>
#include <vector>

#include "perception/types.hpp"

namespace knowbot {
namespace perception {

/** \brief Parameters of the dot detector. Hue in degrees (0..360), saturation and value in 0..1. */
struct DotParams {
  bool red = true;                 ///< look for red dots
  bool green = true;               ///< look for green dots
  double red_hue_low = 340;        ///< red band: hue >= red_hue_low or hue <= red_hue_high
  double red_hue_high = 20;
  double green_hue_low = 75;       ///< green band: green_hue_low <= hue <= green_hue_high
  double green_hue_high = 165;
  double core_value = 0.75;        ///< core pixels: value at least this, and white-ish or in a band
  double core_saturation = 0.45;   ///< "white-ish": saturation at most this
  double core_tint = 0.08;         ///< a core pixel this saturated in a band counts for that band's colour
  double halo_saturation = 0.30;   ///< halo pixels: in a band, saturation at least this
  double halo_value = 0.25;        ///<   and value at least this
  double min_contrast = 0.15;      ///< brightest candidate pixel minus the mean of the ring around it (or, with a
                                   ///<   background image, the largest gain over the background), 0..1
  double halo_gain = 0.1;          ///< with a background image: a pixel gained at least this much light, 0..1,
  double band_ratio = 1.4;         ///<   and the laser's channel gained this many times the others' (halo)
  int min_area = 2;                ///< pixels of a candidate, at least
  int max_area = 900;              ///< pixels of a candidate, at most
  double max_elongation = 4.0;     ///< bounding-box aspect ratio, at most
  double max_height = 2.0;         ///< metres above the floor (robot frame); higher candidates are dropped
  double max_range = 3.0;          ///< metres from the camera; farther candidates are dropped
  int depth_search = 4;            ///< pixels around the centre searched for a valid depth
  int ring = 3;                    ///< pixels of the ring used for the contrast
};

/** \brief One dot candidate. */
struct DotCandidate {
  double row = 0, col = 0;         ///< sub-pixel centre (0-based)
  int area = 0;                    ///< pixels
  std::string colour;              ///< "red" or "green"
  double contrast = 0;             ///< brightest pixel minus the ring's mean value, 0..1
  double score = 0;                ///< ranking score (higher is more dot-like)
  bool has_depth = false;          ///< a valid 3-D point was found near the centre
  double range = 0;                ///< metres from the camera (when has_depth)
  double height = 0;               ///< metres above the floor, robot frame (when has_depth)
};

/** \brief Outcome of the detection. */
enum class DotOutcome { None, One, Several };

/** \brief "none", "one" or "several". */
const char* outcomeName(DotOutcome o);

/** \brief The detection: outcome and the accepted candidates, best first; rejected ones with the reason. */
struct DotResult {
  DotOutcome outcome = DotOutcome::None;
  std::vector<DotCandidate> candidates;         ///< accepted, ranked by score
  std::vector<std::pair<DotCandidate, std::string>> rejected;  ///< filtered out, with the filter's name
};

/** \brief Detects laser dots. `foreground` (w x h, nonzero = foreground) may be empty: then every pixel is
 *  searched. `background` (3 x w x h, the background model's colours) may be empty; with it the dot's colour is
 *  that of the light it adds to the background, so a red dot on a blue surface is still red. The depth filters
 *  use sensor_to_robot for the height. Throws PerceptionError on size mismatch. */
DotResult detectDots(const Frame& frame, const std::vector<uint8_t>& foreground, const Eigen::Isometry3d& sensor_to_robot,
                     const DotParams& params = {}, const std::vector<uint8_t>& background = {});

}  // namespace perception
}  // namespace knowbot
