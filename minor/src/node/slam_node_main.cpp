// slam_node: PF-TinySLAM on `scan`, publishing `map` and the map->odom tf.
#include <cstdio>

#include <ros/ros.h>

#include "gmapping_names.h"
#include "slam_node.h"

int main(int argc, char** argv) {
  // Line-buffered, so that a log file (roslaunch output="log") shows each line as it happens.
  setvbuf(stdout, nullptr, _IOLBF, 0);
  setvbuf(stderr, nullptr, _IOLBF, 0);
  ros::init(argc, argv, "minor");
  ros::NodeHandle nh, pnh("~");
  minor::NodeParams params;
  const minor::RosParamSource source(pnh);
  const std::vector<std::string> errors = minor::loadParams(source, &params);
  if (!errors.empty()) {
    for (const std::string& e : errors)
      ROS_FATAL("minor: bad parameter %s", e.c_str());
    ROS_FATAL("minor: not starting: %zu bad parameter(s)", errors.size());
    return 1;
  }
  for (const std::string& name : minor::unknownParams(source)) {
    const std::string hint = minor::gmappingHint(name);
    ROS_WARN("minor: unknown parameter %s/%s is ignored%s%s", pnh.getNamespace().c_str(),
             name.c_str(), hint.empty() ? "" : ": ", hint.c_str());
  }
  minor::SlamNode node(nh, pnh, params);
  ros::spin();
  return 0;
}
