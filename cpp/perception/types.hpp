// Plain value types shared by the perception stages: frames, intrinsics, extrinsics, the error type.
// No OpenCV or PCL here: those stay inside the .cpp files.
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Geometry>

namespace knowbot {
namespace perception {

/** \brief Bad input the user can fix (a file, a field, a value): the bindings turn it into KnowbotError. */
class PerceptionError : public std::runtime_error {
 public:
  /** \brief problem: what is wrong and what to do; path: the file involved; field: the entry or key. */
  explicit PerceptionError(const std::string& problem, std::string path = "", std::string field = "")
      : std::runtime_error(compose(problem, path, field)), problem_(problem), path_(std::move(path)),
        field_(std::move(field)) {}
  /** \brief What is wrong, without the path and field. */
  const std::string& problem() const { return problem_; }
  /** \brief The file involved, or empty. */
  const std::string& path() const { return path_; }
  /** \brief The entry or key, or empty. */
  const std::string& field() const { return field_; }

 private:
  static std::string compose(const std::string& p, const std::string& path, const std::string& field) {
    std::string s;
    if (!path.empty()) s += path + ": ";
    if (!field.empty()) s += field + ": ";
    return s + p;
  }
  std::string problem_, path_, field_;
};

/** \brief Pinhole intrinsics of the colour camera, pixels (depth registered to colour). */
struct Intrinsics {
  double fx = 525.0;  ///< focal length along columns
  double fy = 525.0;  ///< focal length along rows
  double cx = 319.5;  ///< principal point, column
  double cy = 239.5;  ///< principal point, row
};

/** \brief An organised RGB-D frame: per pixel a colour and a 3-D point in the sensor's optical frame
 *  (x right, y down, z forward, metres). Missing depth is NaN in all three coordinates. */
struct Frame {
  int width = 0;               ///< columns
  int height = 0;              ///< rows
  std::vector<uint8_t> rgb;    ///< 3 x width x height, row-major, R G B
  std::vector<float> xyz;      ///< 3 x width x height, row-major

  /** \brief Number of pixels. */
  int size() const { return width * height; }
  /** \brief True when pixel idx has a finite 3-D point with z > 0. */
  bool valid(int idx) const {
    const float z = xyz[3 * idx + 2];
    return std::isfinite(z) && z > 0.f && std::isfinite(xyz[3 * idx]) && std::isfinite(xyz[3 * idx + 1]);
  }
  /** \brief The 3-D point of pixel idx (undefined when !valid(idx)). */
  Eigen::Vector3f point(int idx) const { return {xyz[3 * idx], xyz[3 * idx + 1], xyz[3 * idx + 2]}; }
  /** \brief True when the colour and point buffers match width x height. */
  bool consistent() const {
    return width > 0 && height > 0 && rgb.size() == size_t(3) * size() && xyz.size() == size_t(3) * size();
  }
};

/** \brief A robot pose in the map frame: position (metres) and heading (radians). */
struct Pose2D {
  double x = 0, y = 0, theta = 0;
};

/** \brief The robot -> map transform of a 2-D pose (z up, the robot on the floor). */
inline Eigen::Isometry3d robotToMap(const Pose2D& p) {
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(p.theta, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  T.translation() = Eigen::Vector3d(p.x, p.y, 0.0);
  return T;
}

/** \brief Sensor (optical frame) -> robot (x forward, y left, z up) for a camera at height `height` metres,
 *  `forward` metres ahead of the robot's centre, pitched down by `tilt` radians, looking along the robot's x. */
inline Eigen::Isometry3d opticalToRobot(double height = 1.0, double tilt = 0.0, double forward = 0.0) {
  Eigen::Matrix3d level;  // optical axes in robot coordinates: x_opt = -y_r, y_opt = -z_r, z_opt = x_r
  level << 0, 0, 1,
           -1, 0, 0,
           0, -1, 0;
  Eigen::Isometry3d T = Eigen::Isometry3d::Identity();
  T.linear() = Eigen::AngleAxisd(tilt, Eigen::Vector3d::UnitY()).toRotationMatrix() * level;
  T.translation() = Eigen::Vector3d(forward, 0.0, height);
  return T;
}

/** \brief Wraps an angle into (-pi, pi]. */
inline double wrapAngle(double a) {
  const double kPi = 3.14159265358979323846;
  a = std::fmod(a + kPi, 2 * kPi);
  if (a <= 0) a += 2 * kPi;
  return a - kPi;
}

constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();

}  // namespace perception
}  // namespace knowbot
