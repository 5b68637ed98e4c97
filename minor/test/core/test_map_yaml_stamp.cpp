// The map YAML's first_scan_stamp: when the map frame was the base's pose, for a
// scorer; written only when known, after map_server's own keys.
#include <gtest/gtest.h>

#include <fstream>
#include <sstream>
#include <string>

#include "minor/map_export.h"

using namespace minor;

namespace {

std::string readYaml(const std::string& base) {
  std::ifstream f(base + ".yaml");
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

DenseMap tinyMap() {
  DenseMap m;
  m.width = m.height = 2;
  m.occupancy = {0, 100, -1, 0};
  return m;
}

}  // namespace

TEST(MapYamlStamp, KnownStampIsWrittenWithNanosecondDigits) {
  OccupancyRows rows = occupancyRows(tinyMap());
  rows.first_scan_stamp = 1797605227.245145082;
  const std::string base = ::testing::TempDir() + "minor_stamped_map";
  std::string err;
  ASSERT_TRUE(saveMapServerFiles(rows, base, SaveThresholds(), &err)) << err;
  const std::string yaml = readYaml(base);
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

TEST(MapYamlStamp, UnknownStampIsLeftOut) {
  const std::string base = ::testing::TempDir() + "minor_unstamped_map";
  std::string err;
  ASSERT_TRUE(saveMapServerFiles(occupancyRows(tinyMap()), base, SaveThresholds(), &err)) << err;
  EXPECT_EQ(readYaml(base).find("first_scan_stamp"), std::string::npos);
}
