// A multimodal per-pixel background model (in the spirit of IMBS, the thesis's reference [118]): while the
// robot is still, each pixel's colour samples are clustered into modes; the modes seen often enough are the
// background, and a pixel of a later frame is foreground when it matches none of them.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "perception/types.hpp"

namespace knowbot {
namespace perception {

/** \brief Parameters of the background model (colour distances in 0..255 units, max over R, G, B). */
struct BackgroundParams {
  int max_modes = 5;               ///< modes kept per pixel, 1..8
  int mode_tolerance = 20;         ///< a sample joins a mode within this distance, 1..255
  double min_mode_fraction = 0.1;  ///< a mode is background when it holds this share of the samples, (0, 1]
  int match_tolerance = 30;        ///< a pixel is background within this distance of a background mode
  int neighbourhood = 1;           ///<   of itself or of a pixel this close (a camera that shakes a little), 0..3
  int min_frames = 5;              ///< frames needed before the model is usable
  double max_translation = 0.02;   ///< metres the robot may drift while gathering (odometry)
  double max_rotation = 0.02;      ///< radians the robot may turn while gathering (odometry)
  double stable_fraction = 0.5;    ///< a pixel is stable when its strongest mode holds this share
  double max_unstable = 0.5;       ///< the scene changed too much when more pixels than this are unstable
  double max_image_shift = 3.0;    ///< pixels: a frame shifted more than this from the first one (phase
                                   ///<   correlation) means the camera moved, whatever the odometry says
};

/** \brief The state of the model after gathering. */
enum class BackgroundStatus {
  Ready,         ///< usable
  TooFewFrames,  ///< fewer than min_frames frames
  RobotMoved,    ///< the odometry moved while the frames were gathered
  SceneChanged,  ///< the image shifted, or too many pixels have no dominant colour (the camera or the scene moved)
};

/** \brief Name of a status ("ready", "too_few_frames", "robot_moved", "scene_changed"). */
const char* statusName(BackgroundStatus s);

/** \brief Gathers frames while the robot is still, then gives the foreground mask of a new frame. */
class BackgroundModel {
 public:
  /** \brief An empty model for width x height RGB frames. */
  BackgroundModel(int width, int height, const BackgroundParams& params = {});

  /** \brief Adds one frame (3 x w x h RGB) seen at the given odometry pose. Throws PerceptionError when the
   *  frame's size differs from the model's. */
  void add(const std::vector<uint8_t>& rgb, const Pose2D& odometry);

  /** \brief Status after the frames added so far: ready, too few frames, robot moved, scene changed. */
  BackgroundStatus status() const;

  /** \brief A sentence explaining the status. */
  std::string explain() const;

  /** \brief Foreground mask (w x h, 255 = foreground) of a frame. With `reference`, also the background colour
   *  nearest to each pixel's colour among the modes of its neighbourhood (3 x w x h): the frame minus it is the
   *  light a laser dot added. Throws PerceptionError unless status() is Ready or the size differs. */
  std::vector<uint8_t> foreground(const std::vector<uint8_t>& rgb, std::vector<uint8_t>* reference = nullptr) const;

  /** \brief The strongest background colour of every pixel (3 x w x h RGB). Throws PerceptionError unless
   *  status() is Ready. */
  std::vector<uint8_t> backgroundImage() const;

  /** \brief Frames added. */
  int frames() const { return frames_; }
  /** \brief Share of pixels without a dominant mode (0..1). */
  double unstableFraction() const;
  /** \brief Largest odometry drift seen while gathering: translation (m) and rotation (rad). */
  double maxTranslation() const { return max_dt_; }
  /** \brief Largest shift (pixels) of a frame against the first, by phase correlation. */
  double maxImageShift() const { return max_shift_; }
  double maxRotation() const { return max_dr_; }
  int width() const { return w_; }
  int height() const { return h_; }

 private:
  void finalise() const;
  int w_, h_;
  BackgroundParams p_;
  int frames_ = 0;
  Pose2D first_;
  double max_dt_ = 0, max_dr_ = 0, max_shift_ = 0;
  std::vector<float> first_grey_;  // the first frame, grey, at half resolution
  std::vector<float> sum_;        // per pixel, per mode: R G B sums
  std::vector<uint16_t> count_;   // per pixel, per mode
  // Finalised background: per pixel up to max_modes colours (R G B) and how many are kept.
  mutable bool final_ = false;
  mutable std::vector<uint8_t> bg_;
  mutable std::vector<uint8_t> nbg_;
  mutable double unstable_ = 0;
};

}  // namespace perception
}  // namespace knowbot
