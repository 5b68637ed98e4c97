// Issue 15: the pose graph, the closure search and its verification.
#include <gtest/gtest.h>

#include <cmath>

#include "minor/branch_and_bound.h"
#include "minor/loop_closer.h"
#include "minor/map_update.h"
#include "minor/mapper.h"
#include "minor/pose_graph.h"
#include "synthetic_world.h"

using namespace minor;

namespace {

double angleDeg(double a) {
  return std::abs(normalizeAngle(a)) * 180.0 / kPi;
}

// A 9 m x 7 m furnished room (the gtests' house).
SyntheticWorld furnishedRoom(double ox = 0.0) {
  SyntheticWorld w;
  w.addPolygon({{ox - 4.0, -3.0}, {ox + 5.0, -3.0}, {ox + 5.0, 4.0}, {ox - 4.0, 4.0}});
  w.addBox(ox + 0.5, 0.5, 0.6, 0.4);
  w.addBox(ox - 2.5, 2.5, 0.3, 0.3);
  w.addBox(ox + 3.5, -1.8, 0.4, 0.3);
  w.addSegment({ox - 4.0, 1.0}, {ox - 2.8, 1.0});
  return w;
}

std::shared_ptr<const CompactScan> keep(const SyntheticWorld& w, const Pose2D& pose, Rng* rng,
                                        double range = 8.0) {
  ScanPoints pts;
  ScanOptions so;
  so.no_return_clear_range = 1.0;
  EXPECT_EQ(convertScan(w.scan(pose, 360, -kPi, kPi / 180, 0.12, range, 0.01, rng), LaserMount(),
                        so, &pts),
            ScanStatus::kOk);
  return std::make_shared<const CompactScan>(compactScan(pts));
}

}  // namespace

// A square loop of 40 one-metre steps whose first guess drifts (odometry 3 %
// long and turning 2 degrees too far at each corner), with precise steps and one
// closure from the last node to the first: after optimisation every node is
// within 1 cm and 0.5 degrees of the truth.
TEST(PoseGraph, ASquareLoopWithDriftingOdometryClosesToTheTruth) {
  std::vector<Pose2D> truth = {Pose2D()};
  for (int side = 0; side < 4; ++side)
    for (int k = 0; k < 10; ++k)
      truth.push_back(truth.back().compose(Pose2D(1.0, 0.0, k == 9 ? kPi / 2 : 0.0)));
  Rng rng(2);
  PoseGraph g;
  Pose2D guess;
  g.addNode(guess);
  for (size_t i = 1; i < truth.size(); ++i) {
    const Pose2D step = truth[i - 1].between(truth[i]);
    guess = guess.compose(Pose2D(step.x * 1.03, step.y, step.theta * 1.02 + 0.002));
    g.addNode(guess);
    PoseGraphEdge e;
    e.from = static_cast<int>(i - 1);
    e.to = static_cast<int>(i);
    e.measurement = Pose2D(step.x + rng.normal(0.0005), step.y + rng.normal(0.0005),
                           step.theta + rng.normal(0.0001));
    e.information = Eigen::Vector3d(1e6, 1e6, 4e6).asDiagonal();
    g.addEdge(e);
  }
  const Pose2D off = truth.back();
  EXPECT_GT(std::hypot(guess.x - off.x, guess.y - off.y), 1.0) << "the first guess must drift";
  PoseGraphEdge closure;
  closure.from = static_cast<int>(truth.size()) - 1;
  closure.to = 0;
  closure.measurement = truth.back().between(truth.front());
  closure.information = Eigen::Vector3d(1e6, 1e6, 4e6).asDiagonal();
  closure.kind = PoseGraphEdge::Kind::kClosure;
  g.addEdge(closure);
  ASSERT_TRUE(g.optimize(OptimizeOptions()).ok);
  for (size_t i = 0; i < truth.size(); ++i) {
    const Pose2D& p = g.poses()[i];
    EXPECT_LT(std::hypot(p.x - truth[i].x, p.y - truth[i].y), 0.01) << "node " << i;
    EXPECT_LT(angleDeg(p.theta - truth[i].theta), 0.5) << "node " << i;
  }
  EXPECT_LT(g.residual(g.edges().back()), 3.0);
}

// A closure that contradicts the rest is held back by the robust loss (it pulls
// less than a plain one would), and shows as a large residual.
TEST(PoseGraph, AWrongClosureShowsAsALargeResidual) {
  auto build = [](PoseGraphEdge::Kind kind) {
    PoseGraph g;
    for (int i = 0; i <= 10; ++i)
      g.addNode(Pose2D(i * 1.0, 0.0, 0.0));
    for (int i = 1; i <= 10; ++i) {
      PoseGraphEdge e;
      e.from = i - 1;
      e.to = i;
      e.measurement = Pose2D(1.0, 0.0, 0.0);
      e.information = Eigen::Vector3d(1e4, 1e4, 1e4).asDiagonal();
      g.addEdge(e);
    }
    PoseGraphEdge wrong;
    wrong.from = 0;
    wrong.to = 10;
    wrong.measurement = Pose2D(8.0, 1.5, 0.3);  // the chain says (10, 0, 0)
    wrong.information = Eigen::Vector3d(1e4, 1e4, 1e4).asDiagonal();
    wrong.kind = kind;
    g.addEdge(wrong);
    EXPECT_TRUE(g.optimize(OptimizeOptions()).ok);
    return g;
  };
  const PoseGraph robust = build(PoseGraphEdge::Kind::kClosure);
  const PoseGraph plain = build(PoseGraphEdge::Kind::kSequential);
  auto moved = [](const PoseGraph& g) {
    return std::hypot(g.poses()[10].x - 10.0, g.poses()[10].y);
  };
  EXPECT_GT(robust.residual(robust.edges().back()), 10.0);
  EXPECT_LT(moved(robust), 0.75 * moved(plain))
      << "robust " << moved(robust) << " m, plain " << moved(plain) << " m";
}

// The search finds a scan 0.5 m and 10 degrees away from where it was expected,
// on a submap of a room, to a cell and a step; the loop closer refines it to
// centimetres.
TEST(LoopCloser, FindsAHalfMetreTenDegreeOffset) {
  const SyntheticWorld w = furnishedRoom();
  Rng rng(1);
  std::vector<LoopNode> nodes;
  for (int i = 0; i < 30; ++i) {
    LoopNode n;
    n.pose = Pose2D(-2.0 + 0.1 * i, -1.0, 0.05 * i);
    n.scan = keep(w, n.pose, &rng);
    nodes.push_back(n);
  }
  LoopClosureOptions o;
  o.submap_size = 30;
  LoopCloser closer(o, MapUpdateOptions(), 0.05);
  const Submap sub = closer.buildSubmap(nodes, 0);
  MatchGrid grid(sub.field, 7);

  const Pose2D truth(1.0, 1.5, 0.3);  // in the submap's (node 0's) frame
  const Pose2D in_map = nodes[0].pose.compose(truth);
  const std::vector<Point2D> points = scanPointsWithin(*keep(w, in_map, &rng), 25.0, 0.1);
  WindowSearch ws;
  ws.centre = truth.compose(Pose2D(0.4, -0.3, 10.0 * kPi / 180));  // 0.5 m, 10 degrees off
  ws.xy = 0.8;
  ws.theta = 0.3;
  ws.min_score = 0.3;
  const WindowMatch m = searchWindow(grid, points, ws);
  ASSERT_TRUE(m.found);
  EXPECT_LT(std::hypot(m.pose.x - truth.x, m.pose.y - truth.y), 0.08);
  EXPECT_LT(angleDeg(m.pose.theta - truth.theta), 1.0);
  // Branch and bound scored a small part of the window.
  EXPECT_LT(m.evaluated, 20000);

  // The whole search: the node 0.5 m / 10 degrees off its place in the graph.
  LoopNode n;
  n.pose = in_map.compose(Pose2D(0.4, -0.3, 10.0 * kPi / 180)).compose(Pose2D());
  n.scan = keep(w, in_map, &rng);
  // Far along a path that came back: the window grows to take in the offset.
  std::vector<LoopNode> run = nodes;
  for (int i = 0; i < 40; ++i) {
    LoopNode away;
    away.pose = Pose2D(-2.0 + 3.0 + 0.5 * i, -1.0, 0.0);
    away.scan = nodes.back().scan;
    run.push_back(away);
  }
  run.push_back(n);
  LoopClosureOptions wide = o;
  wide.min_xy = 0.8;
  wide.min_theta = 0.3;
  LoopCloser searcher(wide, MapUpdateOptions(), 0.05);
  LoopStats stats;
  const auto found = searcher.search(run, static_cast<int>(run.size()) - 1, {}, &stats);
  ASSERT_EQ(found.size(), 1u) << stats.rejected_score << " low, " << stats.rejected_edge
                              << " on the edge, " << stats.rejected_ambiguous << " ambiguous";
  EXPECT_EQ(found[0].from, 0);
  EXPECT_LT(std::hypot(found[0].measurement.x - truth.x, found[0].measurement.y - truth.y), 0.03);
  EXPECT_LT(angleDeg(found[0].measurement.theta - truth.theta), 0.5);
}

// A long corridor without features: every shift along it fits as well, and the
// closure is refused as ambiguous, not accepted at a guess.
// Back in a corridor without features: where along it the scan is, the match
// cannot say; across it and in heading it can. A closure may tie only those.
TEST(LoopCloser, AFeaturelessCorridorTiesOnlyAcrossIt) {
  SyntheticWorld w;
  w.addSegment({-30.0, -1.0}, {30.0, -1.0});
  w.addSegment({-30.0, 1.0}, {30.0, 1.0});
  Rng rng(4);
  std::vector<LoopNode> nodes;
  for (int i = 0; i < 30; ++i) {
    LoopNode n;
    n.pose = Pose2D(-3.0 + 0.2 * i, 0.0, 0.0);
    n.scan = keep(w, n.pose, &rng, 6.0);
    nodes.push_back(n);
  }
  for (int i = 0; i < 40; ++i) {  // away and back
    LoopNode n;
    n.pose = Pose2D(3.0 + 0.5 * i, 0.0, 0.0);
    n.scan = keep(w, n.pose, &rng, 6.0);
    nodes.push_back(n);
  }
  LoopNode back;
  back.pose = Pose2D(0.5, 0.0, 0.0);
  back.scan = keep(w, Pose2D(0.5, 0.0, 0.0), &rng, 6.0);
  nodes.push_back(back);
  LoopClosureOptions o;
  o.min_xy = 1.0;
  LoopCloser closer(o, MapUpdateOptions(), 0.05);
  LoopStats stats;
  const auto found = closer.search(nodes, static_cast<int>(nodes.size()) - 1, {}, &stats);
  EXPECT_GE(stats.candidates, 1u);
  for (const LoopClosure& c : found) {
    EXPECT_TRUE(c.partial);
    // The anchor is node 0 at (-3, 0): the scan is 3.5 m along, on the axis.
    EXPECT_NEAR(c.measurement.y, 0.0, 0.03);
    EXPECT_NEAR(c.measurement.theta, 0.0, 0.01);
    // Along the corridor: the information's floor, a standard deviation of
    // metres; across it and in heading, centimetres and about a degree.
    EXPECT_LT(c.information(0, 0), 1.0);
    EXPECT_GT(c.information(1, 1), 1.0 / (0.05 * 0.05));
    EXPECT_GT(c.information(2, 2), 1.0 / (0.02 * 0.02));
  }
  EXPECT_EQ(stats.partial, found.size());

  // Drift along the corridor (the graph has the scan 0.7 m further than it is)
  // is not corrected by a closure that cannot see it, nor made worse: along the
  // corridor the closure takes the graph's own guess; across it, the match.
  nodes.back().pose = Pose2D(1.2, 0.04, 0.0);
  LoopStats drift_stats;
  const auto drifted = closer.search(nodes, static_cast<int>(nodes.size()) - 1, {}, &drift_stats);
  ASSERT_FALSE(drifted.empty()) << drift_stats.rejected_score << " low, "
                                << drift_stats.rejected_ambiguous << " ambiguous";
  for (const LoopClosure& c : drifted) {
    ASSERT_TRUE(c.partial);
    EXPECT_NEAR(c.measurement.x, 4.2, 0.01);  // node 0 at x = -3
    EXPECT_NEAR(c.measurement.y, 0.0, 0.03);
  }
}

namespace {

// Two identical rooms 16 m apart, joined by a corridor between their doors.
SyntheticWorld twoRooms() {
  SyntheticWorld w;
  for (double ox : {0.0, 16.0}) {
    w.addSegment({ox, 0.0}, {ox + 8.0, 0.0});
    w.addSegment({ox, 0.0}, {ox, 6.0});
    w.addSegment({ox, 6.0}, {ox + 8.0, 6.0});
    w.addSegment({ox + 8.0, 0.0}, {ox + 8.0, 2.5});  // the door is (2.5, 3.5) on x = ox + 8
    w.addSegment({ox + 8.0, 3.5}, {ox + 8.0, 6.0});
    w.addBox(ox + 2.0, 4.5, 0.3, 0.3);
    w.addBox(ox + 5.5, 1.5, 0.5, 0.2);
  }
  w.addSegment({8.0, 2.5}, {16.0, 2.5});
  w.addSegment({8.0, 3.5}, {16.0, 3.5});
  return w;
}

// A few particles, a 5 m loop travel: what the two-room runs below share.
SlamOptions twoRoomsOptions() {
  SlamOptions o;
  o.particles = 3;
  o.threads = 2;
  o.scan.match_point_spacing = 0.05;
  o.scan.no_return_clear_range = 2.0;
  o.loop.min_travel = 5.0;
  return o;
}

// Drives a loop around room A, along the corridor, and a loop around room B
// (twice, so that B closes its own loop), feeding a Mapper; returns it.
std::unique_ptr<Mapper> driveTwoRooms(const SlamOptions& o, bool live = false,
                                      Pose2D* map_to_odom_before_finish = nullptr) {
  const SyntheticWorld w = twoRooms();
  auto m = std::make_unique<Mapper>(o, live);
  Rng rng(9);
  Pose2D truth(1.5, 1.5, 0.0), odom;
  double stamp = 0.0;
  auto step = [&](const Pose2D& motion) {
    truth = truth.compose(motion);
    odom = odom.compose(Pose2D(motion.x * 1.01 + rng.normal(0.002), rng.normal(0.001),
                               motion.theta * 1.01 + rng.normal(0.002)));
    ScanInput in{stamp += 0.2, {}, odom};
    convertScan(w.scan(truth, 360, -kPi, kPi / 180, 0.12, 8.0, 0.01, &rng), LaserMount(), o.scan,
                &in.points);
    m->addScan(std::move(in));
  };
  auto goTo = [&](double x, double y) {
    const double turn = normalizeAngle(std::atan2(y - truth.y, x - truth.x) - truth.theta);
    for (int k = 0; k < 10; ++k)
      step(Pose2D(0.0, 0.0, turn / 10));
    const double d = std::hypot(x - truth.x, y - truth.y);
    for (int k = 0; k < static_cast<int>(d / 0.05); ++k)
      step(Pose2D(0.05, 0.0, 0.0));
  };
  for (double ox : {0.0, 16.0}) {
    for (int lap = 0; lap < (ox > 0 ? 2 : 1); ++lap) {
      goTo(ox + 6.5, 1.0);
      goTo(ox + 6.5, 5.0);
      goTo(ox + 1.0, 5.0);
      goTo(ox + 1.0, 1.0);
    }
    goTo(ox + 7.0, 3.0);
    if (ox == 0.0)
      goTo(17.5, 3.0);
  }
  if (map_to_odom_before_finish)
    *map_to_odom_before_finish = m->mapToOdom();
  m->finish();
  return m;
}

}  // namespace

// Two identical rooms: a scan in room B fits room A's submaps as well as B's own.
// The search window comes from the uncertainty accumulated along the path, which
// keeps A out of reach, and a closure that slipped through would disagree with
// the graph: no closure between the rooms, while B closes its loop.
TEST(LoopCloser, TwoIdenticalRoomsAreNeverClosedOntoEachOther) {
  SlamOptions o = twoRoomsOptions();
  o.loop.search_interval = 5;
  auto count = [](const Mapper& m, size_t* across, size_t* within) {
    const auto history = m.filter().bestTrajectory();
    *across = *within = 0;
    for (const LoopClosure& c : m.loopClosures()) {
      if (!c.enabled)
        continue;
      // The map frame is the start pose (1.5, 1.5): room A is x < 6.5 in it,
      // room B x > 14.5, the corridor between.
      const double xa = history[static_cast<size_t>(c.from)].pose.x;
      const double xb = history[static_cast<size_t>(c.to)].pose.x;
      if ((xa < 6.5 && xb > 14.5) || (xb < 6.5 && xa > 14.5))
        ++*across;
      else
        ++*within;
    }
  };
  size_t across = 0, within = 0;
  count(*driveTwoRooms(o), &across, &within);
  EXPECT_EQ(across, 0u);
  EXPECT_GE(within, 1u) << "no closure at all: the search itself is not working";
}

// The live node's ~save_map finishes the run as slam_offline does: a last search
// and an optimisation of the whole graph, awaited. With no search during the run
// (so that nothing depends on when a live result came), the live and the offline
// runs end on the same closures, trajectory and map->odom, and map->odom moved
// with the correction.
TEST(LoopBackEnd, SavingALiveMapClosesTheLoopAsOfflineDoes) {
  SlamOptions o = twoRoomsOptions();
  o.loop.search_interval = 1000000;  // the final search only
  Pose2D live_before;
  const auto live = driveTwoRooms(o, true, &live_before);
  const auto offline = driveTwoRooms(o, false);
  const LoopStats ls = live->loopStats();
  EXPECT_EQ(ls.searches, 1u);
  ASSERT_GE(ls.accepted, 1u) << "the final search found nothing: the test shows nothing";
  EXPECT_GE(ls.corrections, 1u);
  EXPECT_EQ(ls.accepted, offline->loopStats().accepted);
  const auto a = live->filter().bestTrajectory(), b = offline->filter().bestTrajectory();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].pose.x, b[i].pose.x) << "update " << i;
    EXPECT_DOUBLE_EQ(a[i].pose.y, b[i].pose.y) << "update " << i;
    EXPECT_DOUBLE_EQ(a[i].pose.theta, b[i].pose.theta) << "update " << i;
  }
  EXPECT_DOUBLE_EQ(live->mapToOdom().x, offline->mapToOdom().x);
  EXPECT_DOUBLE_EQ(live->mapToOdom().y, offline->mapToOdom().y);
  EXPECT_DOUBLE_EQ(live->mapToOdom().theta, offline->mapToOdom().theta);
  const Pose2D moved = live_before.between(live->mapToOdom());
  EXPECT_GT(std::hypot(moved.x, moved.y) + std::abs(moved.theta), 1e-4)
      << "map->odom did not follow the correction";
}

// The back end adds up each search's figures into what /diagnostics and the
// summary report: every counter, partial closures too (they were left out once,
// and the summary said 0 however many were found).
TEST(LoopStats, AccumulateAddsEveryCounterAndKeepsTheLatestResidual) {
  LoopStats a, b;
  size_t* fields_a[] = {
      &a.searches,          &a.candidates,       &a.accepted,           &a.rejected_score,
      &a.rejected_edge,     &a.rejected_overlap, &a.rejected_ambiguous, &a.rejected_disagree,
      &a.rejected_residual, &a.partial,          &a.optimizations,      &a.corrections,
      &a.submaps_built};
  size_t* fields_b[] = {
      &b.searches,          &b.candidates,       &b.accepted,           &b.rejected_score,
      &b.rejected_edge,     &b.rejected_overlap, &b.rejected_ambiguous, &b.rejected_disagree,
      &b.rejected_residual, &b.partial,          &b.optimizations,      &b.corrections,
      &b.submaps_built};
  for (size_t i = 0; i < 13; ++i) {
    *fields_a[i] = i + 1;
    *fields_b[i] = 100 * (i + 1);
  }
  a.max_residual = 1.5;
  b.max_residual = 0.5;
  b.disagree = true;
  b.last_correction = 0.3;
  a.accumulate(b);
  for (size_t i = 0; i < 13; ++i)
    EXPECT_EQ(*fields_a[i], 101 * (i + 1)) << "field " << i;
  EXPECT_DOUBLE_EQ(a.max_residual, 0.5);  // b optimised: its residual is the latest
  EXPECT_TRUE(a.disagree);
  EXPECT_DOUBLE_EQ(a.last_correction, 0.3);
  // A search that did not optimise leaves the residual as it was.
  LoopStats search_only;
  search_only.searches = 1;
  a.accumulate(search_only);
  EXPECT_DOUBLE_EQ(a.max_residual, 0.5);
  EXPECT_TRUE(a.disagree);
  EXPECT_EQ(a.searches, 102u);
}
