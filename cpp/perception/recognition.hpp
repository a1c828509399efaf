// Re-recognition of tagged objects (thesis §3.3.3, Fig. 3.7): ORB descriptors on the normalised front views,
// matched with FLANN (LSH) against the instances already known, verified by a RANSAC similarity transform.
#pragma once

#include <memory>
#include <string>
#include <vector>

#include "perception/measures.hpp"

namespace knowbot {
namespace perception {

/** \brief Parameters of the recogniser. */
struct RecognitionParams {
  int features = 500;           ///< ORB keypoints per view, at most
  double ratio = 0.8;           ///< Lowe's ratio test between the two nearest descriptors
  int min_inliers = 8;          ///< fewer geometrically consistent matches is no match
  double reprojection = 6.0;    ///< pixels: RANSAC threshold of the similarity transform
  int min_view_side = 96;       ///< views smaller than this (pixels) are enlarged before ORB
};

/** \brief How well a known instance matches a view. */
struct RecognitionMatch {
  int index = -1;               ///< the instance (order of add())
  std::string label, concept;   ///< the instance's label and class
  int keypoints = 0;            ///< keypoints of the instance
  int matches = 0;              ///< descriptor matches that passed the ratio test
  int inliers = 0;              ///< matches consistent with one similarity transform
  double score = 0;             ///< inliers / min(keypoints of the two views), 0..1
};

/** \brief A gallery of known instances; match() ranks them against a new view. */
class Recogniser {
 public:
  explicit Recogniser(const RecognitionParams& params = {});
  ~Recogniser();
  Recogniser(Recogniser&&) noexcept;
  Recogniser& operator=(Recogniser&&) noexcept;

  /** \brief Adds a known instance; returns its index. Views without keypoints are kept (they never match). */
  int add(const std::string& label, const std::string& concept, const NormalisedView& view);

  /** \brief Every known instance scored against the view, best first (score 0 when below min_inliers). */
  std::vector<RecognitionMatch> match(const NormalisedView& view) const;

  /** \brief Keypoints ORB finds on a view (for diagnostics). */
  int keypoints(const NormalisedView& view) const;

  /** \brief Number of known instances. */
  int size() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace perception
}  // namespace knowbot
