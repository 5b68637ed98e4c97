#include "slam_node.h"

#include <geometry_msgs/TransformStamped.h>

#include "msg_conversion.h"
#include "slam_node_options.h"

namespace minor {

namespace {

// A clock takes a moment to appear when everything starts at once; complain only
// when it is still missing after this long.
constexpr double kStartupGrace = 3.0;  // s (wall)
// The ROS clock going back by more than this is a new run (a bag played again).
constexpr double kClockJumpBack = 1.0;  // s

}  // namespace

SlamNode::SlamNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& params,
                   const ResumeSource* resume)
    : nh_(nh),
      pnh_(pnh),
      params_(params),
      tf_buffer_(ros::Duration(30.0)),
      processor_(params, ScanProcessor::Mode::kLive) {
  with_odom_ = params_.slam.use_odom;
  particle_publisher_ = std::make_unique<ParticlePublisher>(nh_, params_.map_frame);
  reset_srv_ = pnh_.advertiseService("reset", &SlamNode::resetService, this);
  pause_srv_ = pnh_.advertiseService("pause", &SlamNode::pauseService, this);
  save_state_srv_ = pnh_.advertiseService("save_state", &SlamNode::saveStateService, this);
  // Wall time: diagnostics and the clock watchdog must run when /clock does not.
  wall_timer_ = nh_.createWallTimer(ros::WallDuration(1.0), &SlamNode::onWallTick, this);
  start_wall_ = ros::WallTime::now();

  diagnostics_ =
      std::make_unique<NodeDiagnostics>([this] { return snapshot(); }, params_.slam.loop.enabled);
  map_publisher_ = std::make_unique<MapPublisher>(nh_, pnh_, publisherOptions(params_),
                                                  static_cast<MapSource&>(*this));
  if (resume) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    std::string error;
    // Checked when it was read: only options changed since could refuse it.
    // Where the robot stands: resume_pose, else found (resume_check_pose).
    std::optional<Pose2D> initial_pose;
    Pose2D given;
    if (!params_.resume_pose.empty() && parsePose(params_.resume_pose, &given, nullptr))
      initial_pose = given;
    if (!processor_.resume(*resume, initial_pose, &error)) {
      ROS_ERROR("minor: %s; mapping a new map", error.c_str());
    } else {
      for (const std::string& note : resume->notes)
        ROS_WARN("minor: %s", note.c_str());
      resumed_from_ = describeSource(*resume);
      ROS_INFO("minor: %s; %s", resumed_from_.c_str(),
               initial_pose ? "the robot is taken to stand at resume_pose"
               : params_.resume_check_pose
                   ? "the saved pose is checked against the first scan, the loaded map "
                     "searched when it does not fit"
                   : "the robot is taken to stand where that run stopped");
      std::lock_guard<std::mutex> pose(pose_mutex_);
      map_to_odom_ = processor_.mapToOdom();
      map_publisher_->markChanged();
    }
  }
  receiver_ = std::make_unique<ScanReceiver>(nh_, tf_buffer_, receiverOptions(params_),
                                             [this](const std::string& base) {
                                               std::lock_guard<std::mutex> lock(state_mutex_);
                                               processor_.setBaseFrame(base);
                                             });
  worker_ = std::thread([this] { processLoop(); });
  // Last: it reads receiver_.
  tf_thread_ = std::make_unique<PeriodicThread>(params_.transform_publish_period,
                                                [this] { publishTransform(); });
  ROS_INFO("minor: PF-TinySLAM with %d particles, %.3f m cells; frames %s -> %s -> %s%s",
           params_.slam.particles, params_.slam.resolution, params_.map_frame.c_str(),
           params_.odom_frame.c_str(), params_.base_frame.c_str(),
           params_.slam.use_odom ? "" : " (odometry not used)");
}

SlamNode::~SlamNode() {
  tf_thread_->stop();
  receiver_->stop();
  if (worker_.joinable())
    worker_.join();
  map_publisher_->stop();
  if (params_.save_map_on_exit) {
    std::string message;
    if (map_publisher_->saveAll(&message))
      ROS_INFO("minor: on exit: %s", message.c_str());
    else
      ROS_ERROR("minor: saving the map on exit failed: %s", message.c_str());
  }
}

// --- processing thread ---

void SlamNode::processLoop() {
  sensor_msgs::LaserScan::ConstPtr scan;
  while (receiver_->next(&scan))
    handleScan(*scan);
}

void SlamNode::handleScan(const sensor_msgs::LaserScan& scan) {
  using Outcome = ScanProcessor::Outcome;
  const ros::WallTime start = ros::WallTime::now();
  std::lock_guard<std::mutex> lock(state_mutex_);
  const Outcome outcome = processor_.process(scan, tf_buffer_);
  if (!processor_.localizing()) {
    if (const std::optional<std::string> line = resumeLine(processor_.mapper(), &resumed_from_)) {
      const std::string placement = processor_.resumePlacement();
      ROS_INFO("minor: %s%s%s", line->c_str(), placement.empty() ? "" : "; ", placement.c_str());
    }
  }
  switch (outcome) {
    case Outcome::kProcessed:
    case Outcome::kTimeJump: {
      if (outcome == Outcome::kTimeJump)
        ROS_WARN("minor: %s", processor_.message().c_str());
      const double dt = (ros::WallTime::now() - start).toSec();
      ++proc_count_;
      proc_time_sum_ += dt;
      proc_time_max_ = std::max(proc_time_max_, dt);
      proc_times_.add(dt);
      map_publisher_->markChanged();
      particle_publisher_->publish(processor_.filter(), scan.header.stamp);
      break;
    }
    case Outcome::kSkipped:
      break;  // tracked on the best map already (a live Mapper): map->odom follows it
    case Outcome::kRejected:
      ROS_WARN_THROTTLE(5.0, "minor: %s (frame '%s', %zu ranges); skipped",
                        processor_.message().c_str(), scan.header.frame_id.c_str(),
                        scan.ranges.size());
      break;
    case Outcome::kOdomJump:
    case Outcome::kNoTransform:
    case Outcome::kStale:
    case Outcome::kHeld:
      ROS_WARN_THROTTLE(5.0, "minor: %s", processor_.message().c_str());
      break;
    case Outcome::kLocalizing:
      // map->odom stays the saved run's until the robot is found.
      ROS_INFO_THROTTLE(5.0, "minor: resuming: %s", processor_.message().c_str());
      break;
  }
  if (outcome == Outcome::kProcessed || outcome == Outcome::kTimeJump ||
      outcome == Outcome::kSkipped) {
    {
      std::lock_guard<std::mutex> pose(pose_mutex_);
      map_to_odom_ = processor_.mapToOdom();
      with_odom_ = processor_.usingOdom();
    }
    // From the scan's stamp to the moment map->odom accounts for it.
    latency_.add((ros::Time::now() - scan.header.stamp).toSec());
  }
}

// --- render thread (MapSource) ---

std::vector<PosedScan> SlamNode::mapScans() {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return processor_.mapper().globalHistory();  // shared, immutable scans: no cells copied
}

std::vector<StampedPose> SlamNode::path() {
  std::lock_guard<std::mutex> lock(state_mutex_);
  std::vector<StampedPose> history = processor_.filter().bestTrajectory();
  const std::vector<PosedScan> global = processor_.mapper().globalHistory();
  for (size_t i = 0; i < history.size() && i < global.size(); ++i)
    history[i].pose = global[i].pose;
  return history;
}

std::vector<LoopClosure> SlamNode::closures() {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return processor_.mapper().loopClosures();
}

bool SlamNode::mapToSave(OccupancyGrid* grid, std::string* message) {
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
  *grid = processor_.filter().best().map;  // shares the tiles: no cells are copied
  return true;
}

std::vector<StampedPose> SlamNode::trajectoryToSave() {
  std::lock_guard<std::mutex> lock(state_mutex_);
  return processor_.mapper().trajectory();
}

// --- main thread ---

bool SlamNode::saveStateService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  const std::string path = stateFilePath(params_);
  SlamState state;
  {
    // Captured under the lock (a last search and optimisation, as ~save_map
    // does); written without it, so that scans do not wait for the disk.
    std::lock_guard<std::mutex> lock(state_mutex_);
    state = processor_.mapper().captureState();
    std::lock_guard<std::mutex> pose(pose_mutex_);
    map_to_odom_ = processor_.mapToOdom();
  }
  res.success = writeState(state, path, &res.message);
  if (res.success)
    ROS_INFO("minor: %s", res.message.c_str());
  else
    ROS_ERROR("minor: ~save_state failed: %s", res.message.c_str());
  return true;
}

void SlamNode::publishTransform() {
  geometry_msgs::TransformStamped t;
  bool with_odom;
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
  t.child_frame_id = with_odom ? params_.odom_frame : receiver_->baseFrame();
  tf_broadcaster_.sendTransform(t);
}

void SlamNode::onWallTick(const ros::WallTimerEvent&) {
  const ros::Time now = ros::Time::now();
  const ros::WallTime wall = ros::WallTime::now();
  // Throttled on wall time: ROS_*_THROTTLE counts ROS time, which stands still here.
  if (ros::Time::isSimTime() && now.isZero() && (wall - start_wall_).toSec() > kStartupGrace &&
      (warned_no_clock_.isZero() || (wall - warned_no_clock_).toSec() >= 10.0)) {
    warned_no_clock_ = wall;
    ROS_WARN(
        "minor: use_sim_time is true but no /clock has arrived: nothing is mapped or published "
        "until one does (rosbag play --clock, or use_sim_time false)");
  }
  // The clock went back (a bag played again): the next older scan starts a new map.
  if (!last_now_.isZero() && now + ros::Duration(kClockJumpBack) < last_now_) {
    std::lock_guard<std::mutex> lock(state_mutex_);
    processor_.noteClockJump();
    std::lock_guard<std::mutex> pose(pose_mutex_);
    last_tf_stamp_ = ros::Time();
  }
  last_now_ = now;
  diagnostics_->update();
}

bool SlamNode::resetService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  receiver_->clearReady();
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    processor_.reset();
    latency_.clear();
    std::lock_guard<std::mutex> pose(pose_mutex_);
    map_to_odom_ = Pose2D();
  }
  map_publisher_->markChanged();
  res.success = true;
  res.message = "map and particles reset";
  ROS_INFO("minor: reset");
  return true;
}

bool SlamNode::pauseService(std_srvs::SetBool::Request& req, std_srvs::SetBool::Response& res) {
  receiver_->setPaused(req.data);
  res.success = true;
  res.message = req.data ? "paused: scans are ignored" : "running";
  ROS_INFO("minor: %s", res.message.c_str());
  return true;
}

NodeSnapshot SlamNode::snapshot() {
  NodeSnapshot s;
  s.receiver = receiver_->counts();
  s.map = map_publisher_->stats();
  s.no_clock = ros::Time::isSimTime() && ros::Time::now().isZero();
  s.paused = receiver_->paused();
  s.loop_enabled = params_.slam.loop.enabled;
  std::lock_guard<std::mutex> lock(state_mutex_);
  const ParticleFilter& pf = processor_.filter();
  s.scans = processor_.counts();
  s.proc_mean = proc_count_ ? proc_time_sum_ / proc_count_ : 0.0;
  s.proc_max = proc_time_max_;
  s.proc_p50 = proc_times_.quantile(0.5);
  s.proc_p99 = proc_times_.quantile(0.99);
  s.latency_p50 = latency_.quantile(0.5);
  s.latency_p90 = latency_.quantile(0.9);
  s.latency_p99 = latency_.quantile(0.99);
  s.latency_max = latency_.quantile(1.0);
  s.neff = pf.neff();
  s.particles = pf.particles().size();
  for (const Particle& p : pf.particles())
    s.tiles += p.map.tileCount();
  s.tile_bytes = s.tiles * sizeof(Tile);
  s.using_odom = processor_.usingOdom();
  s.base_frame = processor_.params().base_frame;
  s.loops = processor_.mapper().loopStats();
  s.loop_late = processor_.mapper().loopLate();
  return s;
}

}  // namespace minor
