// The tagging pipeline (thesis §3.3.1).
#include "perception/tagger.hpp"

namespace knowbot {
namespace perception {

const char* outcomeName(TagOutcome o) {
  switch (o) {
    case TagOutcome::Tagged: return "tagged";
    case TagOutcome::NoDot: return "no_dot";
    case TagOutcome::SeveralDots: return "several_dots";
    case TagOutcome::NoDepth: return "no_depth";
    case TagOutcome::OnStructure: return "on_structure";
    case TagOutcome::TooSmall: return "too_small";
  }
  return "?";
}

TagResult Tagger::tag(const Frame& f, const std::vector<double>& dot, const std::vector<uint8_t>& fg, const Pose2D& robot,
                      const Eigen::Isometry3d& s2r, const std::vector<uint8_t>& bg) const {
  if (!f.consistent()) throw PerceptionError("frame buffers do not match its size", "", "frame");
  if (!dot.empty() && dot.size() != 2) throw PerceptionError("the dot is (row, col)", "", "dot");
  TagResult res;
  if (dot.empty()) {
    res.detected = true;
    res.dots = detectDots(f, fg, s2r, p_.dot, bg);
    if (res.dots.outcome == DotOutcome::None) {
      res.outcome = TagOutcome::NoDot;
      res.message = "no laser dot found: point at the object and hold the pointer still";
      return res;
    }
    if (res.dots.outcome == DotOutcome::Several) {
      res.outcome = TagOutcome::SeveralDots;
      res.message = std::to_string(res.dots.candidates.size()) +
                    " dot candidates: point with one laser, or give the dot's pixel";
      return res;
    }
    res.dot_row = res.dots.candidates[0].row;
    res.dot_col = res.dots.candidates[0].col;
  } else {
    res.dot_row = dot[0];
    res.dot_col = dot[1];
  }
  res.segment = segmentSeeded(f, res.dot_row, res.dot_col, p_.segment);
  res.message = res.segment.message;
  switch (res.segment.outcome) {
    case SegmentOutcome::NoDepth: res.outcome = TagOutcome::NoDepth; return res;
    case SegmentOutcome::OnStructure: res.outcome = TagOutcome::OnStructure; return res;
    case SegmentOutcome::TooSmall: res.outcome = TagOutcome::TooSmall; return res;
    case SegmentOutcome::Object: break;
  }
  res.measures = measureObject(f, res.segment, s2r, p_.measure);
  const Eigen::Isometry3d r2m = robotToMap(robot);
  const Eigen::Vector3d c = r2m * res.measures.centre;
  res.x = c.x();
  res.y = c.y();
  res.theta = wrapAngle(res.measures.theta + robot.theta);
  res.view = normalisedView(f, res.segment.mask, s2r, res.measures.theta, p_.measure, p_.fx);
  res.outcome = TagOutcome::Tagged;
  return res;
}

}  // namespace perception
}  // namespace knowbot
