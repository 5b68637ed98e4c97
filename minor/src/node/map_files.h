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
/// of the rendered `map`, and base.minorgrid of TinySLAM's `grid`, each file
/// streamed row by row and renamed into place; creates the parent folder.
/// `message` says what was written or what failed.
bool saveMapFiles(const OccupancyRows& map, const OccupancyGrid& grid, const std::string& base,
                  const std::vector<std::pair<double, double>>& trajectory, std::string* message);

/// The two halves of saveMapFiles: base.pgm + base.yaml + base.png, and base.minorgrid.
bool saveRenderedMap(const OccupancyRows& map, const std::string& base,
                     const std::vector<std::pair<double, double>>& trajectory,
                     std::string* message);
bool saveGridCopy(const OccupancyGrid& grid, const std::string& base, std::string* message);

}  // namespace minor
