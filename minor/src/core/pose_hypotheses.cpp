#include "minor/pose_hypotheses.h"

#include <algorithm>
#include <cmath>

#include "minor/localization_quality.h"
#include "minor/rng.h"

namespace minor {

namespace {

double stepLength(const Pose2D& d) {
  return std::max(std::hypot(d.x, d.y), std::abs(d.theta));
}

bool samePlace(const Pose2D& a, const Pose2D& b, double xy, double theta) {
  return std::hypot(a.x - b.x, a.y - b.y) < xy &&
         std::abs(normalizeAngle(a.theta - b.theta)) < theta;
}

}  // namespace

PoseHypotheses::PoseHypotheses(const OccupancyGrid& map, const HypothesisOptions& options,
                               const ScanMatcherOptions& matcher, const MotionNoise& motion,
                               double prior_min_xy, double prior_min_theta,
                               double match_temperature)
    : map_(map),
      options_(options),
      matcher_(matcher),
      motion_(motion),
      prior_min_xy_(prior_min_xy),
      prior_min_theta_(prior_min_theta),
      match_temperature_(match_temperature) {}

void PoseHypotheses::clear() {
  hypotheses_.clear();
  step_odom_.reset();
}

void PoseHypotheses::addSearch(const GlobalResult& result, const std::vector<Point2D>& points,
                               const Pose2D& odom, uint64_t seed) {
  const bool usable = result.status == GlobalResult::Status::kFound ||
                      result.status == GlobalResult::Status::kAmbiguous;
  int best = -1;  // the hypothesis of the search's best candidate
  if (usable) {
    std::vector<bool> seen(hypotheses_.size(), false);
    for (size_t k = 0; k < result.candidates.size(); ++k) {
      const GlobalCandidate& c = result.candidates[k];
      if (c.fit < options_.min_fit)
        continue;
      // The hypotheses, carried by odometry to the scan the search was for.
      int match = -1;
      for (size_t h = 0; h < hypotheses_.size() && match < 0; ++h) {
        const PoseHypothesis& hy = hypotheses_[h];
        const Pose2D there = hy.pose.compose(hy.odom.between(result.odom));
        if (samePlace(there, c.pose, options_.same_xy, options_.same_theta))
          match = static_cast<int>(h);
      }
      if (match < 0) {
        if (static_cast<int>(hypotheses_.size()) >= options_.max_hypotheses)
          continue;
        PoseHypothesis hy;
        hy.pose = c.pose;
        hy.odom = result.odom;
        hypotheses_.push_back(hy);
        seen.push_back(false);
        match = static_cast<int>(hypotheses_.size()) - 1;
      }
      if (k == 0)
        best = match;
      if (!seen[static_cast<size_t>(match)]) {
        seen[static_cast<size_t>(match)] = true;
        ++hypotheses_[static_cast<size_t>(match)].searches;
      }
    }
  }
  if (hypotheses_.empty())
    return;
  score(points, odom, seed, false);
  // By a wide margin: found, nothing near on the coarse grid, a very good fit
  // here, and every other place clearly below it.
  bool wide = best >= 0 && result.status == GlobalResult::Status::kFound &&
              result.coarse_second <= options_.still_coarse_ratio * result.coarse_best;
  if (wide) {
    const PoseHypothesis& b = hypotheses_[static_cast<size_t>(best)];
    wide = b.share >= options_.still_min_share;
    for (size_t h = 0; wide && h < hypotheses_.size(); ++h)
      wide = static_cast<int>(h) == best || hypotheses_[h].share <= b.share - options_.still_margin;
  }
  for (size_t h = 0; h < hypotheses_.size(); ++h)
    hypotheses_[h].still_searches =
        wide && static_cast<int>(h) == best ? hypotheses_[h].still_searches + 1 : 0;
}

void PoseHypotheses::addScan(const std::vector<Point2D>& points, const Pose2D& odom,
                             uint64_t seed) {
  if (hypotheses_.empty() || points.empty()) {
    step_odom_ = odom;
    return;
  }
  if (step_odom_ && stepLength(step_odom_->between(odom)) < options_.step_travel)
    return;
  score(points, odom, seed, true);
}

void PoseHypotheses::score(const std::vector<Point2D>& points, const Pose2D& odom, uint64_t seed,
                           bool step) {
  if (points.empty())
    return;
  const double fit_weight = static_cast<double>(points.size()) / match_temperature_;
  double best_share = 0.0;
  for (size_t h = 0; h < hypotheses_.size(); ++h) {
    PoseHypothesis& hy = hypotheses_[h];
    const Pose2D delta = hy.odom.between(odom);
    const Pose2D predicted = hy.pose.compose(delta);
    MatchPrior prior = motionPrior(motion_, predicted, delta, prior_min_xy_, prior_min_theta_);
    prior.fit_weight = fit_weight;
    Rng rng(mixSeed(seed + h));
    hy.pose = matchScan(map_, points, predicted, matcher_, &rng, &prior).pose;
    hy.odom = odom;
    hy.share = matchShare(map_, points, hy.pose);
    best_share = std::max(best_share, hy.share);
    if (!step)
      continue;
    hy.travel += stepLength(delta);
    ++hy.steps;
    hy.share_sum += hy.share;
    hy.misses = hy.share < options_.min_match ? hy.misses + 1 : 0;
  }
  if (!step)
    return;
  step_odom_ = odom;
  std::vector<PoseHypothesis> kept;
  for (PoseHypothesis& hy : hypotheses_) {
    hy.behind =
        best_share - hy.share >= options_.decisive ? hy.behind + 1 : std::max(0, hy.behind - 1);
    // Two hypotheses that the matcher pulled onto one place are one.
    bool duplicate = false;
    for (const PoseHypothesis& k : kept)
      duplicate = duplicate || samePlace(k.pose, hy.pose, options_.same_xy, options_.same_theta);
    if (hy.misses >= options_.max_misses || hy.behind >= options_.behind_steps || duplicate)
      ++dropped_;
    else
      kept.push_back(hy);
  }
  hypotheses_.swap(kept);
}

std::optional<Pose2D> PoseHypotheses::verified(const Pose2D& odom) const {
  // Found by a wide margin by several searches in a row.
  for (const PoseHypothesis& hy : hypotheses_)
    if (hy.still_searches >= options_.still_searches && hy.misses == 0)
      return hy.pose.compose(hy.odom.between(odom));
  // Over travel: the best, when every other one is behind it at the last step.
  const PoseHypothesis* best = nullptr;
  for (const PoseHypothesis& hy : hypotheses_)
    if (hy.steps > 0 && (!best || hy.share > best->share))
      best = &hy;
  if (!best || best->travel < options_.verify_travel || best->searches < options_.min_searches ||
      best->misses > 0 || best->share_sum < options_.min_match * best->steps)
    return std::nullopt;
  for (const PoseHypothesis& hy : hypotheses_)
    if (&hy != best && (hy.behind == 0 || hy.share > best->share - options_.decisive))
      return std::nullopt;
  return best->pose.compose(best->odom.between(odom));
}

}  // namespace minor
