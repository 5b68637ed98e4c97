// /diagnostics for the node: fed one snapshot of every part's counters per
// update, taken by the owner's callback, so that no lock is held across parts
// while the statuses are written.
//
// Thread: the owner's (the node's main thread) alone.
#pragma once

#include <functional>
#include <string>

#include <diagnostic_updater/diagnostic_updater.h>

#include "map_publisher.h"
#include "minor/loop_closer.h"
#include "scan_processor.h"
#include "scan_receiver.h"

namespace minor {

/// Every figure /diagnostics shows, copied from the parts at one moment.
struct NodeSnapshot {
  ReceiverCounts receiver;
  ScanCounts scans;
  MapUpdateStats map;
  bool no_clock = false;  // use_sim_time, and no /clock yet
  bool paused = false;
  double proc_mean = 0.0, proc_max = 0.0, proc_p50 = 0.0, proc_p99 = 0.0;             // s
  double latency_p50 = 0.0, latency_p90 = 0.0, latency_p99 = 0.0, latency_max = 0.0;  // s
  double neff = 0.0;
  size_t particles = 0, tiles = 0, tile_bytes = 0;
  bool using_odom = false;
  std::string base_frame;
  bool loop_enabled = false;
  LoopStats loops;
  size_t loop_late = 0;
};

class NodeDiagnostics {
 public:
  explicit NodeDiagnostics(std::function<NodeSnapshot()> snapshot, bool loop_closure);
  NodeDiagnostics(const NodeDiagnostics&) = delete;
  NodeDiagnostics& operator=(const NodeDiagnostics&) = delete;

  /// Takes a snapshot and publishes the statuses.
  void update();

 private:
  void diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat);
  void diagnoseLoops(diagnostic_updater::DiagnosticStatusWrapper& stat);

  std::function<NodeSnapshot()> snapshot_fn_;
  diagnostic_updater::Updater updater_;
  NodeSnapshot s_;
  bool warned_disagree_ = false;
};

}  // namespace minor
