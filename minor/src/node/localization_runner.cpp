#include "localization_runner.h"

#include <ctime>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <deque>
#include <iostream>
#include <set>
#include <sstream>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include "bag_player.h"
#include "map_files.h"
#include "minor/atomic_file.h"
#include "msg_conversion.h"
#include "offline_runner.h"
#include "scan_processor.h"

namespace minor {

namespace {

constexpr size_t kMessagesPerCause = 5;  // printed per cause, then only counted

double cpuSeconds() {
  return static_cast<double>(std::clock()) / CLOCKS_PER_SEC;
}

// "x,y,yaw" in metres and radians.
bool parsePose(const std::string& text, Pose2D* pose) {
  std::stringstream in(text);
  double v[3];
  char sep;
  if (!(in >> v[0] >> sep) || sep != ',' || !(in >> v[1] >> sep) || sep != ',' || !(in >> v[2]))
    return false;
  in >> std::ws;
  if (!in.eof() || !std::isfinite(v[0]) || !std::isfinite(v[1]) || !std::isfinite(v[2]))
    return false;
  *pose = Pose2D(v[0], v[1], normalizeAngle(v[2]));
  return true;
}

}  // namespace

LocalizationRunner::LocalizationRunner(const NodeParams& params, const FixedMap& map,
                                       const std::optional<Pose2D>& initial_pose)
    : params_(params), map_(map), initial_pose_(initial_pose), tf_(ros::Duration(3600.0)) {}

LocalizationRunner::~LocalizationRunner() = default;

void LocalizationRunner::processScan(const sensor_msgs::LaserScan& scan) {
  ++counts_.scans;
  if (!localizer_) {
    std::string note;
    if (const auto parent =
            baseFrameFallback(tf_, params_.base_frame, scan.header.frame_id, &note)) {
      std::cerr << "slam_offline: " << note << "\n";
      params_.base_frame = *parent;
    }
    localizer_ = std::make_unique<Localizer>(map_.grid, localizerOptions(params_.slam));
    if (initial_pose_)
      localizer_->setInitialPose(*initial_pose_);
  }
  const double t = scan.header.stamp.toSec();
  if (counts_.first_stamp < 0)
    counts_.first_stamp = t;
  counts_.last_stamp = t;
  if (scan.header.stamp.isZero() || t <= last_stamp_) {
    ++counts_.rejected;
    if (counts_.rejected <= kMessagesPerCause)
      std::cerr << "slam_offline: scan at " << t << " s is out of order or unstamped; skipped\n";
    return;
  }
  Pose2D odom;
  geometry_msgs::TransformStamped base_to_laser;
  try {
    base_to_laser =
        tf_.lookupTransform(params_.base_frame, scan.header.frame_id, scan.header.stamp);
    odom = poseFromTransform(
        tf_.lookupTransform(params_.odom_frame, params_.base_frame, scan.header.stamp).transform);
  } catch (const tf2::TransformException& e) {
    if (++counts_.no_tf <= kMessagesPerCause)
      std::cerr << "slam_offline: no transform at " << t << " s: " << e.what() << "\n";
    return;
  }
  ScanPoints points;
  // Deskewed as mapping deskews (the live node does the same).
  const ScanStatus status = convertScan(
      fromMsg(scan), mountFromTransform(base_to_laser.transform), params_.slam.scan, &points,
      sweepMotion(scan, tf_, params_.odom_frame, params_.base_frame, odom, params_.slam));
  if (status != ScanStatus::kOk) {
    if (++counts_.rejected <= kMessagesPerCause)
      std::cerr << "slam_offline: scan rejected: " << toString(status) << "\n";
    return;
  }
  last_stamp_ = t;
  const LocalizationUpdate u = localizer_->addScan(points, t, odom);
  if (u.updated)
    ++counts_.updates;
  // The first searches and every loss, so that a run that takes long to
  // localize says why.
  if (u.searched && ++counts_.searches_told <= kMessagesPerCause)
    std::fprintf(stderr,
                 "slam_offline: global search at %.3f s: %s (fit %.3f at %.2f, %.2f, %.2f; second "
                 "%.3f at %.2f, %.2f; %d points of %d scans)\n",
                 t, toString(u.search.status), u.search.score, u.search.pose.x, u.search.pose.y,
                 u.search.pose.theta, u.search.second_score, u.search.second.x, u.search.second.y,
                 u.search.points, u.search.scans);
  if (u.searched && counts_.searches_told <= kMessagesPerCause)
    std::fprintf(stderr, "slam_offline:   %d places kept\n", u.hypotheses);
  if (u.became_lost) {
    std::fprintf(stderr, "slam_offline: lost at %.3f s (match %.2f)\n", t, u.quality.match);
    counts_.searches_told = 0;  // the searches of every loss are told too
  }
  if (u.relocalized) {
    std::fprintf(stderr, "slam_offline: localized at %.3f s at (%.2f, %.2f, %.2f)\n", t, u.pose.x,
                 u.pose.y, u.pose.theta);
    counts_.relocalized_at.push_back(t);
  }
  if (!u.has_pose)
    return;
  if (u.relocalized && counts_.localized_at < 0.0)
    counts_.localized_at = t;
  if (last_map_to_odom_ && !u.relocalized) {
    const Pose2D& a = *last_map_to_odom_;
    counts_.max_step_xy =
        std::max(counts_.max_step_xy, std::hypot(u.map_to_odom.x - a.x, u.map_to_odom.y - a.y));
    counts_.max_step_theta =
        std::max(counts_.max_step_theta, std::abs(normalizeAngle(u.map_to_odom.theta - a.theta)));
  }
  last_map_to_odom_ = u.map_to_odom;
  ++counts_.localized;
  trajectory_.push_back({t, u.pose});
}

bool LocalizationRunner::play(const std::vector<std::string>& bags, const std::string& scan_topic,
                              std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  const double cpu0 = cpuSeconds();
  BagPlayer player(&tf_);
  for (const std::string& path : bags)
    if (!player.play(
            path, scan_topic, [this](const sensor_msgs::LaserScan& scan) { processScan(scan); },
            error))
      return false;
  wall_time_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  cpu_time_ = cpuSeconds() - cpu0;
  return true;
}

bool LocalizationRunner::writeOutputs(const std::string& out_dir, std::string* summary_text,
                                      std::string* error) const {
  if (!writeFileAtomically(out_dir + "/trajectory.csv", formatTrajectoryCsv(trajectory_), error))
    return false;
  const LocalizationCounts& c = counts_;
  const double duration = c.last_stamp - c.first_stamp;
  const double wall = std::max(wall_time_, 1e-9);
  char summary[2048];
  std::snprintf(
      summary, sizeof(summary),
      "mode: localization\nmap_source: %s\nscans: %zu\nscans_localized: %zu\nscans_rejected: %zu\n"
      "scans_without_tf: %zu\nfilter_updates: %zu\nparticles: %d\n"
      "localized_at_s: %.6f\nlocalized_after_s: %.3f\nlost_count: %zu\nrelocalizations: %zu\n"
      "global_searches: %zu\nmax_map_odom_step_m: %.4f\nmax_map_odom_step_rad: %.4f\n"
      "wall_time_s: %.3f\ncpu_time_s: %.3f\ndata_duration_s: %.3f\nreal_time_factor: %.1f\n"
      "peak_rss_mb: %.1f\n",
      map_.source.c_str(), c.scans, c.localized, c.rejected, c.no_tf, c.updates,
      localizer_ ? localizer_->options().particles : 0, c.localized_at,
      c.localized_at >= 0.0 ? c.localized_at - c.first_stamp : -1.0,
      localizer_ ? localizer_->lostCount() : 0, localizer_ ? localizer_->relocalizations() : 0,
      localizer_ ? localizer_->globalSearches() : 0, c.max_step_xy, c.max_step_theta, wall_time_,
      cpu_time_, duration, duration / wall, peakRssMb());
  // The stamps at which the pose was (re)seeded, to check each against a reference.
  std::string text = summary;
  text += "relocalized_at_s: [";
  for (size_t k = 0; k < c.relocalized_at.size(); ++k) {
    char stamp[32];
    std::snprintf(stamp, sizeof(stamp), "%s%.6f", k ? ", " : "", c.relocalized_at[k]);
    text += stamp;
  }
  text += "]\n";
  if (!writeFileAtomically(out_dir + "/summary.yaml", text, error))
    return false;
  *summary_text = text;
  return true;
}

int runOfflineLocalization(const NodeParams& params, const std::string& map_yaml,
                           const std::string& initial_pose, const std::vector<std::string>& bags,
                           const std::string& scan_topic, const std::string& out_dir) {
  std::optional<Pose2D> start;
  if (!initial_pose.empty()) {
    Pose2D p;
    if (!parsePose(initial_pose, &p)) {
      std::cerr << "slam_offline: --initial-pose needs X,Y,YAW (m, m, rad), not '" << initial_pose
                << "'\n";
      return 2;
    }
    start = p;
  }
  FixedMap map;
  std::string error;
  FixedMapOptions options;
  options.hole_width = params.slam.map.hole_width;
  if (!loadFixedMap(expandHome(map_yaml), options, &map, &error)) {
    std::cerr << "slam_offline: cannot use the map: " << error << "\n";
    return 2;
  }
  if (std::abs(map.grid.resolution() - params.slam.resolution) > 1e-9)
    std::cerr << "slam_offline: note: the map's resolution (" << map.grid.resolution()
              << " m) is used, not the parameter's (" << params.slam.resolution << " m)\n";
  if (!prepareOutputFolder(out_dir, &error)) {
    std::cerr << "slam_offline: " << error << "\n";
    return 2;
  }
  LocalizationRunner runner(params, map, start);
  if (!runner.play(bags, scan_topic, &error)) {
    std::cerr << "slam_offline: " << error << "\n";
    return 2;
  }
  if (runner.counts().localized == 0) {
    std::cerr << "slam_offline: the robot was never localized (" << runner.counts().scans
              << " scans read, " << runner.counts().no_tf << " without tf, "
              << runner.counts().rejected << " rejected)\n";
  }
  std::string summary;
  if (!runner.writeOutputs(out_dir, &summary, &error)) {
    std::cerr << "slam_offline: " << error << "\n";
    return 4;
  }
  std::cout << summary;
  return runner.counts().localized == 0 ? 3 : 0;
}

}  // namespace minor
