// Exporting grids: occupancy values, raw grids, and map_server's files.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "file_helpers.h"
#include "minor/map_export.h"
#include "minor/occupancy_grid.h"
#include "temp_dir.h"

using namespace minor;

TEST(MapExport, OccupancyValuesAndBounds) {
  OccupancyGrid g(0.1);
  *g.mutableCell(5, 5) = minor::kCellOccupied;
  *g.mutableCell(6, 5) = minor::kCellFree;
  *g.mutableCell(7, 8) = minor::kCellUnknown;
  const minor::DenseMap m = minor::exportGrid(g);
  EXPECT_EQ(m.width, 3);
  EXPECT_EQ(m.height, 4);
  EXPECT_NEAR(m.origin_x, 0.5, 1e-12);
  EXPECT_NEAR(m.origin_y, 0.5, 1e-12);
  EXPECT_EQ(m.occupancy[0], 100);
  EXPECT_EQ(m.occupancy[1], 0);
  EXPECT_EQ(m.occupancy[2], -1);          // never observed
  EXPECT_EQ(m.occupancy[3 * 3 + 2], 50);  // observed at the midpoint
}

TEST(MapExport, RawGridRoundTripIsLossless) {
  OccupancyGrid g(0.05);
  for (int i = -70; i < 90; ++i)
    *g.mutableCell(i, i / 3) = static_cast<uint16_t>(i * 300 + 30000);
  *g.mutableCell(0, 40) = 0;
  const minor::DenseMap m = minor::exportGrid(g);
  const TempDir dir;
  const std::string path = dir.file("grid.minorgrid");
  std::string err;
  ASSERT_TRUE(minor::saveRawGrid(m, path, &err)) << err;
  minor::DenseMap back;
  ASSERT_TRUE(minor::loadRawGrid(path, &back, &err)) << err;
  EXPECT_EQ(back.width, m.width);
  EXPECT_EQ(back.height, m.height);
  EXPECT_EQ(back.origin_x, m.origin_x);
  EXPECT_EQ(back.raw, m.raw);
  EXPECT_EQ(back.observed, m.observed);
  EXPECT_EQ(back.occupancy, m.occupancy);
  EXPECT_FALSE(minor::loadRawGrid(path + ".missing", &back, &err));
}

// A failed .yaml write (a full disk) was reported as success.
TEST(MapExport, AMapWhoseYamlCannotBeWrittenIsReportedAsFailed) {
  DenseMap m;
  m.width = m.height = 2;
  m.occupancy = {0, 100, -1, 0};
  const TempDir dir;
  const std::string base = dir.file("minor_full_disk_map");
  // The 2x2 PGM (about 50 bytes) fits, the YAML (about 150) does not.
  const int status = withFileSizeLimit(100, [&] {
    std::string e;
    return saveMapServerFiles(occupancyRows(m), base, SaveThresholds(), &e);
  });
  EXPECT_EQ(status, 1);
}

// A '#' or ': ' in map_file broke the YAML's image line.
TEST(MapExport, MapFileNamesThatYamlWouldMisreadAreQuoted) {
  DenseMap m;
  m.width = m.height = 1;
  m.occupancy = {0};
  const TempDir dir;
  const std::string base = dir.file("run #3: \"final\" map");
  std::string err;
  ASSERT_TRUE(saveMapServerFiles(occupancyRows(m), base, SaveThresholds(), &err)) << err;
  const std::string yaml = readFile(base + ".yaml");
  EXPECT_EQ(yaml.substr(0, yaml.find('\n')), "image: \"run #3: \\\"final\\\" map.pgm\"");
}

// The map YAML's first_scan_stamp: when the map frame was the base's pose, for a
// scorer; written only when known, after map_server's own keys.
namespace {

std::string readYamlOf(const std::string& base) {
  std::ifstream f(base + ".yaml");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

DenseMap tinyStampMap() {
  DenseMap m;
  m.width = m.height = 2;
  m.occupancy = {0, 100, -1, 0};
  return m;
}

}  // namespace

TEST(MapExport, KnownFirstScanStampIsWrittenWithItsDigitsAfterMapServersKeys) {
  // occupancyRows reads the map it is given when the file is written: keep it alive.
  const DenseMap map = tinyStampMap();
  OccupancyRows rows = occupancyRows(map);
  rows.first_scan_stamp = 1797605227.245145082;
  const TempDir dir;
  const std::string base = dir.file("stamped_map");
  std::string err;
  ASSERT_TRUE(saveMapServerFiles(rows, base, SaveThresholds(), &err)) << err;
  const std::string yaml = readYamlOf(base);
  const size_t at = yaml.find("\nfirst_scan_stamp: ");
  ASSERT_NE(at, std::string::npos) << yaml;
  // A double holds the stamp to about 0.2 us: the digits written keep that.
  EXPECT_NEAR(std::stod(yaml.substr(at + 19)), 1797605227.245145, 1e-6);
  // After every key map_server reads.
  for (const char* key :
       {"image: ", "resolution: ", "origin: ", "negate: ", "occupied_thresh: ", "free_thresh: "}) {
    const size_t k = yaml.find(key);
    ASSERT_NE(k, std::string::npos) << key;
    EXPECT_LT(k, at) << key;
  }
}

TEST(MapExport, UnknownFirstScanStampIsLeftOut) {
  const DenseMap map = tinyStampMap();
  const TempDir dir;
  const std::string base = dir.file("unstamped_map");
  std::string err;
  ASSERT_TRUE(saveMapServerFiles(occupancyRows(map), base, SaveThresholds(), &err)) << err;
  EXPECT_EQ(readYamlOf(base).find("first_scan_stamp"), std::string::npos);
}
