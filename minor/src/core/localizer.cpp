#include "minor/localizer.h"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>

#include "minor/pose_covariance.h"
#include "minor/pose_graph.h"
#include "minor/resampler.h"
#include "minor/rng.h"

namespace minor {

namespace {

// The match's own uncertainty is bounded: 3 mm at best, 3 m at worst.
constexpr double kMinInformation = 1.0 / (3.0 * 3.0);
constexpr double kMaxInformation = 1.0 / (0.003 * 0.003);

double travel(const Pose2D& d) {
  return std::hypot(d.x, d.y);
}

}  // namespace

const char* toString(LocalizerState state) {
  switch (state) {
    case LocalizerState::kSearching:
      return "searching";
    case LocalizerState::kTracking:
      return "tracking";
    case LocalizerState::kLost:
      return "lost";
  }
  return "?";
}

LocalizerOptions localizerOptions(const SlamOptions& slam) {
  LocalizerOptions o;

  o.weight_temperature = slam.weight_temperature;
  o.match_temperature = slam.match_temperature;
  o.prior_min_xy = slam.prior_min_xy;
  o.prior_min_theta = slam.prior_min_theta;
  o.resample_threshold = slam.resample_threshold;
  o.minimum_travel_distance = slam.minimum_travel_distance;
  o.minimum_travel_heading = slam.minimum_travel_heading;
  o.motion = slam.motion;
  o.matcher = slam.matcher;
  o.tracker = slam.tracker;
  o.seed = slam.seed;
  o.threads = slam.threads;
  o.global.max_range = std::min(o.global.max_range, slam.scan.max_range);
  return o;
}

Localizer::Localizer(const OccupancyGrid& map, const LocalizerOptions& options)
    : map_(map),
      options_(options),
      pool_(std::make_unique<ThreadPool>(options.threads)),
      global_(map, options.global),
      lost_(options.quality),
      hypotheses_(map, options.hypotheses, options.tracker, options.motion, options.prior_min_xy,
                  options.prior_min_theta, options.match_temperature) {
  options_.particles = std::max(1, options_.particles);
}

Localizer::~Localizer() = default;

void Localizer::setInitialPose(const Pose2D& pose, double sigma_xy, double sigma_theta) {
  pending_pose_ = pose;
  pending_sigma_xy_ = sigma_xy >= 0.0 ? sigma_xy : options_.seed_sigma_xy;
  pending_sigma_theta_ = sigma_theta >= 0.0 ? sigma_theta : options_.seed_sigma_theta;
}

void Localizer::startGlobalLocalization() {
  state_ = LocalizerState::kSearching;
  failed_searches_ = 0;
  pending_pose_.reset();
  forgetSearches();
  lost_.reset();
}

void Localizer::forgetSearches() {
  hypotheses_.clear();
  last_search_odom_.reset();
  request_.reset();
  in_flight_ = 0;  // a result still out is dropped when it comes back
  landed_.reset();
}

std::optional<SearchRequest> Localizer::takeSearchRequest() {
  std::optional<SearchRequest> r;
  r.swap(request_);
  return r;
}

void Localizer::addSearchResult(uint64_t id, const GlobalResult& result) {
  if (id != 0 && id == in_flight_)
    landed_ = result;
}

MatchPrior Localizer::motionPrior(const Pose2D& predicted, const Pose2D& delta) const {
  return minor::motionPrior(options_.motion, predicted, delta, options_.prior_min_xy,
                            options_.prior_min_theta);
}

void Localizer::seed(const Pose2D& pose, double sigma_xy, double sigma_theta, uint64_t salt) {
  Rng rng(mixSeed(options_.seed ^ mixSeed(salt + 0x5EEDULL)));
  particles_.assign(static_cast<size_t>(options_.particles), Particle{pose, 0.0});
  for (size_t i = 1; i < particles_.size(); ++i)
    particles_[i].pose = Pose2D(pose.x + rng.normal(sigma_xy), pose.y + rng.normal(sigma_xy),
                                normalizeAngle(pose.theta + rng.normal(sigma_theta)));
  best_ = 0;
}

Pose2D Localizer::updateFilter(const ScanPoints& points, const Pose2D& delta, uint64_t salt) {
  const int n = static_cast<int>(particles_.size());
  const uint64_t scan_seed = mixSeed(options_.seed ^ mixSeed(salt + 1));
  std::vector<MatchResult> matches(static_cast<size_t>(n));
  std::vector<double> log_weights(static_cast<size_t>(n));
  const double fit_weight = static_cast<double>(points.match.size()) / options_.match_temperature;
  pool_->parallelFor(n, [&](int i) {
    const Particle& p = particles_[static_cast<size_t>(i)];
    Rng rng(mixSeed(scan_seed + static_cast<uint64_t>(i)));
    const Pose2D start = sampleMotion(p.pose, delta, options_.motion, &rng);
    MatchPrior prior = motionPrior(p.pose.compose(delta), delta);
    prior.fit_weight = fit_weight;
    const MatchResult m = matchScan(map_, points.match, start, options_.matcher, &rng, &prior);
    double lw = p.log_weight - prior.cost(m.pose);
    if (m.fit.valid())
      lw -= m.fit.points * m.fit.normalized() / options_.weight_temperature;
    matches[static_cast<size_t>(i)] = m;
    log_weights[static_cast<size_t>(i)] = lw;
  });
  for (int i = 0; i < n; ++i) {
    particles_[static_cast<size_t>(i)].pose = matches[static_cast<size_t>(i)].pose;
    particles_[static_cast<size_t>(i)].log_weight = log_weights[static_cast<size_t>(i)];
  }
  std::vector<double> w = normalizeLogWeights(log_weights);
  best_ = static_cast<int>(std::max_element(w.begin(), w.end()) - w.begin());
  const Pose2D best = particles_[static_cast<size_t>(best_)].pose;
  if (n > 1 && effectiveSampleSize(w) < options_.resample_threshold * n) {
    Rng rng(mixSeed(scan_seed ^ 0x5245534D504C45ULL));
    const std::vector<int> parents = lowVarianceResample(w, rng.uniform());
    std::vector<Particle> next(parents.size());
    int new_best = -1;
    for (size_t m = 0; m < parents.size(); ++m) {
      next[m] = {particles_[static_cast<size_t>(parents[m])].pose, 0.0};
      if (new_best < 0 && parents[m] == best_)
        new_best = static_cast<int>(m);
    }
    particles_.swap(next);
    best_ = std::max(new_best, 0);
  } else {
    const double top = particles_[static_cast<size_t>(best_)].log_weight;
    for (auto& p : particles_)
      p.log_weight -= top;
  }
  return best;
}

Pose2D Localizer::trackBest(const ScanPoints& points, const Pose2D& delta, double stamp) const {
  const Pose2D& from = particles_[static_cast<size_t>(best_)].pose;
  MatchPrior prior = motionPrior(from.compose(delta), delta);
  if (points.match.empty())
    return prior.mean;
  prior.fit_weight = static_cast<double>(points.match.size()) / options_.match_temperature;
  Rng rng(mixSeed(options_.seed ^ mixSeed(static_cast<uint64_t>(std::llround(stamp * 1e6)))));
  return matchScan(map_, points.match, prior.mean, options_.tracker, &rng, &prior).pose;
}

std::array<double, 9> Localizer::particleCovariance() const {
  std::vector<Pose2D> poses;
  poses.reserve(particles_.size());
  for (const auto& p : particles_)
    poses.push_back(p.pose);
  return weightedCovariance(poses, weights());
}

std::array<double, 9> Localizer::matchCovariance(const ScanPoints& points,
                                                 const Pose2D& pose) const {
  std::array<double, 9> c{};
  if (points.match.empty())
    return c;
  // The match's uncertainty: the inverse of its cost's curvature (a Laplace
  // approximation), bounded so that a corridor gives a long ellipse, not infinity.
  const std::array<double, 9> h =
      matchHessian(map_, points.match, pose,
                   static_cast<double>(points.match.size()) / options_.match_temperature, nullptr);
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      m(r, k) = h[static_cast<size_t>(r * 3 + k)];
  const Eigen::Matrix3d cov =
      boundedInformation(0.5 * (m + m.transpose()), kMinInformation, kMaxInformation).inverse();
  for (int r = 0; r < 3; ++r)
    for (int k = 0; k < 3; ++k)
      c[static_cast<size_t>(r * 3 + k)] = cov(r, k);
  return c;
}

bool Localizer::searchDue(const Pose2D& odom, double stamp) const {
  if (in_flight_ != 0)
    return false;
  if (!last_search_odom_)
    return true;
  // Standing still with a place found by a wide margin: another look, at a newer scan.
  for (const PoseHypothesis& h : hypotheses_.hypotheses())
    if (h.still_searches > 0 && stamp - last_search_stamp_ >= options_.still_search_period)
      return true;
  // Searches that keep failing (the robot is off the map, or in a long stretch
  // of alike places) come farther apart: twice as far after every four, up to
  // eight times.
  const double every = options_.search_travel * (1 << std::min<size_t>(failed_searches_ / 4, 3));
  const Pose2D d = last_search_odom_->between(odom);
  return travel(d) >= every || std::abs(d.theta) >= every;
}

LocalizationUpdate Localizer::addScan(const ScanPoints& points, double stamp, const Pose2D& odom) {
  LocalizationUpdate u;
  const uint64_t salt = ++scans_;
  global_.addScan(points.hits, odom);
  const bool had_pose = state_ != LocalizerState::kSearching;
  Pose2D estimate;
  if (had_pose)
    estimate = particles_[static_cast<size_t>(best_)].pose.compose(update_odom_.between(odom));

  if (pending_pose_) {
    seed(*pending_pose_, pending_sigma_xy_, pending_sigma_theta_, salt);
    pending_pose_.reset();
    forgetSearches();
    u.relocalized = true;
  } else if (state_ != LocalizerState::kTracking) {
    if (searchDue(odom, stamp)) {
      // The window holds one scan (standing still): the look is at this newer one.
      if (global_.scanCount() == 1) {
        global_.clearScans();
        global_.addScan(points.hits, odom);
      }
      // Lost, the odometry may be why: the newest scan alone is searched too.
      SearchRequest request{global_.job(state_ == LocalizerState::kLost), next_search_id_++};
      in_flight_ = request.id;
      last_search_odom_ = odom;
      last_search_stamp_ = stamp;
      if (options_.background_search)
        request_ = std::move(request);
      else
        landed_ = request.job.run();
    }
    if (landed_) {
      u.searched = true;
      u.search = *landed_;
      landed_.reset();
      in_flight_ = 0;
      ++searches_;
      // Every place the search proposes is carried by odometry and scored
      // against the scans until travel tells them apart.
      hypotheses_.addSearch(u.search, points.match, odom,
                            mixSeed(options_.seed ^ mixSeed(salt + 0x4C4F4F4BULL)));
      // Only a search that finds one place by itself resets the back-off: alike
      // places already kept are told apart by travel, not by more searches.
      failed_searches_ = u.search.status == GlobalResult::Status::kFound ? 0 : failed_searches_ + 1;
    }
    hypotheses_.addScan(points.match, odom, mixSeed(options_.seed ^ mixSeed(salt + 0x4859ULL)));
    u.hypotheses = static_cast<int>(hypotheses_.hypotheses().size());
    if (const std::optional<Pose2D> verified = hypotheses_.verified(odom)) {
      const Pose2D at = *verified;
      forgetSearches();
      const bool same_place =
          had_pose && travel(estimate.between(at)) < options_.global.distinct_xy &&
          std::abs(normalizeAngle(at.theta - estimate.theta)) < options_.global.distinct_theta;
      if (same_place) {
        state_ = LocalizerState::kTracking;  // it was here after all: no jump
        lost_.reset();
      } else {
        seed(at, options_.seed_sigma_xy, options_.seed_sigma_theta, salt);
        u.relocalized = true;
        u.verified = true;
      }
      failed_searches_ = 0;
    }
  }
  if (u.relocalized || (u.searched && state_ == LocalizerState::kTracking))
    failed_searches_ = 0;
  if (u.relocalized) {
    if (had_pose || relocalizations_ > 0 || map_to_odom_)
      ++relocalizations_;
    state_ = LocalizerState::kTracking;
    lost_.reset();
    update_odom_ = odom;
    estimate = particles_[0].pose;
  }
  u.state = state_;
  if (state_ == LocalizerState::kSearching)
    return u;

  if (!u.relocalized) {
    const Pose2D delta = update_odom_.between(odom);
    if (travel(delta) >= options_.minimum_travel_distance ||
        std::abs(delta.theta) >= options_.minimum_travel_heading) {
      estimate = updateFilter(points, delta, salt);
      update_odom_ = odom;
      u.updated = true;
    } else {
      estimate = trackBest(points, delta, stamp);
    }
  }
  u.quality = assessQuality(map_, points.match, estimate, particleCovariance(), options_.quality);
  if (state_ == LocalizerState::kTracking && lost_.update(u.quality, stamp)) {
    state_ = LocalizerState::kLost;
    ++lost_count_;
    u.became_lost = true;
    // The scans kept so far may be of the place the robot was taken from.
    global_.clearScans();
    global_.addScan(points.hits, odom);
    forgetSearches();
  }
  u.state = state_;
  u.has_pose = true;
  u.pose = estimate;
  // The match's part is worked out at updates only (it changes little between
  // them, and costs as much as a tracking climb).
  if (u.updated || u.relocalized || !have_match_covariance_) {
    match_covariance_ = matchCovariance(points, estimate);
    have_match_covariance_ = true;
  }
  u.covariance = particleCovariance();
  for (size_t i = 0; i < 9; ++i)
    u.covariance[i] += match_covariance_[i];

  // map->odom: the one allowed jump at a (re)seeding, small steps otherwise.
  const Pose2D target = estimate.compose(odom.inverse());
  if (!map_to_odom_ || u.relocalized) {
    map_to_odom_ = target;
  } else {
    Pose2D& m = *map_to_odom_;
    const double dx = target.x - m.x, dy = target.y - m.y, d = std::hypot(dx, dy);
    const double k = d > options_.max_correction_xy ? options_.max_correction_xy / d : 1.0;
    const double dt = normalizeAngle(target.theta - m.theta);
    m = Pose2D(m.x + k * dx, m.y + k * dy,
               normalizeAngle(m.theta + std::clamp(dt, -options_.max_correction_theta,
                                                   options_.max_correction_theta)));
  }
  u.map_to_odom = *map_to_odom_;
  return u;
}

std::vector<Pose2D> Localizer::particlePoses() const {
  std::vector<Pose2D> out;
  for (const Particle& p : particles_)
    out.push_back(p.pose);
  return out;
}

std::vector<double> Localizer::weights() const {
  std::vector<double> lw;
  for (const Particle& p : particles_)
    lw.push_back(p.log_weight);
  return lw.empty() ? lw : normalizeLogWeights(lw);
}

}  // namespace minor
