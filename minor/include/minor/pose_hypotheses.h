// The places the global search proposes, kept side by side until travel tells
// them apart: each is carried by odometry, matched on the map and scored
// against every new scan, and one is taken only when it clearly beats all the
// others over enough travel (or, standing still, when repeated searches find it
// by a wide margin and it fits very well). Alike places stay side by side:
// two identical rooms never give a pose.
#pragma once

#include <optional>
#include <vector>

#include "minor/global_localizer.h"
#include "minor/motion_model.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/scan_matcher.h"

namespace minor {

struct HypothesisOptions {
  /// Places kept at once; a candidate beyond them is left out.
  int max_hypotheses = 8;
  /// A candidate fitting at least this (the search's fit, 0..1) becomes a hypothesis.
  double min_fit = 0.6;
  /// A candidate this close (m, rad) to a hypothesis is the same place.
  double same_xy = 0.6;      // m
  double same_theta = 0.35;  // rad
  /// Every hypothesis is matched and scored at each `step_travel` of travel
  /// (m, or the same in rad of turn).
  double step_travel = 0.2;  // m
  /// A step is a miss when less than `min_match` of the scan lands on the map's
  /// walls there; `max_misses` misses in a row drop the hypothesis.
  double min_match = 0.5;
  int max_misses = 3;
  /// A step puts a hypothesis behind when its share is `decisive` below the
  /// step's best; `behind_steps` such steps (net of steps not behind) drop it.
  /// Noise between two copies of one place stays well under `decisive`.
  double decisive = 0.08;
  int behind_steps = 3;
  /// The best is taken after this much scored travel (m, with rad of turn
  /// counted as m), found by at least `min_searches` searches, when every
  /// other hypothesis is behind it at the last step.
  double verify_travel = 2.0;  // m
  int min_searches = 2;
  /// Standing still (or not): taken when `still_searches` searches in a row
  /// found it (status found) and, scored at the search's scan, at least
  /// `still_min_share` of the scan lands on walls there and every other
  /// hypothesis is at least `still_margin` below it; the search itself had no
  /// place clearly apart reaching `still_coarse_ratio` of its coarse score.
  int still_searches = 3;
  double still_min_share = 0.8;
  double still_margin = 0.1;
  double still_coarse_ratio = 0.9;
};

struct PoseHypothesis {
  Pose2D pose;  // the base in the map frame at odometry `odom`
  Pose2D odom;
  double travel = 0.0;  // scored travel, m (+ rad)
  int steps = 0, misses = 0, behind = 0;
  int searches = 0;        // searches that found it
  int still_searches = 0;  // searches in a row that found it by a wide margin
  double share = 0.0;      // the last step's share of the scan on walls
  double share_sum = 0.0;
};

class PoseHypotheses {
 public:
  /// `map` must outlive this. Each hypothesis is matched at a step with
  /// `matcher` (the localizer's tracker: a hypothesis is refined already) under the odometry prior
  /// of `motion` (floored at `prior_min_xy`, `prior_min_theta`) and the fit weighted by
  /// `match_temperature`, as the filter does.
  PoseHypotheses(const OccupancyGrid& map, const HypothesisOptions& options,
                 const ScanMatcherOptions& matcher, const MotionNoise& motion, double prior_min_xy,
                 double prior_min_theta, double match_temperature);

  /// The candidates of a search (for the scan at `result.odom`) join the
  /// hypotheses or strengthen the ones they agree with; then every hypothesis
  /// is matched and scored on the scan of now (`points` at odometry `odom`),
  /// which counts for the look standing still, not as a step of travel.
  void addSearch(const GlobalResult& result, const std::vector<Point2D>& points, const Pose2D& odom,
                 uint64_t seed);
  /// One scan (its matching points in the base frame) at odometry `odom`: the
  /// hypotheses are matched and scored when a step of travel is due.
  void addScan(const std::vector<Point2D>& points, const Pose2D& odom, uint64_t seed);
  /// The pose (at odometry `odom`) of the hypothesis verified, if one is.
  std::optional<Pose2D> verified(const Pose2D& odom) const;
  void clear();

  const std::vector<PoseHypothesis>& hypotheses() const { return hypotheses_; }
  /// Hypotheses dropped so far (by misses or by falling behind).
  size_t dropped() const { return dropped_; }

 private:
  const OccupancyGrid& map_;
  HypothesisOptions options_;
  ScanMatcherOptions matcher_;
  MotionNoise motion_;
  double prior_min_xy_, prior_min_theta_, match_temperature_;
  /// Matches every hypothesis on the scan and scores it; a step of travel
  /// also counts misses and falls behind, and drops.
  void score(const std::vector<Point2D>& points, const Pose2D& odom, uint64_t seed, bool step);

  std::vector<PoseHypothesis> hypotheses_;
  std::optional<Pose2D> step_odom_;  // odometry at the last step
  size_t dropped_ = 0;
};

}  // namespace minor
