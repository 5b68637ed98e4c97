#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>

#include "filter_input.h"
#include "minor/map_export.h"
#include "minor/particle_filter.h"
#include "synthetic_world.h"

using namespace minor;

namespace {

// A 9 m x 7 m room with furniture; the robot drives a loop through it.
SyntheticWorld houseWorld() {
  SyntheticWorld w;
  w.addPolygon({{-4.0, -3.0}, {5.0, -3.0}, {5.0, 4.0}, {-4.0, 4.0}});
  w.addBox(0.5, 0.5, 0.6, 0.4);
  w.addBox(-2.5, 2.5, 0.3, 0.3);
  w.addBox(3.5, -1.8, 0.4, 0.3);
  w.addBox(3.0, 2.7, 0.5, 0.2);
  w.addSegment({-4.0, 1.0}, {-2.8, 1.0});
  return w;
}

struct SimRun {
  std::vector<Pose2D> truth;
  std::vector<Pose2D> odom;
  std::vector<LaserScan> scans;
};

// A loop around the central box at ~0.2 m/s, 5 Hz scans, noisy wheel odometry.
SimRun makeRun(const SyntheticWorld& w, int steps, uint64_t seed) {
  SimRun run;
  Rng rng(seed);
  Pose2D truth(-2.0, -1.5, 0.0), odom = truth;
  odom = Pose2D();  // odometry starts at zero wherever the robot is
  const double dt = 0.2;
  for (int i = 0; i < steps; ++i) {
    run.truth.push_back(truth);
    run.odom.push_back(odom);
    run.scans.push_back(w.scan(truth, 360, -kPi, kPi / 180, 0.12, 3.5, 0.01, &rng));
    // Steer around the rectangle (-2,-1.5) .. (3,2.2).
    const double v = 0.2;
    double omega = 0.0;
    const bool corner = (truth.x > 2.7 && truth.theta < 1.4 && truth.theta > -0.2) ||
                        (truth.y > 1.9 && truth.theta < 3.0 && truth.theta > 1.2) ||
                        (truth.x < -1.7 && std::abs(truth.theta) > 2.9) ||
                        (truth.y < -1.2 && truth.theta < -1.3 && truth.theta > -2.0);
    if (corner)
      omega = 0.8;
    const Pose2D step(v * dt, 0.0, omega * dt);
    truth = truth.compose(step);
    // Odometry: 3 % scale error on translation, 4 % on rotation, plus jitter.
    const Pose2D noisy(step.x * 1.03 + rng.normal(0.003), rng.normal(0.002),
                       step.theta * 1.04 + rng.normal(0.004));
    odom = odom.compose(noisy);
  }
  return run;
}

SlamOptions testOptions(int threads) {
  SlamOptions o;
  o.particles = 8;
  o.threads = threads;
  o.seed = 11;
  o.scan.match_point_spacing = 0.05;
  return o;
}

double ate(const std::vector<StampedPose>& est, const SimRun& run) {
  // The map frame is the robot's start pose.
  const Pose2D start = run.truth.front();
  double sq = 0.0;
  for (size_t i = 0; i < est.size(); ++i) {
    const Pose2D t = start.between(run.truth[i]);
    sq += std::pow(est[i].pose.x - t.x, 2) + std::pow(est[i].pose.y - t.y, 2);
  }
  return std::sqrt(sq / est.size());
}

std::vector<StampedPose> runFilter(ParticleFilter* pf, const SimRun& run, bool use_odom) {
  for (size_t i = 0; i < run.scans.size(); ++i) {
    addScan(pf, run.scans[i], 0.2 * i,
            use_odom ? std::optional<Pose2D>(run.odom[i]) : std::nullopt);
  }
  return pf->bestTrajectory();
}

// Share of world-wall sample points whose cell (or a neighbour) the map marks occupied.
double wallRecall(const ParticleFilter& pf, const SyntheticWorld& w, const Pose2D& start) {
  const OccupancyGrid& g = pf.best().map;
  int seen = 0, hit = 0;
  for (const auto& s : w.segments()) {
    const double len = std::hypot(s.b.x - s.a.x, s.b.y - s.a.y);
    for (double t = 0; t <= len; t += 0.05) {
      const Point2D wp = {s.a.x + (s.b.x - s.a.x) * t / len, s.a.y + (s.b.y - s.a.y) * t / len};
      const Point2D mp = start.inverse().transform(wp);
      const int cx = g.cellIndex(mp.x), cy = g.cellIndex(mp.y);
      if (!g.observed(cx, cy))
        continue;
      ++seen;
      bool occ = false;
      for (int dx = -1; dx <= 1; ++dx)
        for (int dy = -1; dy <= 1; ++dy)
          occ |= occupancyPercent(g.value(cx + dx, cy + dy)) >= 65;
      hit += occ;
    }
  }
  return seen ? static_cast<double>(hit) / seen : 0.0;
}

}  // namespace

TEST(ParticleFilter, TracksTheTruePathWithNoisyOdometry) {
  const SyntheticWorld w = houseWorld();
  const SimRun run = makeRun(w, 300, 3);
  ParticleFilter pf(testOptions(2));
  const auto est = runFilter(&pf, run, true);
  ASSERT_EQ(est.size(), run.scans.size());
  EXPECT_LT(ate(est, run), 0.05);
  // Over run seeds 3..7 the recall lies in 0.892..0.909, with the climb's motion
  // prior and without it alike; 0.9 sat in the middle of that spread.
  EXPECT_GT(wallRecall(pf, w, run.truth.front()), 0.88);
  EXPECT_GT(pf.neff(), 0.0);
  EXPECT_EQ(pf.particles().size(), 8u);
}

TEST(ParticleFilter, TracksWithoutOdometry) {
  const SyntheticWorld w = houseWorld();
  const SimRun run = makeRun(w, 300, 4);
  SlamOptions o = testOptions(2);
  o.use_odom = false;
  ParticleFilter pf(o);
  const auto est = runFilter(&pf, run, false);
  EXPECT_LT(ate(est, run), 0.05);
}

TEST(ParticleFilter, BitIdenticalAcrossRunsAndThreadCounts) {
  const SyntheticWorld w = houseWorld();
  const SimRun run = makeRun(w, 80, 5);
  ParticleFilter a(testOptions(1)), b(testOptions(2)), c(testOptions(2));
  const auto ta = runFilter(&a, run, true), tb = runFilter(&b, run, true),
             tc = runFilter(&c, run, true);
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].pose.x, tb[i].pose.x);
    EXPECT_EQ(ta[i].pose.theta, tb[i].pose.theta);
    EXPECT_EQ(tb[i].pose.y, tc[i].pose.y);
  }
  EXPECT_EQ(exportGrid(a.best().map).raw, exportGrid(b.best().map).raw);
  for (size_t i = 0; i < a.particles().size(); ++i)
    EXPECT_EQ(a.particles()[i].pose.x, b.particles()[i].pose.x);
}

namespace {

// A 2 m wide, 30 m long corridor with pillars along both walls, driven straight
// through at 0.2 m/s with 5 Hz scans and noisy odometry.
SimRun corridorRun(int steps, uint64_t seed, SyntheticWorld* w) {
  w->addPolygon({{-1.0, -1.0}, {30.0, -1.0}, {30.0, 1.0}, {-1.0, 1.0}});
  for (double x = 0.5; x < 30.0; x += 1.7)
    w->addBox(x, x < 15.0 ? -0.85 : 0.85, 0.15, 0.15);
  SimRun run;
  Rng rng(seed);
  Pose2D truth(0.0, 0.0, 0.0), odom;
  for (int i = 0; i < steps; ++i) {
    run.truth.push_back(truth);
    run.odom.push_back(odom);
    run.scans.push_back(w->scan(truth, 360, -kPi, kPi / 180, 0.12, 3.5, 0.01, &rng));
    const Pose2D step(0.04, 0.0, 0.0);
    truth = truth.compose(step);
    odom = odom.compose(
        Pose2D(step.x * 1.03 + rng.normal(0.003), rng.normal(0.002), rng.normal(0.004)));
  }
  return run;
}

}  // namespace

TEST(ParticleFilter, ResamplingSharesTilesInsteadOfCopyingMaps) {
  // Resampling copies a particle by reference: its children share every tile and
  // un-share only the ones they write, i.e. the tiles in view. Tiles the robot
  // has left behind must therefore stay shared by the whole cloud.
  SyntheticWorld w;
  const SimRun run = corridorRun(300, 7, &w);  // 12 m: the start is far out of view
  SlamOptions o = testOptions(2);
  o.resample_threshold = 1.01;  // resample after every scan
  o.weight_temperature = 0.05;  // and let the best particle win, so lineages merge
  ParticleFilter pf(o);
  runFilter(&pf, run, true);
  const auto& ps = pf.particles();
  const OccupancyGrid& g0 = ps[0].map;
  int x0, y0, x1, y1;
  ASSERT_TRUE(g0.bounds(&x0, &y0, &x1, &y1));
  const Pose2D here = pf.bestPose();
  const double reach = 3.5 + o.map.hole_width + 0.5;  // range, hole and slack (m)
  std::set<const Tile*> distinct;
  size_t total = 0, behind = 0, behind_shared = 0;
  for (int cy = y0; cy <= y1; cy += kTileSize)
    for (int cx = x0; cx <= x1; cx += kTileSize) {
      // Tile corners nearest to the robot: all out of reach means out of view.
      const double nx = std::clamp(here.x, cx * o.resolution, (cx + kTileSize) * o.resolution);
      const double ny = std::clamp(here.y, cy * o.resolution, (cy + kTileSize) * o.resolution);
      const bool out_of_view = std::hypot(nx - here.x, ny - here.y) > reach;
      for (const Particle& p : ps) {
        const Tile* t = p.map.tile(cx, cy);
        if (!t)
          continue;
        ++total;
        distinct.insert(t);
        if (!out_of_view)
          continue;
        ++behind;
        behind_shared += p.map.sharesTileWith(g0, cx, cy);
      }
    }
  ASSERT_GE(behind, 8u * 4u);  // a few tiles per particle left behind
  EXPECT_EQ(behind_shared, behind);
  // Memory: tiles left behind exist once for the whole cloud; only the ones in
  // view have a private copy per particle.
  EXPECT_LE(distinct.size(), behind / ps.size() + (total - behind));
}

TEST(ParticleFilter, ResetForgetsTheMap) {
  const SyntheticWorld w = houseWorld();
  const SimRun run = makeRun(w, 10, 8);
  ParticleFilter pf(testOptions(1));
  runFilter(&pf, run, true);
  EXPECT_TRUE(pf.initialized());
  pf.reset();
  EXPECT_FALSE(pf.initialized());
  EXPECT_EQ(pf.best().map.tileCount(), 0u);
  EXPECT_EQ(pf.bestPose().x, 0.0);
}

TEST(ParticleFilter, CovarianceReflectsTheCloud) {
  const SyntheticWorld w = houseWorld();
  const SimRun run = makeRun(w, 30, 9);
  ParticleFilter pf(testOptions(2));
  runFilter(&pf, run, true);
  const auto c = pf.covariance();
  EXPECT_GE(c[0], 0.0);
  EXPECT_GE(c[4], 0.0);
  EXPECT_GE(c[8], 0.0);
  EXPECT_NEAR(c[1], c[3], 1e-15);
  EXPECT_LT(c[0], 0.05);
}

TEST(ParticleFilter, ScansCorrectOdometryThatMisjudgesDistance) {
  // A 40 m corridor with door niches, seen by a forward-only 180-degree laser
  // (1 degree, 50 m, 1 cm noise) while odometry overstates or understates every
  // step by 3 %: the motion prior must not drag the estimate to the odometry.
  SyntheticWorld w;
  for (double x = -1.0; x < 45.0; x += 3.0) {
    w.addSegment({x, 1.0}, {x + 2.0, 1.0});
    w.addSegment({x + 2.0, 1.0}, {x + 2.0, 1.3});
    w.addSegment({x + 2.0, 1.3}, {x + 3.0, 1.3});
    w.addSegment({x + 3.0, 1.3}, {x + 3.0, 1.0});
    w.addSegment({x + 0.5, -1.0}, {x + 2.5, -1.0});
    w.addSegment({x + 2.5, -1.0}, {x + 2.5, -1.3});
    w.addSegment({x + 2.5, -1.3}, {x + 3.5, -1.3});
    w.addSegment({x + 3.5, -1.3}, {x + 3.5, -1.0});
  }
  for (double odom_scale : {0.97, 1.03}) {
    SlamOptions o;
    o.particles = 3;
    o.threads = 2;
    o.scan.match_point_spacing = 0.05;
    ParticleFilter pf(o);
    Rng rng(11);
    const Pose2D start(0.0123, 0.0371, 0.0);  // off the cell grid
    Pose2D truth = start, odom;
    for (int i = 0; i <= 200; ++i) {
      addScan(&pf, w.scan(truth, 180, -kPi / 2, kPi / 180, 0.1, 50.0, 0.01, &rng), 0.2 * i, odom);
      truth = truth.compose(Pose2D(0.2, 0.0, 0.0));
      odom = odom.compose(Pose2D(0.2 * odom_scale, 0.0, 0.0));
    }
    // The filter's map frame is the first pose: 40 m travelled, and odometry
    // would say 38.8 or 41.2.
    const Pose2D e = pf.bestPose();
    EXPECT_NEAR(e.x, 40.0, 0.1) << "odometry scale " << odom_scale;
    EXPECT_NEAR(e.y, 0.0, 0.1) << "odometry scale " << odom_scale;
    EXPECT_NEAR(e.theta, 0.0, 0.01) << "odometry scale " << odom_scale;
  }
}

// The along-track bias: in a corridor whose walls say nothing about progress
// along it, the scan matcher once matched every step about 3 % short (walls just
// come into view, or seen at a grazing angle, were fainter than walls passed, and
// a scan fitted better pulled back onto those). Perfect odometry, so that only the
// matching can shorten the path. What remains (under 2 % here, with 0.24 m
// between updates; the Radish logs' steps are within 0.6 %) is the frontier:
// the newest scan's points beyond the mapped wall.
TEST(ParticleFilter, StepsAlongACorridorAreNotMatchedShort) {
  SyntheticWorld w;
  w.addSegment({-5.0, -0.75}, {40.0, -0.75});
  w.addSegment({-5.0, 0.75}, {40.0, 0.75});
  w.addSegment({-5.0, -0.75}, {-5.0, 0.75});
  Rng place(3);
  for (double x = -3.0; x < 40.0; x += 2.5 + 2.0 * place.uniform())
    w.addBox(x, place.uniform() < 0.5 ? 0.62 : -0.62, 0.1 + 0.1 * place.uniform(), 0.1);
  SlamOptions o;
  o.particles = 1;
  o.threads = 1;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;
  ParticleFilter pf(o);
  Rng rng(1);
  const double step = 0.24;
  const int steps = 125;  // 30 m
  Pose2D truth, odom;
  for (int i = 0; i <= steps; ++i) {
    addScan(&pf, w.scan(truth, 360, -kPi, kPi / 180, 0.12, 3.5, 0.01, &rng), 0.2 * i, odom);
    truth = truth.compose(Pose2D(step, 0.0, 0.0));
    odom = truth;
  }
  const double travelled = pf.bestPose().x, expected = step * steps;
  // Measured: 0.962 before (the along-track bias), 0.982 after.
  EXPECT_GT(travelled / expected, 0.975) << travelled << " m of " << expected;
  EXPECT_LT(travelled / expected, 1.01) << travelled << " m of " << expected;
}

// A scan between updates is placed by the best map where the odometry misplaced
// it, and the filter is left exactly as it was.
TEST(ParticleFilter, TrackPlacesSkippedScansWithoutChangingTheFilter) {
  const SyntheticWorld w = houseWorld();
  const SimRun run = makeRun(w, 160, 5);
  ParticleFilter pf(testOptions(2));
  for (int i = 0; i < 150; ++i)
    addScan(&pf, run.scans[i], 0.2 * i, run.odom[i]);
  const Pose2D best_before = pf.bestPose();
  const std::vector<double> weights_before = pf.weights();
  const size_t tiles_before = pf.best().map.tileCount();

  std::vector<ParticleFilter::TrackRequest> requests;
  std::vector<Pose2D> truth;
  std::vector<double> odom_error;
  for (int k = 1; k <= 4; ++k) {
    const int i = 149 + k;
    // The scan where the robot really is, odometry that is off by up to 0.1 m.
    const Pose2D slip(0.025 * k, -0.02 * k, 0.01 * k);
    ParticleFilter::TrackRequest r{0.2 * i, run.odom[i].compose(slip), {}};
    ASSERT_EQ(convertScan(run.scans[i], LaserMount(), pf.options().scan, &r.points),
              ScanStatus::kOk);
    requests.push_back(r);
    // Where the map puts the robot: the best pose moved by the true motion.
    truth.push_back(best_before.compose(run.truth[149].between(run.truth[i])));
    const Pose2D predicted = best_before.compose(run.odom[149].between(r.odom));
    odom_error.push_back(std::hypot(predicted.x - truth.back().x, predicted.y - truth.back().y));
  }
  const auto tracked = pf.track(requests);
  ASSERT_EQ(tracked.size(), requests.size());
  for (size_t k = 0; k < tracked.size(); ++k) {
    ASSERT_TRUE(tracked[k]);
    const double err = std::hypot(tracked[k]->x - truth[k].x, tracked[k]->y - truth[k].y);
    EXPECT_LT(err, 0.03) << "scan " << k << ", odometry off by " << odom_error[k];
    EXPECT_LT(err, 0.5 * odom_error[k]) << "scan " << k;
    EXPECT_LT(std::abs(normalizeAngle(tracked[k]->theta - truth[k].theta)), 0.02);
  }
  EXPECT_GT(odom_error.back(), 0.1);

  // Nothing changed, and the same request gives the same answer.
  EXPECT_EQ(pf.bestPose().x, best_before.x);
  EXPECT_EQ(pf.bestPose().theta, best_before.theta);
  EXPECT_EQ(pf.weights(), weights_before);
  EXPECT_EQ(pf.best().map.tileCount(), tiles_before);
  EXPECT_EQ(pf.scanCount(), 150u);
  const auto again = pf.track(requests);
  for (size_t k = 0; k < tracked.size(); ++k)
    EXPECT_EQ(again[k]->x, tracked[k]->x);

  // Nothing to say without odometry or points, or before the first scan.
  std::vector<ParticleFilter::TrackRequest> empty{{30.0, run.odom[150], {}}};
  EXPECT_FALSE(pf.track(empty).front());
  ParticleFilter fresh(testOptions(1));
  EXPECT_FALSE(fresh.track(requests).front());
  SlamOptions no_odom = testOptions(1);
  no_odom.use_odom = false;
  ParticleFilter scans_only(no_odom);
  addScan(&scans_only, run.scans[0], 0.0, std::nullopt);
  EXPECT_FALSE(scans_only.track(requests).front());
}
