// The GMapping -> minor table behind the unknown-parameter warnings: every
// GMapping name is there once, every minor name it gives is a real parameter, and
// a GMapping launch file's names get a hint while other unknown names do not.
#include <gtest/gtest.h>

#include <set>
#include <string>

#include "gmapping_names.h"
#include "param_source.h"
#include "slam_params.h"

using namespace minor;

namespace {

std::set<std::string> minorNames() {
  std::set<std::string> names;
  NodeParams p;
  visitParams(
      p, [&](const char* n, auto&, const char*, const Limits&, const char*) { names.insert(n); });
  return names;
}

}  // namespace

TEST(GmappingNames, EveryDocumentedGmappingParameterIsListedOnce) {
  // slam_gmapping's documented private parameters.
  const char* documented[] = {"inverted_laser",
                              "throttle_scans",
                              "base_frame",
                              "map_frame",
                              "odom_frame",
                              "map_update_interval",
                              "maxUrange",
                              "maxRange",
                              "sigma",
                              "kernelSize",
                              "lstep",
                              "astep",
                              "iterations",
                              "lsigma",
                              "ogain",
                              "lskip",
                              "minimumScore",
                              "srr",
                              "srt",
                              "str",
                              "stt",
                              "linearUpdate",
                              "angularUpdate",
                              "temporalUpdate",
                              "resampleThreshold",
                              "particles",
                              "xmin",
                              "ymin",
                              "xmax",
                              "ymax",
                              "delta",
                              "occ_thresh",
                              "llsamplerange",
                              "llsamplestep",
                              "lasamplerange",
                              "lasamplestep",
                              "transform_publish_period",
                              "tf_delay"};
  std::set<std::string> listed;
  for (const GmappingName& g : gmappingNames()) {
    EXPECT_TRUE(listed.insert(g.gmapping).second) << g.gmapping << " is listed twice";
    EXPECT_STRNE(g.note, "") << g.gmapping << " has no note";
  }
  for (const char* name : documented)
    EXPECT_TRUE(listed.count(name)) << "GMapping's " << name << " is missing from the table";
  EXPECT_EQ(listed.size(), sizeof(documented) / sizeof(documented[0]));
}

TEST(GmappingNames, EveryEquivalentIsAMinorParameter) {
  const std::set<std::string> names = minorNames();
  for (const GmappingName& g : gmappingNames()) {
    if (*g.minor) {
      EXPECT_TRUE(names.count(g.minor)) << g.gmapping << " -> " << g.minor << " is not a minor "
                                        << "parameter";
    }
  }
}

TEST(GmappingNames, HintNamesTheEquivalentOrSaysThereIsNone) {
  EXPECT_EQ(gmappingHint("delta").rfind("GMapping's 'delta' is minor's 'resolution'", 0), 0u)
      << gmappingHint("delta");
  EXPECT_NE(gmappingHint("linearUpdate").find("'minimum_travel_distance'"), std::string::npos);
  EXPECT_NE(gmappingHint("srr").find("'odom_alpha3'"), std::string::npos);
  EXPECT_NE(gmappingHint("maxUrange").find("'max_range'"), std::string::npos);
  EXPECT_EQ(gmappingHint("xmin").rfind("GMapping's 'xmin' has no equivalent in minor", 0), 0u)
      << gmappingHint("xmin");
  EXPECT_NE(gmappingHint("kernelSize").find("no equivalent"), std::string::npos);
  // Not GMapping's: no hint (ROS names are case-sensitive, as GMapping reads them).
  EXPECT_EQ(gmappingHint("no_such_param"), "");
  EXPECT_EQ(gmappingHint("maxurange"), "");
  EXPECT_EQ(findGmappingName("no_such_param"), nullptr);
}

TEST(GmappingNames, AGmappingParameterFileIsReportedNameByName) {
  // What slam_node and slam_offline report: unknownParams, then a hint for each.
  MapParamSource src;
  src.set("delta", "0.05");
  src.set("xmin", "-50");
  src.set("particles", "30");  // the same name in both: known, not reported
  src.set("typo_param", "1");
  const std::vector<std::string> unknown = unknownParams(src);
  ASSERT_EQ(unknown, (std::vector<std::string>{"delta", "typo_param", "xmin"}));
  EXPECT_NE(gmappingHint(unknown[0]).find("'resolution'"), std::string::npos);
  EXPECT_EQ(gmappingHint(unknown[1]), "");
  EXPECT_NE(gmappingHint(unknown[2]).find("no equivalent"), std::string::npos);
}

TEST(GmappingNames, MarkdownHasOneRowPerName) {
  const std::string md = formatGmappingMarkdown();
  size_t rows = 0;
  for (size_t pos = 0; (pos = md.find("\n", pos)) != std::string::npos; ++pos)
    ++rows;
  EXPECT_EQ(rows, gmappingNames().size());
  EXPECT_NE(md.find("| `delta` | `resolution` | map cell size (m) |"), std::string::npos) << md;
  EXPECT_NE(md.find("| `xmin` | none |"), std::string::npos) << md;
}
