#include "minor/resume_localization.h"

#include <utility>

#include "minor/rng.h"
#include "minor/scan_matcher.h"

namespace minor {

ResumeLocalization::ResumeLocalization(const SlamState& state,
                                       const ResumeLocalizationOptions& options, bool use_odom)
    : grid_(state.grid),
      saved_pose_(state.endPose()),
      saved_raw_odom_(state.last_raw_odom),
      saved_stamp_(state.last_stamp),
      options_(options),
      use_odom_(use_odom),
      seed_(state.options.seed),
      matcher_(state.options.matcher) {}

ResumeLocalization::~ResumeLocalization() = default;

bool ResumeLocalization::checkSavedPose(const ScanInput& scan) {
  if (scan.points.match.empty())
    return false;
  // A free climb from the saved pose, as the mapper's own first match after a
  // resume: a robot nudged by a few decimetres is still found there.
  Rng rng(mixSeed(seed_ ^ 0x434845434BULL));
  const MatchResult m = matchScan(grid_, scan.points.match, saved_pose_, matcher_, &rng);
  if (!m.fit.valid())
    return false;
  saved_fit_ = 1.0 - m.fit.normalized();
  return *saved_fit_ >= options_.min_fit;
}

bool ResumeLocalization::addScan(const ScanInput& scan) {
  if (placed())
    return true;
  ScanInput s = scan;
  if (!use_odom_)
    s.odom.reset();
  if (held_.empty() && !localizer_) {
    first_stamp_ = s.stamp;
    const bool follows = s.odom && saved_raw_odom_ && s.stamp > saved_stamp_ &&
                         s.stamp - saved_stamp_ <= Mapper::kResumeMaxGap;
    if (follows || !options_.check_saved_pose || checkSavedPose(s)) {
      how_ = follows ? How::kContinued : How::kSavedPose;
      placed_stamp_ = s.stamp;
      held_.push_back(std::move(s));
      return true;
    }
    localizer_ = std::make_unique<Localizer>(grid_, options_.localizer);
  }
  if (held_.size() >= options_.max_held) {
    held_.erase(held_.begin());
    ++dropped_;
  }
  // Without odometry the localizer sees a robot standing still: its searches
  // then join scans of one place only when it does.
  const Pose2D odom = s.odom ? *s.odom : Pose2D();
  const LocalizationUpdate u = localizer_->addScan(s.points, s.stamp, odom);
  held_.push_back(std::move(s));
  if (!u.relocalized || !u.has_pose)
    return false;
  // Verified at the newest scan: odometry takes the pose back to the first held
  // one, which the mapper then matches from there. Without odometry nothing ties
  // the earlier scans to this pose: only this one is mapped.
  how_ = How::kSearched;
  placed_stamp_ = held_.back().stamp;
  if (held_.front().odom && held_.back().odom) {
    start_ = u.pose.compose(held_.back().odom->between(*held_.front().odom));
  } else {
    dropped_ += held_.size() - 1;
    held_.erase(held_.begin(), held_.end() - 1);
    start_ = u.pose;
  }
  placed_held_ = held_.size();
  return true;
}

std::vector<ScanInput> ResumeLocalization::takeScans() {
  std::vector<ScanInput> out;
  out.swap(held_);
  return out;
}

}  // namespace minor
