// Reading maps to localize in: map_server's YAML/PGM rules (negate, thresholds,
// origin with yaw), minor's lossless grid beside its save, and clear refusals.
#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <fstream>

#include "minor/fixed_map.h"

namespace minor {

namespace {

class TempFolder {
 public:
  TempFolder() {
    path_ =
        std::filesystem::temp_directory_path() /
        ("minor_fixed_map_" + std::to_string(::testing::UnitTest::GetInstance()->random_seed()) +
         "_" + ::testing::UnitTest::GetInstance()->current_test_info()->name());
    std::filesystem::create_directories(path_);
  }
  ~TempFolder() { std::filesystem::remove_all(path_); }
  std::string file(const std::string& name) const { return (path_ / name).string(); }
  void write(const std::string& name, const std::string& text) const {
    std::ofstream(file(name), std::ios::binary) << text;
  }

 private:
  std::filesystem::path path_;
};

// A 4 x 2 P5 image: top row 0 10 128 255, bottom row 255 255 200 0.
std::string pgm(const std::string& maxval = "255", size_t cut = 0) {
  std::string s = "P5\n# a comment\n4 2\n" + maxval + "\n";
  const unsigned char px[] = {0, 10, 128, 255, 255, 255, 200, 0};
  s.append(reinterpret_cast<const char*>(px), sizeof(px) - cut);
  return s;
}

// Occupancy of the cell holding map point (x, y).
int occupancyAt(const DenseMap& m, double x, double y) {
  const int cx = static_cast<int>(std::floor((x - m.origin_x) / m.resolution));
  const int cy = static_cast<int>(std::floor((y - m.origin_y) / m.resolution));
  if (cx < 0 || cy < 0 || cx >= m.width || cy >= m.height)
    return -2;
  return m.occupancy[static_cast<size_t>(cy) * m.width + cx];
}

}  // namespace

TEST(FixedMap, MapServerThresholdsAndNegate) {
  MapServerYaml y;
  EXPECT_EQ(pixelOccupancy(0, y), 100);
  EXPECT_EQ(pixelOccupancy(254, y), 0);
  EXPECT_EQ(pixelOccupancy(205, y), -1);  // map_saver's unknown
  y.negate = true;
  EXPECT_EQ(pixelOccupancy(0, y), 0);
  EXPECT_EQ(pixelOccupancy(254, y), 100);
  y.negate = false;
  y.occupied_thresh = 0.9;
  EXPECT_EQ(pixelOccupancy(51, y), -1);  // p = 0.8: no longer occupied
  y.mode = "scale";
  EXPECT_GT(pixelOccupancy(51, y), 0);
  EXPECT_LT(pixelOccupancy(51, y), 100);
}

TEST(FixedMap, ReadsAForeignMapWithNegateThresholdsAndARotatedOrigin) {
  TempFolder tmp;
  tmp.write("m.pgm", pgm());
  tmp.write("m.yaml",
            "image: m.pgm\nresolution: 0.5\norigin: [1.0, 2.0, 1.5707963267948966]\n"
            "negate: 1\noccupied_thresh: 0.7\nfree_thresh: 0.2\n# another tool's comment\n");
  FixedMap map;
  std::string error;
  ASSERT_TRUE(loadFixedMap(tmp.file("m.yaml"), FixedMapOptions(), &map, &error)) << error;
  EXPECT_EQ(map.source, "pgm");
  // The yaw turns the image's x axis onto the map's y axis: pixel (column c,
  // row r counted from the bottom) has its centre at origin + R(yaw) (c + 0.5, r + 0.5) res.
  auto at = [&](int c, int r) {
    return occupancyAt(map.occupancy, 1.0 - (r + 0.5) * 0.5, 2.0 + (c + 0.5) * 0.5);
  };
  // Negated: white (255) is occupied, black (0) free; 10 -> p = 0.04 free; 128 -> 0.5 unknown.
  EXPECT_EQ(at(0, 1), 0);    // top row, 0
  EXPECT_EQ(at(1, 1), 0);    // 10
  EXPECT_EQ(at(2, 1), -1);   // 128
  EXPECT_EQ(at(3, 1), 100);  // 255
  EXPECT_EQ(at(0, 0), 100);  // bottom row, 255
  EXPECT_EQ(at(2, 0), 100);  // 200 -> p = 0.78 > 0.7
  EXPECT_EQ(at(3, 0), 0);    // 0
  // The matcher's grid: the occupied pixel (top row, last column) is a wall.
  const int cx = map.grid.cellIndex(1.0 - 0.75), cy = map.grid.cellIndex(2.0 + 1.75);
  EXPECT_TRUE(map.grid.observed(cx, cy));
  EXPECT_EQ(map.grid.value(cx, cy), kCellOccupied);
}

TEST(FixedMap, ReadsTheLosslessGridBesideMinorsSaveWhenAsked) {
  TempFolder tmp;
  OccupancyGrid g(0.05);
  *g.mutableCell(3, 4) = 1234;
  *g.mutableCell(10, 2) = 60000;
  std::string error;
  ASSERT_TRUE(saveRawGrid(g, tmp.file("m.minorgrid"), &error)) << error;
  tmp.write("m.pgm", pgm());
  tmp.write("m.yaml", "image: \"m.pgm\"\nresolution: 0.05\norigin: [0.0, 0.0, 0.0]\nnegate: 0\n");
  FixedMap map;
  FixedMapOptions raw;
  raw.prefer_minorgrid = true;
  ASSERT_TRUE(loadFixedMap(tmp.file("m.yaml"), raw, &map, &error)) << error;
  EXPECT_EQ(map.source, "minorgrid");
  EXPECT_EQ(map.grid.value(3, 4), 1234);
  EXPECT_EQ(map.grid.value(10, 2), 60000);
  EXPECT_FALSE(map.grid.observed(5, 5));
  FixedMapOptions no_raw;
  no_raw.prefer_minorgrid = false;
  ASSERT_TRUE(loadFixedMap(tmp.file("m.yaml"), no_raw, &map, &error)) << error;
  EXPECT_EQ(map.source, "pgm");
  // A truncated grid is refused, not half-read.
  const auto size = std::filesystem::file_size(tmp.file("m.minorgrid"));
  std::filesystem::resize_file(tmp.file("m.minorgrid"), size / 2);
  EXPECT_FALSE(loadFixedMap(tmp.file("m.yaml"), raw, &map, &error));
  EXPECT_NE(error.find("truncated"), std::string::npos) << error;
}

TEST(FixedMap, RefusesMalformedFilesWithAMessage) {
  TempFolder tmp;
  tmp.write("ok.pgm", pgm());
  tmp.write("short.pgm", pgm("255", 3));
  tmp.write("deep.pgm", pgm("65535"));
  tmp.write("text.pgm", "hello\n");
  const std::string good = "resolution: 0.05\norigin: [0, 0, 0]\n";
  const struct {
    const char* yaml;
    std::string text;
    const char* expect;
  } cases[] = {
      {"no_res.yaml", "image: ok.pgm\norigin: [0, 0, 0]\n", "resolution"},
      {"neg_res.yaml", "image: ok.pgm\nresolution: -1\norigin: [0, 0, 0]\n", "resolution"},
      {"origin.yaml", "image: ok.pgm\nresolution: 0.05\norigin: [0, 0]\n", "origin"},
      {"negate.yaml", "image: ok.pgm\nnegate: 2\n" + good, "negate"},
      {"thresh.yaml", "image: ok.pgm\nfree_thresh: 0.8\n" + good, "free_thresh"},
      {"garbage.yaml", "image ok.pgm\n" + good, "line 1"},
      {"no_image.yaml", good, "image"},
      {"missing.yaml", "image: nowhere.pgm\n" + good, "cannot open"},
      {"short.yaml", "image: short.pgm\n" + good, "truncated"},
      {"deep.yaml", "image: deep.pgm\n" + good, "8-bit"},
      {"text.yaml", "image: text.pgm\n" + good, "not a PGM"},
  };
  for (const auto& c : cases) {
    tmp.write(c.yaml, c.text);
    FixedMap map;
    std::string error;
    EXPECT_FALSE(loadFixedMap(tmp.file(c.yaml), FixedMapOptions(), &map, &error)) << c.yaml;
    EXPECT_NE(error.find(c.expect), std::string::npos) << c.yaml << ": " << error;
  }
  FixedMap map;
  std::string error;
  EXPECT_FALSE(loadFixedMap(tmp.file("absent.yaml"), FixedMapOptions(), &map, &error));
  EXPECT_NE(error.find("cannot open"), std::string::npos) << error;
}

}  // namespace minor
