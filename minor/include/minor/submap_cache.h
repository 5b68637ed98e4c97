// The few submaps the loop-closure searches used last, with the search pyramids
// built from them: a search every few updates meets the same old submaps again,
// and building one (its field, its pyramid) costs more than searching it.
#pragma once

#include <cstddef>
#include <list>
#include <memory>
#include <vector>

#include "minor/branch_and_bound.h"
#include "minor/pose2d.h"
#include "minor/submap_builder.h"
#include "minor/trajectory_map.h"

namespace minor {

/// One submap as the cache keeps it.
struct CachedSubmap {
  int index = 0;                   // which submap of the history
  std::vector<Pose2D> built_from;  // its scans' poses in the frame of the first
  Submap grids;
  std::unique_ptr<MatchGrid> match;  // the search pyramid of grids.field
};

/// True when `a` and `b` hold as many poses and each pair lies within `xy` (m)
/// and `theta` (rad) of each other: a submap built from `b` still stands for `a`.
bool samePoses(const std::vector<Pose2D>& a, const std::vector<Pose2D>& b, double xy, double theta);

class SubmapCache {
 public:
  /// Keeps the `capacity` submaps used last, built at `resolution` from hits
  /// within `max_range` of the laser.
  SubmapCache(double resolution, double max_range, size_t capacity = 3);

  /// Submap `index` built from `scans` (base poses in the map frame). The cached
  /// one when its scans still lie as they did (an optimisation that moves them
  /// apart by more than a centimetre or a few milliradians has it built again);
  /// `*built` says which.
  const CachedSubmap& get(int index, const std::vector<PosedScan>& scans, bool* built);

  size_t size() const { return cache_.size(); }
  void clear() { cache_.clear(); }

 private:
  double resolution_, max_range_;
  size_t capacity_;
  std::list<CachedSubmap> cache_;  // most recently used first
};

}  // namespace minor
