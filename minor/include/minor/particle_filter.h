// PF-TinySLAM: a particle filter whose particles each carry a pose and a map
// (report Algorithms 1 and 2), with TinySLAM's hill climbing as the proposal.
#pragma once

#include <array>
#include <memory>
#include <optional>
#include <vector>

#include "minor/laser_scan.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/slam_options.h"
#include "minor/thread_pool.h"
#include "minor/trajectory_map.h"

namespace minor {

/// One pose of a particle's history; histories share their common past.
struct TrajectoryNode {
  double stamp;
  Pose2D pose;
  std::shared_ptr<const TrajectoryNode> parent;
  std::shared_ptr<const CompactScan> scan;  // shared by all particles' nodes of one scan
};

struct StampedPose {
  double stamp;  // s
  Pose2D pose;
};

struct Particle {
  Pose2D pose;
  /// This particle's own motion over the last scan interval, for the
  /// constant-velocity prediction used without odometry.
  Pose2D last_motion;
  double log_weight = 0.0;
  ScanFit last_fit;
  OccupancyGrid map;
  std::shared_ptr<const TrajectoryNode> history;
};

/// What one call to ParticleFilter::addPoints did.
struct UpdateResult {
  bool resampled = false;
  double neff = 0.0;
  int iterations = 0;  // mutations evaluated, all particles together
  /// How sharply the best particle's match pinned its pose: the curvature of its
  /// match cost (x, y, theta in the map frame, row-major), zero for the first scan.
  std::array<double, 9> information{};
};

class ParticleFilter {
 public:
  explicit ParticleFilter(const SlamOptions& options);
  ~ParticleFilter();

  /// Updates the filter with a scan taken at `stamp` (s), converted to points in
  /// the base frame (convertScan). `odom` is the odometry pose of the base at that
  /// stamp, if any; it is ignored when options.use_odom is false.
  UpdateResult addPoints(const ScanPoints& points, double stamp, const std::optional<Pose2D>& odom);

  /// A scan that does not update the filter (one the travel gate skipped).
  struct TrackRequest {
    double stamp;  // s
    Pose2D odom;   // odometry pose of the base at the stamp
    ScanPoints points;
  };
  /// Where the best particle's map puts each scan, in parallel: a climb from the
  /// best pose moved by odometry since the last update, under the same motion
  /// prior. Leaves the filter as it is. Nothing for a scan that cannot be
  /// matched (no odometry, or no points), the prediction for one that fits
  /// nowhere.
  std::vector<std::optional<Pose2D>> track(const std::vector<TrackRequest>& scans) const;

  /// Forgets everything: no map, particles back at the origin.
  void reset();

  /// After a pose-graph optimisation: the best particle's history moved to
  /// `poses` (one per update, oldest first) and `map` its matching grid rebuilt
  /// from them; every particle becomes that particle, at its newest pose.
  void adoptCorrected(const std::vector<Pose2D>& poses, const OccupancyGrid& map);

  /// The odometry and time of the last update and the best particle's last
  /// motion: with its history and map, what the filter needs to go on later.
  struct Continuation {
    Pose2D last_motion;
    std::optional<Pose2D> odom;  // at the last update
    double stamp = 0.0;          // s, of the last update
    double interval = 0.0;       // s, between the last two updates
  };
  Continuation continuation() const;

  /// A saved run's best particle, for every particle: its history (`poses` and
  /// `scans`, one per update, oldest first), its matching grid and `c`. Nothing
  /// is changed when the two lists differ in length or are empty.
  void restore(const std::vector<StampedPose>& poses,
               const std::vector<std::shared_ptr<const CompactScan>>& scans,
               const OccupancyGrid& map, const Continuation& c);

  /// Moves every particle to about `pose`, the first exactly, the others
  /// spread by Gaussians of `spread_xy` (m) and `spread_theta` (rad), with equal
  /// weights, and takes `odom` at `stamp` as the odometry they stand at: the
  /// next update matches from there (a resumed run's first scan). The history
  /// and the maps are kept.
  void relocate(const Pose2D& pose, const std::optional<Pose2D>& odom, double stamp,
                double spread_xy, double spread_theta);

  /// Moves every stamp of the particles' histories by `dt` (s): a resumed run
  /// whose clock started over keeps its history in time order.
  void shiftStamps(double dt);

  const SlamOptions& options() const { return options_; }
  bool initialized() const { return initialized_; }
  size_t scanCount() const { return scan_count_; }

  const std::vector<Particle>& particles() const { return particles_; }
  /// Normalised weights, in the particles' order.
  std::vector<double> weights() const;
  const Particle& best() const { return particles_[best_]; }
  Pose2D bestPose() const { return particles_[best_].pose; }
  /// Weighted covariance of (x, y, theta) over the cloud, row-major 3x3.
  std::array<double, 9> covariance() const;
  double neff() const { return neff_; }
  /// The best particle's own history, oldest first.
  std::vector<StampedPose> bestTrajectory() const;
  /// The best particle's history with its scans, oldest first: renderMap() draws
  /// the map users see from it.
  std::vector<PosedScan> bestScans() const;

 private:
  void resample(std::vector<double>* weights, uint64_t scan_seed);
  /// The odometry prior around `predicted` for a motion of `delta`.
  MatchPrior motionPrior(const Pose2D& predicted, const Pose2D& delta) const;

  SlamOptions options_;
  std::unique_ptr<ThreadPool> pool_;
  std::vector<Particle> particles_;
  std::optional<Pose2D> last_odom_;
  double last_stamp_ = 0.0;
  double last_interval_ = 0.0;
  bool initialized_ = false;
  size_t scan_count_ = 0;
  int best_ = 0;
  double neff_ = 0.0;
};

/// Releases a history chain iteratively (a long chain would otherwise recurse once
/// per node in shared_ptr's destructor).
void releaseHistory(std::shared_ptr<const TrajectoryNode>* history);

}  // namespace minor
