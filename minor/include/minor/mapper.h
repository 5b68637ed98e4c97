// The SLAM system as both front ends drive it (the live node and the offline
// runner): the travel gate, the particle filter, the tracking of gated scans and
// the record of every scan from which the trajectory is made. It takes scans
// already converted to points; it knows nothing of ROS.
#pragma once

#include <array>
#include <deque>
#include <memory>
#include <optional>
#include <utility>
#include <vector>

#include "minor/dense_trajectory.h"
#include "minor/laser_scan.h"
#include "minor/loop_back_end.h"
#include "minor/particle_filter.h"
#include "minor/pose2d.h"
#include "minor/slam_options.h"
#include "minor/slam_state.h"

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
    kHeld,      // held back behind a late loop-closure result; taken once it lands
  };

  /// `live`: loop closure never makes a scan wait, and a gated scan is tracked as
  /// it comes, so that map->odom follows every scan (the node); otherwise a
  /// search's result is awaited at the update it is due and gated scans are
  /// tracked in batches (the offline runner), so that every run on the same data
  /// gives the same map. The trajectory is the same either way.
  explicit Mapper(const SlamOptions& options, bool live = false);

  /// Takes one scan, in time order. Odometry is ignored unless options.use_odom.
  /// Live, while a loop-closure result is due and not ready, scans are held back
  /// (kHeld) and taken, in order, as soon as it has landed.
  Outcome addScan(ScanInput scan);

  /// Waits for a late loop-closure result and takes the scans held back for it.
  void releaseHeldScans();
  /// Scans held back for a late loop-closure result.
  size_t heldScans() const { return held_.size(); }
  /// For tests: loop-closure results come this much later (s), as on a loaded
  /// machine.
  void delayLoopResults(double seconds) { loop_.delayResults(seconds); }

  /// Forgets everything: map, particles, trajectory, closures.
  void reset();

  /// The end of a run, or a map about to be saved: a last loop-closure search and
  /// an optimisation of the whole graph, awaited and applied, so that what is
  /// written is what slam_offline writes. Mapping may go on afterwards.
  void finish();

  /// What is needed to go on mapping later: finishes first (as a map save does)
  /// unless nothing was added since the last finish(), so that the state holds
  /// the optimised graph and the map just written is the state's.
  SlamState captureState();

  /// Replaces everything with a saved run's state and goes on mapping from it:
  /// every particle becomes its best particle, the pose graph and its closures
  /// are the saved ones (new scans close loops onto the old submaps). The first
  /// scan after it is the robot's first in the loaded map:
  /// - without `initial_pose`, when its odometry follows the saved run's within
  ///   kResumeMaxGap (the same run, or a bag split in two), mapping simply goes on;
  /// - otherwise the robot is taken to stand at `initial_pose` (by default where
  ///   the run stopped), odometry is re-anchored there (as over a jump), the scan
  ///   is matched against the loaded grid from there, and the particles start
  ///   around the match; that scan is then the first update of the new part.
  ///   When its stamp is not after the saved run's last one (a clock that
  ///   started over), the saved stamps move back to end kResumeMaxGap before it,
  ///   so that the history and the trajectory stay in time order.
  /// False, with the reason and nothing changed, when the state cannot be
  /// continued with these options (another resolution); `differences` lists the
  /// other options that differ from the saved ones.
  bool restore(const SlamState& state, const std::optional<Pose2D>& initial_pose,
               std::vector<std::string>* differences, std::string* error);

  /// How the last resume went (restore() and its first scan).
  struct ResumeReport {
    bool resumed = false;       // restore() succeeded since the last reset
    bool pending = false;       // its first scan has not come yet
    bool continued = false;     // that scan followed the saved odometry
    Pose2D start;               // where the robot was taken to stand
    Pose2D localized;           // where the first scan's match put it
    std::optional<double> fit;  // that match's normalised fit (0 best), if it ran
    /// s the saved run's stamps were moved by, when the new clock started
    /// before the saved run's last scan (0 otherwise).
    double stamp_shift = 0.0;
  };
  const ResumeReport& resumeReport() const { return resume_; }

  /// The best history with the poses the pose graph gives them: what the map
  /// users see is drawn from (the filter's own history without loop closure).
  std::vector<PosedScan> globalHistory() const { return loop_.globalHistory(filter_); }

  /// Loop closure so far (accepted, rejected, residuals).
  LoopStats loopStats() const { return loop_.stats(); }
  std::vector<LoopClosure> loopClosures() const { return loop_.closures(); }
  /// Searches whose result came later than loop.apply_delay updates (live only).
  size_t loopLate() const { return loop_.late(); }
  /// Scans written into the matching grid for loop-closure corrections.
  size_t loopRewrittenScans() const { return loop_.rewrittenScans(); }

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

  /// Without an initial pose, a resumed run's first scan continues the saved
  /// odometry when it comes at most this long after the saved run's last scan.
  static constexpr double kResumeMaxGap = 1.0;  // s

  /// A pose at every scan recorded since the start (or the last reset): the
  /// filter's at updates, tracked or odometry motion in between, bent to meet
  /// the next update (denseTrajectory).
  std::vector<StampedPose> trajectory();

 private:
  /// addScan() once no loop-closure result is waited for.
  Outcome take(ScanInput scan);
  /// Lands a late loop-closure result that is ready and takes the scans held
  /// for it; with `wait`, waits for it first.
  void releaseHeld(bool wait);
  /// Updates the filter with a scan that passed the gates.
  Outcome update(ScanInput scan, const std::optional<Pose2D>& raw_odom);
  /// A resumed run's first scan when it does not simply continue (restore()).
  Outcome resumeAt(ScanInput scan, const std::optional<Pose2D>& raw_odom);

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
  std::deque<ScanInput> held_;  // behind a late loop-closure result, oldest first
  LoopBackEnd loop_;
  bool live_;
  std::optional<Pose2D> resume_pose_;  // explicit initial pose of a pending resume
  // A resume that did not continue the saved odometry: the saved part's records
  // and updates, so that trajectory() does not bend the saved part's last scans
  // toward the first update of the new one (the robot may have been carried).
  std::optional<std::pair<size_t, size_t>> resume_break_;
  ResumeReport resume_;
  bool finished_ = false;  // finish() ran and no update came since
};

}  // namespace minor
