// What a mapping run saves to go on later (Cartographer's "state"): the pose
// graph, the scans and their poses, the best particle's matching grid, the
// trajectory at every scan, the odometry bookkeeping and the parameters. Its
// payload goes into a state file (state_file.h); loading decodes into a separate
// object, which is handed to the mapper only once complete and checked.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "minor/dense_trajectory.h"
#include "minor/loop_closer.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/slam_options.h"

namespace minor {

struct SlamState {
  /// The parameters of the run that saved it.
  SlamOptions options;
  /// Names of saved parameters this build does not know (a newer writer's).
  std::vector<std::string> unread_options;

  /// The pose graph. Its nodes are the best particle's updates, oldest first,
  /// each with its scan (the points the renderer draws, the submaps and any grid
  /// rebuild are made of), its stamp and pose; the sequential edge into node i
  /// is the filter's match there (the pose of i seen from i - 1, with node i's
  /// information); the closures join older nodes to newer ones.
  std::vector<LoopNode> nodes;
  std::vector<LoopClosure> closures;
  /// The loop back end's optimised poses where the filter did not adopt them
  /// (LoopBackEnd::globalHistory); empty after a finished run.
  std::vector<Pose2D> optimized;
  LoopStats loop_stats;

  /// The best particle's matching grid, cell for cell.
  OccupancyGrid grid;

  /// The filter's motion state at its last update.
  Pose2D last_motion;
  std::optional<Pose2D> filter_odom;  // odometry it saw there, if any
  double filter_stamp = 0.0;          // s
  double filter_interval = 0.0;       // s, to the update before

  /// Every scan of the run (the trajectory is made from these and the nodes).
  std::vector<ScanStamp> scans;
  std::vector<TrackedMotion> tracked;

  /// The mapper's odometry bookkeeping (Mapper's members of the same names).
  Pose2D map_to_odom;
  std::optional<Pose2D> last_update_odom, last_update_raw_odom, last_raw_odom;
  double last_stamp = 0.0;  // s, of the newest scan
  Pose2D odom_fix;
  bool odom_fixed = false;

  /// Where the robot was at the newest scan: map->odom with its odometry, or the
  /// newest node without odometry.
  Pose2D endPose() const;
};

/// The payload of a state file. Its layout is described in saved_state.md.
std::string encodeState(const SlamState& state);
/// Decodes and checks a payload (counts, node indices, the grid's size and
/// resolution). `out` is assigned only when the whole payload is good.
bool decodeState(const std::string& payload, SlamState* out, std::string* error);

/// Writes `state` to `path` atomically. Refuses a state with no node (nothing
/// was mapped).
bool saveStateFile(const SlamState& state, const std::string& path, std::string* error);
/// Reads, checks and decodes `path`; `out` is left untouched on any error.
bool loadStateFile(const std::string& path, SlamState* out, std::string* error);

/// Whether a run with options `now` can go on from a state saved with `saved`:
/// false, with the reason, when the grids cannot be combined (another
/// resolution). Every other field that differs is listed in `differences`
/// ("name: saved A, now B"); the thread count, which depends on the machine,
/// is left out.
bool checkResumeOptions(const SlamOptions& saved, const SlamOptions& now,
                        std::vector<std::string>* differences, std::string* error);

}  // namespace minor
