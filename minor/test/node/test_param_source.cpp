// Parameter sources: a YAML file of flat name: value lines, and `_name:=value`
// from the command line, which wins (MapParamSource).
#include <gtest/gtest.h>

#include <string>

#include "file_helpers.h"
#include "param_source.h"
#include "slam_params.h"
#include "temp_dir.h"

using namespace minor;

TEST(ParamSource, YamlValuesAndCommandLineOverrides) {
  const TempDir dir;
  MapParamSource src;
  std::string err;
  ASSERT_TRUE(src.loadYaml(writeTextFile(dir.file("good.yaml"),
                                         "# comment\nparticles: 30\nresolution: 0.1\n"
                                         "use_odom: false\nbase_frame: 'base_link'\n"),
                           &err))
      << err;
  src.set("particles", "12");
  NodeParams p;
  EXPECT_TRUE(loadParams(src, &p).empty());
  EXPECT_EQ(p.slam.particles, 12);  // the command line wins over the file
  EXPECT_DOUBLE_EQ(p.slam.resolution, 0.1);
  EXPECT_FALSE(p.slam.use_odom);
  EXPECT_EQ(p.base_frame, "base_link");
  EXPECT_EQ(p.map_frame, "map");  // not given: the default
}

TEST(ParamSource, FilesThatAreNotFlatMapsAreRefusedWithTheirLine) {
  const TempDir dir;
  std::string err;
  MapParamSource a;
  EXPECT_FALSE(a.loadYaml(
      writeTextFile(dir.file("nested.yaml"), "particles: 3\nmatcher:\n  sigma: 2\n"), &err));
  EXPECT_NE(err.find("nested.yaml:2"), std::string::npos) << err;
  MapParamSource b;
  EXPECT_FALSE(b.loadYaml(writeTextFile(dir.file("list.yaml"), "- 1\n- 2\n"), &err));
  EXPECT_NE(err.find("list.yaml"), std::string::npos) << err;
  MapParamSource c;
  EXPECT_FALSE(c.loadYaml(dir.file("does_not_exist.yaml"), &err));
  EXPECT_NE(err.find("cannot open"), std::string::npos) << err;
  MapParamSource d;
  EXPECT_FALSE(d.loadYaml(writeTextFile(dir.file("broken.yaml"), "particles: [1, 2\n"), &err));
}
