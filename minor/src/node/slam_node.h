// The ROS shell around the PF-TinySLAM core: subscribes to scans through a tf2
// message filter, processes them on a worker thread, publishes map, particles,
// pose, trajectory and the map->odom tf, and offers the map services.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/GetMap.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "scan_processor.h"

namespace minor {

class SlamNode {
 public:
  SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& params);
  ~SlamNode();

 private:
  void scanCallback(const sensor_msgs::LaserScan::ConstPtr& scan);
  void workerLoop();
  void handleScan(const sensor_msgs::LaserScan& scan);
  void publishTransform(const ros::TimerEvent&);
  void publishMap(const ros::TimerEvent&);
  void publishCloud(const ros::Time& stamp);
  void checkOdomFrame(const ros::TimerEvent&);
  void resetTargetFrames(bool with_odom);
  bool exportMap(nav_msgs::OccupancyGrid* map);
  bool saveMap(std::string* message);

  bool dynamicMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res);
  bool saveMapService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool resetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool pauseService(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);

  ros::NodeHandle nh_, pnh_;
  NodeParams params_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Subscriber scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::LaserScan>> scan_filter_;

  ros::Publisher map_pub_, metadata_pub_, particles_pub_, pose_pub_, trajectory_pub_;
  ros::ServiceServer dynamic_map_srv_, save_srv_, reset_srv_, pause_srv_;
  ros::Timer tf_timer_, map_timer_, odom_check_timer_;
  diagnostic_updater::Updater diagnostics_;

  // Guards processor_ and everything derived from the filter.
  std::mutex filter_mutex_;
  ScanProcessor processor_;
  bool map_changed_ = false;
  RenderOptions render_options_;

  // Scans waiting for the worker; the oldest is dropped when full.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<sensor_msgs::LaserScan::ConstPtr> queue_;
  bool stop_ = false;
  std::thread worker_;

  std::atomic<bool> paused_{false};
  bool odom_filter_active_ = false;

  // Statistics for /diagnostics (under filter_mutex_).
  size_t scans_in_ = 0, scans_processed_ = 0, scans_dropped_ = 0, scans_skipped_ = 0,
         scans_rejected_ = 0;
  double proc_time_sum_ = 0.0, proc_time_max_ = 0.0;
  ros::WallTime rate_window_start_;
  size_t rate_window_count_ = 0;
  double scan_rate_ = 0.0;
};

}  // namespace minor
