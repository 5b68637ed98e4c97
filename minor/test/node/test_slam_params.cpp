// The node's parameters: read from a source against their declared types and
// limits (loadParams), unknown names listed (unknownParams), and printed back
// (formatParams).
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include "file_helpers.h"
#include "param_source.h"
#include "slam_params.h"
#include "temp_dir.h"

using namespace minor;

namespace {

std::string joined(const std::vector<std::string>& v) {
  std::string s;
  for (const auto& e : v)
    s += e + "\n";
  return s;
}

}  // namespace

// A value that is not of the parameter's type is an error naming the
// parameter, the value and where it came from, never a silent default.
TEST(SlamParams, MistypedValuesAreErrorsNamingParameterAndFile) {
  const TempDir dir;
  MapParamSource src;
  std::string err;
  const std::string path = writeTextFile(dir.file("typo.yaml"), "particles: 3O\nresolution: abc\n");
  ASSERT_TRUE(src.loadYaml(path, &err)) << err;
  src.set("use_odom", "maybe");
  src.set("seed", "1.5");
  NodeParams p;
  const std::vector<std::string> errors = loadParams(src, &p);
  const std::string all = joined(errors);
  ASSERT_EQ(errors.size(), 4u) << all;
  EXPECT_NE(all.find("particles: '3O' (" + path + ":1) is not an integer"), std::string::npos)
      << all;
  EXPECT_NE(all.find("resolution: 'abc' (" + path + ":2) is not a number"), std::string::npos)
      << all;
  EXPECT_NE(all.find("use_odom: 'maybe' (the command line) is not true or false"),
            std::string::npos)
      << all;
  EXPECT_NE(all.find("seed: '1.5'"), std::string::npos) << all;
  EXPECT_EQ(p.slam.particles, NodeParams().slam.particles);
}

TEST(SlamParams, OutOfRangeValuesNameTheirRange) {
  const TempDir dir;
  const std::pair<const char*, const char*> cases[] = {
      {"particles", "0"},
      {"particles", "99999999999"},
      {"resolution", "0.0001"},
      {"resolution", ".nan"},
      {"sigma_xy", "-1"},
      {"sigma_theta", "20"},
      {"map_quality", "0"},
      {"scan_queue_size", "0"},
      {"threads", "-1"},
      {"map_update_interval", "0"},
      {"resample_threshold", "1.5"},
      {"map_frame", "''"},
  };
  for (const auto& c : cases) {
    MapParamSource src;
    std::string err;
    ASSERT_TRUE(src.loadYaml(
        writeTextFile(dir.file("range.yaml"), std::string(c.first) + ": " + c.second + "\n"),
        &err));
    NodeParams p;
    const std::vector<std::string> errors = loadParams(src, &p);
    ASSERT_EQ(errors.size(), 1u) << c.first << " = " << c.second;
    EXPECT_EQ(errors[0].rfind(std::string(c.first) + ":", 0), 0u) << errors[0];
    if (std::string(c.first) != "map_frame") {
      EXPECT_NE(errors[0].find("outside"), std::string::npos) << errors[0];
    }
  }
  // The range itself is in the message.
  MapParamSource src;
  src.set("particles", "0");
  NodeParams p;
  EXPECT_EQ(joined(loadParams(src, &p)), "particles: 0 is outside [1, 10000]\n");
}

TEST(SlamParams, UnknownNamesAreListed) {
  MapParamSource src;
  src.set("particles", "4");
  src.set("maxUrange", "8");
  src.set("linearUpdate", "0.5");
  const std::vector<std::string> unknown = unknownParams(src);
  EXPECT_EQ(unknown, (std::vector<std::string>{"linearUpdate", "maxUrange"}));
}

// What --print-params writes reads back as the very same parameters.
TEST(SlamParams, PrintedParametersReadBackExactly) {
  const TempDir dir;
  NodeParams changed;
  changed.slam.particles = 17;
  changed.slam.matcher.sigma_theta = 0.123456789;
  changed.map_file = "/tmp/some map";
  changed.slam.use_odom = false;
  MapParamSource src;
  std::string err;
  ASSERT_TRUE(src.loadYaml(writeTextFile(dir.file("printed.yaml"), formatParams(changed)), &err))
      << err;
  NodeParams back;
  ASSERT_TRUE(loadParams(src, &back).empty());
  EXPECT_EQ(formatParams(back), formatParams(changed));
  EXPECT_EQ(back.slam.particles, 17);
  EXPECT_NEAR(back.slam.matcher.sigma_theta, 0.123456789, 1e-10);
  EXPECT_EQ(back.map_file, "/tmp/some map");
  // The default sigma_theta is 20 degrees in radians, printed exactly enough.
  NodeParams defaults;
  EXPECT_NE(formatParams(defaults).find("sigma_theta: 0.3490658504\n"), std::string::npos);
}
