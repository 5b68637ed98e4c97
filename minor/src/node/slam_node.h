// The ROS shell around the PF-TinySLAM core, as wiring over parts with one job
// each: the ScanReceiver (subscription, drops by cause, the tf wait) hands
// placed scans to the processing thread here, which runs the ScanProcessor and
// the ParticlePublisher; the MapPublisher draws, publishes and saves the map on
// its own thread; a PeriodicThread publishes map->odom; the main queue runs the
// NodeDiagnostics and answers ~reset and ~pause. Locks: state_mutex_ before
// pose_mutex_; the receiver's base-frame callback takes state_mutex_ under the
// receiver's lock, and nothing holding state_mutex_ calls into the receiver.
#pragma once

#include <memory>
#include <mutex>
#include <thread>
#include <vector>

#include <ros/ros.h>
#include <sensor_msgs/LaserScan.h>
#include <std_srvs/SetBool.h>
#include <std_srvs/Trigger.h>
#include <tf2_ros/buffer.h>
#include <tf2_ros/transform_broadcaster.h>

#include "latency_window.h"
#include "map_publisher.h"
#include "node_diagnostics.h"
#include "particle_publisher.h"
#include "queue_thread.h"
#include "scan_processor.h"
#include "scan_receiver.h"
#include "slam_state_io.h"

namespace minor {

class SlamNode : private MapSource {
 public:
  /// With `resume`, the mapper goes on from that saved state (read and checked
  /// before, see loadResumeSource) instead of starting a new map.
  SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& params,
           const ResumeSource* resume = nullptr);
  ~SlamNode() override;
  SlamNode(const SlamNode&) = delete;
  SlamNode& operator=(const SlamNode&) = delete;

 private:
  // Processing thread.
  void processLoop();
  void handleScan(const sensor_msgs::LaserScan& scan);
  // MapSource, for the render thread.
  std::vector<PosedScan> mapScans() override;
  std::vector<StampedPose> path() override;
  std::vector<LoopClosure> closures() override;
  bool mapToSave(OccupancyGrid* grid, std::string* message) override;
  std::vector<StampedPose> trajectoryToSave() override;
  // Main thread.
  void publishTransform();  // tf thread
  void onWallTick(const ros::WallTimerEvent&);
  bool resetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool pauseService(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res);
  bool saveStateService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  NodeSnapshot snapshot();

  ros::NodeHandle nh_, pnh_;
  const NodeParams params_;
  tf2_ros::Buffer tf_buffer_;
  tf2_ros::TransformBroadcaster tf_broadcaster_;

  // The processor and what is read from it; held while a scan is processed
  // (milliseconds), never while a map is drawn or a file written.
  std::mutex state_mutex_;
  ScanProcessor processor_;                           // GUARDED_BY(state_mutex_)
  LatencyWindow latency_;                             // GUARDED_BY(state_mutex_)
  LatencyWindow proc_times_{1000};                    // GUARDED_BY(state_mutex_)
  double proc_time_sum_ = 0.0, proc_time_max_ = 0.0;  // GUARDED_BY(state_mutex_)
  size_t proc_count_ = 0;                             // GUARDED_BY(state_mutex_)
  std::string resumed_from_;  // until the first scan after a resume; GUARDED_BY(state_mutex_)

  // What the tf timer publishes: copied after each scan, so that publishing
  // map->odom never waits for a scan being processed.
  std::mutex pose_mutex_;
  Pose2D map_to_odom_;       // GUARDED_BY(pose_mutex_)
  bool with_odom_ = true;    // GUARDED_BY(pose_mutex_)
  ros::Time last_tf_stamp_;  // GUARDED_BY(pose_mutex_)

  std::unique_ptr<ParticlePublisher> particle_publisher_;  // processing thread
  ros::ServiceServer reset_srv_, pause_srv_, save_state_srv_;
  // Wall time all: on simulated time roscpp polls its ROS-time timers every
  // millisecond, which cost more CPU than the filter on a bag played at -r 2.
  ros::WallTimer wall_timer_;
  ros::WallTime start_wall_, warned_no_clock_;  // main thread
  ros::Time last_now_;                          // main thread

  // Last, so that they stop first: they call back into the members above.
  std::unique_ptr<MapPublisher> map_publisher_;
  std::unique_ptr<ScanReceiver> receiver_;
  std::unique_ptr<NodeDiagnostics> diagnostics_;
  std::thread worker_;
  std::unique_ptr<PeriodicThread> tf_thread_;  // map->odom every transform_publish_period
};

}  // namespace minor
