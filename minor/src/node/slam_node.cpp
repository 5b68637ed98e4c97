#include "slam_node.h"

#include <fstream>

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/Path.h>

#include "map_files.h"
#include "minor/atomic_file.h"
#include "msg_conversion.h"

namespace minor {

namespace {

// Frames and clocks take a moment to appear when everything starts at once;
// complain only when they are still missing after this long.
constexpr double kStartupGrace = 3.0;  // s (wall)
// Stamps later than this (2100-01-01) are refused before tf sees them.
constexpr uint32_t kLatestStampSec = 4102444800u;
// The ROS clock going back by more than this is a new run (a bag played again).
constexpr double kClockJumpBack = 1.0;  // s
// The subscriber's own queue: deep, because its callback only hands scans on.
constexpr uint32_t kSubscriberQueue = 100;
// How long the processing thread waits for odometry at a sweep's end (deskew).
constexpr double kSweepTfWait = 0.2;  // s (wall)

// A warning at most every `period` seconds of wall time, whatever ROS time does.
template <typename... Args>
void warnEvery(ros::WallTime* last, double period, const char* format, Args... args) {
  const ros::WallTime now = ros::WallTime::now();
  if (!last->isZero() && (now - *last).toSec() < period)
    return;
  *last = now;
  ROS_WARN(format, args...);
}

const char* reasonText(tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
  switch (reason) {
    case tf2_ros::filter_failure_reasons::OutTheBack:
      return "the scan is older than the tf buffer";
    case tf2_ros::filter_failure_reasons::EmptyFrameID:
      return "the scan has no frame_id";
    default:
      return "its transforms did not arrive in time";
  }
}

}  // namespace

SlamNode::SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& params)
    : nh_(nh),
      pnh_(pnh),
      params_(params),
      renderer_(params.slam.resolution, renderOptions(params)),
      tf_buffer_(ros::Duration(30.0)),
      tf_listener_(tf_buffer_),
      processor_(params, ScanProcessor::Mode::kLive) {
  render_options_ = renderOptions(params_);
  with_odom_ = params_.slam.use_odom;

  // Receive: the subscriber and the message filter on their own queue.
  ros::NodeHandle receive_nh(nh_);
  receive_nh.setCallbackQueue(&receive_queue_);
  scan_filter_ = std::make_unique<tf2_ros::MessageFilter<sensor_msgs::LaserScan>>(
      tf_buffer_, params_.base_frame, 50, receive_nh);
  scan_filter_->registerCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& scan) { onScanWithTf(scan); });
  scan_filter_->registerFailureCallback(
      [this](const sensor_msgs::LaserScan::ConstPtr& scan,
             tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
        onTfFailure(scan, reason);
      });
  setTargetFrames(params_.base_frame, params_.slam.use_odom);
  // Scans pass through a plain subscriber first, to count them, to notice a
  // frame tf has never heard of, and to fall back to the laser's parent frame.
  scan_sub_ = receive_nh.subscribe<sensor_msgs::LaserScan>(
      "scan", kSubscriberQueue,
      [this](const sensor_msgs::LaserScan::ConstPtr& scan) { onScan(scan); });

  // Render: the map timer and the services that render or write files.
  ros::NodeHandle render_nh(nh_), render_pnh(pnh_);
  render_nh.setCallbackQueue(&render_queue_);
  render_pnh.setCallbackQueue(&render_queue_);
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  metadata_pub_ = nh_.advertise<nav_msgs::MapMetaData>("map_metadata", 1, true);
  trajectory_pub_ = nh_.advertise<nav_msgs::Path>("trajectory", 1, true);
  if (params_.slam.loop.enabled)
    graph_pub_ = nh_.advertise<visualization_msgs::MarkerArray>("loop_graph", 1, true);
  map_timer_ = render_nh.createWallTimer(ros::WallDuration(params_.map_update_interval),
                                         &SlamNode::onMapTimer, this);
  dynamic_map_srv_ = render_nh.advertiseService("dynamic_map", &SlamNode::dynamicMap, this);
  save_srv_ = render_pnh.advertiseService("save_map", &SlamNode::saveMapService, this);
  save_trajectory_srv_ =
      render_pnh.advertiseService("save_trajectory", &SlamNode::saveTrajectoryService, this);

  // Main queue: small, quick work only.
  particles_pub_ = nh_.advertise<geometry_msgs::PoseArray>("particles", 1);
  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 1);
  reset_srv_ = pnh_.advertiseService("reset", &SlamNode::resetService, this);
  pause_srv_ = pnh_.advertiseService("pause", &SlamNode::pauseService, this);
  tf_timer_ = nh_.createWallTimer(ros::WallDuration(params_.transform_publish_period),
                                  &SlamNode::publishTransform, this);
  if (params_.slam.use_odom)
    odom_check_timer_ =
        nh_.createWallTimer(ros::WallDuration(2.0), &SlamNode::checkOdomFrame, this);
  // Wall time: diagnostics and the clock watchdog must run when /clock does not.
  wall_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &SlamNode::onWallTick, this);
  diagnostics_.setHardwareID("none");
  diagnostics_.add("PF-TinySLAM", this, &SlamNode::diagnose);
  if (params_.slam.loop.enabled)
    diagnostics_.add("PF-TinySLAM loop closure", this, &SlamNode::diagnoseLoops);
  start_wall_ = rate_window_start_ = ros::WallTime::now();

  worker_ = std::thread([this] { processLoop(); });
  receive_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &receive_queue_);
  render_spinner_ = std::make_unique<ros::AsyncSpinner>(1, &render_queue_);
  receive_spinner_->start();
  render_spinner_->start();
  ROS_INFO("minor: PF-TinySLAM with %d particles, %.3f m cells; frames %s -> %s -> %s%s",
           params_.slam.particles, params_.slam.resolution, params_.map_frame.c_str(),
           params_.odom_frame.c_str(), params_.base_frame.c_str(),
           params_.slam.use_odom ? "" : " (odometry not used)");
}

SlamNode::~SlamNode() {
  receive_spinner_->stop();
  {
    std::lock_guard<std::mutex> lock(queue_mutex_);
    stop_ = true;
  }
  queue_cv_.notify_all();
  if (worker_.joinable())
    worker_.join();
  render_spinner_->stop();
  if (params_.save_map_on_exit) {
    std::string message;
    if (saveMap(&message))
      ROS_INFO("minor: %s", message.c_str());
    else
      ROS_ERROR("minor: saving the map on exit failed: %s", message.c_str());
    // The trajectory goes with the map, as ~save_map writes it.
    if (saveTrajectory(&message))
      ROS_INFO("minor: %s", message.c_str());
    else
      ROS_ERROR("minor: saving the trajectory on exit failed: %s", message.c_str());
  }
}

// --- receive thread ---

void SlamNode::setTargetFrames(const std::string& base, bool with_odom) {
  std::vector<std::string> frames = {base};
  if (with_odom)
    frames.push_back(params_.odom_frame);
  // The scans waiting for the old frames would wait for ever: they go, counted.
  if (filter_entered_ > filter_left_) {
    drops_.tf_wait += filter_entered_ - filter_left_;
    filter_left_ = filter_entered_;
  }
  scan_filter_->clear();
  scan_filter_->setTargetFrames(frames);
  filter_base_frame_ = base;
  filter_with_odom_ = with_odom;
}

void SlamNode::onScan(const sensor_msgs::LaserScan::ConstPtr& scan) {
  {
    std::lock_guard<std::mutex> lock(receive_mutex_);
    ++scans_received_;
    ++rate_window_count_;
    const uint32_t seq = scan->header.seq;
    // A gap in the sequence numbers is scans lost before they reached us.
    if (have_seq_ && seq > last_seq_ + 1 && seq - last_seq_ < 1000000)
      drops_.lost_upstream += seq - last_seq_ - 1;
    have_seq_ = seq != 0;
    last_seq_ = seq;
    if (first_scan_wall_.isZero())
      first_scan_wall_ = ros::WallTime::now();
    const bool grace_over = (ros::WallTime::now() - first_scan_wall_).toSec() > kStartupGrace;
    if (!tf_buffer_._frameExists(scan->header.frame_id)) {
      if (grace_over)
        ROS_WARN_THROTTLE(5.0, "minor: scan frame '%s' is unknown to tf (no transform to %s)",
                          scan->header.frame_id.c_str(), filter_base_frame_.c_str());
    } else if (!base_fallback_checked_ && grace_over) {
      // The configured base frame has had its chance: follow the laser's parent.
      base_fallback_checked_ = true;
      std::string note;
      if (const auto parent =
              baseFrameFallback(tf_buffer_, filter_base_frame_, scan->header.frame_id, &note)) {
        ROS_WARN("minor: %s", note.c_str());
        {
          std::lock_guard<std::mutex> state(state_mutex_);
          processor_.setBaseFrame(*parent);
        }
        setTargetFrames(*parent, filter_with_odom_);
      }
    }
  }
  // tf2 adds its cache length to a stamp and throws when that leaves ros::Time's
  // range: such a stamp is nonsense anyway.
  if (scan->header.stamp.sec > kLatestStampSec) {
    std::lock_guard<std::mutex> lock(receive_mutex_);
    ++drops_.bad_stamp;
    warnEvery(&warned_bad_stamp_, 5.0, "minor: scan stamped %u s (beyond year 2100); dropped",
              scan->header.stamp.sec);
    return;
  }
  try {
    {
      std::lock_guard<std::mutex> lock(receive_mutex_);
      ++filter_entered_;
    }
    scan_filter_->add(scan);  // its callbacks come back through the receive queue
  } catch (const std::exception& e) {
    std::lock_guard<std::mutex> lock(receive_mutex_);
    ++drops_.bad_stamp;
    warnEvery(&warned_bad_stamp_, 5.0, "minor: scan at %.3f dropped: %s",
              scan->header.stamp.toSec(), e.what());
  }
}

void SlamNode::onTfFailure(const sensor_msgs::LaserScan::ConstPtr& scan,
                           tf2_ros::filter_failure_reasons::FilterFailureReason reason) {
  std::lock_guard<std::mutex> lock(receive_mutex_);
  ++drops_.tf_wait;
  ++filter_left_;
  ROS_WARN_THROTTLE(5.0, "minor: scan at %.3f in frame '%s' dropped: %s (waiting for %s%s%s)",
                    scan->header.stamp.toSec(), scan->header.frame_id.c_str(), reasonText(reason),
                    filter_base_frame_.c_str(), filter_with_odom_ ? " and " : "",
                    filter_with_odom_ ? params_.odom_frame.c_str() : "");
}

void SlamNode::onScanWithTf(const sensor_msgs::LaserScan::ConstPtr& scan) {
  {
    std::lock_guard<std::mutex> lock(receive_mutex_);
    ++filter_left_;
    if (paused_) {
      ++drops_.paused;
      return;
    }
  }
  std::lock_guard<std::mutex> lock(queue_mutex_);
  // Oldest stamp first: the message filter may release held scans out of order.
  auto at = queue_.end();
  while (at != queue_.begin() && (*std::prev(at))->header.stamp > scan->header.stamp)
    --at;
  queue_.insert(at, scan);
  while (queue_.size() > static_cast<size_t>(params_.scan_queue_size)) {
    queue_.pop_front();
    std::lock_guard<std::mutex> rlock(receive_mutex_);
    ++drops_.queue_full;
    ROS_WARN_THROTTLE(10.0,
                      "minor: %zu scans dropped: processing fell behind and the queue of "
                      "scan_queue_size %d scans was full",
                      drops_.queue_full, params_.scan_queue_size);
  }
  queue_cv_.notify_one();
}

// --- processing thread ---

void SlamNode::processLoop() {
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
    handleScan(*scan);
  }
}

void SlamNode::handleScan(const sensor_msgs::LaserScan& scan) {
  // Deskewing needs odometry at the end of the sweep, which may trail the stamp.
  const ros::Time end = ScanProcessor::sweepEnd(scan);
  std::string base;
  bool with_odom;
  {
    std::lock_guard<std::mutex> lock(receive_mutex_);
    base = filter_base_frame_;
    with_odom = filter_with_odom_;
  }
  // On wall time: a bag that has ended stops the ROS clock, and a wait on ROS time
  // would then never end (the last scan of a bag was never processed).
  if (end != scan.header.stamp && with_odom) {
    const ros::WallTime give_up = ros::WallTime::now() + ros::WallDuration(kSweepTfWait);
    while (!tf_buffer_.canTransform(params_.odom_frame, base, end) &&
           ros::WallTime::now() < give_up && ros::ok())
      ros::WallDuration(0.002).sleep();
  }
  const ros::WallTime start = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(state_mutex_);
  const ScanProcessor::Outcome outcome = processor_.process(scan, tf_buffer_);
  switch (outcome) {
    case ScanProcessor::Outcome::kProcessed:
    case ScanProcessor::Outcome::kTimeJump: {
      if (outcome == ScanProcessor::Outcome::kTimeJump)
        ROS_WARN("minor: %s", processor_.message().c_str());
      const double dt = (ros::WallTime::now() - start).toSec();
      ++proc_count_;
      proc_time_sum_ += dt;
      proc_time_max_ = std::max(proc_time_max_, dt);
      proc_times_.add(dt);
      map_changed_ = true;
      publishCloud(scan.header.stamp);
      break;
    }
    case ScanProcessor::Outcome::kSkipped:
      break;  // tracked on the best map already (a live Mapper): map->odom follows it
    case ScanProcessor::Outcome::kRejected:
      ROS_WARN_THROTTLE(5.0, "minor: %s (frame '%s', %zu ranges); skipped",
                        processor_.message().c_str(), scan.header.frame_id.c_str(),
                        scan.ranges.size());
      break;
    case ScanProcessor::Outcome::kOdomJump:
    case ScanProcessor::Outcome::kNoTransform:
    case ScanProcessor::Outcome::kStale:
    case ScanProcessor::Outcome::kHeld:
      ROS_WARN_THROTTLE(5.0, "minor: %s", processor_.message().c_str());
      break;
  }
  if (outcome == ScanProcessor::Outcome::kProcessed ||
      outcome == ScanProcessor::Outcome::kTimeJump || outcome == ScanProcessor::Outcome::kSkipped) {
    {
      std::lock_guard<std::mutex> pose(pose_mutex_);
      map_to_odom_ = processor_.mapToOdom();
      with_odom_ = processor_.usingOdom();
    }
    // From the scan's stamp to the moment map->odom accounts for it.
    latency_.add((ros::Time::now() - scan.header.stamp).toSec());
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
}

// --- render thread ---

void SlamNode::syncRender() {
  std::vector<PosedScan> scans;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    scans = processor_.mapper().globalHistory();
  }
  // Outside the lock: the scans are shared, immutable, and kept alive here.
  renderer_.sync(scans);
  graph_nodes_.resize(scans.size());
  for (size_t i = 0; i < scans.size(); ++i)
    graph_nodes_[i] = scans[i].pose;
}

void SlamNode::publishGraph() {
  if (!params_.slam.loop.enabled)
    return;
  std::vector<LoopClosure> closures;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    closures = processor_.mapper().loopClosures();
  }
  visualization_msgs::MarkerArray markers;
  toGraphMarkers(graph_nodes_, closures, params_.map_frame, ros::Time::now(), &markers);
  graph_pub_.publish(markers);
}

void SlamNode::mapHeader(nav_msgs::OccupancyGrid* map) const {
  map->header.frame_id = params_.map_frame;
  map->header.stamp = ros::Time::now();
  map->info.map_load_time = map->header.stamp;
}

void SlamNode::publishTrajectory() {
  std::vector<StampedPose> history;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    history = processor_.filter().bestTrajectory();
    const std::vector<PosedScan> global = processor_.mapper().globalHistory();
    for (size_t i = 0; i < history.size() && i < global.size(); ++i)
      history[i].pose = global[i].pose;
  }
  nav_msgs::Path path;
  path.header.frame_id = params_.map_frame;
  path.header.stamp = ros::Time::now();
  path.poses.reserve(history.size());
  for (const StampedPose& sp : history) {
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = params_.map_frame;
    ps.header.stamp.fromSec(sp.stamp);
    ps.pose = toPose(sp.pose);
    path.poses.push_back(ps);
  }
  trajectory_pub_.publish(path);
}

void SlamNode::onMapTimer(const ros::WallTimerEvent&) {
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!map_changed_)
      return;
    map_changed_ = false;  // only publication clears it, so dynamic_map never starves /map
  }
  const ros::WallTime start = ros::WallTime::now();
  syncRender();
  nav_msgs::OccupancyGrid map;
  mapHeader(&map);
  // The image is the message's cells: lent to it for the publish, not copied.
  toOccupancyGrid(renderer_.image(), &map, false);
  map.data.swap(renderer_.imageCells());
  map_pub_.publish(map);
  map.data.swap(renderer_.imageCells());
  metadata_pub_.publish(map.info);
  {
    // Alone: diagnose() takes state_mutex_ before this one, publishTrajectory()
    // takes state_mutex_, so holding this over it deadlocks the two.
    std::lock_guard<std::mutex> lock(render_stats_mutex_);
    map_update_last_ = (ros::WallTime::now() - start).toSec();
    map_update_times_.add(map_update_last_);
  }
  // Latched, and sent whether or not anyone listens now: late subscribers get it.
  publishTrajectory();
  publishGraph();
}

bool SlamNode::saveMap(std::string* message) {
  OccupancyGrid grid;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    if (!processor_.filter().initialized()) {
      *message = "no map yet: no scan has been processed";
      return false;
    }
    // What is saved is what slam_offline would write: a last loop-closure search
    // and an optimisation of the whole graph first. Scans wait meanwhile.
    processor_.mapper().finish();
    {
      std::lock_guard<std::mutex> pose(pose_mutex_);
      map_to_odom_ = processor_.mapToOdom();
    }
    map_changed_ = true;
    grid = processor_.filter().best().map;  // shares the tiles: no cells are copied
  }
  syncRender();
  if (ros::ok()) {
    // The optimised ones, latched before the caller hears the map is saved.
    publishTrajectory();
    publishGraph();
  }
  std::vector<std::pair<double, double>> path;
  for (const PosedScan& s : renderer_.cast())
    path.emplace_back(s.pose.x, s.pose.y);
  // Streamed from the tiles over the cells reached (/map has slack around them).
  return saveMapFiles(occupancyRows(renderer_.grid()), grid, params_.map_file, path, message);
}

bool SlamNode::saveTrajectory(std::string* message) {
  std::vector<StampedPose> traj;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    traj = processor_.mapper().trajectory();
  }
  if (traj.empty()) {
    *message = "no trajectory yet: no scan has been processed";
    return false;
  }
  const std::string path = expandHome(params_.map_file) + "_trajectory.csv";
  if (!writeFileAtomically(path, formatTrajectoryCsv(traj), message))
    return false;
  *message = "trajectory of " + std::to_string(traj.size()) + " scans saved to " + path;
  return true;
}

bool SlamNode::dynamicMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
  syncRender();
  mapHeader(&res.map);
  toOccupancyGrid(renderer_.image(), &res.map);
  return true;
}

bool SlamNode::saveMapService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  std::string map_message, traj_message;
  res.success = saveMap(&map_message);
  // The trajectory goes with the map, so that the two can be scored together.
  if (res.success && !saveTrajectory(&traj_message))
    res.success = false;
  res.message = res.success ? map_message + "; " + traj_message
                            : (map_message.empty() ? traj_message : map_message);
  return true;
}

bool SlamNode::saveTrajectoryService(std_srvs::Trigger::Request&,
                                     std_srvs::Trigger::Response& res) {
  res.success = saveTrajectory(&res.message);
  return true;
}

// --- main thread ---

void SlamNode::publishTransform(const ros::WallTimerEvent&) {
  geometry_msgs::TransformStamped t;
  bool with_odom;
  std::string base;
  {
    std::lock_guard<std::mutex> lock(receive_mutex_);
    base = filter_base_frame_;
  }
  {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    t.transform = toTransform(map_to_odom_);
    with_odom = with_odom_;
    // Future-dated, as amcl does, so that consumers looking up "now" never starve;
    // once per stamp, since a coarse simulated clock can fire the timer twice.
    t.header.stamp = ros::Time::now() + ros::Duration(params_.transform_tolerance);
    if (t.header.stamp <= last_tf_stamp_)
      return;
    last_tf_stamp_ = t.header.stamp;
  }
  t.header.frame_id = params_.map_frame;
  t.child_frame_id = with_odom ? params_.odom_frame : base;
  tf_broadcaster_.sendTransform(t);
}

void SlamNode::onWallTick(const ros::WallTimerEvent&) {
  const ros::Time now = ros::Time::now();
  // Throttled on wall time: ROS_*_THROTTLE counts ROS time, which stands still here.
  if (ros::Time::isSimTime() && now.isZero() &&
      (ros::WallTime::now() - start_wall_).toSec() > kStartupGrace)
    warnEvery(&warned_no_clock_, 10.0,
              "minor: use_sim_time is true but no /clock has arrived: nothing is mapped "
              "or published until one does (rosbag play --clock, or use_sim_time false)");
  // The clock went back (a bag played again): the next older scan starts a new map.
  if (!last_now_.isZero() && now + ros::Duration(kClockJumpBack) < last_now_) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    processor_.noteClockJump();
    std::lock_guard<std::mutex> pose(pose_mutex_);
    last_tf_stamp_ = ros::Time();
  }
  last_now_ = now;
  diagnostics_.force_update();
}

void SlamNode::checkOdomFrame(const ros::WallTimerEvent&) {
  // Odometry exists only if odom is above the base in the tree: our own
  // map->odom makes the frame exist without any odometry behind it.
  std::lock_guard<std::mutex> lock(receive_mutex_);
  // Not before the first scan: on simulated time the timer fires at the first
  // /clock, which a bag plays before its first odometry tf.
  if (scans_received_ == 0)
    return;
  const bool connected = isAncestor(tf_buffer_, params_.odom_frame, filter_base_frame_);
  if (filter_with_odom_ && !connected) {
    ROS_WARN("minor: no odometry (%s is not above %s in tf); mapping on scans alone until it is",
             params_.odom_frame.c_str(), filter_base_frame_.c_str());
    setTargetFrames(filter_base_frame_, false);
  } else if (!filter_with_odom_ && connected) {
    ROS_INFO("minor: odometry found (%s -> %s); using it", params_.odom_frame.c_str(),
             filter_base_frame_.c_str());
    setTargetFrames(filter_base_frame_, true);
  }
}

bool SlamNode::resetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  {
    std::lock_guard<std::mutex> qlock(queue_mutex_);
    queue_.clear();
  }
  std::lock_guard<std::mutex> lock(state_mutex_);
  processor_.reset();
  latency_.clear();
  map_changed_ = true;
  {
    std::lock_guard<std::mutex> pose(pose_mutex_);
    map_to_odom_ = Pose2D();
  }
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
  NodeDrops drops;
  size_t received, waiting;
  {
    std::lock_guard<std::mutex> lock(receive_mutex_);
    drops = drops_;
    received = scans_received_;
    waiting = filter_entered_ - filter_left_;
    const ros::WallTime now = ros::WallTime::now();
    const double window = (now - rate_window_start_).toSec();
    if (window >= 1.0) {
      scan_rate_ = rate_window_count_ / window;
      rate_window_count_ = 0;
      rate_window_start_ = now;
    }
  }
  std::lock_guard<std::mutex> lock(state_mutex_);
  const ParticleFilter& pf = processor_.filter();
  const ScanCounts& c = processor_.counts();
  size_t tiles = 0;
  for (const Particle& p : pf.particles())
    tiles += p.map.tileCount();
  const size_t lost = drops.lost_upstream + drops.tf_wait + drops.queue_full + drops.bad_stamp +
                      c.rejected + c.no_tf + c.stale + c.odom_jumps;
  if (ros::Time::isSimTime() && ros::Time::now().isZero())
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "use_sim_time is set but no /clock");
  else if (paused_)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "paused");
  else if (received == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "no scans received yet");
  else if (c.processed == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "scans received, none processed (see the counts by cause)");
  else if (drops.queue_full + drops.lost_upstream > 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN, "falling behind: scans dropped");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "mapping");
  stat.add("scan rate in (Hz)", scan_rate_);
  stat.add("scans received", received);
  stat.add("scans processed (filter updates)", c.processed);
  stat.add("scans gated (travel)", c.gated);
  stat.add("scans not processed", lost);
  stat.add("lost before the node (seq gaps)", drops.lost_upstream);
  stat.add("dropped waiting for tf", drops.tf_wait);
  stat.add("dropped, processing queue full", drops.queue_full);
  stat.add("dropped while paused", drops.paused);
  stat.add("dropped, stamp out of range", drops.bad_stamp);
  stat.add("waiting for tf now", waiting);
  stat.add("rejected (malformed)", c.rejected);
  stat.add("no transform at the stamp", c.no_tf);
  stat.add("stale (older than the last)", c.stale);
  stat.add("odometry jumps", c.odom_jumps);
  stat.add("time jumps (map reset)", c.time_jumps);
  stat.add("processing time mean (s)", proc_count_ ? proc_time_sum_ / proc_count_ : 0.0);
  stat.add("processing time max (s)", proc_time_max_);
  stat.add("processing time p50 (s)", proc_times_.quantile(0.5));
  stat.add("processing time p99 (s)", proc_times_.quantile(0.99));
  stat.add("stamp to tf latency p50 (s)", latency_.quantile(0.5));
  stat.add("stamp to tf latency p90 (s)", latency_.quantile(0.9));
  stat.add("stamp to tf latency p99 (s)", latency_.quantile(0.99));
  stat.add("stamp to tf latency max (s)", latency_.quantile(1.0));
  stat.add("N_eff", pf.neff());
  stat.add("particles", pf.particles().size());
  stat.add("using odometry", processor_.usingOdom());
  stat.add("base frame", processor_.params().base_frame);
  {
    std::lock_guard<std::mutex> render(render_stats_mutex_);
    stat.add("map update time p50 (s)", map_update_times_.quantile(0.5));
    stat.add("map update time max (s)", map_update_times_.quantile(1.0));
    stat.add("map update time last (s)", map_update_last_);
  }
  stat.add("map tiles (all particles)", tiles);
  stat.add("map memory upper bound (MB)", tiles * sizeof(Tile) / 1e6);
}

// Whether the map can be trusted: closures that disagree with the rest of the
// graph (disabled after optimisation) mean two places were taken for one, or
// the odometry failed; a user should look before relying on the map.
void SlamNode::diagnoseLoops(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  LoopStats ls;
  size_t late;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    ls = processor_.mapper().loopStats();
    late = processor_.mapper().loopLate();
  }
  if (ls.disagree && !warned_disagree_) {
    warned_disagree_ = true;
    ROS_WARN(
        "minor: %zu loop closure(s) disagreed with the rest of the graph and were dropped "
        "(largest residual %.1f sigma): the map may be wrong",
        ls.rejected_residual, ls.max_residual);
  }
  if (ls.disagree)
    stat.summary(diagnostic_msgs::DiagnosticStatus::WARN,
                 "loop closures disagree with the graph: the map may be wrong");
  else if (ls.accepted == 0)
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "no loop closed yet");
  else
    stat.summary(diagnostic_msgs::DiagnosticStatus::OK, "loops closed, graph consistent");
  const size_t rejected = ls.rejected_score + ls.rejected_edge + ls.rejected_overlap +
                          ls.rejected_ambiguous + ls.rejected_disagree + ls.rejected_residual;
  stat.add("searches", ls.searches);
  stat.add("candidates", ls.candidates);
  stat.add("closures accepted", ls.accepted);
  stat.add("closures tying only across a corridor", ls.partial);
  stat.add("closures rejected", rejected);
  stat.add("rejected: score", ls.rejected_score);
  stat.add("rejected: on the window edge", ls.rejected_edge);
  stat.add("rejected: overlap", ls.rejected_overlap);
  stat.add("rejected: ambiguous", ls.rejected_ambiguous);
  stat.add("rejected: disagree with the scan's other closures", ls.rejected_disagree);
  stat.add("rejected: residual after optimisation", ls.rejected_residual);
  stat.add("largest residual after optimisation (sigma)", ls.max_residual);
  stat.add("optimisations", ls.optimizations);
  stat.add("filter corrections", ls.corrections);
  stat.add("last correction of the newest pose (m)", ls.last_correction);
  stat.add("results later than loop_apply_delay", late);
  stat.add("submaps built", ls.submaps_built);
}

}  // namespace minor
