// slam_node: PF-TinySLAM on `scan`, publishing `map` and the map->odom tf.
#include <unistd.h>

#include <cstdio>
#include <memory>

#include <ros/ros.h>

#include "gmapping_names.h"
#include "map_files.h"
#include "queue_thread.h"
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
  // A state to resume is read and checked before anything starts: a file that
  // cannot be continued stops the node rather than being mapped over.
  std::unique_ptr<minor::ResumeSource> resume;
  if (!params.state_file.empty()) {
    const std::string path = minor::expandHome(params.state_file);
    std::string error;
    if (access(path.c_str(), F_OK) != 0) {
      ROS_WARN("minor: state_file %s does not exist yet: a new map (~save_state writes it)",
               path.c_str());
    } else {
      resume = std::make_unique<minor::ResumeSource>();
      if (!minor::loadResumeSource(path, params.slam, resume.get(), &error)) {
        ROS_FATAL("minor: cannot resume: %s", error.c_str());
        ROS_FATAL("minor: not starting (clear state_file to start a new map)");
        return 1;
      }
    }
  }
  minor::SlamNode node(nh, pnh, params, resume.get());
  minor::spinGlobalQueue();
  return 0;
}
