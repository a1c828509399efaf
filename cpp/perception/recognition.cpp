// ORB + FLANN (LSH) matching of normalised views with a RANSAC similarity check.
#include "perception/recognition.hpp"

#include <algorithm>

#include <opencv2/calib3d.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/flann.hpp>
#include <opencv2/imgproc.hpp>

namespace knowbot {
namespace perception {

namespace {
struct Features {
  std::vector<cv::KeyPoint> keypoints;
  cv::Mat descriptors;
};
}  // namespace

struct Recogniser::Impl {
  RecognitionParams p;
  cv::Ptr<cv::ORB> orb;
  struct Entry {
    std::string label, concept;
    Features feat;
  };
  std::vector<Entry> gallery;

  Features extract(const NormalisedView& v) const {
    Features out;
    if (v.width <= 0 || v.height <= 0 || v.rgb.size() != size_t(3) * v.width * v.height) return out;
    cv::Mat rgb(v.height, v.width, CV_8UC3, const_cast<uint8_t*>(v.rgb.data())), grey;
    cv::cvtColor(rgb, grey, cv::COLOR_RGB2GRAY);
    cv::Mat mask;
    if (v.mask.size() == size_t(v.width) * v.height)
      mask = cv::Mat(v.height, v.width, CV_8U, const_cast<uint8_t*>(v.mask.data())).clone();
    const int side = std::min(v.width, v.height);
    if (side < p.min_view_side && side > 0) {  // small objects: enlarge so ORB's patches fit
      const double s = double(p.min_view_side) / side;
      cv::resize(grey, grey, cv::Size(), s, s, cv::INTER_LINEAR);
      if (!mask.empty()) cv::resize(mask, mask, grey.size(), 0, 0, cv::INTER_NEAREST);
    }
    if (!mask.empty()) cv::dilate(mask, mask, cv::Mat(), cv::Point(-1, -1), 2);
    orb->detectAndCompute(grey, mask, out.keypoints, out.descriptors);
    return out;
  }
};

Recogniser::Recogniser(const RecognitionParams& params) : impl_(std::make_unique<Impl>()) {
  impl_->p = params;
  if (params.features < 10) throw PerceptionError("features must be at least 10", "", "recognition.features");
  impl_->orb = cv::ORB::create(params.features, 1.2f, 8, 15, 0, 2, cv::ORB::HARRIS_SCORE, 15, 12);
}
Recogniser::~Recogniser() = default;
Recogniser::Recogniser(Recogniser&&) noexcept = default;
Recogniser& Recogniser::operator=(Recogniser&&) noexcept = default;

int Recogniser::add(const std::string& label, const std::string& concept, const NormalisedView& view) {
  impl_->gallery.push_back({label, concept, impl_->extract(view)});
  return static_cast<int>(impl_->gallery.size()) - 1;
}

int Recogniser::size() const { return static_cast<int>(impl_->gallery.size()); }

int Recogniser::keypoints(const NormalisedView& view) const { return static_cast<int>(impl_->extract(view).keypoints.size()); }

std::vector<RecognitionMatch> Recogniser::match(const NormalisedView& view) const {
  const Features q = impl_->extract(view);
  std::vector<RecognitionMatch> out;
  for (size_t g = 0; g < impl_->gallery.size(); ++g) {
    const auto& e = impl_->gallery[g];
    RecognitionMatch m;
    m.index = static_cast<int>(g);
    m.label = e.label;
    m.concept = e.concept;
    m.keypoints = static_cast<int>(e.feat.keypoints.size());
    if (q.descriptors.rows >= 2 && e.feat.descriptors.rows >= 2) {
      cv::FlannBasedMatcher matcher(cv::makePtr<cv::flann::LshIndexParams>(6, 12, 1),
                                    cv::makePtr<cv::flann::SearchParams>(32));
      std::vector<std::vector<cv::DMatch>> knn;
      matcher.knnMatch(q.descriptors, e.feat.descriptors, knn, 2);
      std::vector<cv::Point2f> a, b;
      for (const auto& pair : knn) {
        if (pair.size() < 2 || pair[0].distance >= impl_->p.ratio * pair[1].distance) continue;
        a.push_back(q.keypoints[pair[0].queryIdx].pt);
        b.push_back(e.feat.keypoints[pair[0].trainIdx].pt);
      }
      m.matches = static_cast<int>(a.size());
      if (m.matches >= 3) {
        std::vector<uchar> inl;
        cv::Mat T = cv::estimateAffinePartial2D(a, b, inl, cv::RANSAC, impl_->p.reprojection, 2000, 0.99);
        if (!T.empty()) m.inliers = static_cast<int>(std::count(inl.begin(), inl.end(), 1));
      }
      if (m.inliers >= impl_->p.min_inliers)
        m.score = double(m.inliers) / std::max<int>(1, std::min<int>(q.keypoints.size(), e.feat.keypoints.size()));
    }
    out.push_back(m);
  }
  std::stable_sort(out.begin(), out.end(), [](const RecognitionMatch& x, const RecognitionMatch& y) {
    return x.score != y.score ? x.score > y.score : x.inliers > y.inliers;
  });
  return out;
}

}  // namespace perception
}  // namespace knowbot
