// Where a resumed run's robot stands in the loaded map, found before mapping goes
// on (Mapper::restore is then given that pose): the saved run's odometry simply
// continuing, the saved pose checked against the first scan, or, when it does not
// fit, a global search of the loaded map with the localizer (Localizer). The
// scans seen while searching are held, not lost: once a pose is verified they
// are handed back, the first one placed by odometry from the verified pose, to
// be mapped in order.
#pragma once

#include <memory>
#include <optional>
#include <vector>

#include "minor/localizer.h"
#include "minor/mapper.h"
#include "minor/occupancy_grid.h"
#include "minor/slam_state.h"

namespace minor {

struct ResumeLocalizationOptions {
  /// The global search and its verification (localizerOptions of the run's
  /// mapping options by default).
  LocalizerOptions localizer;
  /// Check the saved pose against the first scan, searching the whole map when
  /// it does not fit; false: take the saved pose as it is (the robot was not moved).
  bool check_saved_pose = true;
  /// The fit (1 - normalised ScanFit, as the global search judges its answers)
  /// the first scan needs at the saved pose after a climb from it.
  double min_fit = 0.6;
  /// Scans held while searching at the most; older ones are dropped (and counted).
  size_t max_held = 20000;
};

class ResumeLocalization {
 public:
  enum class How {
    kPending,    // no verified pose yet
    kContinued,  // the scan followed the saved run's odometry: mapping simply goes on
    kSavedPose,  // the saved pose (checked, or taken as it is)
    kSearched,   // found by a global search of the loaded map
  };

  /// `state` is the loaded state (its grid and where the run stopped); `use_odom`
  /// as the mapping run's.
  ResumeLocalization(const SlamState& state, const ResumeLocalizationOptions& options,
                     bool use_odom);
  ~ResumeLocalization();

  /// Holds one scan (in time order); true once the robot is placed: then
  /// startPose() and takeScans() say where and what to map.
  bool addScan(const ScanInput& scan);
  bool placed() const { return how_ != How::kPending; }
  How how() const { return how_; }

  /// Where the first held scan was taken, for Mapper::restore; nullopt: as
  /// Mapper::restore does without an initial pose (the saved odometry goes on,
  /// or the saved pose).
  const std::optional<Pose2D>& startPose() const { return start_; }
  /// The held scans, oldest first, to give the restored mapper in order.
  std::vector<ScanInput> takeScans();

  size_t heldScans() const { return held_.size(); }
  /// Held scans dropped: over max_held, or before the verified one without odometry.
  size_t droppedScans() const { return dropped_; }
  size_t searches() const { return localizer_ ? localizer_->globalSearches() : 0; }
  /// The saved pose's fit at the first scan, when it was checked.
  std::optional<double> savedFit() const { return saved_fit_; }
  /// Stamps (s) of the first scan and of the one with the verified pose.
  double firstStamp() const { return first_stamp_; }
  double placedStamp() const { return placed_stamp_; }
  /// Scans held when a search placed the robot (all mapped but the dropped ones).
  size_t placedHeld() const { return placed_held_; }
  const ResumeLocalizationOptions& options() const { return options_; }

 private:
  bool checkSavedPose(const ScanInput& scan);

  OccupancyGrid grid_;  // the loaded map (shares the state's tiles)
  Pose2D saved_pose_;
  std::optional<Pose2D> saved_raw_odom_;
  double saved_stamp_ = 0.0;
  ResumeLocalizationOptions options_;
  bool use_odom_;
  uint64_t seed_;
  ScanMatcherOptions matcher_;
  std::unique_ptr<Localizer> localizer_;
  std::vector<ScanInput> held_;
  How how_ = How::kPending;
  std::optional<Pose2D> start_;
  std::optional<double> saved_fit_;
  size_t dropped_ = 0;
  size_t placed_held_ = 0;  // held when placed by a search
  double first_stamp_ = -1.0, placed_stamp_ = -1.0;
};

}  // namespace minor
