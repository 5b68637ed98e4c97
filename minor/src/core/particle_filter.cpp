#include "minor/particle_filter.h"

#include <algorithm>
#include <cmath>
#include <map>

#include "minor/map_update.h"
#include "minor/motion_model.h"
#include "minor/odometry_fusion.h"
#include "minor/pose_covariance.h"
#include "minor/resampler.h"
#include "minor/scan_matcher.h"

namespace minor {

namespace {

// Updates between two looks for far tiles to share (map_share_distance).
constexpr size_t kShareEvery = 16;

}  // namespace

void releaseHistory(std::shared_ptr<const TrajectoryNode>* history) {
  std::shared_ptr<const TrajectoryNode> node = std::move(*history);
  // Unlink nodes we hold the last reference to, one at a time.
  while (node && node.use_count() == 1) {
    std::shared_ptr<const TrajectoryNode> parent = node->parent;
    node.reset();
    node = std::move(parent);
  }
}

ParticleFilter::ParticleFilter(const SlamOptions& options)
    : options_(options), pool_(std::make_unique<ThreadPool>(options.threads)) {
  options_.particles = std::max(1, options_.particles);
  reset();
}

ParticleFilter::~ParticleFilter() {
  for (auto& p : particles_)
    releaseHistory(&p.history);
}

void ParticleFilter::reset() {
  for (auto& p : particles_)
    releaseHistory(&p.history);
  particles_.assign(static_cast<size_t>(options_.particles), Particle());
  for (auto& p : particles_)
    p.map = OccupancyGrid(options_.resolution);
  last_odom_.reset();
  last_stamp_ = last_interval_ = 0.0;
  initialized_ = false;
  scan_count_ = 0;
  best_ = 0;
  neff_ = static_cast<double>(options_.particles);
}

MatchPrior ParticleFilter::motionPrior(const Pose2D& predicted, const Pose2D& delta) const {
  return minor::motionPrior(options_.motion, predicted, delta, options_.prior_min_xy,
                            options_.prior_min_theta);
}

UpdateResult ParticleFilter::addPoints(const ScanPoints& points, double stamp,
                                       const std::optional<Pose2D>& odom_in) {
  UpdateResult result;
  const std::optional<Pose2D> odom = options_.use_odom ? odom_in : std::nullopt;
  const int n = static_cast<int>(particles_.size());
  // One seed per scan and particle: results do not depend on thread scheduling,
  // and copies made by resampling draw different noise.
  const uint64_t scan_seed = mixSeed(options_.seed ^ mixSeed(scan_count_ + 1));

  const auto kept = std::make_shared<const CompactScan>(compactScan(points));
  if (!initialized_) {
    pool_->parallelFor(n, [&](int i) {
      Particle& p = particles_[i];
      updateMap(points, p.pose, options_.map, &p.map);
      p.history =
          std::make_shared<const TrajectoryNode>(TrajectoryNode{stamp, p.pose, nullptr, kept});
    });
    initialized_ = true;
    last_odom_ = odom;
    last_stamp_ = stamp;
    last_interval_ = 0.0;
    ++scan_count_;
    result.neff = neff_;
    return result;
  }

  std::optional<Pose2D> delta;
  if (odom && last_odom_)
    delta = last_odom_->between(*odom);
  // Without odometry: each particle's own last motion, scaled to this interval
  // (bounded, so that a gap in the data does not fling the particles away).
  const double interval = stamp - last_stamp_;
  const bool predict = !odom && options_.predict_motion && last_interval_ > 1e-6 && interval > 0.0;
  const double scale = predict ? std::min(interval / last_interval_, 2.0) : 0.0;
  // Match every particle, then commit the poses and weights together.
  std::vector<MatchResult> matches(n);
  std::vector<double> log_weights(n);
  std::vector<std::optional<MatchPrior>> priors(n);
  pool_->parallelFor(n, [&](int i) {
    const Particle& p = particles_[i];
    Rng rng(mixSeed(scan_seed + static_cast<uint64_t>(i)));
    Pose2D start = p.pose;
    if (delta) {
      start = sampleMotion(p.pose, *delta, options_.motion, &rng);
    } else if (predict) {
      // At most a robot's worth of motion per scan, so that one bad match cannot
      // snowball through the prediction.
      const Pose2D& v = p.last_motion;
      const double len = std::hypot(v.x, v.y) * scale;
      const double k = len > 0.5 ? 0.5 / len : 1.0;
      start = sampleMotion(
          p.pose, Pose2D(v.x * scale * k, v.y * scale * k, std::clamp(v.theta * scale, -0.8, 0.8)),
          options_.motion, &rng);
    }
    // With odometry the climb maximises the posterior: the fit (at
    // match_temperature) plus a Gaussian around the odometry prediction three
    // times as wide as the motion noise. A scan that fits about as well anywhere
    // stays where odometry puts it, and a climb cannot wander into another basin
    // of a symmetric place (a square room turned by 90 degrees) for a hair's
    // better fit.
    std::optional<MatchPrior> prior;
    if (delta) {
      prior = motionPrior(p.pose.compose(*delta), *delta);
      prior->fit_weight = static_cast<double>(points.match.size()) / options_.match_temperature;
    }
    MatchResult m = matchScan(p.map, points.match, start, options_.matcher, &rng,
                              prior && options_.match_prior ? &*prior : nullptr);
    if (prior && options_.odom_fusion && m.fit.valid()) {
      // Along a direction the scan leaves free, odometry decides.
      const OdometryFusionOptions fusion;
      const Pose2D fused = fuseFreeDirection(
          m.pose,
          matchSecantInformation(p.map, points.match, m.pose, prior->fit_weight, fusion.step),
          prior->mean, fusion);
      if (fused.x != m.pose.x || fused.y != m.pose.y) {
        m.pose = fused;
        m.fit = scoreScan(p.map, points.match, m.pose);
      }
    }
    // log w += -n * fit / T - |match - prediction|^2 / (2 sigma^2)
    double lw = p.log_weight;
    if (m.fit.valid())
      lw -= m.fit.points * m.fit.normalized() / options_.weight_temperature;
    if (prior)
      lw -= prior->cost(m.pose);
    matches[i] = m;
    log_weights[i] = lw;
    priors[i] = prior;
  });

  for (const MatchResult& m : matches)
    result.iterations += m.iterations;
  for (int i = 0; i < n; ++i) {
    Particle& p = particles_[i];
    p.last_motion = p.pose.between(matches[i].pose);
    p.pose = matches[i].pose;
    p.last_fit = matches[i].fit;
    p.log_weight = log_weights[i];
  }

  std::vector<double> w = normalizeLogWeights(log_weights);
  neff_ = effectiveSampleSize(w);
  result.neff = neff_;
  best_ = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
  // The best match's sharpness, on the map it was matched against (before this
  // scan is written into it): the information of its edge in a pose graph.
  result.information =
      matchHessian(particles_[best_].map, points.match, particles_[best_].pose,
                   static_cast<double>(points.match.size()) / options_.match_temperature,
                   priors[best_] ? &*priors[best_] : nullptr);
  if (n > 1 && neff_ < options_.resample_threshold * n) {
    resample(&w, scan_seed);
    result.resampled = true;
  } else {
    // Keep log-weights near zero so that long runs never lose precision.
    const double top = particles_[best_].log_weight;
    for (auto& p : particles_)
      p.log_weight -= top;
  }

  pool_->parallelFor(n, [&](int i) {
    Particle& p = particles_[i];
    updateMap(points, p.pose, options_.map, &p.map);
    p.history =
        std::make_shared<const TrajectoryNode>(TrajectoryNode{stamp, p.pose, p.history, kept});
  });
  if (options_.map_share_distance > 0.0 && scan_count_ % kShareEvery == 0) {
    const Particle& b = particles_[best_];
    pool_->parallelFor(n, [&](int i) {
      if (i != best_)
        particles_[i].map.adoptFarTiles(b.map, b.pose.x, b.pose.y, options_.map_share_distance);
    });
  }
  last_odom_ = odom;
  last_interval_ = interval;
  last_stamp_ = stamp;
  ++scan_count_;
  return result;
}

std::vector<std::optional<Pose2D>> ParticleFilter::track(
    const std::vector<TrackRequest>& scans) const {
  std::vector<std::optional<Pose2D>> out(scans.size());
  if (!initialized_ || !last_odom_ || !options_.use_odom)
    return out;
  const Particle& p = particles_[best_];
  pool_->parallelFor(static_cast<int>(scans.size()), [&](int i) {
    const TrackRequest& r = scans[i];
    if (r.points.match.empty())
      return;
    const Pose2D delta = last_odom_->between(r.odom);
    MatchPrior prior = motionPrior(p.pose.compose(delta), delta);
    prior.fit_weight = static_cast<double>(r.points.match.size()) / options_.match_temperature;
    // Seeded by the stamp: a rerun tracks the same scans the same way.
    Rng rng(mixSeed(options_.seed ^ mixSeed(static_cast<uint64_t>(std::llround(r.stamp * 1e6)))));
    out[i] = matchScan(p.map, r.points.match, prior.mean, options_.tracker, &rng, &prior).pose;
  });
  return out;
}

void ParticleFilter::adoptCorrected(const std::vector<Pose2D>& poses, const OccupancyGrid& map) {
  std::vector<const TrajectoryNode*> chain;
  for (const TrajectoryNode* n = particles_[best_].history.get(); n; n = n->parent.get())
    chain.push_back(n);
  std::reverse(chain.begin(), chain.end());
  if (chain.size() != poses.size() || poses.empty())
    return;
  std::shared_ptr<const TrajectoryNode> history;
  for (size_t i = 0; i < chain.size(); ++i)
    history = std::make_shared<const TrajectoryNode>(
        TrajectoryNode{chain[i]->stamp, poses[i], history, chain[i]->scan});
  Particle corrected = particles_[best_];
  corrected.pose = poses.back();
  corrected.map = map;
  corrected.history = history;
  corrected.log_weight = 0.0;
  for (auto& p : particles_)
    releaseHistory(&p.history);
  particles_.assign(particles_.size(), corrected);
  best_ = 0;
  neff_ = static_cast<double>(particles_.size());
}

ParticleFilter::Continuation ParticleFilter::continuation() const {
  Continuation c;
  c.last_motion = particles_[best_].last_motion;
  c.odom = last_odom_;
  c.stamp = last_stamp_;
  c.interval = last_interval_;
  return c;
}

void ParticleFilter::restore(const std::vector<StampedPose>& poses,
                             const std::vector<std::shared_ptr<const CompactScan>>& scans,
                             const OccupancyGrid& map, const Continuation& c) {
  if (poses.empty() || poses.size() != scans.size())
    return;
  std::shared_ptr<const TrajectoryNode> history;
  for (size_t i = 0; i < poses.size(); ++i)
    history = std::make_shared<const TrajectoryNode>(
        TrajectoryNode{poses[i].stamp, poses[i].pose, history, scans[i]});
  Particle p;
  p.pose = poses.back().pose;
  p.last_motion = c.last_motion;
  p.map = map;
  p.history = std::move(history);
  for (auto& q : particles_)
    releaseHistory(&q.history);
  particles_.assign(particles_.size(), p);
  last_odom_ = c.odom;
  last_stamp_ = c.stamp;
  last_interval_ = c.interval;
  initialized_ = true;
  scan_count_ = poses.size();
  best_ = 0;
  neff_ = static_cast<double>(particles_.size());
}

void ParticleFilter::relocate(const Pose2D& pose, const std::optional<Pose2D>& odom, double stamp,
                              double spread_xy, double spread_theta) {
  Rng rng(mixSeed(options_.seed ^ 0x52454C4F43415445ULL));
  for (size_t i = 0; i < particles_.size(); ++i) {
    Particle& p = particles_[i];
    p.pose = i == 0 ? pose
                    : pose.compose(Pose2D(rng.normal(spread_xy), rng.normal(spread_xy),
                                          rng.normal(spread_theta)));
    p.last_motion = Pose2D();
    p.log_weight = 0.0;
  }
  last_odom_ = odom;
  last_stamp_ = stamp;
  last_interval_ = 0.0;
  best_ = 0;
  neff_ = static_cast<double>(particles_.size());
}

void ParticleFilter::shiftStamps(double dt) {
  // Histories share their past: each node is rebuilt once, whoever holds it.
  std::map<const TrajectoryNode*, std::shared_ptr<const TrajectoryNode>> moved;
  for (auto& p : particles_) {
    std::vector<const TrajectoryNode*> chain;
    for (const TrajectoryNode* n = p.history.get(); n && !moved.count(n); n = n->parent.get())
      chain.push_back(n);
    // Oldest first, each onto its parent's moved copy.
    for (auto it = chain.rbegin(); it != chain.rend(); ++it) {
      const TrajectoryNode* n = *it;
      std::shared_ptr<const TrajectoryNode> parent =
          n->parent ? moved.at(n->parent.get()) : nullptr;
      moved[n] = std::make_shared<const TrajectoryNode>(
          TrajectoryNode{n->stamp + dt, n->pose, std::move(parent), n->scan});
    }
  }
  for (auto& p : particles_) {
    std::shared_ptr<const TrajectoryNode> head = p.history ? moved.at(p.history.get()) : nullptr;
    releaseHistory(&p.history);
    p.history = std::move(head);
  }
  moved.clear();
  last_stamp_ += dt;
}

void ParticleFilter::resample(std::vector<double>* weights, uint64_t scan_seed) {
  Rng rng(mixSeed(scan_seed ^ 0x5245534D504C45ULL));
  const std::vector<int> parents = lowVarianceResample(*weights, rng.uniform());
  std::vector<Particle> next(parents.size());
  int new_best = -1;
  for (size_t m = 0; m < parents.size(); ++m) {
    next[m] = particles_[parents[m]];  // shares tiles and history, copies nothing big
    next[m].log_weight = 0.0;
    if (new_best < 0 && parents[m] == best_)
      new_best = static_cast<int>(m);
  }
  for (auto& p : particles_)
    releaseHistory(&p.history);
  particles_ = std::move(next);
  best_ = std::max(new_best, 0);
  neff_ = static_cast<double>(particles_.size());
}

std::vector<double> ParticleFilter::weights() const {
  std::vector<double> lw(particles_.size());
  for (size_t i = 0; i < lw.size(); ++i)
    lw[i] = particles_[i].log_weight;
  return normalizeLogWeights(lw);
}

std::array<double, 9> ParticleFilter::covariance() const {
  std::vector<Pose2D> poses;
  poses.reserve(particles_.size());
  for (const auto& p : particles_)
    poses.push_back(p.pose);
  return weightedCovariance(poses, weights());
}

std::vector<PosedScan> ParticleFilter::bestScans() const {
  std::vector<PosedScan> out;
  for (const TrajectoryNode* n = particles_[best_].history.get(); n; n = n->parent.get())
    out.push_back({n->pose, n->scan});
  std::reverse(out.begin(), out.end());
  return out;
}

std::vector<StampedPose> ParticleFilter::bestTrajectory() const {
  std::vector<StampedPose> out;
  for (const TrajectoryNode* n = particles_[best_].history.get(); n; n = n->parent.get())
    out.push_back({n->stamp, n->pose});
  std::reverse(out.begin(), out.end());
  return out;
}

}  // namespace minor
