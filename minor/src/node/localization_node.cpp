#include "localization_node.h"

#include <cmath>

#include <diagnostic_msgs/DiagnosticStatus.h>
#include <diagnostic_msgs/KeyValue.h>
#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/TransformStamped.h>
#include <nav_msgs/OccupancyGrid.h>
#include <tf2/exceptions.h>

#include "msg_conversion.h"
#include "scan_processor.h"

namespace minor {

namespace {

ScanReceiver::Options receiverOptions(const NodeParams& p) {
  ScanReceiver::Options o;
  o.base_frame = p.base_frame;
  o.odom_frame = p.odom_frame;
  o.use_odom = true;  // localization needs odometry between scans
  o.odom_wait = p.odom_wait;
  o.queue_size = static_cast<size_t>(p.scan_queue_size);
  o.wait.max_age = p.tf_wait_max_age;
  o.wait.tolerance = p.tf_wait_tolerance;
  return o;
}

diagnostic_msgs::KeyValue keyValue(const std::string& key, double value) {
  diagnostic_msgs::KeyValue kv;
  kv.key = key;
  char buf[64];
  std::snprintf(buf, sizeof(buf), "%.4g", value);
  kv.value = buf;
  return kv;
}

}  // namespace

LocalizationNode::LocalizationNode(ros::NodeHandle nh, ros::NodeHandle pnh, const NodeParams& node,
                                   const LocalizationParams& params, FixedMap map)
    : nh_(nh),
      pnh_(pnh),
      node_(node),
      params_(params),
      map_(std::move(map)),
      tf_buffer_(ros::Duration(30.0)),
      diagnostics_(nh, pnh) {
  base_frame_ = node_.base_frame;
  LocalizerOptions options = params_.localizer;
  options.background_search = true;  // on searcher_, not on the processing thread
  localizer_ = std::make_unique<Localizer>(map_.grid, options);
  if (params_.hasInitialPose())
    localizer_->setInitialPose(
        Pose2D(params_.initial_pose_x, params_.initial_pose_y, params_.initial_pose_a));

  // The map, served once and latched: there is no map_server.
  map_pub_ = nh_.advertise<nav_msgs::OccupancyGrid>("map", 1, true);
  nav_msgs::OccupancyGrid grid;
  toOccupancyGrid(map_.occupancy, &grid);
  grid.header.frame_id = node_.map_frame;
  grid.header.stamp = ros::Time::now();
  grid.info.map_load_time = grid.header.stamp;
  map_pub_.publish(grid);

  pose_pub_ = nh_.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 5);
  particles_pub_ = nh_.advertise<geometry_msgs::PoseArray>("particles", 2);
  quality_pub_ = nh_.advertise<diagnostic_msgs::DiagnosticStatus>("localization_quality", 5);
  initial_pose_sub_ = nh_.subscribe("initialpose", 2, &LocalizationNode::onInitialPose, this);
  global_srv_ = nh_.advertiseService("global_localization",
                                     &LocalizationNode::globalLocalizationService, this);
  pause_srv_ = pnh_.advertiseService("pause", &LocalizationNode::pauseService, this);
  diagnostics_.setHardwareID("none");
  diagnostics_.add("localization", this, &LocalizationNode::diagnose);
  diag_timer_ = nh_.createWallTimer(ros::WallDuration(1.0),
                                    [this](const ros::WallTimerEvent&) { diagnostics_.update(); });
  receiver_ = std::make_unique<ScanReceiver>(nh_, tf_buffer_, receiverOptions(node_),
                                             [this](const std::string& base) {
                                               std::lock_guard<std::mutex> lock(state_mutex_);
                                               base_frame_ = base;
                                             });
  worker_ = std::thread([this] { processLoop(); });
  searcher_ = std::thread([this] { searchLoop(); });
  tf_thread_ = std::make_unique<PeriodicThread>(node_.transform_publish_period,
                                                [this] { publishTransform(); });
  ROS_INFO("minor: localizing in %s (%d x %d cells of %.3f m, from the %s), %s",
           params_.map.c_str(), map_.occupancy.width, map_.occupancy.height,
           map_.occupancy.resolution, map_.source == "minorgrid" ? "lossless grid" : "image",
           params_.hasInitialPose() ? "from the initial pose given" : "no initial pose: searching");
}

LocalizationNode::~LocalizationNode() {
  tf_thread_->stop();
  receiver_->stop();
  if (worker_.joinable())
    worker_.join();
  {
    std::lock_guard<std::mutex> lock(search_mutex_);
    stopping_ = true;
  }
  search_wake_.notify_all();
  if (searcher_.joinable())
    searcher_.join();
}

void LocalizationNode::searchLoop() {
  for (;;) {
    SearchRequest request;
    {
      std::unique_lock<std::mutex> lock(search_mutex_);
      search_wake_.wait(lock, [this] { return stopping_ || search_; });
      if (stopping_)
        return;
      request = std::move(*search_);
      search_.reset();
    }
    // The job owns its points and reads only immutable grids: no lock held.
    const GlobalResult result = request.job.run();
    std::lock_guard<std::mutex> lock(state_mutex_);
    localizer_->addSearchResult(request.id, result);
  }
}

void LocalizationNode::processLoop() {
  sensor_msgs::LaserScan::ConstPtr scan;
  while (receiver_->next(&scan))
    handleScan(*scan);
}

void LocalizationNode::handleScan(const sensor_msgs::LaserScan& scan) {
  LocalizationUpdate u;
  {
    std::lock_guard<std::mutex> lock(state_mutex_);
    ++scans_;
    Pose2D odom;
    geometry_msgs::TransformStamped base_to_laser;
    try {
      base_to_laser =
          tf_buffer_.lookupTransform(base_frame_, scan.header.frame_id, scan.header.stamp);
      odom = poseFromTransform(
          tf_buffer_.lookupTransform(node_.odom_frame, base_frame_, scan.header.stamp).transform);
    } catch (const tf2::TransformException& e) {
      ++no_tf_;
      ROS_WARN_THROTTLE(5.0, "minor: no transform for the scan at %.3f: %s",
                        scan.header.stamp.toSec(), e.what());
      return;
    }
    ScanPoints points;
    // Deskewed as mapping deskews: a robot turning at 1.5 rad/s turns 0.3 rad in an
    // LDS-01 sweep, which the matcher would otherwise read as a heading error.
    const ScanStatus status = convertScan(
        fromMsg(scan), mountFromTransform(base_to_laser.transform), node_.slam.scan, &points,
        sweepMotion(scan, tf_buffer_, node_.odom_frame, base_frame_, odom, node_.slam));
    if (status != ScanStatus::kOk) {
      ++rejected_;
      ROS_WARN_THROTTLE(5.0, "minor: scan rejected: %s (frame '%s', %zu ranges); skipped",
                        toString(status), scan.header.frame_id.c_str(), scan.ranges.size());
      return;
    }
    u = localizer_->addScan(points, scan.header.stamp.toSec(), odom);
    last_ = u;
    if (std::optional<SearchRequest> request = localizer_->takeSearchRequest()) {
      {
        std::lock_guard<std::mutex> search_lock(search_mutex_);
        search_ = std::move(request);
      }
      search_wake_.notify_one();
    }
    if (u.updated || u.relocalized) {
      geometry_msgs::PoseArray cloud;
      cloud.header.frame_id = node_.map_frame;
      cloud.header.stamp = scan.header.stamp;
      for (const Pose2D& p : localizer_->particlePoses())
        cloud.poses.push_back(toPose(p));
      particles_pub_.publish(cloud);
    }
  }
  if (u.searched && u.search.status == GlobalResult::Status::kAmbiguous)
    ROS_INFO_THROTTLE(5.0,
                      "minor: global search ambiguous: (%.2f, %.2f) and (%.2f, %.2f) fit alike; "
                      "still searching",
                      u.search.pose.x, u.search.pose.y, u.search.second.x, u.search.second.y);
  if (u.relocalized)
    ROS_INFO("minor: localized at (%.3f, %.3f, %.3f)%s", u.pose.x, u.pose.y, u.pose.theta,
             u.verified ? " by the global search" : " from the initial pose");
  if (u.became_lost)
    ROS_WARN("minor: lost (the scans have not matched the map for %.1f s): searching the map",
             params_.localizer.quality.lost_after);
  publishResult(u, scan.header.stamp);
}

void LocalizationNode::publishResult(const LocalizationUpdate& u, const ros::Time& stamp) {
  diagnostic_msgs::DiagnosticStatus q;
  q.name = "minor: localization";
  q.level = u.state == LocalizerState::kTracking ? diagnostic_msgs::DiagnosticStatus::OK
                                                 : diagnostic_msgs::DiagnosticStatus::WARN;
  q.message = toString(u.state);
  q.values = {keyValue("quality", u.quality.score), keyValue("match", u.quality.match),
              keyValue("spread_xy", u.quality.spread_xy),
              keyValue("spread_theta", u.quality.spread_theta)};
  quality_pub_.publish(q);
  if (!u.has_pose)
    return;  // searching: no pose at all, and map->odom not published yet
  {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    map_to_odom_ = u.map_to_odom;
  }
  geometry_msgs::PoseWithCovarianceStamped msg;
  msg.header.frame_id = node_.map_frame;
  msg.header.stamp = stamp;
  msg.pose.pose = toPose(u.pose);
  // ROS order: x, y, z, roll, pitch, yaw.
  const int idx[3] = {0, 1, 5};
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      msg.pose.covariance[static_cast<size_t>(idx[r] * 6 + idx[c])] =
          u.covariance[static_cast<size_t>(r * 3 + c)];
  if (u.state == LocalizerState::kLost) {
    // Not a confident pose: a consumer reading the covariance sees "anywhere".
    msg.pose.covariance[0] = msg.pose.covariance[7] = params_.lost_variance;
    msg.pose.covariance[35] = kPi * kPi;
  }
  pose_pub_.publish(msg);
}

void LocalizationNode::onInitialPose(
    const geometry_msgs::PoseWithCovarianceStamped::ConstPtr& msg) {
  if (!msg->header.frame_id.empty() && msg->header.frame_id != node_.map_frame) {
    ROS_WARN("minor: initialpose in frame '%s' ignored: it must be in '%s'",
             msg->header.frame_id.c_str(), node_.map_frame.c_str());
    return;
  }
  geometry_msgs::Transform t;
  t.translation.x = msg->pose.pose.position.x;
  t.translation.y = msg->pose.pose.position.y;
  t.rotation = msg->pose.pose.orientation;
  const Pose2D p = poseFromTransform(t);
  if (!std::isfinite(p.x) || !std::isfinite(p.y) || !std::isfinite(p.theta)) {
    ROS_WARN("minor: initialpose with non-finite values ignored");
    return;
  }
  const double sxy =
      std::sqrt(std::max(0.0, 0.5 * (msg->pose.covariance[0] + msg->pose.covariance[7])));
  const double sa = std::sqrt(std::max(0.0, msg->pose.covariance[35]));
  std::lock_guard<std::mutex> lock(state_mutex_);
  // rviz sends 0.25 m and 0.26 rad; a tighter spread is taken from the parameters.
  localizer_->setInitialPose(p, sxy > 0.0 ? std::min(sxy, 0.5) : -1.0,
                             sa > 0.0 ? std::min(sa, 0.5) : -1.0);
  ROS_INFO("minor: initial pose (%.3f, %.3f, %.3f) given: the next scan re-seeds the particles",
           p.x, p.y, p.theta);
}

bool LocalizationNode::globalLocalizationService(std_srvs::Empty::Request&,
                                                 std_srvs::Empty::Response&) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  localizer_->startGlobalLocalization();
  ROS_INFO("minor: global localization requested: searching the whole map");
  return true;
}

bool LocalizationNode::pauseService(std_srvs::SetBool::Request& req,
                                    std_srvs::SetBool::Response& res) {
  receiver_->setPaused(req.data);
  res.success = true;
  res.message = req.data ? "paused: scans are dropped" : "resumed";
  return true;
}

void LocalizationNode::publishTransform() {
  geometry_msgs::TransformStamped t;
  {
    std::lock_guard<std::mutex> lock(pose_mutex_);
    if (!map_to_odom_)
      return;  // not localized yet: no map->odom rather than a made-up one
    t.transform = toTransform(*map_to_odom_);
    t.header.stamp = ros::Time::now() + ros::Duration(node_.transform_tolerance);
    if (t.header.stamp <= last_tf_stamp_)
      return;
    last_tf_stamp_ = t.header.stamp;
  }
  t.header.frame_id = node_.map_frame;
  t.child_frame_id = node_.odom_frame;
  tf_broadcaster_.sendTransform(t);
}

void LocalizationNode::diagnose(diagnostic_updater::DiagnosticStatusWrapper& status) {
  std::lock_guard<std::mutex> lock(state_mutex_);
  const LocalizerState state = localizer_->state();
  if (state == LocalizerState::kTracking)
    status.summary(diagnostic_msgs::DiagnosticStatus::OK, "localized");
  else if (state == LocalizerState::kLost)
    status.summary(diagnostic_msgs::DiagnosticStatus::ERROR, "lost: searching the map");
  else
    status.summary(diagnostic_msgs::DiagnosticStatus::WARN, "not localized yet: searching the map");
  status.add("state", toString(state));
  status.add("quality", last_.quality.score);
  status.add("match", last_.quality.match);
  status.add("spread_xy_m", last_.quality.spread_xy);
  status.add("lost_count", localizer_->lostCount());
  status.add("relocalizations", localizer_->relocalizations());
  status.add("global_searches", localizer_->globalSearches());
  status.add("scans", scans_);
  status.add("scans_without_tf", no_tf_);
  status.add("scans_rejected", rejected_);
  // Scans the receiver did not hand on: a search must never be why.
  const ReceiverCounts rc = receiver_->counts();
  status.add("scans_received", rc.received);
  status.add("scans_dropped_queue_full", rc.queue_full);
  status.add("scans_lost_upstream", rc.lost_upstream);
  status.add("scans_dropped_tf_wait", rc.tf_wait.total());
  status.add("search_in_flight", localizer_->searchInFlight());
  status.add("places_kept", localizer_->hypotheses().hypotheses().size());
  status.add("paused", receiver_->paused());
}

}  // namespace minor
