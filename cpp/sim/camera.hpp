// The simulated RGB-D camera: ray-cast boxes and cylinders (with colours, optional front textures) over a floor
// into 640x480 colour + depth, with a laser dot where the simulated user points, Kinect-like depth noise and
// missing depth at edges and grazing angles. Deterministic for a given seed. The simulated robot (issue 7)
// and the perception experiments use it.
#pragma once

#include <array>
#include <string>
#include <vector>

#include "perception/types.hpp"

namespace knowbot {
namespace sim {

/** \brief Shapes of simulated objects. */
enum class Shape { Box, Cylinder };

/** \brief An object of the simulated world (map frame: x, y on the floor, z up; metres, radians). */
struct SimObject {
  std::string label;
  Shape shape = Shape::Box;
  double x = 0, y = 0;      ///< centre of the footprint
  double z = 0;             ///< height of the base above the floor
  double theta = 0;         ///< direction of the front's outward normal
  double width = 0.5;       ///< across the front (a cylinder's diameter)
  double depth = 0.5;       ///< along theta (ignored for cylinders)
  double height = 0.5;      ///< vertical
  std::array<uint8_t, 3> colour{{200, 200, 200}};  ///< RGB
  int texture_width = 0, texture_height = 0;       ///< optional RGB texture on the front face (boxes) or
  std::vector<uint8_t> texture;                    ///<   wrapped around (cylinders); 3 x w x h
};

/** \brief The world the camera sees. */
struct SimScene {
  std::vector<SimObject> objects;
  bool floor = true;                                    ///< an infinite floor at z = 0
  std::array<uint8_t, 3> floor_colour{{150, 140, 130}};
  Eigen::Vector3d light = Eigen::Vector3d(0.3, 0.2, 1.0).normalized();  ///< towards the light (map frame)
  double ambient = 0.6;                                 ///< 0..1: the share of light every surface gets
};

/** \brief The camera: image size, intrinsics, where it sits on the robot, its working range. */
struct CameraModel {
  int width = 640, height = 480;
  perception::Intrinsics K;
  Eigen::Isometry3d sensor_to_robot = perception::opticalToRobot(1.0, 0.0);
  double min_range = 0.4;   ///< metres; nearer surfaces have no depth
  double max_range = 6.0;   ///< metres; farther surfaces have no depth
};

/** \brief How a laser dot looks in the colour image. */
struct LaserDotStyle {
  std::string colour = "red";  ///< "red" or "green"
  double radius = 2.0;         ///< pixels: the spread (sigma) of the spot's light
  double brightness = 2.0;     ///< peak intensity; above 1 the core saturates to white
};

/** \brief The simulated user's laser pointer: from origin towards target (map frame). */
struct LaserPointer {
  bool on = false;
  Eigen::Vector3d origin = Eigen::Vector3d::Zero();
  Eigen::Vector3d target = Eigen::Vector3d::UnitX();
  LaserDotStyle style;
};

/** \brief Sensor noise. */
struct NoiseModel {
  bool enabled = true;
  double sigma0 = 0.0012;      ///< depth noise sigma = sigma0 + sigma2 (z - 0.4)^2 (Kinect, Nguyen et al. 2012)
  double sigma2 = 0.0019;
  double edge_missing = 0.6;   ///< probability that a pixel near a depth edge has no depth
  int edge_band = 2;           ///< pixels on the far side of an edge affected
  double edge_jump = 0.05;     ///< metres: a neighbour this much nearer makes an edge
  double grazing_deg = 80;     ///< incidence beyond this: no depth
  double dropout = 0.002;      ///< probability of a random missing depth
  double rgb_sigma = 2.0;      ///< colour noise (0..255 units)
  unsigned seed = 1;
};

/** \brief One rendered frame and its ground truth. */
struct SimFrame {
  int width = 0, height = 0;
  std::vector<uint8_t> rgb;      ///< 3 x w x h
  std::vector<float> depth;      ///< w x h metres, NaN where missing
  std::vector<int32_t> labels;   ///< w x h: object index, -2 floor, -1 nothing
  bool dot_visible = false;      ///< the laser dot is in the image and not hidden
  double dot_row = -1, dot_col = -1;               ///< its true sub-pixel centre
  Eigen::Vector3d dot_point = Eigen::Vector3d::Zero();  ///< where the laser hit (map frame)
  int dot_object = -1;           ///< what it hit: object index, -2 floor, -1 nothing
  /** \brief The organised frame (back-projected with the camera's intrinsics). */
  perception::Frame frame(const perception::Intrinsics& K) const;
};

/** \brief The first surface along a ray (map frame). Returns false when nothing is hit; else the distance t
 *  along dir (in units of |dir|), the object index (-2 floor) and the outward normal. */
bool castRay(const SimScene& scene, const Eigen::Vector3d& origin, const Eigen::Vector3d& dir, double& t, int& object,
             Eigen::Vector3d& normal);

/** \brief Renders the scene from the robot pose. Throws PerceptionError on invalid objects or camera. */
SimFrame render(const SimScene& scene, const CameraModel& camera, const perception::Pose2D& robot,
                const LaserPointer& laser = {}, const NoiseModel& noise = {});

/** \brief Draws a laser dot (additive light, saturating core, coloured halo) centred at the sub-pixel (row, col)
 *  of an RGB image; used by render() and to composite dots into real frames. */
void drawLaserDot(std::vector<uint8_t>& rgb, int width, int height, double row, double col, const LaserDotStyle& style);

/** \brief The map -> camera (optical) transform of a camera on a robot at a pose. */
Eigen::Isometry3d cameraToMap(const CameraModel& camera, const perception::Pose2D& robot);

}  // namespace sim
}  // namespace knowbot
