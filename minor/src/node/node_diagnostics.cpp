#include "node_diagnostics.h"

#include <ros/ros.h>

namespace minor {

NodeDiagnostics::NodeDiagnostics(std::function<NodeSnapshot()> snapshot, bool loop_closure)
    : snapshot_fn_(std::move(snapshot)) {
  updater_.setHardwareID("none");
  updater_.add("PF-TinySLAM", this, &NodeDiagnostics::diagnose);
  if (loop_closure)
    updater_.add("PF-TinySLAM loop closure", this, &NodeDiagnostics::diagnoseLoops);
}

void NodeDiagnostics::update() {
  s_ = snapshot_fn_();
  updater_.force_update();
}

void NodeDiagnostics::diagnose(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const ReceiverCounts& r = s_.receiver;
  const ScanCounts& c = s_.scans;
  const size_t tf_wait = r.tf_wait.total();
  const size_t lost = r.lost_upstream + tf_wait + r.queue_full + r.bad_stamp + c.rejected +
                      c.no_tf + c.stale + c.odom_jumps;
  using diagnostic_msgs::DiagnosticStatus;
  if (s_.no_clock)
    stat.summary(DiagnosticStatus::WARN, "use_sim_time is set but no /clock");
  else if (s_.paused)
    stat.summary(DiagnosticStatus::WARN, "paused");
  else if (r.received == 0)
    stat.summary(DiagnosticStatus::WARN, "no scans received yet");
  else if (c.processed == 0)
    stat.summary(DiagnosticStatus::WARN,
                 "scans received, none processed (see the counts by cause)");
  else if (r.queue_full + r.lost_upstream > 0)
    stat.summary(DiagnosticStatus::WARN, "falling behind: scans dropped");
  else
    stat.summary(DiagnosticStatus::OK, "mapping");
  stat.add("scan rate in (Hz)", r.scan_rate);
  stat.add("scans received", r.received);
  stat.add("scans processed (filter updates)", c.processed);
  stat.add("scans gated (travel)", c.gated);
  stat.add("scans not processed", lost);
  stat.add("lost before the node (seq gaps)", r.lost_upstream);
  stat.add("dropped waiting for tf", tf_wait);
  stat.add("dropped waiting for tf: older than the tf held", r.tf_wait.before_tf);
  stat.add("dropped waiting for tf: tf passed it", r.tf_wait.tf_passed);
  stat.add("dropped waiting for tf: too old in data time", r.tf_wait.too_old);
  stat.add("dropped waiting for tf: too many waiting", r.tf_wait.overflow);
  stat.add("dropped, processing queue full", r.queue_full);
  stat.add("dropped while paused", r.paused);
  stat.add("dropped, stamp out of range", r.bad_stamp);
  stat.add("waiting for tf now", r.waiting);
  stat.add("waiting for processing now", r.queued);
  stat.add("rejected (malformed)", c.rejected);
  stat.add("no transform at the stamp", c.no_tf);
  stat.add("stale (older than the last)", c.stale);
  stat.add("odometry jumps", c.odom_jumps);
  stat.add("time jumps (map reset)", c.time_jumps);
  stat.add("processing time mean (s)", s_.proc_mean);
  stat.add("processing time max (s)", s_.proc_max);
  stat.add("processing time p50 (s)", s_.proc_p50);
  stat.add("processing time p99 (s)", s_.proc_p99);
  stat.add("stamp to tf latency p50 (s)", s_.latency_p50);
  stat.add("stamp to tf latency p90 (s)", s_.latency_p90);
  stat.add("stamp to tf latency p99 (s)", s_.latency_p99);
  stat.add("stamp to tf latency max (s)", s_.latency_max);
  stat.add("N_eff", s_.neff);
  stat.add("particles", s_.particles);
  stat.add("using odometry", s_.using_odom);
  stat.add("base frame", s_.base_frame);
  stat.add("map update time p50 (s)", s_.map.p50);
  stat.add("map update time max (s)", s_.map.max);
  stat.add("map update time last (s)", s_.map.last);
  stat.add("maps drawn and sent", s_.map.renders);
  stat.add("map tiles (all particles)", s_.tiles);
  stat.add("map memory upper bound (MB)", s_.tile_bytes / 1e6);
}

// Whether the map can be trusted: closures that disagree with the rest of the
// graph (disabled after optimisation) mean two places were taken for one, or
// the odometry failed; a user should look before relying on the map.
void NodeDiagnostics::diagnoseLoops(diagnostic_updater::DiagnosticStatusWrapper& stat) {
  const LoopStats& ls = s_.loops;
  if (ls.disagree && !warned_disagree_) {
    warned_disagree_ = true;
    ROS_WARN(
        "minor: %zu loop closure(s) disagreed with the rest of the graph and were dropped "
        "(largest residual %.1f sigma): the map may be wrong",
        ls.rejected_residual, ls.max_residual);
  }
  using diagnostic_msgs::DiagnosticStatus;
  if (ls.disagree)
    stat.summary(DiagnosticStatus::WARN,
                 "loop closures disagree with the graph: the map may be wrong");
  else if (ls.accepted == 0)
    stat.summary(DiagnosticStatus::OK, "no loop closed yet");
  else
    stat.summary(DiagnosticStatus::OK, "loops closed, graph consistent");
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
  stat.add("results later than loop_apply_delay", s_.loop_late);
  stat.add("submaps built", ls.submaps_built);
}

}  // namespace minor
