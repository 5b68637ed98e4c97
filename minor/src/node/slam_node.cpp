#include "slam_node.h"

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/Path.h>

#include "map_files.h"
#include "msg_conversion.h"

namespace minor {

namespace {

// Tracked scans only refine slam_offline's trajectory file; live, they would
// cost time on every update and change nothing published.
NodeParams liveParams(NodeParams params) {
  params.slam.track_skipped_scans = false;
  return params;
}

}  // namespace

SlamNode::SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& params)
    : nh_(nh),
      pnh_(pnh),
      params_(params),
      tf_buffer_(ros::Duration(30.0)),
      tf_listener_(tf_buffer_),
      processor_(liveParams(params)) {
  render_options_ = renderOptions(params_);
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  metadata_pub_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  particles_pub_ = nh_.advertise<geometry_msgs::PoseArray>("particles", 1);
  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 1);
  trajectory_pub_ = nh_.advertise<nav_msgs::Path>("trajectory", 1, true);

  dynamic_map_srv_ = nh_.advertiseService("dynamic_map", &SlamNode::dynamicMap, this);
  save_srv_ = pnh_.advertiseService("save_map", &SlamNode::saveMapService, this);
  reset_srv_ = pnh_.advertiseService("reset", &SlamNode::resetService, this);
  pause_srv_ = pnh_.advertiseService("pause", &SlamNode::pauseService, this);

  // A queue of a few scans in the filter: tf may lag a little behind the laser.
  scan_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::LaserScan>>(
      tf_buffer_, params_.base_frame, 20, nh_);
  // Scans pass through a plain subscriber first, so that a scan in a frame tf has
  // never heard of is reported at once instead of waiting in the filter's queue.
  scan_sub_ = nh_.subscribe<sensor_msgs::LaserScan>(
      "scan", 5, [this](const sensor_msgs::LaserScan::ConstPtr& scan) {
        if (!tf_buffer_._frameExists(scan->header.frame_id))
          ROS_WARN_THROTTLE(5.0, "minor: scan frame '%s' is unknown to tf (no transform to %s)",
                            scan->header.frame_id.c_str(), params_.base_frame.c_str());
        scan_filter_->add(scan);
      });
  scan_filter_->registerCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& scan) { scanCallback(scan); });
  scan_filter_->registerFailureCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& scan,
             tf2_ros::filter_failure_reasons::FilterFailureReason) {
        ROS_WARN_THROTTLE(5.0, "minor: no tf for scan frame '%s' in %s%s at %.3f; scan dropped",
                          scan->header.frame_id.c_str(), params_.base_frame.c_str(),
                          odom_filter_active_ ? (" and " + params_.odom_frame).c_str() : "",
                          scan->header.stamp.toSec());
      });
  resetTargetFrames(params_.slam.use_odom);
  if (params_.slam.use_odom)
    odom_check_timer_ = nh_.createTimer(ros::Duration(2.0), &SlamNode::checkOdomFrame, this);

  tf_timer_ = nh_.createTimer(ros::Duration(params_.transform_publish_period),
                              &SlamNode::publishTransform, this);
  map_timer_ =
      nh_.createTimer(ros::Duration(params_.map_update_interval), &SlamNode::publishMap, this);

  diagnostics_.setHardwareID("none");
  diagnostics_.add("PF-TinySLAM", this, &SlamNode::diagnose);
  rate_window_start_ = ros::WallTime::now();

  worker_ = std::thread([this] { workerLoop(); });
  ROS_INFO("minor: PF-TinySLAM with %d particles, %.3f m cells; frames %s -> %s -> %s%s",
           params_.slam.particles, params_.slam.resolution, params_.map_frame.c_str(),
           params_.odom_frame.c_str(), params_.base_frame.c_str(),
           params_.slam.use_odom ? "" : " (odometry not used)");
}

SlamNode::~SlamNode() {
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stop_ = true;
  }
  queue_cv_.notify_all();
  if (worker_.joinable())
    worker_.join();
  if (params_.save_map_on_exit) {
    std::string message;
    if (saveMap(&message))
      ROS_INFO("minor: %s", message.c_str());
    else
      ROS_ERROR("minor: saving the map on exit failed: %s", message.c_str());
  }
}

void SlamNode::resetTargetFrames(bool with_odom) {
  std::vector<std::string> frames = {params_.base_frame};
  if (with_odom)
    frames.push_back(params_.odom_frame);
  scan_filter_->setTargetFrames(frames);
  odom_filter_active_ = with_odom;
}

void SlamNode::checkOdomFrame(const ros::TimerEvent&) {
  // With no odom frame at all, waiting for it would drop every scan: map on scans
  // alone until it appears.
  const bool exists = tf_buffer_._frameExists(params_.odom_frame);
  if (odom_filter_active_ && !exists) {
    ROS_WARN("minor: frame '%s' does not exist; mapping without odometry until it appears",
             params_.odom_frame.c_str());
    resetTargetFrames(false);
  } else if (!odom_filter_active_ && exists) {
    ROS_INFO("minor: frame '%s' appeared; using odometry", params_.odom_frame.c_str());
    resetTargetFrames(true);
  }
}

void SlamNode::scanCallback(const sensor_msgs::LaserScan::ConstPtr& scan) {
  std::lock_guard<std::mutex> lock(queue_mutex_);
  ++scans_in_;
  ++rate_window_count_;
  queue_.push_back(scan);
  while (queue_.size() > static_cast<size_t>(params_.scan_queue_size)) {
    queue_.pop_front();  // falling behind: the oldest scan is the least useful
    ++scans_dropped_;
    ROS_WARN_THROTTLE(10.0, "minor: processing is slower than the scan rate; dropped %zu scans",
                      scans_dropped_);
  }
  queue_cv_.notify_one();
}

void SlamNode::workerLoop() {
  for (;;) {
    sensor_msgs::LaserScan::ConstPtr scan;
    {
      std::unique_lock<std::mutex> lock(queue_mutex_);
      queue_cv_.wait(lock, [this] { return stop_ || !queue_.empty(); });
      if (stop_)
        return;
      scan = queue_.front();
      queue_.pop_front();
    }
    if (!paused_)
      handleScan(*scan);
  }
}

void SlamNode::handleScan(const sensor_msgs::LaserScan& scan) {
  const ros::WallTime start = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(filter_mutex_);
  const ScanProcessor::Outcome outcome = processor_.process(scan, tf_buffer_);
  switch (outcome) {
    case ScanProcessor::Outcome::kProcessed: {
      const double dt = (ros::WallTime::now() - start).toSec();
      ++scans_processed_;
      proc_time_sum_ += dt;
      proc_time_max_ = std::max(proc_time_max_, dt);
      map_changed_ = true;
      publishCloud(scan.header.stamp);
      break;
    }
    case ScanProcessor::Outcome::kSkipped:
      ++scans_skipped_;
      break;
    case ScanProcessor::Outcome::kTimeJump:
      ROS_WARN("minor: %s", processor_.message().c_str());
      map_changed_ = true;
      publishCloud(scan.header.stamp);
      break;
    case ScanProcessor::Outcome::kRejected:
      ++scans_rejected_;
      ROS_WARN_THROTTLE(5.0, "minor: %s (frame '%s', %zu ranges); skipped",
                        processor_.message().c_str(), scan.header.frame_id.c_str(),
                        scan.ranges.size());
      break;
    case ScanProcessor::Outcome::kNoTransform:
    case ScanProcessor::Outcome::kOutOfOrder:
      ++scans_rejected_;
      ROS_WARN_THROTTLE(5.0, "minor: %s", processor_.message().c_str());
      break;
  }
}

void SlamNode::publishCloud(const ros::Time& stamp) {
  const ParticleFilter& pf = processor_.filter();
  geometry_msgs::PoseArray cloud;
  cloud.header.frame_id = params_.map_frame;
  cloud.header.stamp = stamp;
  for (const Particle& p : pf.particles())
    cloud.poses.push_back(toPose(p.pose));
  particles_pub_.publish(cloud);

  geometry_msgs::PoseWithCovarianceStamped pose;
  pose.header = cloud.header;
  pose.pose.pose = toPose(pf.bestPose());
  const auto c = pf.covariance();
  const int idx[3] = {0, 1, 5};  // x, y, yaw in the 6x6 covariance
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      pose.pose.covariance[idx[r] * 6 + idx[k]] = c[r * 3 + k];
  pose_pub_.publish(pose);

  if (trajectory_pub_.getNumSubscribers() > 0) {
    nav_msgs::Path path;
    path.header = cloud.header;
    for (const StampedPose& sp : pf.bestTrajectory()) {
      geometry_msgs::PoseStamped ps;
      ps.header.frame_id = params_.map_frame;
      ps.header.stamp.fromSec(sp.stamp);
      ps.pose = toPose(sp.pose);
      path.poses.push_back(ps);
    }
    trajectory_pub_.publish(path);
  }
}

void SlamNode::publishTransform(const ros::TimerEvent&) {
  geometry_msgs::TransformStamped t;
  bool with_odom;
  {
    std::lock_guard<std::mutex> lock(filter_mutex_);
    t.transform = toTransform(processor_.mapToOdom());
    with_odom = processor_.usingOdom();
  }
  // Future-dated, as amcl does, so that consumers looking up "now" never starve.
  t.header.stamp = ros::Time::now() + ros::Duration(params_.transform_tolerance);
  t.header.frame_id = params_.map_frame;
  t.child_frame_id = with_odom ? params_.odom_frame : params_.base_frame;
  tf_broadcaster_.sendTransform(t);
  diagnostics_.update();
}

bool SlamNode::exportMap(nav_msgs::OccupancyGrid* map) {
  std::vector<PosedScan> scans;
  {
    std::lock_guard<std::mutex> lock(filter_mutex_);
    scans = processor_.filter().bestScans();
  }
  // Rendered outside the lock: the scans are shared, immutable, and kept alive here.
  const DenseMap dense = renderMap(scans, params_.slam.resolution, render_options_);
  toOccupancyGrid(dense, map);
  map->header.frame_id = params_.map_frame;
  map->header.stamp = ros::Time::now();
  map->info.map_load_time = map->header.stamp;
  return true;
}

void SlamNode::publishMap(const ros::TimerEvent&) {
  {
    std::lock_guard<std::mutex> lock(filter_mutex_);
    if (!map_changed_)
      return;
    map_changed_ = false;  // only publication clears it, so dynamic_map never starves /map
  }
  nav_msgs::OccupancyGrid map;
  exportMap(&map);
  map_pub_.publish(map);
  metadata_pub_.publish(map.info);
}

bool SlamNode::saveMap(std::string* message) {
  std::vector<PosedScan> scans;
  DenseMap grid;
  std::vector<std::pair<double, double>> path;
  {
    std::lock_guard<std::mutex> lock(filter_mutex_);
    if (!processor_.filter().initialized()) {
      *message = "no map yet: no scan has been processed";
      return false;
    }
    scans = processor_.filter().bestScans();
    grid = exportGrid(processor_.filter().best().map);
  }
  for (const PosedScan& s : scans)
    path.emplace_back(s.pose.x, s.pose.y);
  return saveMapFiles(renderMap(scans, params_.slam.resolution, render_options_), grid,
                      params_.map_file, path, message);
}

bool SlamNode::dynamicMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
  return exportMap(&res.map);
}

bool SlamNode::saveMapService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  res.success = saveMap(&res.message);
  return true;
}

bool SlamNode::resetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  {
    std::lock_guard<std::mutex> qlock(queue_mutex_);
    queue_.clear();
  }
  std::lock_guard<std::mutex> lock(filter_mutex_);
  processor_.reset();
  map_changed_ = true;
  res.success = true;
  res.message = "map and particles reset";
  ROS_INFO("minor: reset");
  return true;
}

bool SlamNode::pauseService(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  paused_ = req.data;
  res.success = true;
  res.message = req.data ? "paused: scans are ignored" : "running";
  ROS_INFO("minor: %s", res.message.c_str());
  return true;
}

void SlamNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const ros::WallTime now = ros::WallTime::now();
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    const double window = (now - rate_window_start_).toSec();
    if (window >= 1.0) {
      scan_rate_ = rate_window_count_ / window;
      rate_window_count_ = 0;
      rate_window_start_ = now;
    }
  }
  std::lock_guard<std::mutex> lock(filter_mutex_);
  const ParticleFilter& pf = processor_.filter();
  size_t tiles = 0;
  for (const Particle& p : pf.particles())
    tiles += p.map.tileCount();
  if (paused_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "paused");
  else if (scans_in_ == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scans received yet");
  else if (scans_dropped_ > 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "falling behind: scans dropped");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
  stat.add("scan rate in (Hz)", scan_rate_);
  stat.add("scans received", scans_in_);
  stat.add("scans processed", scans_processed_);
  stat.add("scans skipped (travel)", scans_skipped_);
  stat.add("scans dropped (queue)", scans_dropped_);
  stat.add("scans rejected", scans_rejected_);
  stat.add("processing time mean (s)", scans_processed_ ? proc_time_sum_ / scans_processed_ : 0.0);
  stat.add("processing time max (s)", proc_time_max_);
  stat.add("N_eff", pf.neff());
  stat.add("particles", pf.particles().size());
  stat.add("using odometry", processor_.usingOdom());
  stat.add("map tiles (all particles)", tiles);
  stat.add("map memory upper bound (MB)", tiles * sizeof(Tile) / 1e6);
}

}  // namespace minor
