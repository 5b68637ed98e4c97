#include "minor/submap_cache.h"

#include <cmath>
#include <utility>

namespace minor {

namespace {

constexpr int kMatchLevels = 7;  // blocks of up to 64 cells
// A submap stands while its scans stay this close to where they were.
constexpr double kSameXy = 0.01;      // m
constexpr double kSameTheta = 0.002;  // rad

}  // namespace

bool samePoses(const std::vector<Pose2D>& a, const std::vector<Pose2D>& b, double xy,
               double theta) {
  bool same = a.size() == b.size();
  for (size_t k = 0; same && k < a.size(); ++k)
    same = std::hypot(a[k].x - b[k].x, a[k].y - b[k].y) < xy &&
           std::abs(normalizeAngle(a[k].theta - b[k].theta)) < theta;
  return same;
}

SubmapCache::SubmapCache(double resolution, double max_range, size_t capacity)
    : resolution_(resolution), max_range_(max_range), capacity_(capacity) {}

const CachedSubmap& SubmapCache::get(int index, const std::vector<PosedScan>& scans, bool* built) {
  std::vector<Pose2D> rel;
  for (const PosedScan& s : scans)
    rel.push_back(scans.front().pose.between(s.pose));
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->index != index)
      continue;
    if (samePoses(rel, it->built_from, kSameXy, kSameTheta)) {
      cache_.splice(cache_.begin(), cache_, it);
      *built = false;
      return cache_.front();
    }
    cache_.erase(it);  // an optimisation moved its scans: built again below
    break;
  }
  *built = true;
  CachedSubmap c{index, rel, buildSubmap(scans, max_range_, resolution_), nullptr};
  c.match = std::make_unique<MatchGrid>(c.grids.field, kMatchLevels);
  cache_.push_front(std::move(c));
  while (cache_.size() > capacity_)
    cache_.pop_back();
  return cache_.front();
}

}  // namespace minor
