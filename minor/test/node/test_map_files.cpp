// Saving a map: map_server's PGM + YAML, the PNG and the lossless grid.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>

#include "file_helpers.h"
#include "map_files.h"
#include "temp_dir.h"

using namespace minor;

namespace {

DenseMap smallMap() {
  DenseMap m;
  m.width = 3;
  m.height = 2;
  m.resolution = 0.05;
  m.origin_x = -1.0;
  m.origin_y = 0.5;
  m.occupancy = {0, 100, -1, 25, 65, 50};  // row 0 is the bottom row (y = origin_y)
  m.raw = {65535, 0, 32768, 49151, 22937, 32768};
  m.observed = {1, 1, 0, 1, 1, 1};
  return m;
}

// TinySLAM's grid with the same observed cells: cell (-20 + x, 10 + y) is
// smallMap()'s (x, y) at 0.05 m.
OccupancyGrid smallGrid() {
  OccupancyGrid g(0.05);
  const DenseMap m = smallMap();
  for (int y = 0; y < m.height; ++y)
    for (int x = 0; x < m.width; ++x)
      if (m.observed[y * m.width + x])
        *g.mutableCell(-20 + x, 10 + y) = m.raw[y * m.width + x];
  return g;
}

}  // namespace

TEST(MapFiles, WritesMapServerFilesPngAndGridIntoANewFolder) {
  const TempDir tmp;
  const std::string dir = tmp.file("sub");
  const std::string base = dir + "/map";
  std::string message;
  const DenseMap map = smallMap();
  ASSERT_TRUE(saveMapFiles(occupancyRows(map), smallGrid(), base, {{-0.95, 0.55}}, &message))
      << message;
  EXPECT_NE(message.find("3x2 cells"), std::string::npos) << message;

  // PGM: top row first; 254 free (<= 25 %), 0 occupied (>= 65 %), 205 unknown.
  const std::string pgm = readFile(base + ".pgm");
  const std::string head = "P5\n";
  ASSERT_EQ(pgm.compare(0, head.size(), head), 0);
  const std::string pixels = pgm.substr(pgm.size() - 6);
  EXPECT_EQ(static_cast<unsigned char>(pixels[0]), 254);  // (0, 1): 25 %
  EXPECT_EQ(static_cast<unsigned char>(pixels[1]), 0);    // (1, 1): 65 %
  EXPECT_EQ(static_cast<unsigned char>(pixels[2]), 205);  // (2, 1): 50 %
  EXPECT_EQ(static_cast<unsigned char>(pixels[3]), 254);  // (0, 0): free
  EXPECT_EQ(static_cast<unsigned char>(pixels[4]), 0);    // (1, 0): occupied
  EXPECT_EQ(static_cast<unsigned char>(pixels[5]), 205);  // (2, 0): unknown

  const std::string yaml = readFile(base + ".yaml");
  EXPECT_NE(yaml.find("image: \"map.pgm\"\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("resolution: 0.050000\n"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("origin: [-1.000000, 0.500000, 0.000000]"), std::string::npos) << yaml;
  EXPECT_NE(yaml.find("occupied_thresh: 0.65\nfree_thresh: 0.196\n"), std::string::npos) << yaml;

  const std::string png = readFile(base + ".png");
  ASSERT_GT(png.size(), 8u);
  EXPECT_EQ(png.substr(1, 3), "PNG");

  // The grid file holds the observed cells' box of TinySLAM's values, lossless.
  DenseMap grid;
  std::string err;
  ASSERT_TRUE(loadRawGrid(base + ".minorgrid", &grid, &err)) << err;
  EXPECT_EQ(grid.width, 3);
  EXPECT_EQ(grid.height, 2);
  EXPECT_DOUBLE_EQ(grid.origin_x, -1.0);
  EXPECT_DOUBLE_EQ(grid.origin_y, 0.5);
  EXPECT_EQ(grid.raw, (std::vector<uint16_t>{65535, 0, 32768, 49151, 22937, 32768}));
  EXPECT_EQ(grid.observed, (std::vector<uint8_t>{1, 1, 0, 1, 1, 1}));
}

TEST(MapFiles, AFolderThatCannotBeWrittenIsAnError) {
  std::string message;
  const DenseMap map = smallMap();
  EXPECT_FALSE(saveMapFiles(occupancyRows(map), smallGrid(), "/proc/minor/map", {}, &message));
  EXPECT_FALSE(message.empty());
}
