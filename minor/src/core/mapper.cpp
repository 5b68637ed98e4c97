#include "minor/mapper.h"

#include <algorithm>
#include <cmath>
#include <utility>

#include "minor/scan_matcher.h"

namespace minor {

namespace {

// Gated scans waiting to be tracked: the best map does not change until the next
// update, so tracking them early gives the same answer and bounds the memory a
// robot standing still would otherwise fill.
constexpr size_t kMaxPendingTracks = 64;

// Scans held back while a loop-closure result is late: beyond this many (a
// machine that cannot keep up at all) the scan thread waits for the result
// rather than hold more.
constexpr size_t kMaxHeldScans = 256;

// Slack over the speed limits, for stamps that jitter.
constexpr double kJumpSlackXy = 0.5;     // m
constexpr double kJumpSlackTheta = 0.5;  // rad

}  // namespace

Mapper::Mapper(const SlamOptions& options, bool live)
    : filter_(options), loop_(options, !live), live_(live) {}

void Mapper::reset() {
  filter_.reset();
  last_update_ = UpdateResult();
  map_to_odom_ = Pose2D();
  last_update_odom_.reset();
  last_raw_odom_.reset();
  last_stamp_ = 0.0;
  odom_fix_ = Pose2D();
  odom_fixed_ = false;
  records_.clear();
  pending_tracks_.clear();
  tracked_.clear();
  information_.clear();
  held_.clear();
  loop_.reset();
  resume_pose_.reset();
  resume_break_.reset();
  resume_ = ResumeReport();
  finished_ = false;
}

SlamState Mapper::captureState() {
  if (!finished_)
    finish();
  SlamState s;
  s.options = filter_.options();
  if (!filter_.initialized())
    return s;
  const std::vector<StampedPose> poses = filter_.bestTrajectory();
  const std::vector<PosedScan> scans = filter_.bestScans();
  s.nodes.resize(poses.size());
  for (size_t i = 0; i < poses.size(); ++i) {
    s.nodes[i].stamp = poses[i].stamp;
    s.nodes[i].pose = poses[i].pose;
    s.nodes[i].scan = scans[i].scan;
    if (i < information_.size())
      s.nodes[i].information = information_[i];
  }
  s.closures = loop_.closures();
  s.optimized = loop_.optimizedPoses();
  s.loop_stats = loop_.stats();
  s.grid = filter_.best().map;
  const ParticleFilter::Continuation c = filter_.continuation();
  s.last_motion = c.last_motion;
  s.filter_odom = c.odom;
  s.filter_stamp = c.stamp;
  s.filter_interval = c.interval;
  s.scans = records_;
  s.tracked = tracked_;
  s.map_to_odom = map_to_odom_;
  s.last_update_odom = last_update_odom_;
  s.last_update_raw_odom = last_update_raw_odom_;
  s.last_raw_odom = last_raw_odom_;
  s.last_stamp = last_stamp_;
  s.odom_fix = odom_fix_;
  s.odom_fixed = odom_fixed_;
  return s;
}

bool Mapper::restore(const SlamState& state, const std::optional<Pose2D>& initial_pose,
                     std::vector<std::string>* differences, std::string* error) {
  if (!checkResumeOptions(state.options, filter_.options(), differences, error))
    return false;
  if (state.nodes.empty()) {
    if (error)
      *error = "the state holds no node";
    return false;
  }
  reset();
  std::vector<StampedPose> poses(state.nodes.size());
  std::vector<std::shared_ptr<const CompactScan>> scans(state.nodes.size());
  information_.resize(state.nodes.size());
  for (size_t i = 0; i < state.nodes.size(); ++i) {
    poses[i] = {state.nodes[i].stamp, state.nodes[i].pose};
    scans[i] = state.nodes[i].scan;
    information_[i] = state.nodes[i].information;
  }
  ParticleFilter::Continuation c;
  c.last_motion = state.last_motion;
  c.odom = state.filter_odom;
  c.stamp = state.filter_stamp;
  c.interval = state.filter_interval;
  filter_.restore(poses, scans, state.grid, c);
  loop_.restore(state.closures, state.optimized, state.loop_stats);
  records_ = state.scans;
  tracked_ = state.tracked;
  map_to_odom_ = state.map_to_odom;
  last_update_odom_ = state.last_update_odom;
  last_update_raw_odom_ = state.last_update_raw_odom;
  last_raw_odom_ = state.last_raw_odom;
  last_stamp_ = state.last_stamp;
  odom_fix_ = state.odom_fix;
  odom_fixed_ = state.odom_fixed;
  resume_pose_ = initial_pose;
  resume_.resumed = resume_.pending = true;
  resume_.start = initial_pose ? *initial_pose : state.endPose();
  finished_ = true;  // a state is captured finished
  return true;
}

void Mapper::finish() {
  releaseHeldScans();
  flushTracking();
  if (!filter_.initialized())
    return;
  finished_ = true;
  const Pose2D before = filter_.bestPose();
  if (!loop_.finish(&filter_, information_))
    return;
  // map->odom (which the tracked scans may have moved since the last update)
  // moves with the correction of the newest update.
  const Pose2D fix = filter_.bestPose().compose(before.inverse());
  map_to_odom_ = fix.compose(map_to_odom_);
}

Mapper::Outcome Mapper::addScan(ScanInput scan) {
  releaseHeld(false);
  if (loop_.waiting()) {
    // A loop-closure result is late: the filter goes on only once it has landed
    // at the update it was due, so that the map is the one an offline run makes.
    finished_ = false;
    held_.push_back(std::move(scan));
    if (held_.size() >= kMaxHeldScans)
      releaseHeld(true);
    return Outcome::kHeld;
  }
  return take(std::move(scan));
}

void Mapper::releaseHeldScans() {
  releaseHeld(true);
}

void Mapper::releaseHeld(bool wait) {
  for (;;) {
    if (loop_.waiting()) {
      if (!wait)
        return;
      loop_.awaitResult();
    }
    if (loop_.resultDue()) {
      // Lands at the update it was due (the filter has not moved since), and
      // map->odom follows the correction as it would have then.
      loop_.afterUpdate(filter_.scanCount() - 1, &filter_, information_);
      const Pose2D best = filter_.bestPose();
      map_to_odom_ = last_update_raw_odom_ ? best.compose(last_update_raw_odom_->inverse()) : best;
      continue;  // the search that starts there may be late in turn
    }
    if (held_.empty())
      return;
    ScanInput next = std::move(held_.front());
    held_.pop_front();
    take(std::move(next));
  }
}

Mapper::Outcome Mapper::take(ScanInput scan) {
  const SlamOptions& o = filter_.options();
  if (!o.use_odom)
    scan.odom.reset();
  const std::optional<Pose2D> raw_odom = scan.odom;
  if (resume_.pending) {
    resume_.pending = false;
    const bool follows = !resume_pose_ && raw_odom && last_raw_odom_ && scan.stamp > last_stamp_ &&
                         scan.stamp - last_stamp_ <= kResumeMaxGap;
    if (!follows)
      return resumeAt(std::move(scan), raw_odom);
    resume_.continued = true;
  }
  if (raw_odom) {
    if (last_raw_odom_) {
      const Pose2D d = last_raw_odom_->between(*raw_odom);
      const double dt = std::max(0.0, scan.stamp - last_stamp_);
      if (std::hypot(d.x, d.y) > o.max_odom_speed * dt + kJumpSlackXy ||
          std::abs(d.theta) > o.max_odom_turn_rate * dt + kJumpSlackTheta) {
        // Take the robot to have stood still over the jump (and track what waits
        // under the odometry it was gated with).
        flushTracking();
        odom_fix_ = odom_fix_.compose(*last_raw_odom_).compose(raw_odom->inverse());
        odom_fixed_ = true;
        last_jump_ = d;
        last_raw_odom_ = raw_odom;
        last_stamp_ = scan.stamp;
        return Outcome::kOdomJump;
      }
    }
    last_raw_odom_ = raw_odom;
    if (odom_fixed_)
      scan.odom = odom_fix_.compose(*raw_odom);
  }
  last_stamp_ = scan.stamp;
  if (scan.odom && last_update_odom_ && filter_.initialized()) {
    const Pose2D d = last_update_odom_->between(*scan.odom);
    const bool moved = std::hypot(d.x, d.y) >= o.minimum_travel_distance ||
                       std::abs(d.theta) >= o.minimum_travel_heading;
    if (!moved) {
      records_.push_back({scan.stamp, scan.odom, false});
      if (o.track_skipped_scans) {
        pending_tracks_.push_back({scan.stamp, *scan.odom, std::move(scan.points)});
        // Live, at once, so that map->odom follows every scan; offline in batches,
        // in parallel. The best map is the same until the next update either way.
        if (live_ || pending_tracks_.size() >= kMaxPendingTracks)
          flushTracking();
      }
      return Outcome::kGated;
    }
  }

  return update(std::move(scan), raw_odom);
}

Mapper::Outcome Mapper::resumeAt(ScanInput scan, const std::optional<Pose2D>& raw_odom) {
  // The robot stood still (in odometry) since the saved run's last scan, as
  // over a jump; where it stands in the map comes from the match below.
  if (raw_odom) {
    if (last_raw_odom_) {
      odom_fix_ = odom_fix_.compose(*last_raw_odom_).compose(raw_odom->inverse());
      odom_fixed_ = true;
    }
    last_raw_odom_ = raw_odom;
    if (odom_fixed_)
      scan.odom = odom_fix_.compose(*raw_odom);
  }
  if (scan.stamp <= last_stamp_) {
    const double dt = scan.stamp - kResumeMaxGap - last_stamp_;
    for (ScanStamp& r : records_)
      r.stamp += dt;
    for (TrackedMotion& t : tracked_)
      t.stamp += dt;
    filter_.shiftStamps(dt);
    resume_.stamp_shift = dt;
  }
  last_stamp_ = scan.stamp;
  Pose2D pose = resume_.start;
  if (!scan.points.match.empty()) {
    // A free climb (no odometry prior) on the loaded grid: the start may be off
    // by a few decimetres and degrees.
    Rng rng(mixSeed(filter_.options().seed ^ 0x524553554D45ULL));
    const MatchResult m =
        matchScan(filter_.best().map, scan.points.match, pose, filter_.options().matcher, &rng);
    pose = m.pose;
    if (m.fit.valid())
      resume_.fit = m.fit.normalized();
  }
  resume_.localized = pose;
  resume_break_ = std::make_pair(records_.size(), filter_.scanCount());
  const double res = filter_.options().resolution;
  filter_.relocate(pose, scan.odom, scan.stamp, res, 0.5 * res);
  return update(std::move(scan), raw_odom);
}

Mapper::Outcome Mapper::update(ScanInput scan, const std::optional<Pose2D>& raw_odom) {
  flushTracking();
  finished_ = false;
  last_update_ = filter_.addPoints(scan.points, scan.stamp, scan.odom);
  records_.push_back({scan.stamp, scan.odom, true});
  if (scan.odom)
    last_update_odom_ = scan.odom;
  last_update_raw_odom_ = raw_odom;
  information_.push_back(last_update_.information);
  loop_.afterUpdate(filter_.scanCount() - 1, &filter_, information_);
  // tf's odometry is the raw one: map->odom takes the filter's pose to it.
  const Pose2D best = filter_.bestPose();
  map_to_odom_ = raw_odom ? best.compose(raw_odom->inverse()) : best;
  return Outcome::kUpdated;
}

void Mapper::flushTracking() {
  if (pending_tracks_.empty())
    return;
  const std::vector<std::optional<Pose2D>> poses = filter_.track(pending_tracks_);
  const Pose2D anchor = filter_.bestPose();
  for (size_t i = 0; i < poses.size(); ++i)
    if (poses[i])
      tracked_.push_back({pending_tracks_[i].stamp, anchor.between(*poses[i])});
  // map->odom follows the newest tracked scan: tf's (raw) odometry is the
  // filter's with the jump correction undone.
  if (poses.back())
    map_to_odom_ = poses.back()->compose(pending_tracks_.back().odom.inverse()).compose(odom_fix_);
  pending_tracks_.clear();
}

std::vector<StampedPose> Mapper::trajectory() {
  flushTracking();
  std::vector<ScanStamp> scans = records_;
  spliceTracked(tracked_, &scans);
  // The filter's updates at the poses the graph gives them.
  std::vector<StampedPose> history = filter_.bestTrajectory();
  const std::vector<PosedScan> global = globalHistory();
  for (size_t i = 0; i < history.size() && i < global.size(); ++i)
    history[i].pose = global[i].pose;
  if (!resume_break_ || resume_break_->first > scans.size() ||
      resume_break_->second > history.size())
    return denseTrajectory(scans, history);
  // Each side of a resume's break on its own: odometry carries the saved part's
  // last scans forward instead of bending them to the new part's first update.
  const auto [records, updates] = *resume_break_;
  std::vector<StampedPose> out =
      denseTrajectory({scans.begin(), scans.begin() + static_cast<std::ptrdiff_t>(records)},
                      {history.begin(), history.begin() + static_cast<std::ptrdiff_t>(updates)});
  const std::vector<StampedPose> after =
      denseTrajectory({scans.begin() + static_cast<std::ptrdiff_t>(records), scans.end()},
                      {history.begin() + static_cast<std::ptrdiff_t>(updates), history.end()});
  out.insert(out.end(), after.begin(), after.end());
  return out;
}

}  // namespace minor
