// The ROS shell around the PF-TinySLAM core. Three threads, so that no one part
// can hold up another: scans are received (subscriber and tf2 message filter) on
// their own callback queue, processed in stamp order on a worker thread, and the
// map is rendered and published on a third; the main queue publishes map->odom,
// diagnostics and answers ~reset and ~pause.
#pragma once

#include <atomic>
#include <condition_variable>
#include <deque>
#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <diagnostic_updater/diagnostic_updater.h>
#include <nav_msgs/GetMap.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/message_filter.h>
#include <tf2_ros/transform_broadcaster.h>
#include <tf2_ros/transform_listener.h>

#include "latency_window.h"
#include "minor/map_renderer.h"
#include "scan_processor.h"

namespace minor {

/// Scans the node did not process, by where they were lost.
struct NodeDrops {
  size_t lost_upstream = 0;  // gaps in header.seq: the subscriber's queue or the transport
  size_t tf_wait = 0;        // the message filter gave up waiting for tf
  size_t queue_full = 0;     // the processing queue was full: the oldest was dropped
  size_t paused = 0;         // arrived while ~pause was on
  size_t bad_stamp = 0;      // stamped beyond what tf can take
};

class SlamNode {
 public:
  SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& params);
  ~SlamNode();

 private:
  // Receive thread.
  void onScan(const sensor_msgs::LaserScan::ConstPtr& scan);
  void onScanWithTf(const sensor_msgs::LaserScan::ConstPtr& scan);
  void onTfFailure(const sensor_msgs::LaserScan::ConstPtr& scan,
                   tf2_ros::filter_failure_reasons::FilterFailureReason reason);
  void setTargetFrames(const std::string& base, bool with_odom);
  // Processing thread.
  void processLoop();
  void handleScan(const sensor_msgs::LaserScan& scan);
  // Render thread.
  void onMapTimer(const ros::WallTimerEvent&);
  /// Brings the render up to date with the best history (render thread only).
  void syncRender();
  void publishGraph();
  void mapHeader(nav_msgs::OccupancyGrid* map) const;
  void publishTrajectory();
  bool dynamicMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res);
  bool saveMapService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool saveTrajectoryService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool saveMap(std::string* message);
  bool saveTrajectory(std::string* message);
  // Main thread.
  void publishTransform(const ros::WallTimerEvent&);
  void onWallTick(const ros::WallTimerEvent&);
  void checkOdomFrame(const ros::WallTimerEvent&);
  bool resetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool pauseService(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseLoops(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void publishCloud(const ros::Time& stamp);

  ros::NodeHandle nh_, pnh_;
  NodeParams params_;

  // The render thread's own: the map drawn so far, updated where it changed.
  MapRenderer renderer_;
  std::vector<Pose2D> graph_nodes_;  // the poses of the last sync, for the graph markers
  std::mutex render_stats_mutex_;    // map_update_times_, read by diagnostics
  LatencyWindow map_update_times_{200};
  double map_update_last_ = 0.0;  // s, the latest map update's

  // Each queue has its own spinner thread (the main one is ros::spin's).
  ros::CallbackQueue receive_queue_, render_queue_;
  std::unique_ptr<ros::AsyncSpinner> receive_spinner_, render_spinner_;

  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformListener tf_listener_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;
  ros::Subscriber scan_sub_;
  std::unique_ptr<tf2_ros::MessageFilter<sensor_msgs::LaserScan>> scan_filter_;

  ros::Publisher map_pub_, metadata_pub_, particles_pub_, pose_pub_, trajectory_pub_, graph_pub_;
  ros::ServiceServer dynamic_map_srv_, save_srv_, save_trajectory_srv_, reset_srv_, pause_srv_;
  // Wall timers all: on simulated time roscpp polls its ROS-time timers every
  // millisecond, which cost more CPU than the filter on a bag played at -r 2.
  ros::WallTimer tf_timer_, map_timer_, odom_check_timer_, wall_timer_;
  diagnostic_updater::Updater diagnostics_;

  // The processor and everything read from it; held while a scan is processed
  // (milliseconds), never while a map is rendered or a file written.
  std::mutex state_mutex_;
  ScanProcessor processor_;
  bool map_changed_ = false;
  RenderOptions render_options_;
  LatencyWindow latency_;
  LatencyWindow proc_times_{1000};
  bool warned_disagree_ = false;  // diagnostics thread only
  double proc_time_sum_ = 0.0, proc_time_max_ = 0.0;
  size_t proc_count_ = 0;

  // What the tf timer publishes: copied from the processor after each scan, so
  // that publishing map->odom never waits for a scan being processed.
  std::mutex pose_mutex_;
  Pose2D map_to_odom_;
  bool with_odom_ = true;
  ros::Time last_tf_stamp_;

  // Scans waiting for the worker, oldest stamp first.
  std::mutex queue_mutex_;
  std::condition_variable queue_cv_;
  std::deque<sensor_msgs::LaserScan::ConstPtr> queue_;
  bool stop_ = false;
  std::thread worker_;

  // Receive-side bookkeeping (receive thread, counters read by diagnostics).
  std::mutex receive_mutex_;
  NodeDrops drops_;
  size_t scans_received_ = 0;
  uint32_t last_seq_ = 0;
  bool have_seq_ = false;
  ros::WallTime first_scan_wall_;
  std::string filter_base_frame_;
  bool filter_with_odom_ = false;
  bool base_fallback_checked_ = false;
  size_t filter_entered_ = 0, filter_left_ = 0;  // scans into and out of the tf filter
  ros::WallTime warned_bad_stamp_, warned_no_clock_;

  // Main-thread bookkeeping.
  std::atomic<bool> paused_{false};
  ros::WallTime start_wall_;
  ros::Time last_now_;
  ros::WallTime rate_window_start_;
  size_t rate_window_count_ = 0;
  double scan_rate_ = 0.0;
};

}  // namespace minor
