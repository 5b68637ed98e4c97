#include "minor/map_renderer.h"

#include <algorithm>
#include <cmath>

namespace minor {

namespace {

// How far a scan's farthest point may have moved, in cells, before it is re-cast.
// An optimisation moves every pose a little; re-casting the whole history for
// sub-millimetre moves made each map update after one cost as much as all the
// scans, and the updates grew with the run. A quarter of a cell is not visible.
constexpr double kRecastTolerance = 0.25;

// The farthest a point of the scan lies from the base (m): how far it moves per
// radian the pose turns.
float reachOf(const CompactScan& scan) {
  float r2 = scan.origin_x * scan.origin_x + scan.origin_y * scan.origin_y;
  for (const std::vector<float>* v : {&scan.hits, &scan.clears})
    for (size_t i = 0; i + 1 < v->size(); i += 2)
      r2 = std::max(r2, (*v)[i] * (*v)[i] + (*v)[i + 1] * (*v)[i + 1]);
  return std::sqrt(r2);
}

// True when no point of a scan of `reach` moves by more than `tolerance` (m)
// from pose `a` to pose `b`.
bool closeEnough(const Pose2D& a, const Pose2D& b, float reach, double tolerance) {
  if (a.x == b.x && a.y == b.y && a.theta == b.theta)
    return true;
  return std::hypot(a.x - b.x, a.y - b.y) + reach * std::abs(normalizeAngle(a.theta - b.theta)) <=
         tolerance;
}

}  // namespace

MapRenderer::MapRenderer(double resolution, const RenderOptions& options)
    : grid_(resolution, options) {
  image_.resolution = resolution;
}

MapRenderer::SyncStats MapRenderer::sync(const std::vector<PosedScan>& scans) {
  SyncStats stats;
  if (scans.empty()) {  // a reset: start again from an empty image too
    stats.removed = cast_.size();
    clear();
    return stats;
  }
  // Histories grow at the end and share their past: compare scan by scan. A scan
  // that moved less than the tolerance stays cast from where it was cast (so that
  // small moves never add up unseen).
  const double tolerance = kRecastTolerance * grid_.resolution();
  std::vector<PosedScan> next = scans;
  std::vector<float> reach(scans.size(), 0.0f);
  const size_t common = std::min(scans.size(), cast_.size());
  for (size_t i = 0; i < common; ++i) {
    const PosedScan& was = cast_[i];
    const PosedScan& now = scans[i];
    if (was.scan == now.scan &&
        (!now.scan || closeEnough(was.pose, now.pose, reach_[i], tolerance))) {
      next[i].pose = was.pose;
      reach[i] = reach_[i];
      continue;
    }
    if (was.scan) {
      grid_.remove(was.pose, *was.scan);
      ++stats.removed;
    }
    if (now.scan) {
      grid_.add(now.pose, *now.scan);
      reach[i] = reachOf(*now.scan);
      ++stats.cast;
    }
  }
  for (size_t i = common; i < cast_.size(); ++i)
    if (cast_[i].scan) {
      grid_.remove(cast_[i].pose, *cast_[i].scan);
      ++stats.removed;
    }
  for (size_t i = common; i < scans.size(); ++i)
    if (scans[i].scan) {
      grid_.add(scans[i].pose, *scans[i].scan);
      reach[i] = reachOf(*scans[i].scan);
      ++stats.cast;
    }
  cast_ = std::move(next);
  reach_ = std::move(reach);
  return stats;
}

void MapRenderer::growImage(int x0, int y0, int x1, int y1) {
  const int old_w = image_.width, old_h = image_.height;
  // Slack of an eighth (at least two tiles) on each side that grows, tile-aligned,
  // so that exploring reallocates the image a logarithmic number of times.
  const int slack_x = std::max(2 * kTileSize, (x1 - x0 + 1) / 8);
  const int slack_y = std::max(2 * kTileSize, (y1 - y0 + 1) / 8);
  if (old_w > 0) {
    const int ox1 = image_x0_ + old_w - 1, oy1 = image_y0_ + old_h - 1;
    x0 = x0 < image_x0_ ? x0 - slack_x : image_x0_;
    y0 = y0 < image_y0_ ? y0 - slack_y : image_y0_;
    x1 = x1 > ox1 ? x1 + slack_x : ox1;
    y1 = y1 > oy1 ? y1 + slack_y : oy1;
  } else {
    x0 -= slack_x;
    y0 -= slack_y;
    x1 += slack_x;
    y1 += slack_y;
  }
  x0 = (x0 >> kTileBits) << kTileBits;
  y0 = (y0 >> kTileBits) << kTileBits;
  x1 = ((x1 >> kTileBits) << kTileBits) + kTileSize - 1;
  y1 = ((y1 >> kTileBits) << kTileBits) + kTileSize - 1;
  // Drawn anew from the tiles rather than copied from the old image, so that the
  // two never exist at once: the image is the largest thing the node holds.
  image_.occupancy = std::vector<int8_t>();
  image_.width = x1 - x0 + 1;
  image_.height = y1 - y0 + 1;
  image_.occupancy.assign(static_cast<size_t>(image_.width) * image_.height, -1);
  image_x0_ = x0;
  image_y0_ = y0;
  image_.origin_x = x0 * image_.resolution;
  image_.origin_y = y0 * image_.resolution;
  const int r = std::max(0, grid_.options().peak_radius);
  grid_.forEachTile([&](int tx, int ty) {
    refresh((tx << kTileBits) - r, (ty << kTileBits) - r, (tx << kTileBits) + kTileSize - 1 + r,
            (ty << kTileBits) + kTileSize - 1 + r);
  });
}

void MapRenderer::refresh(int x0, int y0, int x1, int y1) {
  x0 = std::max(x0, image_x0_);
  y0 = std::max(y0, image_y0_);
  x1 = std::min(x1, image_x0_ + image_.width - 1);
  y1 = std::min(y1, image_y0_ + image_.height - 1);
  for (int y = y0; y <= y1; ++y)
    grid_.row(
        y, x0, x1 - x0 + 1,
        &image_.occupancy[static_cast<size_t>(y - image_y0_) * image_.width + (x0 - image_x0_)]);
}

const DenseMap& MapRenderer::image() {
  int x0, y0, x1, y1;
  if (grid_.reachedBox(&x0, &y0, &x1, &y1)) {
    const int m = grid_.options().margin;
    if (image_.width == 0 || x0 - m < image_x0_ || y0 - m < image_y0_ ||
        x1 + m >= image_x0_ + image_.width || y1 + m >= image_y0_ + image_.height)
      growImage(x0 - m, y0 - m, x1 + m, y1 + m);
  }
  if (image_.width == 0) {
    image_.width = image_.height = 1;
    image_.occupancy.assign(1, -1);
  }
  // A changed count changes its own cell and, through the peak rule, the cells
  // within peak_radius of it.
  const int r = std::max(0, grid_.options().peak_radius);
  for (const auto& t : grid_.takeChanged()) {
    const int cx = t.first << kTileBits, cy = t.second << kTileBits;
    refresh(cx - r, cy - r, cx + kTileSize - 1 + r, cy + kTileSize - 1 + r);
  }
  return image_;
}

size_t MapRenderer::bytes() const {
  return grid_.bytes() + image_.occupancy.size() + cast_.size() * sizeof(PosedScan);
}

void MapRenderer::clear() {
  grid_.clear();
  cast_.clear();
  reach_.clear();
  image_ = DenseMap();
  image_.resolution = grid_.resolution();
  image_x0_ = image_y0_ = 0;
}

}  // namespace minor
