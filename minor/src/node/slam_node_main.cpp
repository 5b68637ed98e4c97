// slam_node: PF-TinySLAM on `scan`, publishing `map` and the map->odom tf.
#include <ros/ros.h>

#include "slam_node.h"

int main(int argc, char** argv) {
  ros::init(argc, argv, "minor");
  ros::NodeHandle nh, pnh("~");
  minor::NodeParams params;
  const std::string error = minor::loadParams(minor::RosParamSource(pnh), &params);
  if (!error.empty()) {
    ROS_FATAL("minor: bad parameters: %s", error.c_str());
    return 1;
  }
  minor::SlamNode node(nh, pnh, params);
  ros::spin();
  return 0;
}
