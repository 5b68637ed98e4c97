// localization_node: localizes in a fixed map read from a file. Serves `map`
// (latched) itself, publishes map->odom, `pose` (PoseWithCovarianceStamped,
// where amcl_pose is expected), `particles` and `localization_quality`;
// listens to `initialpose`; services `global_localization` (std_srvs/Empty, amcl's
// name) and `~pause`; reports its state in /diagnostics.
//
// Threads: scans arrive through a ScanReceiver and are localized on the
// processing thread; a global search runs on the search thread, over a
// snapshot of the scans it needs, and hands its result back to the localizer
// (so that no scan waits for a search); map->odom is published by a
// PeriodicThread, services and diagnostics run on the main queue. localizer_ and its inputs are
// guarded by state_mutex_, the published map->odom by pose_mutex_, the search waiting to run by
// search_mutex_.
#pragma once

#include <condition_variable>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/Empty.h>
#include <std_srvs/SetBool.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>

#include "localization_params.h"
#include "minor/fixed_map.h"
#include "minor/localizer.h"
#include "queue_thread.h"
#include "scan_receiver.h"

namespace minor {

class LocalizationNode {
 public:
  LocalizationNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& node,
                   const LocalizationParams& params, FixedMap map);
  ~LocalizationNode();

 private:
  void processLoop();
  void searchLoop();
  void handleScan(const sensor_msgs::LaserScan& scan);
  void publishResult(const LocalizationUpdate& u, const ros::Time& stamp);
  void onInitialPose(const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg);
  bool globalLocalizationService(std_srvs::Empty::Request&, std_srvs::Empty::Response&);
  bool pauseService(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void publishTransform();  // tf thread
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& status);

  ros::NodeHandle nh_, pnh_;
  NodeParams node_;
  LocalizationParams params_;
  FixedMap map_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  std::unique_ptr<ScanReceiver> receiver_;
  std::thread worker_, searcher_;

  std::mutex search_mutex_;
  std::condition_variable search_wake_;
  std::optional<SearchRequest> search_;  // GUARDED_BY(search_mutex_)
  bool stopping_ = false;                // GUARDED_BY(search_mutex_)

  std::mutex state_mutex_;
  std::unique_ptr<Localizer> localizer_;         // GUARDED_BY(state_mutex_)
  LocalizationUpdate last_;                      // GUARDED_BY(state_mutex_)
  size_t scans_ = 0, no_tf_ = 0, rejected_ = 0;  // GUARDED_BY(state_mutex_)
  std::string base_frame_;                       // GUARDED_BY(state_mutex_)

  std::mutex pose_mutex_;
  std::optional<Pose2D> map_to_odom_;  // GUARDED_BY(pose_mutex_)
  ros::Time last_tf_stamp_;            // GUARDED_BY(pose_mutex_)

  ros::Publisher map_pub_, pose_pub_, particles_pub_, quality_pub_;
  ros::Subscriber initial_pose_sub_;
  ros::ServiceServer global_srv_, pause_srv_;
  ros::WallTimer diag_timer_;
  diagnostic_updater::Updater diagnostics_;
  std::unique_ptr<PeriodicThread> tf_thread_;  // map->odom every transform_publish_period
};

}  // namespace minor
