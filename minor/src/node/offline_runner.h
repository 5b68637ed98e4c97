// The offline runner: plays recorded bags into the scan processor as fast as it
// goes, without a ROS master, and writes what a run produced (map, trajectory,
// summary). slam_offline is a short main around it.
#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <tf2/buffer_core.h>

#include "scan_processor.h"
#include "slam_params.h"

namespace minor {

/// What a run counted beyond the processor's own counts, for the summary.
struct OfflineCounts {
  size_t scans = 0;  // read from the bags
  size_t resamplings = 0;
  size_t mutations = 0;
  double first_stamp = -1.0, last_stamp = -1.0;  // s
};

class OfflineRunner {
 public:
  explicit OfflineRunner(const NodeParams& params);
  ~OfflineRunner();

  /// How progress is shown on stderr while play() runs.
  enum class Progress {
    kAuto,   // a line rewritten every 2 s on a terminal, else a line every 10 % of the scans
    kLines,  // a new line every 10 s, for logs of long runs
    kQuiet,
  };
  void setProgress(Progress p) { progress_ = p; }
  /// Called with the scan processor once it exists, before the first scan
  /// reaches it (a resumed run is resumed there).
  void setBeforeFirstScan(std::function<void(ScanProcessor*)> f) {
    before_first_scan_ = std::move(f);
  }

  /// Plays every bag, in order, into one run. Returns false with a message when
  /// a bag cannot be read or lacks the scan topic or tf.
  bool play(const std::vector<std::string>& bags, const std::string& scan_topic,
            std::string* error);

  const OfflineCounts& counts() const { return counts_; }
  /// Null until the first scan arrives (the base frame is chosen then).
  const ScanProcessor* processor() const { return processor_.get(); }
  /// The parameters in effect (base_frame may have been changed to the laser's parent).
  const NodeParams& params() const { return params_; }
  /// Wall time spent in play(), s.
  double wallTime() const { return wall_time_; }

  /// Writes map.{pgm,yaml,png,minorgrid}, trajectory.{csv,tum}, closures.csv,
  /// summary.yaml and params.yaml into `out_dir`. `summary` receives the summary's
  /// text, and a last line naming the files written.
  bool writeOutputs(const std::string& out_dir, std::string* summary, std::string* error);

 private:
  void processScan(const sensor_msgs::LaserScan& scan);
  void showProgress(bool last);

  NodeParams params_;
  tf2::BufferCore tf_;
  std::unique_ptr<ScanProcessor> processor_;
  OfflineCounts counts_;
  double wall_time_ = 0.0;
  Progress progress_ = Progress::kAuto;
  std::function<void(ScanProcessor*)> before_first_scan_;
  bool terminal_ = false;
  bool localizing_told_ = false;  // a resume's search was reported
  size_t total_scans_ = 0;
  std::vector<std::string> startup_messages_;  // tf misses before the first processed scan
  int progress_tenths_ = 0;                    // the last 10 % step reported (kAuto off a terminal)
  std::chrono::steady_clock::time_point start_, last_progress_;
};

/// Creates `out_dir` and checks that a file can be written into it.
bool prepareOutputFolder(const std::string& out_dir, std::string* error);

/// The high-water mark of this process's resident memory, MB.
double peakRssMb();

}  // namespace minor
