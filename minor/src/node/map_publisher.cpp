#include "map_publisher.h"

#include <nav_msgs/MapMetaData.h>
#include <nav_msgs/Path.h>

#include "map_files.h"
#include "minor/atomic_file.h"
#include "msg_conversion.h"

namespace minor {

MapPublisher::MapPublisher(ros::NodeHandle nh, ros::NodeHandle pnh, const Options& options,
                           MapSource& source)
    : options_(options), source_(source), renderer_(options.resolution, options.render) {
  nh.setCallbackQueue(&queue_);
  pnh.setCallbackQueue(&queue_);
  // The connect callbacks run on this queue: a first subscriber gets what changed.
  const auto connect = [this](const ros::SingleSubscriberPublisher& s) { onSubscriber(s); };
  map_pub_ = nh.advertise<nav_msgs::OccupancyGrid>("map", 1, connect, {}, {}, true);
  metadata_pub_ = nh.advertise<nav_msgs::MapMetaData>("map_metadata", 1, connect, {}, {}, true);
  trajectory_pub_ = nh.advertise<nav_msgs::Path>("trajectory", 1, connect, {}, {}, true);
  if (options_.loop_graph)
    graph_pub_ =
        nh.advertise<visualization_msgs::MarkerArray>("loop_graph", 1, connect, {}, {}, true);
  timer_ =
      nh.createWallTimer(ros::WallDuration(options_.update_interval), &MapPublisher::onTimer, this);
  dynamic_map_srv_ = nh.advertiseService("dynamic_map", &MapPublisher::dynamicMap, this);
  save_srv_ = pnh.advertiseService("save_map", &MapPublisher::saveMapService, this);
  save_trajectory_srv_ =
      pnh.advertiseService("save_trajectory", &MapPublisher::saveTrajectoryService, this);
  queue_thread_ = std::make_unique<QueueThread>(&queue_);
}

MapPublisher::~MapPublisher() {
  stop();
}

void MapPublisher::stop() {
  queue_thread_->stop();
}

MapUpdateStats MapPublisher::stats() {
  std::lock_guard<std::mutex> lock(stats_mutex_);
  MapUpdateStats s = stats_;
  s.p50 = update_times_.quantile(0.5);
  s.max = update_times_.quantile(1.0);
  return s;
}

void MapPublisher::onTimer(const ros::WallTimerEvent&) {
  publishDirty();
}

void MapPublisher::onSubscriber(const ros::SingleSubscriberPublisher&) {
  publishDirty();
}

void MapPublisher::publishDirty() {
  if (changed_.exchange(false))
    map_dirty_ = trajectory_dirty_ = graph_dirty_ = true;
  // Nobody listening: nothing drawn. The flags stay until someone does.
  if (map_dirty_ && (map_pub_.getNumSubscribers() > 0 || metadata_pub_.getNumSubscribers() > 0))
    publishMap();
  if (trajectory_dirty_ && trajectory_pub_.getNumSubscribers() > 0)
    publishTrajectory();
  if (graph_dirty_ && graph_pub_ && graph_pub_.getNumSubscribers() > 0)
    publishGraph();
}

void MapPublisher::header(nav_msgs::OccupancyGrid* map) const {
  map->header.frame_id = options_.map_frame;
  map->header.stamp = ros::Time::now();
  map->info.map_load_time = map->header.stamp;
}

void MapPublisher::publishMap() {
  map_dirty_ = false;
  const ros::WallTime start = ros::WallTime::now();
  renderer_.sync(source_.mapScans());
  nav_msgs::OccupancyGrid map;
  header(&map);
  // The image is the message's cells: lent to it for the publish, not copied.
  toOccupancyGrid(renderer_.image(), &map, false);
  map.data.swap(renderer_.imageCells());
  map_pub_.publish(map);
  map.data.swap(renderer_.imageCells());
  metadata_pub_.publish(map.info);
  std::lock_guard<std::mutex> lock(stats_mutex_);
  stats_.last = (ros::WallTime::now() - start).toSec();
  update_times_.add(stats_.last);
  ++stats_.renders;
}

void MapPublisher::publishTrajectory() {
  trajectory_dirty_ = false;
  nav_msgs::Path path;
  path.header.frame_id = options_.map_frame;
  path.header.stamp = ros::Time::now();
  const std::vector<StampedPose> poses = source_.path();
  path.poses.reserve(poses.size());
  for (const StampedPose& sp : poses) {
    geometry_msgs::PoseStamped ps;
    ps.header.frame_id = options_.map_frame;
    ps.header.stamp.fromSec(sp.stamp);
    ps.pose = toPose(sp.pose);
    path.poses.push_back(ps);
  }
  trajectory_pub_.publish(path);
}

void MapPublisher::publishGraph() {
  graph_dirty_ = false;
  const std::vector<PosedScan> scans = source_.mapScans();
  std::vector<Pose2D> nodes(scans.size());
  for (size_t i = 0; i < scans.size(); ++i)
    nodes[i] = scans[i].pose;
  visualization_msgs::MarkerArray markers;
  toGraphMarkers(nodes, source_.closures(), options_.map_frame, ros::Time::now(), &markers);
  graph_pub_.publish(markers);
}

bool MapPublisher::saveMap(std::string* message) {
  OccupancyGrid grid;
  if (!source_.mapToSave(&grid, message))
    return false;
  // What was saved changed what is drawn (a last optimisation): sent to whoever
  // listens before the caller hears the map is saved.
  changed_ = true;
  renderer_.sync(source_.mapScans());
  if (ros::ok())
    publishDirty();
  std::vector<std::pair<double, double>> path;
  for (const PosedScan& s : renderer_.cast())
    path.emplace_back(s.pose.x, s.pose.y);
  // Streamed from the tiles over the cells reached (/map has slack around them).
  OccupancyRows rows = occupancyRows(renderer_.grid());
  // The map frame is the base's pose at the first processed scan: its stamp lets a
  // scorer place the map in the world from a recorded ground truth.
  const std::vector<StampedPose> poses = source_.path();
  if (!poses.empty())
    rows.first_scan_stamp = poses.front().stamp;
  return saveMapFiles(rows, grid, options_.map_file, path, message);
}

bool MapPublisher::saveTrajectory(std::string* message) {
  const std::vector<StampedPose> traj = source_.trajectoryToSave();
  if (traj.empty()) {
    *message = "no trajectory yet: no scan has been processed";
    return false;
  }
  const std::string path = expandHome(options_.map_file) + "_trajectory.csv";
  if (!writeFileAtomically(path, formatTrajectoryCsv(traj), message))
    return false;
  *message = "trajectory of " + std::to_string(traj.size()) + " scans saved to " + path;
  return true;
}

bool MapPublisher::saveAll(std::string* message) {
  std::string map_message, traj_message;
  bool ok = saveMap(&map_message);
  // The trajectory goes with the map, so that the two can be scored together.
  if (ok && !saveTrajectory(&traj_message))
    ok = false;
  *message =
      ok ? map_message + "; " + traj_message : (traj_message.empty() ? map_message : traj_message);
  return ok;
}

bool MapPublisher::dynamicMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res) {
  renderer_.sync(source_.mapScans());
  header(&res.map);
  toOccupancyGrid(renderer_.image(), &res.map);
  return true;
}

bool MapPublisher::saveMapService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res) {
  res.success = saveAll(&res.message);
  if (res.success)
    ROS_INFO("minor: %s", res.message.c_str());
  else
    ROS_ERROR("minor: ~save_map failed: %s", res.message.c_str());
  return true;
}

bool MapPublisher::saveTrajectoryService(std_srvs::Trigger::Request&,
                                         std_srvs::Trigger::Response& res) {
  res.success = saveTrajectory(&res.message);
  if (res.success)
    ROS_INFO("minor: %s", res.message.c_str());
  else
    ROS_ERROR("minor: ~save_trajectory failed: %s", res.message.c_str());
  return true;
}

}  // namespace minor
