#include "minor/map_renderer.h"

#include <algorithm>

namespace minor {

namespace {

bool samePose(const Pose2D& a, const Pose2D& b) {
  return a.x == b.x && a.y == b.y && a.theta == b.theta;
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
  // Histories grow at the end and share their past: compare scan by scan.
  const size_t common = std::min(scans.size(), cast_.size());
  for (size_t i = 0; i < common; ++i) {
    const PosedScan& was = cast_[i];
    const PosedScan& now = scans[i];
    if (was.scan == now.scan && samePose(was.pose, now.pose))
      continue;
    if (was.scan) {
      grid_.remove(was.pose, *was.scan);
      ++stats.removed;
    }
    if (now.scan) {
      grid_.add(now.pose, *now.scan);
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
      ++stats.cast;
    }
  cast_ = scans;
  return stats;
}

void MapRenderer::growImage(int x0, int y0, int x1, int y1) {
  const int old_w = image_.width, old_h = image_.height;
  if (old_w > 0) {
    x0 = std::min(x0, image_x0_);
    y0 = std::min(y0, image_y0_);
    x1 = std::max(x1, image_x0_ + old_w - 1);
    y1 = std::max(y1, image_y0_ + old_h - 1);
  }
  // Slack of a quarter (at least two tiles) on every side, tile-aligned, so that
  // exploring reallocates the image a logarithmic number of times.
  const int slack_x = std::max(2 * kTileSize, (x1 - x0 + 1) / 4);
  const int slack_y = std::max(2 * kTileSize, (y1 - y0 + 1) / 4);
  x0 = ((x0 - slack_x) >> kTileBits) << kTileBits;
  y0 = ((y0 - slack_y) >> kTileBits) << kTileBits;
  x1 = (((x1 + slack_x) >> kTileBits) << kTileBits) + kTileSize - 1;
  y1 = (((y1 + slack_y) >> kTileBits) << kTileBits) + kTileSize - 1;
  const int w = x1 - x0 + 1, h = y1 - y0 + 1;
  std::vector<int8_t> grown(static_cast<size_t>(w) * h, -1);
  for (int y = 0; y < old_h; ++y)
    std::copy_n(&image_.occupancy[static_cast<size_t>(y) * old_w], old_w,
                &grown[static_cast<size_t>(y + image_y0_ - y0) * w + (image_x0_ - x0)]);
  image_.occupancy = std::move(grown);
  image_.width = w;
  image_.height = h;
  image_x0_ = x0;
  image_y0_ = y0;
  image_.origin_x = x0 * image_.resolution;
  image_.origin_y = y0 * image_.resolution;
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

OccupancyRows MapRenderer::rows() {
  image();
  OccupancyRows rows;
  rows.resolution = grid_.resolution();
  int x0, y0, x1, y1;
  if (!grid_.bounds(&x0, &y0, &x1, &y1)) {
    rows.width = rows.height = 1;
    rows.row = [](int, int8_t* out) { out[0] = -1; };
    return rows;
  }
  const int m = grid_.options().margin;
  x0 -= m;
  y0 -= m;
  rows.width = x1 + m - x0 + 1;
  rows.height = y1 + m - y0 + 1;
  rows.origin_x = x0 * rows.resolution;
  rows.origin_y = y0 * rows.resolution;
  const int dx = x0 - image_x0_, dy = y0 - image_y0_, width = rows.width;
  const DenseMap* image = &image_;
  rows.row = [image, dx, dy, width](int y, int8_t* out) {
    std::copy_n(&image->occupancy[static_cast<size_t>(y + dy) * image->width + dx], width, out);
  };
  return rows;
}

const DenseMap& MapRenderer::image() {
  int x0, y0, x1, y1;
  if (grid_.bounds(&x0, &y0, &x1, &y1)) {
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
  image_ = DenseMap();
  image_.resolution = grid_.resolution();
  image_x0_ = image_y0_ = 0;
}

}  // namespace minor
