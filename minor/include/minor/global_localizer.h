// Global localization without an initial pose: a branch-and-bound search of the
// whole map (every cell, the heading in steps) for a few recent scans joined by
// odometry, then a check that the answer is good and that no other place is
// nearly as good. Two alike rooms give "ambiguous", never a guess.
#pragma once

#include <deque>
#include <memory>
#include <vector>

#include "minor/branch_and_bound.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"

namespace minor {

struct GlobalLocalizerOptions {
  /// The whole-map search runs on a copy of the map this coarse (the darkest
  /// cell of each block), then is refined on the map itself.
  double search_resolution = 0.2;  // m
  /// Hits used: within this range of the robot, one per `point_spacing`, at most `max_points`.
  double max_range = 20.0;      // m
  double point_spacing = 0.15;  // m
  int max_points = 300;
  /// Scans joined by odometry into one search: the last `window_scans` taken at
  /// least `window_spacing` of travel (m, or the same in rad of turn) apart.
  int window_scans = 6;
  double window_spacing = 0.25;  // m
  /// Candidates: the best pose on the coarse grid if its points score at least
  /// this there (0..1: the mean darkness of the cells under them), and up to
  /// `candidates` - 1 more, each clearly apart from the others, scoring at least
  /// `candidate_ratio` times the best. A second scoring `coarse_ambiguity` times
  /// the best already there makes the answer ambiguous (a long corridor: 0.98
  /// and more on the ACES log; a room turned half round: 0.93).
  double min_score = 0.45;
  int candidates = 3;
  double candidate_ratio = 0.8;
  double coarse_ambiguity = 0.97;
  /// Each refined on the map's own cells and scored by the matcher's fit (1 -
  /// the mean cell value under the points: free space counts against); the best
  /// is taken if it scores at least `min_fine_score` and no other candidate clearly apart from it
  /// (farther than `distinct_xy` or turned more than `distinct_theta`) scores
  /// `ambiguity` times as much above 0.5 (what points in unknown space score).
  double min_fine_score = 0.6;
  double ambiguity = 0.9;
  double distinct_xy = 0.6;      // m
  double distinct_theta = 0.35;  // rad
};

/// One place the search considered: its pose refined on the map's cells.
struct GlobalCandidate {
  Pose2D pose;                // of the newest scan's base, in the map frame
  double coarse_score = 0.0;  // on the coarse grid, 0..1
  double fit = 0.0;           // the matcher's fit on the map's cells, 0..1
};

struct GlobalResult {
  enum class Status {
    kFound,      // verified: good enough and unique
    kAmbiguous,  // another place fits nearly as well: `second` says where
    kNoMatch,    // nothing scored min_score
    kNoData,     // no scan with points yet
  };
  Status status = Status::kNoData;
  Pose2D pose;  // of the newest scan's base, in the map frame
  double score = 0.0;
  Pose2D second;  // the best pose clearly apart from `pose` (kAmbiguous)
  double second_score = 0.0;
  /// Every candidate refined, best fit first (also when ambiguous): the
  /// hypotheses that travel then tells apart.
  std::vector<GlobalCandidate> candidates;
  /// The best coarse score of a place clearly apart from the best, or 0 when
  /// none reached `candidate_ratio` of it: how wide the search's margin is.
  double coarse_second = 0.0;
  double coarse_best = 0.0;
  Pose2D odom;         // the odometry pose of the newest scan searched
  int points = 0;      // points searched
  int scans = 0;       // scans joined
  long evaluated = 0;  // candidates scored, all levels and searches
};

const char* toString(GlobalResult::Status status);

struct GlobalSearchContext;

/// One whole-map search over a snapshot of the scans: it owns its points and
/// shares the localizer's immutable grids, so it can run on another thread
/// while the localizer goes on (the map must outlive it).
class GlobalSearchJob {
 public:
  GlobalResult run() const;
  /// The odometry pose of the newest scan in the snapshot: the result is for it.
  const Pose2D& odom() const { return odom_; }
  int points() const { return static_cast<int>(points_.size()); }

 private:
  friend class GlobalLocalizer;
  GlobalResult runOn(const std::vector<Point2D>& points, int scans) const;
  std::shared_ptr<const GlobalSearchContext> context_;
  std::vector<Point2D> points_;
  /// The newest scan alone (when asked for), searched when the joined ones fit nowhere.
  std::vector<Point2D> newest_points_;
  int scans_ = 0;
  Pose2D odom_;
};

class GlobalLocalizer {
 public:
  GlobalLocalizer(const OccupancyGrid& map, const GlobalLocalizerOptions& options);
  ~GlobalLocalizer();

  /// Adds a scan (its hits in the base frame) seen at odometry pose `odom`. Kept
  /// when it is far enough from the last kept one (or is the first).
  void addScan(const std::vector<Point2D>& hits, const Pose2D& odom);
  /// Forgets the scans (after a kidnap the old ones describe another place).
  void clearScans();
  int scanCount() const { return static_cast<int>(window_.size()); }
  /// The odometry pose of the newest scan kept.
  const Pose2D& newestOdom() const { return window_.back().odom; }

  /// Searches the whole map for the newest scan's pose, with the window's
  /// scans joined to it (in that scan's base frame, by odometry).
  GlobalResult search() const { return job().run(); }
  /// The same search as a job to run later or elsewhere. With `newest_alone`,
  /// the newest scan is searched by itself when the joined ones fit nowhere
  /// (after a loss: the odometry that joins them may be what went wrong).
  GlobalSearchJob job(bool newest_alone = false) const;

  /// The joined points of the window's newest `scans` scans (all when 0) in
  /// the newest scan's base frame.
  std::vector<Point2D> joinedPoints(int scans = 0) const;

 private:
  struct WindowScan {
    Pose2D odom;
    std::vector<Point2D> hits;
  };
  GlobalLocalizerOptions options_;
  std::shared_ptr<const GlobalSearchContext> context_;
  std::deque<WindowScan> window_;
};

/// A copy of `grid` at `factor` times its cell size, each cell the darkest of its
/// block (observed where any cell of the block was).
OccupancyGrid downsampleDarkest(const OccupancyGrid& grid, int factor);

}  // namespace minor
