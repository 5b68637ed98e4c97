#include "slam_node_options.h"

#include "map_files.h"

namespace minor {

ScanReceiver::Options receiverOptions(const NodeParams& p) {
  ScanReceiver::Options o;
  o.base_frame = p.base_frame;
  o.odom_frame = p.odom_frame;
  o.use_odom = p.slam.use_odom;
  o.odom_wait = p.odom_wait;
  o.queue_size = static_cast<size_t>(p.scan_queue_size);
  o.wait.max_age = p.tf_wait_max_age;
  o.wait.tolerance = p.tf_wait_tolerance;
  return o;
}

MapPublisher::Options publisherOptions(const NodeParams& p) {
  MapPublisher::Options o;
  o.map_frame = p.map_frame;
  o.map_file = p.map_file;
  o.resolution = p.slam.resolution;
  o.render = renderOptions(p);
  o.update_interval = p.map_update_interval;
  o.loop_graph = p.slam.loop.enabled;
  return o;
}

std::string stateFilePath(const NodeParams& p) {
  return expandHome(p.state_file.empty() ? p.map_file + ".state" : p.state_file);
}

}  // namespace minor
