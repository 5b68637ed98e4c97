#include "offline_runner.h"

#include <sys/resource.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <deque>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <set>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include "map_files.h"

namespace minor {

namespace {

constexpr size_t kMessagesPerCause = 5;  // printed per cause, then only counted

}  // namespace

// getrusage's ru_maxrss is not used: on Linux it keeps the parent's peak across
// fork and exec, so a run started from a large process (a Python benchmark)
// would report that process's size.
double peakRssMb() {
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line))
    if (line.rfind("VmHWM:", 0) == 0)
      return std::atof(line.c_str() + 6) / 1024.0;  // kB
  struct rusage ru;
  getrusage(RUSAGE_SELF, &ru);
  return ru.ru_maxrss / 1024.0;
}

OfflineRunner::OfflineRunner(const NodeParams& params)
    : params_(params), tf_(ros::Duration(3600.0)) {}

OfflineRunner::~OfflineRunner() = default;

void OfflineRunner::processScan(const sensor_msgs::LaserScan& scan) {
  if (!processor_) {
    // Bags name their base frame as they like: follow the laser's parent when
    // the configured base frame is not in the tree.
    if (!tf_._frameExists(params_.base_frame)) {
      std::string parent;
      if (tf_._getParent(scan.header.frame_id, ros::Time(0), parent) && !parent.empty()) {
        std::cerr << "slam_offline: base_frame '" << params_.base_frame
                  << "' is not in the bag's tf; using '" << parent
                  << "', the scan frame's parent\n";
        params_.base_frame = parent;
      }
    }
    processor_ = std::make_unique<ScanProcessor>(params_);
  }
  ++counts_.scans;
  const double t = scan.header.stamp.toSec();
  if (counts_.first_stamp < 0)
    counts_.first_stamp = t;
  counts_.last_stamp = t;
  switch (processor_->process(scan, tf_)) {
    case ScanProcessor::Outcome::kProcessed:
      ++counts_.processed;
      if (processor_->mapper().lastUpdate().resampled)
        ++counts_.resamplings;
      counts_.mutations += static_cast<size_t>(processor_->mapper().lastUpdate().iterations);
      break;
    case ScanProcessor::Outcome::kRejected:
      if (++counts_.rejected <= kMessagesPerCause)
        std::cerr << "slam_offline: " << processor_->message() << "\n";
      break;
    case ScanProcessor::Outcome::kNoTransform:
      if (++counts_.no_tf <= kMessagesPerCause)
        std::cerr << "slam_offline: " << processor_->message() << "\n";
      break;
    case ScanProcessor::Outcome::kTimeJump:
      std::cerr << "slam_offline: " << processor_->message() << "\n";
      counts_.processed = 1;
      break;
    default:
      break;
  }
}

bool OfflineRunner::playBag(const std::string& path, const std::string& scan_topic,
                            std::string* error) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    *error = "cannot read bag " + path + ": " + e.what();
    return false;
  }
  std::set<std::string> topics;
  {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      topics.insert(c->topic);
  }
  if (!topics.count(scan_topic) || (!topics.count("/tf") && !topics.count("/tf_static"))) {
    *error = path + " lacks the expected topics (" + scan_topic +
             " of sensor_msgs/LaserScan and /tf or /tf_static); it has:";
    for (const auto& t : topics)
      *error += " " + t;
    return false;
  }
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending;
  double latest_tf = -1.0;
  rosbag::View view(bag, rosbag::TopicQuery({scan_topic, "/tf", "/tf_static"}));
  for (const rosbag::MessageInstance& m : view) {
    if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg)
        continue;
      const bool is_static = m.getTopic() == "/tf_static";
      for (const auto& t : msg->transforms) {
        try {
          tf_.setTransform(t, "bag", is_static);
        } catch (const std::exception&) {
        }
        if (!is_static)
          latest_tf = std::max(latest_tf, t.header.stamp.toSec());
      }
    } else {
      const auto scan = m.instantiate<sensor_msgs::LaserScan>();
      if (!scan) {
        *error = scan_topic + " is not sensor_msgs/LaserScan in " + path;
        return false;
      }
      pending.push_back(scan);
    }
    // A scan waits until tf has caught up with the end of its sweep (tf may be
    // written after it).
    while (!pending.empty() && ScanProcessor::sweepEnd(*pending.front()).toSec() <= latest_tf) {
      processScan(*pending.front());
      pending.pop_front();
    }
  }
  for (; !pending.empty(); pending.pop_front())
    processScan(*pending.front());
  return true;
}

bool OfflineRunner::play(const std::vector<std::string>& bags, const std::string& scan_topic,
                         std::string* error) {
  const auto start = std::chrono::steady_clock::now();
  for (const std::string& path : bags)
    if (!playBag(path, scan_topic, error))
      return false;
  wall_time_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  return true;
}

bool OfflineRunner::writeOutputs(const std::string& out_dir, std::string* summary_text,
                                 std::string* error) {
  std::filesystem::create_directories(out_dir);
  Mapper& mapper = processor_->mapper();
  const ParticleFilter& pf = mapper.filter();
  const std::vector<StampedPose> traj = mapper.trajectory();
  std::vector<std::pair<double, double>> xy;
  for (const auto& p : traj)
    xy.emplace_back(p.pose.x, p.pose.y);
  std::string message;
  // One dense map at a time: the rendered one, written and freed, then the grid.
  const bool saved =
      saveRenderedMap(renderMap(pf.bestScans(), params_.slam.resolution, renderOptions(params_)),
                      out_dir + "/map", xy, &message) &&
      saveGridCopy(exportGrid(pf.best().map), out_dir + "/map", &message);
  if (!saved) {
    *error = message;
    return false;
  }
  {
    std::ofstream csv(out_dir + "/trajectory.csv"), tum(out_dir + "/trajectory.tum");
    csv << "t,x,y,theta\n";
    char buf[256];
    for (const auto& p : traj) {
      std::snprintf(buf, sizeof(buf), "%.6f,%.6f,%.6f,%.6f\n", p.stamp, p.pose.x, p.pose.y,
                    p.pose.theta);
      csv << buf;
      std::snprintf(buf, sizeof(buf), "%.6f %.6f %.6f 0 0 0 %.9f %.9f\n", p.stamp, p.pose.x,
                    p.pose.y, std::sin(p.pose.theta / 2), std::cos(p.pose.theta / 2));
      tum << buf;
    }
  }
  const OfflineCounts& c = counts_;
  const double duration = c.last_stamp - c.first_stamp;
  const double wall = std::max(wall_time_, 1e-9);
  char summary[1024];
  std::snprintf(
      summary, sizeof(summary),
      "scans: %zu\nscans_processed: %zu\nscans_rejected: %zu\nscans_without_tf: %zu\n"
      "resamplings: %zu\nmutations_per_match: %.0f\nparticles: %d\nwall_time_s: %.3f\nscans_per_s: "
      "%.1f\ndata_duration_s: %.3f\n"
      "real_time_factor: %.1f\npeak_rss_mb: %.1f\n",
      c.scans, c.processed, c.rejected, c.no_tf, c.resamplings,
      static_cast<double>(c.mutations) /
          std::max<double>(1.0, static_cast<double>(c.processed) * params_.slam.particles),
      params_.slam.particles, wall_time_, c.scans / wall, duration, duration / wall, peakRssMb());
  std::ofstream(out_dir + "/summary.yaml") << summary;
  std::ofstream(out_dir + "/params.yaml") << formatParams(params_);
  *summary_text = std::string(summary) + message + "\n";
  return true;
}

}  // namespace minor
