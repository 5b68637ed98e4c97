#include "minor/loop_back_end.h"

#include <algorithm>
#include <chrono>
#include <cmath>

#include "minor/map_update.h"
#include "minor/pose_graph.h"

namespace minor {

namespace {

// A new closure worth an optimisation disagrees with the graph by more than
// this many standard deviations.
constexpr double kInformative = 2.0;

}  // namespace

LoopBackEnd::LoopBackEnd(const SlamOptions& options, bool wait)
    : options_(options),
      wait_(wait),
      closer_(options.loop, options.map, options.resolution),
      corrected_(options.resolution, options.map) {
  if (options_.loop.enabled)
    worker_ = std::thread([this] { workerLoop(); });
}

LoopBackEnd::~LoopBackEnd() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stop_ = true;
  }
  cv_.notify_all();
  if (worker_.joinable())
    worker_.join();
}

void LoopBackEnd::workerLoop() {
  for (;;) {
    Job job;
    double delay = 0.0;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      cv_.wait(lock, [this] { return stop_ || job_; });
      if (stop_)
        return;
      job = std::move(*job_);
      job_.reset();
      busy_ = true;
      delay = result_delay_;
    }
    Outcome out = run(job);
    if (delay > 0.0)  // a loaded machine, for tests
      std::this_thread::sleep_for(std::chrono::duration<double>(delay));
    {
      std::lock_guard<std::mutex> lock(mutex_);
      busy_ = false;
      if (out.generation == generation_)
        outcome_ = std::move(out);
    }
    cv_.notify_all();
  }
}

std::vector<LoopNode> LoopBackEnd::snapshot(
    const ParticleFilter& filter, const std::vector<std::array<double, 9>>& information) const {
  const std::vector<StampedPose> traj = filter.bestTrajectory();
  const std::vector<PosedScan> scans = filter.bestScans();
  std::vector<LoopNode> nodes(traj.size());
  for (size_t i = 0; i < traj.size(); ++i) {
    nodes[i].stamp = traj[i].stamp;
    nodes[i].pose = traj[i].pose;
    nodes[i].scan = scans[i].scan;
    if (i < information.size())
      nodes[i].information = information[i];
  }
  return nodes;
}

LoopBackEnd::Outcome LoopBackEnd::run(const Job& job) {
  Outcome out;
  out.update = job.update;
  out.generation = job.generation;
  out.closures = job.closures;
  const int newest = static_cast<int>(job.nodes.size()) - 1;
  const std::vector<LoopClosure> found =
      closer_.search(job.nodes, newest, job.closures, &out.stats);
  out.closures.insert(out.closures.end(), found.begin(), found.end());
  const bool any = std::any_of(out.closures.begin(), out.closures.end(),
                               [](const LoopClosure& c) { return c.enabled; });
  if ((found.empty() && !job.final) || !any)
    return out;
  // Closures the graph already agrees with would not move it: no optimisation.
  const bool news = std::any_of(found.begin(), found.end(), [&](const LoopClosure& c) {
    const Eigen::Vector3d e =
        relativeError(job.nodes[static_cast<size_t>(c.from)].pose,
                      job.nodes[static_cast<size_t>(c.to)].pose, c.measurement);
    return std::sqrt(std::max(0.0, e.dot(c.information * e))) > kInformative;
  });
  if (!news && !job.final)
    return out;
  if (!closer_.optimize(job.nodes, &out.closures, &out.poses, &out.stats))
    return out;
  out.optimized = true;
  // The filter goes on with its own map unless the optimisation moved where it
  // is now: its map is consistent with itself, and collapsing the particles onto
  // one corrected history costs them the diversity they need where odometry
  // lies. The published map and the trajectory follow the optimised poses anyway.
  const Pose2D& was = job.nodes.back().pose;
  const Pose2D& now = out.poses.back();
  const double moved_xy = std::hypot(was.x - now.x, was.y - now.y);
  const double moved_theta = std::abs(normalizeAngle(was.theta - now.theta));
  out.stats.last_correction = moved_xy;
  const LoopClosureOptions& o = options_.loop;
  if (!job.final && moved_xy < o.min_correction_xy && moved_theta < o.min_correction_theta)
    return out;
  out.correct = true;
  ++out.stats.corrections;
  // The matching grid the filter goes on with: every scan at its optimised
  // pose. Kept from the last correction, only the tiles crossed by scans that
  // moved are rebuilt (a closure 50 m back moves the last 50 m).
  if (corrected_generation_ != job.generation) {
    corrected_.clear();
    corrected_generation_ = job.generation;
  }
  std::vector<std::shared_ptr<const CompactScan>> scans(job.nodes.size());
  for (size_t i = 0; i < job.nodes.size(); ++i)
    scans[i] = job.nodes[i].scan;
  const CorrectedGrid::Cost cost = corrected_.update(scans, out.poses);
  out.rewritten = cost.replayed + cost.added;
  out.grid = corrected_.grid();
  return out;
}

bool LoopBackEnd::apply(const Outcome& out, ParticleFilter* filter) {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    closures_ = out.closures;
    stats_.accumulate(out.stats);
    rewritten_ += out.rewritten;
    if (out.optimized && !out.correct)
      optimized_ = out.poses;  // the global view, over the filter's own history
  }
  if (!out.correct)
    return false;
  // Updates made since the search was taken follow the correction of its newest
  // node rigidly, and are written into the rebuilt grid.
  const std::vector<StampedPose> now = filter->bestTrajectory();
  const std::vector<PosedScan> scans = filter->bestScans();
  const size_t k = out.poses.size() - 1;
  if (now.size() <= k)
    return false;
  const Pose2D fix = out.poses[k].compose(now[k].pose.inverse());
  std::vector<Pose2D> poses = out.poses;
  OccupancyGrid grid = out.grid;
  for (size_t i = k + 1; i < now.size(); ++i) {
    poses.push_back(fix.compose(now[i].pose));
    if (scans[i].scan)
      updateMap(toScanPoints(*scans[i].scan), poses.back(), options_.map, &grid);
  }
  filter->adoptCorrected(poses, grid);
  std::lock_guard<std::mutex> lock(mutex_);
  optimized_.clear();  // the filter's history is the optimised one now
  return true;
}

std::vector<PosedScan> LoopBackEnd::globalHistory(const ParticleFilter& filter) const {
  std::vector<PosedScan> scans = filter.bestScans();
  std::lock_guard<std::mutex> lock(mutex_);
  const size_t k = optimized_.size();
  if (k == 0 || scans.size() < k)
    return scans;
  // Later updates follow the correction of the last optimised one rigidly.
  const Pose2D fix = optimized_[k - 1].compose(scans[k - 1].pose.inverse());
  for (size_t i = 0; i < scans.size(); ++i)
    scans[i].pose = i < k ? optimized_[i] : fix.compose(scans[i].pose);
  return scans;
}

bool LoopBackEnd::afterUpdate(size_t update, ParticleFilter* filter,
                              const std::vector<std::array<double, 9>>& information) {
  const LoopClosureOptions& o = options_.loop;
  if (!o.enabled)
    return false;
  bool corrected = false;
  std::optional<Outcome> ready;
  {
    std::unique_lock<std::mutex> lock(mutex_);
    if (in_flight_ && update >= *in_flight_ + static_cast<size_t>(std::max(0, o.apply_delay))) {
      if (wait_)
        cv_.wait(lock, [this] { return outcome_.has_value(); });
      if (!outcome_) {
        // Live and late: the caller holds the next scans back until it is ready
        // (waiting()), so that it lands at this very update, as offline.
        if (!overdue_)
          ++late_;
        overdue_ = true;
        return false;
      }
      ready = std::move(outcome_);
      outcome_.reset();
      in_flight_.reset();
      overdue_ = false;
    }
  }
  if (ready)
    corrected = apply(*ready, filter);
  const size_t interval = static_cast<size_t>(std::max(1, o.search_interval));
  std::lock_guard<std::mutex> lock(mutex_);
  if (!in_flight_ && update > 0 && update % interval == 0) {
    Job job;
    job.update = update;
    job.generation = generation_;
    job.nodes = snapshot(*filter, information);
    job.closures = closures_;
    job_ = std::move(job);
    in_flight_ = update;
    cv_.notify_all();
  }
  return corrected;
}

bool LoopBackEnd::finish(ParticleFilter* filter,
                         const std::vector<std::array<double, 9>>& information) {
  if (!options_.loop.enabled || !filter->initialized())
    return false;
  auto awaitOutcome = [this]() {
    std::unique_lock<std::mutex> lock(mutex_);
    std::optional<Outcome> out;
    if (in_flight_) {
      cv_.wait(lock, [this] { return outcome_.has_value(); });
      out = std::move(outcome_);
      outcome_.reset();
      in_flight_.reset();
      overdue_ = false;
    }
    return out;
  };
  bool corrected = false;
  if (std::optional<Outcome> out = awaitOutcome())
    corrected = apply(*out, filter);
  // One more search, of the newest update, and an optimisation of everything.
  {
    std::lock_guard<std::mutex> lock(mutex_);
    Job job;
    job.update = filter->scanCount() - 1;
    job.generation = generation_;
    job.nodes = snapshot(*filter, information);
    job.closures = closures_;
    job.final = true;
    job_ = std::move(job);
    in_flight_ = filter->scanCount() - 1;
  }
  cv_.notify_all();
  if (std::optional<Outcome> out = awaitOutcome())
    corrected = apply(*out, filter) || corrected;
  return corrected;
}

void LoopBackEnd::reset() {
  std::unique_lock<std::mutex> lock(mutex_);
  ++generation_;
  optimized_.clear();
  job_.reset();
  outcome_.reset();
  in_flight_.reset();
  overdue_ = false;
  closures_.clear();
  stats_ = LoopStats();
  late_ = 0;
  rewritten_ = 0;
}

std::vector<Pose2D> LoopBackEnd::optimizedPoses() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return optimized_;
}

void LoopBackEnd::restore(const std::vector<LoopClosure>& closures,
                          const std::vector<Pose2D>& optimized, const LoopStats& stats) {
  reset();
  std::lock_guard<std::mutex> lock(mutex_);
  closures_ = closures;
  optimized_ = optimized;
  stats_ = stats;
}

LoopStats LoopBackEnd::stats() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return stats_;
}

std::vector<LoopClosure> LoopBackEnd::closures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return closures_;
}

bool LoopBackEnd::waiting() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return overdue_ && !outcome_;
}

bool LoopBackEnd::resultDue() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return overdue_;
}

void LoopBackEnd::awaitResult() {
  std::unique_lock<std::mutex> lock(mutex_);
  cv_.wait(lock, [this] { return !overdue_ || outcome_.has_value(); });
}

void LoopBackEnd::delayResults(double seconds) {
  std::lock_guard<std::mutex> lock(mutex_);
  result_delay_ = seconds;
}

size_t LoopBackEnd::rewrittenScans() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return rewritten_;
}

size_t LoopBackEnd::late() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return late_;
}

}  // namespace minor
