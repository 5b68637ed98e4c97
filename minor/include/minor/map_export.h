// Dense exports of a grid: ROS occupancy values and files in map_server's format.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <vector>

#include "minor/occupancy_grid.h"

namespace minor {

/// A dense rectangular copy of the observed part of a grid.
struct DenseMap {
  int width = 0, height = 0;              // cells
  double resolution = 0.05;               // m/cell
  double origin_x = 0.0, origin_y = 0.0;  // map-frame position of cell (0, 0)'s corner, m
  std::vector<int8_t> occupancy;          // row-major, row 0 at origin_y; -1 unknown, 0..100
  std::vector<uint16_t> raw;              // TinySLAM values, same layout
  std::vector<uint8_t> observed;          // 1 where the cell was ever written
};

/// Occupancy row by row (-1 unknown, 0..100; row 0 at origin_y): what the map
/// writers stream from, so that no dense copy of a large map is made for a file.
struct OccupancyRows {
  int width = 0, height = 0;                    // cells
  double resolution = 0.05;                     // m/cell
  double origin_x = 0.0, origin_y = 0.0;        // m
  std::function<void(int y, int8_t* out)> row;  // fills `width` cells of row y
  // When the map frame was the robot's base pose (the first processed scan), s;
  // written to the YAML as first_scan_stamp so that a scorer finds the map in the
  // world from the ground truth then. Negative: unknown, not written.
  double first_scan_stamp = -1.0;
};

/// The rows of a dense map.
OccupancyRows occupancyRows(const DenseMap& map);

/// Occupancy in percent from a TinySLAM cell value (0 free .. 100 occupied).
inline int8_t occupancyPercent(uint16_t value) {
  return static_cast<int8_t>(100 - (static_cast<int>(value) * 100 + kCellFree / 2) / kCellFree);
}

/// Copies the bounding box of the observed tiles (plus `margin` cells). An empty
/// grid gives a 1x1 unknown map at the origin.
DenseMap exportGrid(const OccupancyGrid& grid, int margin = 0);

/// Thresholds map_saver applies when writing a PGM (percent occupancy).
struct SaveThresholds {
  int occupied = 65;  // >= this is written 0 (black)
  int free = 25;      // <= this is written 254 (white); the rest 205 (grey)
};

/// Writes `base`.pgm + `base`.yaml as map_server/map_saver do (plus
/// first_scan_stamp when known, a key map_server ignores). Returns false and
/// sets `error` on failure.
bool saveMapServerFiles(const OccupancyRows& map, const std::string& base, const SaveThresholds& t,
                        std::string* error);

/// Writes an 8-bit greyscale PNG of the occupancy (white free, black occupied, grey
/// unknown), top row = highest y. Optional path (x, y in the map frame, metres)
/// drawn in red.
bool savePng(const OccupancyRows& map, const std::string& path,
             const std::vector<std::pair<double, double>>& trajectory, std::string* error);

/// Lossless copy of the 16-bit grid and its observed mask, in a small documented
/// binary format ("MINORGRID1"), and its reader.
bool saveRawGrid(const DenseMap& map, const std::string& path, std::string* error);
/// The same, streamed from the grid over its observed cells (no dense copy).
bool saveRawGrid(const OccupancyGrid& grid, const std::string& path, std::string* error);
bool loadRawGrid(const std::string& path, DenseMap* map, std::string* error);

}  // namespace minor
