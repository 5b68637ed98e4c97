// A map to localize in, read from disk: minor's own save (map_server YAML + PGM,
// with the lossless .minorgrid beside them when it is there) or any map_server
// YAML/PGM made by another tool. Nothing is ever written into it.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "minor/map_export.h"
#include "minor/occupancy_grid.h"

namespace minor {

/// The fields of a map_server YAML file (map_server's defaults where optional).
struct MapServerYaml {
  std::string image;        // as written; resolved against the YAML's folder
  double resolution = 0.0;  // m/pixel
  double origin_x = 0.0, origin_y = 0.0, origin_yaw = 0.0;  // pose of the lower-left pixel, m, rad
  bool negate = false;
  double occupied_thresh = 0.65;
  double free_thresh = 0.196;
  std::string mode = "trinary";  // trinary, scale or raw
};

/// Parses map_server's YAML keys from `text`. False with a message naming the
/// key on a missing or malformed one.
bool parseMapServerYaml(const std::string& text, MapServerYaml* yaml, std::string* error);

/// An 8-bit greyscale image, row 0 at the top (as in the file).
struct GreyImage {
  int width = 0, height = 0;
  std::vector<uint8_t> pixels;  // row-major
};

/// Reads a binary (P5) or plain (P2) PGM with a maximum value below 256.
bool loadPgm(const std::string& path, GreyImage* image, std::string* error);

struct FixedMap {
  /// What the matchers look at, in TinySLAM's values (0 occupied .. 65535 free):
  /// the saved grid itself when the .minorgrid is there, else walls from the
  /// image with TinySLAM's V-shaped hole dug around them.
  OccupancyGrid grid;
  /// What the node serves on `map` (-1 unknown, 0..100), axis-aligned in the map frame.
  DenseMap occupancy;
  /// Where `grid` came from: "minorgrid" or "pgm".
  std::string source;
};

/// How an image becomes a grid.
struct FixedMapOptions {
  /// Width of the hole dug around each wall cell of an image (m): mapping's
  /// hole_width, so that a foreign map gives the matcher the same slopes.
  double hole_width = 0.3;
  /// Use `base`.minorgrid beside `base`.yaml when it is there. Off by default:
  /// the .minorgrid is the best particle's own grid, the image is drawn from
  /// the trajectory after the last loop-closure optimisation, and localizing in
  /// the image is the closer to the mapping run (ACES: median 0.0137 against
  /// 0.0170 m, FR079: 0.0115 m against a run the grid lost at a place the
  /// optimisation had moved).
  bool prefer_minorgrid = false;
};

/// Occupancy (-1, 0..100) of one pixel under map_server's rules.
int pixelOccupancy(uint8_t pixel, const MapServerYaml& yaml);

/// The image resampled into cells aligned with the map frame (an origin yaw
/// rotates the image; the nearest pixel decides each cell).
DenseMap occupancyFromImage(const GreyImage& image, const MapServerYaml& yaml);

/// The matcher's grid from an occupancy map: free cells free, occupied ones
/// occupied, and TinySLAM's hole of `hole_width` around each occupied cell.
OccupancyGrid gridFromOccupancy(const DenseMap& occupancy, double hole_width);

/// The matcher's grid from a lossless copy (loadRawGrid).
OccupancyGrid gridFromRaw(const DenseMap& raw);

/// Loads `yaml_path` and its image (and the .minorgrid beside it). False with a
/// message on any unreadable, malformed or inconsistent file; `map` is then untouched.
bool loadFixedMap(const std::string& yaml_path, const FixedMapOptions& options, FixedMap* map,
                  std::string* error);

}  // namespace minor
