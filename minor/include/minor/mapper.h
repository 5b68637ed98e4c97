// The SLAM system as both front ends drive it (the live node and the offline
// runner): the travel gate, the particle filter, the tracking of gated scans and
// the record of every scan from which the trajectory is made. It takes scans
// already converted to points; it knows nothing of ROS.
#pragma once

#include <optional>
#include <vector>

#include <array>
#include <memory>

#include "minor/dense_trajectory.h"
#include "minor/laser_scan.h"
#include "minor/loop_back_end.h"
#include "minor/particle_filter.h"
#include "minor/pose2d.h"
#include "minor/slam_options.h"

namespace minor {

/// One scan as the mapper takes it.
struct ScanInput {
  double stamp = 0.0;          // s
  ScanPoints points;           // in the base frame at the stamp, deskewed
  std::optional<Pose2D> odom;  // odometry pose of the base at the stamp, if known
};

class Mapper {
 public:
  enum class Outcome {
    kUpdated,   // the filter was updated
    kGated,     // too little travel since the last update: recorded (and tracked)
    kOdomJump,  // odometry moved implausibly far since the last scan: dropped
  };

  /// `live`: loop closure never makes a scan wait, and a gated scan is tracked as
  /// it comes, so that map->odom follows every scan (the node); otherwise a
  /// search's result is awaited at the update it is due and gated scans are
  /// tracked in batches (the offline runner), so that every run on the same data
  /// gives the same map. The trajectory is the same either way.
  explicit Mapper(const SlamOptions& options, bool live = false);

  /// Takes one scan, in time order. Odometry is ignored unless options.use_odom.
  Outcome addScan(ScanInput scan);

  /// Forgets everything: map, particles, trajectory, closures.
  void reset();

  /// The end of a run, or a map about to be saved: a last loop-closure search and
  /// an optimisation of the whole graph, awaited and applied, so that what is
  /// written is what slam_offline writes. Mapping may go on afterwards.
  void finish();

  /// The best history with the poses the pose graph gives them: what the map
  /// users see is drawn from (the filter's own history without loop closure).
  std::vector<PosedScan> globalHistory() const { return loop_.globalHistory(filter_); }

  /// Loop closure so far (accepted, rejected, residuals).
  LoopStats loopStats() const { return loop_.stats(); }
  std::vector<LoopClosure> loopClosures() const { return loop_.closures(); }
  /// Searches whose result came later than loop.apply_delay updates (live only).
  size_t loopLate() const { return loop_.late(); }

  const ParticleFilter& filter() const { return filter_; }
  const SlamOptions& options() const { return filter_.options(); }
  /// What the last update did.
  const UpdateResult& lastUpdate() const { return last_update_; }
  /// map->odom from the best particle at the last update (map->base when the
  /// scan had no odometry).
  Pose2D mapToOdom() const { return map_to_odom_; }
  /// Gated scans waiting to be tracked (at most a few dozen).
  size_t pendingTracks() const { return pending_tracks_.size(); }
  /// The last odometry jump (kOdomJump): its motion in the old odometry frame.
  Pose2D lastOdomJump() const { return last_jump_; }

  /// With track_skipped_scans, gated scans wait and are matched together, in
  /// parallel, on the best particle's map just before the next update changes
  /// it; this matches the ones waiting now, and map->odom follows the newest.
  /// A match depends only on the scan and the filter, which does not change
  /// until the next update: matching now or later gives the same pose.
  void flushTracking();

  /// A pose at every scan recorded since the start (or the last reset): the
  /// filter's at updates, tracked or odometry motion in between, bent to meet
  /// the next update (denseTrajectory).
  std::vector<StampedPose> trajectory();

 private:
  ParticleFilter filter_;
  UpdateResult last_update_;
  Pose2D map_to_odom_;
  std::optional<Pose2D> last_update_odom_;
  std::optional<Pose2D> last_update_raw_odom_;  // as tf has it
  // Odometry as given, at the last scan, and the correction that takes it to the
  // continuous odometry the filter sees (it absorbs jumps).
  std::optional<Pose2D> last_raw_odom_;
  double last_stamp_ = 0.0;
  Pose2D odom_fix_;
  bool odom_fixed_ = false;
  Pose2D last_jump_;
  std::vector<ScanStamp> records_;
  std::vector<ParticleFilter::TrackRequest> pending_tracks_;
  std::vector<TrackedMotion> tracked_;
  std::vector<std::array<double, 9>> information_;  // each update's match curvature
  LoopBackEnd loop_;
  bool live_;
};

}  // namespace minor
