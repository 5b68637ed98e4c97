// slam_offline: PF-TinySLAM over recorded bags, without a ROS master. Reads
// scans and tf through the rosbag API, processes every scan as fast as it can,
// and writes the map, the trajectory and a summary.
//
//   slam_offline --bag FILE [--bag FILE ...] --out DIR [--params FILE.yaml]
//                [--scan-topic /scan] [_name:=value ...]
//   slam_offline --print-params | --print-params-markdown
#include <sys/resource.h>

#include <algorithm>
#include <chrono>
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
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>
#include <tf2/exceptions.h>
#include <tf2_msgs/TFMessage.h>

#include "map_files.h"
#include "minor/dense_trajectory.h"
#include "msg_conversion.h"
#include "scan_processor.h"

namespace {

using minor::Pose2D;

void usage() {
  std::cerr << "usage: slam_offline --bag FILE [--bag FILE ...] --out DIR [--params FILE.yaml]\n"
               "                    [--scan-topic /scan] [_name:=value ...]\n"
               "       slam_offline --print-params | --print-params-markdown\n";
}

// The high-water mark of this process's own memory. getrusage's ru_maxrss is not
// used: on Linux it keeps the parent's peak across fork and exec, so a run started
// from a large process (a Python benchmark) would report that process's size.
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

}  // namespace

int main(int argc, char** argv) {
  std::vector<std::string> bags;
  std::string out_dir, params_file, scan_topic = "/scan";
  minor::MapParamSource source;
  std::vector<std::pair<std::string, std::string>> overrides;
  bool print_params = false, print_markdown = false;
  for (int i = 1; i < argc; ++i) {
    const std::string a = argv[i];
    auto next = [&](const char* what) -> std::string {
      if (i + 1 >= argc) {
        std::cerr << "slam_offline: " << a << " needs " << what << "\n";
        std::exit(2);
      }
      return argv[++i];
    };
    if (a == "--bag") {
      bags.push_back(next("a file"));
    } else if (a == "--out") {
      out_dir = next("a folder");
    } else if (a == "--params") {
      params_file = next("a YAML file");
    } else if (a == "--scan-topic") {
      scan_topic = next("a topic");
    } else if (a == "--print-params") {
      print_params = true;
    } else if (a == "--print-params-markdown") {
      print_markdown = true;
    } else if (a == "-h" || a == "--help") {
      usage();
      return 0;
    } else if (a.size() > 3 && a[0] == '_' && a.find(":=") != std::string::npos) {
      const size_t eq = a.find(":=");
      overrides.emplace_back(a.substr(1, eq - 1), a.substr(eq + 2));
    } else {
      std::cerr << "slam_offline: unknown argument '" << a << "'\n";
      usage();
      return 2;
    }
  }
  if (!params_file.empty()) {
    std::string err;
    if (!source.loadYaml(params_file, &err)) {
      std::cerr << "slam_offline: " << err << "\n";
      return 2;
    }
  }
  for (const auto& kv : overrides)
    source.set(kv.first, kv.second);
  minor::NodeParams params;
  const std::string bad = minor::loadParams(source, &params);
  {
    // Every name given must be a parameter we know: typos should not pass silently.
    std::set<std::string> known;
    minor::NodeParams probe;
    minor::visitParams(probe,
                       [&](const char* n, auto&, const char*, const char*) { known.insert(n); });
    for (const auto& kv : source.values())
      if (!known.count(kv.first)) {
        std::cerr << "slam_offline: unknown parameter '" << kv.first << "'\n";
        return 2;
      }
  }
  if (!bad.empty()) {
    std::cerr << "slam_offline: bad parameters: " << bad << "\n";
    return 2;
  }
  if (print_params) {
    std::cout << minor::formatParams(params);
    return 0;
  }
  if (print_markdown) {
    std::cout << minor::formatParamsMarkdown(params);
    return 0;
  }
  if (bags.empty() || out_dir.empty()) {
    usage();
    return 2;
  }

  const auto wall_start = std::chrono::steady_clock::now();
  tf2::BufferCore tf(ros::Duration(3600.0));
  std::unique_ptr<minor::ScanProcessor> processor;
  std::vector<minor::ScanStamp> records;
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending;
  double latest_tf = -1.0, first_stamp = -1.0, last_stamp = -1.0;
  size_t n_scans = 0, n_processed = 0, n_rejected = 0, n_notf = 0, n_resampled = 0, n_mutations = 0;
  std::string base_frame_note;

  auto processScan = [&](const sensor_msgs::LaserScan& scan) {
    if (!processor) {
      // Bags name their base frame as they like: follow the laser's parent when
      // the configured base frame is not in the tree.
      if (!tf._frameExists(params.base_frame)) {
        std::string parent;
        if (tf._getParent(scan.header.frame_id, ros::Time(0), parent) && !parent.empty()) {
          base_frame_note = "base_frame '" + params.base_frame +
                            "' is not in the bag's tf; using '" + parent +
                            "', the scan frame's parent";
          params.base_frame = parent;
          std::cerr << "slam_offline: " << base_frame_note << "\n";
        }
      }
      processor = std::make_unique<minor::ScanProcessor>(params);
    }
    ++n_scans;
    const double t = scan.header.stamp.toSec();
    if (first_stamp < 0)
      first_stamp = t;
    last_stamp = t;
    const auto outcome = processor->process(scan, tf);
    minor::ScanStamp rec{t, std::nullopt,
                         outcome == minor::ScanProcessor::Outcome::kProcessed ||
                             outcome == minor::ScanProcessor::Outcome::kTimeJump};
    if (params.slam.use_odom) {
      try {
        rec.odom = minor::poseFromTransform(
            tf.lookupTransform(params.odom_frame, params.base_frame, scan.header.stamp).transform);
      } catch (const tf2::TransformException&) {
      }
    }
    switch (outcome) {
      case minor::ScanProcessor::Outcome::kProcessed:
        ++n_processed;
        if (processor->lastUpdate().resampled)
          ++n_resampled;
        n_mutations += static_cast<size_t>(processor->lastUpdate().iterations);
        break;
      case minor::ScanProcessor::Outcome::kRejected:
        ++n_rejected;
        if (n_rejected <= 5)
          std::cerr << "slam_offline: " << processor->message() << "\n";
        break;
      case minor::ScanProcessor::Outcome::kNoTransform:
        ++n_notf;
        if (n_notf <= 5)
          std::cerr << "slam_offline: " << processor->message() << "\n";
        break;
      case minor::ScanProcessor::Outcome::kTimeJump:
        std::cerr << "slam_offline: " << processor->message() << "\n";
        records.clear();
        n_processed = 1;
        break;
      default:
        break;
    }
    if (outcome != minor::ScanProcessor::Outcome::kNoTransform &&
        outcome != minor::ScanProcessor::Outcome::kRejected)
      records.push_back(rec);
  };

  for (const std::string& path : bags) {
    rosbag::Bag bag;
    try {
      bag.open(path, rosbag::bagmode::Read);
    } catch (const rosbag::BagException& e) {
      std::cerr << "slam_offline: cannot read bag " << path << ": " << e.what() << "\n";
      return 2;
    }
    std::set<std::string> topics;
    {
      rosbag::View all(bag);
      for (const rosbag::ConnectionInfo* c : all.getConnections())
        topics.insert(c->topic);
    }
    if (!topics.count(scan_topic) || (!topics.count("/tf") && !topics.count("/tf_static"))) {
      std::cerr << "slam_offline: " << path << " lacks the expected topics (" << scan_topic
                << " of sensor_msgs/LaserScan and /tf or /tf_static); it has:";
      for (const auto& t : topics)
        std::cerr << " " << t;
      std::cerr << "\n";
      return 2;
    }
    rosbag::View view(bag, rosbag::TopicQuery({scan_topic, "/tf", "/tf_static"}));
    for (const rosbag::MessageInstance& m : view) {
      if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
        const auto msg = m.instantiate<tf2_msgs::TFMessage>();
        if (!msg)
          continue;
        const bool is_static = m.getTopic() == "/tf_static";
        for (const auto& t : msg->transforms) {
          try {
            tf.setTransform(t, "bag", is_static);
          } catch (const std::exception&) {
          }
          if (!is_static)
            latest_tf = std::max(latest_tf, t.header.stamp.toSec());
        }
      } else {
        const auto scan = m.instantiate<sensor_msgs::LaserScan>();
        if (!scan) {
          std::cerr << "slam_offline: " << scan_topic << " is not sensor_msgs/LaserScan in " << path
                    << "\n";
          return 2;
        }
        pending.push_back(scan);
      }
      // A scan waits until tf has caught up with the end of its sweep (tf may be
      // written after it).
      while (!pending.empty() &&
             minor::ScanProcessor::sweepEnd(*pending.front()).toSec() <= latest_tf) {
        processScan(*pending.front());
        pending.pop_front();
      }
    }
  }
  while (!pending.empty()) {
    processScan(*pending.front());
    pending.pop_front();
  }
  const double wall =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - wall_start).count();
  if (!processor || n_processed == 0) {
    std::cerr << "slam_offline: no scan could be processed (" << n_scans << " read, " << n_notf
              << " without tf, " << n_rejected << " rejected)\n";
    return 3;
  }

  std::filesystem::create_directories(out_dir);
  const minor::ParticleFilter& pf = processor->filter();
  const auto history = pf.bestTrajectory();
  processor->flushTracking();
  minor::spliceTracked(processor->takeTracked(), &records);
  const auto traj = minor::denseTrajectory(records, history);
  std::vector<std::pair<double, double>> xy;
  for (const auto& p : traj)
    xy.emplace_back(p.pose.x, p.pose.y);
  std::string message;
  // One dense map at a time: the rendered one, written and freed, then the grid.
  const bool saved =
      minor::saveRenderedMap(
          minor::renderMap(pf.bestScans(), params.slam.resolution, minor::renderOptions(params)),
          out_dir + "/map", xy, &message) &&
      minor::saveGridCopy(minor::exportGrid(pf.best().map), out_dir + "/map", &message);
  if (!saved) {
    std::cerr << "slam_offline: " << message << "\n";
    return 4;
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
  const double duration = last_stamp - first_stamp;
  char summary[1024];
  std::snprintf(
      summary, sizeof(summary),
      "scans: %zu\nscans_processed: %zu\nscans_rejected: %zu\nscans_without_tf: %zu\n"
      "resamplings: %zu\nmutations_per_match: %.0f\nparticles: %d\nwall_time_s: %.3f\nscans_per_s: "
      "%.1f\ndata_duration_s: %.3f\n"
      "real_time_factor: %.1f\npeak_rss_mb: %.1f\n",
      n_scans, n_processed, n_rejected, n_notf, n_resampled,
      static_cast<double>(n_mutations) /
          std::max<double>(1.0, static_cast<double>(n_processed) * params.slam.particles),
      params.slam.particles, wall, n_scans / std::max(wall, 1e-9), duration,
      duration / std::max(wall, 1e-9), peakRssMb());
  std::ofstream(out_dir + "/summary.yaml") << summary;
  std::ofstream(out_dir + "/params.yaml") << minor::formatParams(params);
  std::cout << summary << message << "\n";
  return 0;
}
