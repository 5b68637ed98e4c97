#include "minor/corrected_grid.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "minor/submap_builder.h"

namespace minor {

namespace {

// A scan is written again when its farthest point moves by more than this share
// of a cell: none, so that the grid is the one built from scratch bit for bit
// and an offline map does not depend on which corrections came before. (A
// quarter of a cell, as the renderer leaves, saved nothing where an
// optimisation moves every node a little, and changed the maps.)
constexpr double kMoveCells = 0.0;

double farthest(const CompactScan& s) {
  double r2 = 0.0;
  auto far = [&](const std::vector<float>& v) {
    for (size_t i = 0; i + 1 < v.size(); i += 2)
      r2 =
          std::max(r2, static_cast<double>(v[i]) * v[i] + static_cast<double>(v[i + 1]) * v[i + 1]);
  };
  far(s.hits);
  far(s.clears);
  return std::sqrt(r2);
}

}  // namespace

CorrectedGrid::CorrectedGrid(double resolution, const MapUpdateOptions& options)
    : resolution_(resolution), options_(options), grid_(resolution) {}

void CorrectedGrid::clear() {
  grid_ = OccupancyGrid(resolution_);
  written_.clear();
  reach_.clear();
  footprint_.clear();
  crossing_.clear();
}

void CorrectedGrid::cross(uint32_t scan, const std::vector<std::pair<int, int>>& tiles) {
  for (const auto& t : tiles)
    crossing_[key(t.first, t.second)].push_back(scan);
}

CorrectedGrid::Cost CorrectedGrid::update(
    const std::vector<std::shared_ptr<const CompactScan>>& scans,
    const std::vector<Pose2D>& poses) {
  Cost cost;
  const size_t n = std::min(scans.size(), poses.size());
  if (n < written_.size())
    clear();
  const size_t old = written_.size();
  std::unordered_set<uint64_t> dirty;
  // Scans that moved: their old and their new tiles are rebuilt.
  for (size_t i = 0; i < old; ++i) {
    if (!scans[i])
      continue;
    const Pose2D& w = written_[i];
    const Pose2D& p = poses[i];
    const double moved =
        std::hypot(p.x - w.x, p.y - w.y) + reach_[i] * std::abs(normalizeAngle(p.theta - w.theta));
    if (moved <= kMoveCells * resolution_)
      continue;
    ++cost.moved;
    for (const auto& t : footprint_[i]) {
      dirty.insert(key(t.first, t.second));
      std::vector<uint32_t>& list = crossing_[key(t.first, t.second)];
      list.erase(std::remove(list.begin(), list.end(), static_cast<uint32_t>(i)), list.end());
    }
    footprint_[i] = scanTiles(toScanPoints(*scans[i]), p, options_, resolution_);
    for (const auto& t : footprint_[i])
      dirty.insert(key(t.first, t.second));
    cross(static_cast<uint32_t>(i), footprint_[i]);
    written_[i] = p;
  }
  // New scans.
  std::vector<ScanPoints> added(n - old);
  for (size_t i = old; i < n; ++i) {
    written_.push_back(poses[i]);
    reach_.push_back(scans[i] ? farthest(*scans[i]) : 0.0);
    footprint_.emplace_back();
    if (!scans[i])
      continue;
    ++cost.added;
    added[i - old] = toScanPoints(*scans[i]);
    footprint_.back() = scanTiles(added[i - old], poses[i], options_, resolution_);
    cross(static_cast<uint32_t>(i), footprint_.back());
  }
  // The dirty tiles, from scratch: every scan crossing one, in order.
  if (!dirty.empty()) {
    std::vector<uint32_t> replay;
    for (uint64_t k : dirty) {
      const auto it = crossing_.find(k);
      if (it != crossing_.end())
        replay.insert(replay.end(), it->second.begin(), it->second.end());
    }
    std::sort(replay.begin(), replay.end());
    replay.erase(std::unique(replay.begin(), replay.end()), replay.end());
    const std::function<bool(int, int)> inDirty = [&](int tx, int ty) {
      return dirty.count(key(tx, ty)) > 0;
    };
    OccupancyGrid fresh(resolution_);
    for (uint32_t i : replay)
      updateMapWithin(i >= old ? added[i - old] : toScanPoints(*scans[i]), poses[i], options_,
                      inDirty, &fresh);
    for (uint64_t k : dirty)
      grid_.takeTile(fresh, static_cast<int32_t>(k >> 32), static_cast<int32_t>(k & 0xffffffffU));
    cost.tiles = dirty.size();
    cost.replayed = replay.size();
  }
  // New scans into the tiles that were not rebuilt (after what they hold).
  const std::function<bool(int, int)> clean = [&](int tx, int ty) {
    return dirty.count(key(tx, ty)) == 0;
  };
  for (size_t i = old; i < n; ++i)
    if (scans[i])
      updateMapWithin(added[i - old], poses[i], options_, clean, &grid_);
  return cost;
}

}  // namespace minor
