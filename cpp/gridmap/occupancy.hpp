#pragma once
/** \file occupancy.hpp \brief Free / occupied / unknown classification of a metric-map image. */
#include <string>

#include "gridmap/image_io.hpp"
#include "gridmap/types.hpp"

namespace knowbot {
namespace gridmap {

/** \brief Parameters of the classification (ROS map_server names where they exist). */
struct ClassifyParams {
  /** "auto": robust, from the image's histogram (the thesis maps are not binary: free 255, one unknown
   *  grey per map, anti-aliased walls); "trinary"/"scale": map_server's thresholds on p = (255 - v) / 255;
   *  "raw": the value is the occupancy in percent (0..100), anything else unknown. */
  std::string mode = "auto";
  bool negate = false;             ///< map_server's negate: white is occupied
  double occupied_thresh = 0.65;   ///< p above: occupied (ROS modes)
  double free_thresh = 0.196;      ///< p below: free (ROS modes)
  int unknown_tolerance = 3;       ///< auto: grey levels around the unknown grey that are unknown [0, 20]
  double peak_min_fraction = 0.01; ///< auto: a grey level is a class peak when it covers this fraction
};

/** \brief What the classification decided, to report to the user. */
struct ClassifyReport {
  std::string mode;
  int free_value = -1;     ///< auto: the grey of free space
  int unknown_value = -1;  ///< auto: the grey of unknown space, -1 when the map has none
  int free_cut = -1;       ///< auto: greys at or above are free
  int occupied_cut = -1;   ///< auto: greys below are occupied
  long long free = 0, occupied = 0, unknown = 0;
};

/** \brief Classifies every pixel. \throws GridMapError on invalid parameters. */
OccupancyGrid classify(const GrayImage& image, const MapFrame& frame, const ClassifyParams& params,
                       ClassifyReport* report = nullptr);

}  // namespace gridmap
}  // namespace knowbot
