#include "offline_runner.h"

#include <sys/resource.h>
#include <unistd.h>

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

#include "bag_player.h"
#include "map_files.h"
#include "minor/atomic_file.h"
#include "minor/map_renderer.h"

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
    std::string note;
    if (const auto parent =
            baseFrameFallback(tf_, params_.base_frame, scan.header.frame_id, &note)) {
      std::cerr << "slam_offline: " << note << "\n";
      params_.base_frame = *parent;
    }
    processor_ = std::make_unique<ScanProcessor>(params_, ScanProcessor::Mode::kOffline);
    if (before_first_scan_)
      before_first_scan_(processor_.get());
  }
  ++counts_.scans;
  showProgress(false);
  const double t = scan.header.stamp.toSec();
  if (counts_.first_stamp < 0)
    counts_.first_stamp = t;
  counts_.last_stamp = t;
  const ScanCounts before = processor_->counts();
  const ScanProcessor::Outcome outcome = processor_->process(scan, tf_);
  const ScanCounts& after = processor_->counts();
  switch (outcome) {
    case ScanProcessor::Outcome::kProcessed:
      if (processor_->mapper().lastUpdate().resampled)
        ++counts_.resamplings;
      counts_.mutations += static_cast<size_t>(processor_->mapper().lastUpdate().iterations);
      break;
    case ScanProcessor::Outcome::kTimeJump:
      std::cerr << "slam_offline: " << processor_->message() << "\n";
      break;
    case ScanProcessor::Outcome::kLocalizing:
      // Once: the search's outcome is told when it ends (slam_offline's resume line).
      if (!localizing_told_)
        std::cerr << "slam_offline: " << processor_->message() << "\n";
      localizing_told_ = true;
      break;
    case ScanProcessor::Outcome::kNoTransform:
      // A recording starts with scans older than the first transform that places
      // them (the recorder subscribed to the scans first): normal, so only counted,
      // unless no scan is ever placed (play() says why then).
      if (after.processed == 0) {
        if (startup_messages_.size() < kMessagesPerCause)
          startup_messages_.push_back(processor_->message());
        break;
      }
      [[fallthrough]];
    default:
      // The first few of each kind of trouble, then only the counts in the summary.
      if ((after.rejected > before.rejected && after.rejected <= kMessagesPerCause) ||
          (after.no_tf > before.no_tf && after.no_tf <= kMessagesPerCause) ||
          (after.stale > before.stale && after.stale <= kMessagesPerCause) ||
          (after.odom_jumps > before.odom_jumps && after.odom_jumps <= kMessagesPerCause))
        std::cerr << "slam_offline: " << processor_->message() << "\n";
      break;
  }
}

void OfflineRunner::showProgress(bool last) {
  if (progress_ == Progress::kQuiet)
    return;
  const auto now = std::chrono::steady_clock::now();
  // Off a terminal (a log file, a pipe) a new line at every 10 % of the scans.
  const bool by_tenths = progress_ == Progress::kAuto && !terminal_;
  if (by_tenths) {
    const int tenths = total_scans_ ? static_cast<int>(10 * counts_.scans / total_scans_) : 0;
    if (tenths <= progress_tenths_ && !(last && progress_tenths_ < 10))
      return;
    progress_tenths_ = last ? 10 : tenths;
  } else {
    const double period = progress_ == Progress::kLines ? 10.0 : 2.0;
    if (!last && std::chrono::duration<double>(now - last_progress_).count() < period)
      return;
  }
  last_progress_ = now;
  const double wall = std::chrono::duration<double>(now - start_).count();
  const double data =
      counts_.first_stamp >= 0 ? counts_.last_stamp - counts_.first_stamp : 0.0;  // s of the log
  char line[200];
  std::snprintf(line, sizeof(line),
                "slam_offline: %zu of %zu scans (%.0f %%), %.0f s of data, %.0f scans/s, %.0fx "
                "real time, %.0f MB",
                counts_.scans, total_scans_,
                total_scans_ ? 100.0 * counts_.scans / total_scans_ : 0.0, data,
                counts_.scans / std::max(wall, 1e-9), data / std::max(wall, 1e-9), peakRssMb());
  if (progress_ == Progress::kLines || by_tenths)
    std::cerr << line << "\n";
  else
    std::cerr << "\r" << line << "\033[K" << (last ? "\n" : "") << std::flush;
}

bool OfflineRunner::play(const std::vector<std::string>& bags, const std::string& scan_topic,
                         std::string* error) {
  start_ = last_progress_ = std::chrono::steady_clock::now();
  terminal_ = isatty(STDERR_FILENO);
  // The number of scans, for the progress line (the bags' index knows it).
  for (const std::string& path : bags) {
    try {
      rosbag::Bag bag(path, rosbag::bagmode::Read);
      total_scans_ += rosbag::View(bag, rosbag::TopicQuery(scan_topic)).size();
    } catch (const rosbag::BagException&) {
      // the player says what is wrong with it
    }
  }
  BagPlayer player(&tf_);
  for (const std::string& path : bags)
    if (!player.play(
            path, scan_topic, [this](const sensor_msgs::LaserScan& scan) { processScan(scan); },
            error))
      return false;
  if (processor_ && processor_->counts().processed == 0)
    for (const std::string& m : startup_messages_)
      std::cerr << "slam_offline: " << m << "\n";
  // The last loop-closure search and an optimisation of the whole graph.
  if (processor_)
    processor_->mapper().finish();
  wall_time_ = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
  showProgress(true);
  return true;
}

bool OfflineRunner::writeOutputs(const std::string& out_dir, std::string* summary_text,
                                 std::string* error) {
  if (!prepareOutputFolder(out_dir, error))
    return false;
  Mapper& mapper = processor_->mapper();
  const ParticleFilter& pf = mapper.filter();
  const std::vector<StampedPose> traj = mapper.trajectory();
  std::vector<std::pair<double, double>> xy;
  for (const auto& p : traj)
    xy.emplace_back(p.pose.x, p.pose.y);
  std::string message;
  // Cast once into tiles and streamed into the files: no dense copy of the map.
  MapRenderer renderer(params_.slam.resolution, renderOptions(params_));
  renderer.sync(mapper.globalHistory());

  OccupancyRows rows = occupancyRows(renderer.grid());
  if (!traj.empty())
    rows.first_scan_stamp = traj.front().stamp;  // the map frame's moment, for evaluate
  const bool saved = saveMapFiles(rows, pf.best().map, out_dir + "/map", xy, &message);
  if (!saved) {
    *error = message;
    return false;
  }
  if (!writeFileAtomically(out_dir + "/trajectory.csv", formatTrajectoryCsv(traj), error) ||
      !writeFileAtomically(out_dir + "/trajectory.tum", formatTrajectoryTum(traj), error))
    return false;
  const OfflineCounts& c = counts_;
  const ScanCounts& sc = processor_->counts();
  const double duration = c.last_stamp - c.first_stamp;
  const double wall = std::max(wall_time_, 1e-9);
  const size_t updates = pf.scanCount();  // since the last time jump, if any
  const LoopStats loop = mapper.loopStats();
  // Memory per area explored: peak RSS over the best map's written cells.
  const double rss = peakRssMb(), area = pf.best().map.observedArea();
  char summary[2048];
  std::snprintf(
      summary, sizeof(summary),
      "scans: %zu\nscans_processed: %zu\nscans_rejected: %zu\nscans_without_tf: %zu\n"
      "scans_stale: %zu\nodometry_jumps: %zu\ntime_jumps: %zu\n"
      "resamplings: %zu\nmutations_per_match: %.0f\nparticles: %d\nwall_time_s: %.3f\nscans_per_s: "
      "%.1f\ndata_duration_s: %.3f\n"
      "real_time_factor: %.1f\npeak_rss_mb: %.1f\narea_explored_m2: %.1f\nmb_per_1000m2: %.2f\n"
      "loop_searches: %zu\nloop_candidates: %zu\nloop_closures_accepted: %zu\n"
      "loop_rejected_score: %zu\nloop_rejected_edge: %zu\nloop_rejected_overlap: %zu\n"
      "loop_rejected_ambiguous: %zu\nloop_rejected_disagree: %zu\n"
      "loop_rejected_residual: %zu\nloop_optimizations: %zu\nloop_corrections: %zu\n"
      "loop_closures_partial: %zu\nloop_max_residual: %.2f\nloop_closures_disagree: %s\n"
      "loop_submaps_built: %zu\n",
      c.scans, updates, sc.rejected, sc.no_tf, sc.stale, sc.odom_jumps, sc.time_jumps,
      c.resamplings,
      static_cast<double>(c.mutations) /
          std::max<double>(1.0, static_cast<double>(sc.processed) * params_.slam.particles),
      params_.slam.particles, wall_time_, c.scans / wall, duration, duration / wall, rss, area,
      area > 0.0 ? 1000.0 * rss / area : 0.0, loop.searches, loop.candidates, loop.accepted,
      loop.rejected_score, loop.rejected_edge, loop.rejected_overlap, loop.rejected_ambiguous,
      loop.rejected_disagree, loop.rejected_residual, loop.optimizations, loop.corrections,
      loop.partial, loop.max_residual, loop.disagree ? "true" : "false", loop.submaps_built);
  // The closures, for whoever wants to see why the map is as it is.
  const std::vector<StampedPose> history = pf.bestTrajectory();
  std::string closures = "from_t,to_t,x,y,theta,score,overlap,enabled,residual\n";
  for (const LoopClosure& lc : mapper.loopClosures()) {
    if (lc.from >= static_cast<int>(history.size()) || lc.to >= static_cast<int>(history.size()))
      continue;
    char line[256];
    std::snprintf(line, sizeof(line), "%.6f,%.6f,%.4f,%.4f,%.5f,%.3f,%.3f,%d,%.2f\n",
                  history[static_cast<size_t>(lc.from)].stamp,
                  history[static_cast<size_t>(lc.to)].stamp, lc.measurement.x, lc.measurement.y,
                  lc.measurement.theta, lc.score, lc.overlap, lc.enabled ? 1 : 0, lc.residual);
    closures += line;
  }
  if (!writeFileAtomically(out_dir + "/closures.csv", closures, error) ||
      !writeFileAtomically(out_dir + "/summary.yaml", summary, error) ||
      !writeFileAtomically(out_dir + "/params.yaml", formatParams(params_), error))
    return false;
  *summary_text = std::string(summary) + "slam_offline: saved " + out_dir +
                  "/{map.pgm,map.yaml,map.png,map.minorgrid,trajectory.csv,trajectory.tum,"
                  "closures.csv,summary.yaml,params.yaml} (" +
                  std::to_string(rows.width) + "x" + std::to_string(rows.height) + " cells, " +
                  std::to_string(traj.size()) + " poses)\n";
  return true;
}

bool prepareOutputFolder(const std::string& out_dir, std::string* error) {
  std::error_code ec;
  std::filesystem::create_directories(out_dir, ec);
  if (ec) {
    *error = "cannot create the output folder " + out_dir + ": " + ec.message();
    return false;
  }
  // A real write, not a permission check: read-only mounts and full disks too.
  std::string why;
  const std::string probe = out_dir + "/.slam_offline_write_test";
  if (!writeFileAtomically(probe, "ok\n", &why)) {
    *error = "cannot write into the output folder " + out_dir + ": " + why;
    return false;
  }
  std::filesystem::remove(probe, ec);
  return true;
}

}  // namespace minor
