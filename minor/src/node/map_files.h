// Saving a map the way users expect: map_server PGM + YAML, a PNG, and the
// lossless 16-bit grid, side by side at one base path.
#pragma once

#include <string>
#include <utility>
#include <vector>

#include "minor/map_export.h"
#include "minor/particle_filter.h"

namespace minor {

/// `~/x` with the home folder spelled out; other paths as they are.
std::string expandHome(const std::string& path);

/// A trajectory as `t,x,y,theta` lines under a header, and in TUM's format
/// (`t x y z qx qy qz qw`), as slam_offline and ~save_trajectory write them.
std::string formatTrajectoryCsv(const std::vector<StampedPose>& trajectory);
std::string formatTrajectoryTum(const std::vector<StampedPose>& trajectory);

/// Writes base.pgm, base.yaml and base.png (with the trajectory drawn, if given)
/// of the rendered `map`, and base.minorgrid of TinySLAM's `grid`; creates the
/// parent folder. `message` says what was written or what failed.
bool saveMapFiles(const DenseMap& map, const DenseMap& grid, const std::string& base,
                  const std::vector<std::pair<double, double>>& trajectory, std::string* message);

/// The two halves of saveMapFiles, for callers that free one map before making the
/// other: base.pgm + base.yaml + base.png, and base.minorgrid.
bool saveRenderedMap(const DenseMap& map, const std::string& base,
                     const std::vector<std::pair<double, double>>& trajectory,
                     std::string* message);
bool saveGridCopy(const DenseMap& grid, const std::string& base, std::string* message);

}  // namespace minor
