// localization_node: localizes in a map from a file (`~map`), publishing
// `map`, `pose` and the map->odom tf. See docs/localization.md.
#include <cstdio>

#include <ros/ros.h>

#include "amcl_names.h"
#include "gmapping_names.h"
#include "localization_node.h"
#include "map_files.h"
#include "queue_thread.h"

int main(int argc, char** argv) {
  setvbuf(stdout, nullptr, _IOLBF, 0);
  setvbuf(stderr, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "minor_localization");
  ros::NodeHandle nh, pnh("~");
  minor::NodeParams node;
  minor::LocalizationParams params;
  const minor::RosParamSource source(pnh);
  const std::vector<std::string> errors = minor::loadLocalizationParams(source, &node, &params);
  if (!errors.empty()) {
    for (const std::string& e : errors)
      ROS_FATAL("minor: bad parameter %s", e.c_str());
    ROS_FATAL("minor: not starting: %zu bad parameter(s)", errors.size());
    return 1;
  }
  for (const std::string& name : minor::unknownLocalizationParams(source)) {
    std::string hint = minor::amclHint(name);
    if (hint.empty())
      hint = minor::gmappingHint(name);
    ROS_WARN("minor: unknown parameter %s/%s is ignored%s%s", pnh.getNamespace().c_str(),
             name.c_str(), hint.empty() ? "" : ": ", hint.c_str());
  }
  minor::FixedMap map;
  minor::FixedMapOptions options;
  options.hole_width = node.slam.map.hole_width;
  options.prefer_minorgrid = params.use_minorgrid;
  std::string error;
  if (!minor::loadFixedMap(minor::expandHome(params.map), options, &map, &error)) {
    ROS_FATAL("minor: cannot use the map: %s", error.c_str());
    return 1;
  }
  minor::LocalizationNode localization(nh, pnh, node, params, std::move(map));
  minor::spinGlobalQueue();
  return 0;
}
