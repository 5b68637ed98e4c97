// The closure search, its steps and their verification.
#include <gtest/gtest.h>

#include <cmath>

#include "loop_worlds.h"
#include "match_pattern.h"
#include "minor/branch_and_bound.h"
#include "minor/loop_closer.h"
#include "minor/map_update.h"
#include "minor/mapper.h"

using namespace minor;

namespace {

double angleDeg(double a) {
  return std::abs(normalizeAngle(a)) * 180.0 / kPi;
}

}  // namespace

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

namespace {

std::vector<LoopNode> nodesAt(const std::vector<Pose2D>& poses) {
  std::vector<LoopNode> nodes;
  for (const Pose2D& p : poses) {
    LoopNode n;
    n.pose = p;
    nodes.push_back(n);
  }
  return nodes;
}

LoopClosure closureBetween(int from, int to) {
  LoopClosure c;
  c.from = from;
  c.to = to;
  return c;
}

}  // namespace

TEST(LoopSearchSteps, PathLengthsAddTheSteps) {
  const auto along =
      pathLengths(nodesAt({Pose2D(), Pose2D(3, 4, 1), Pose2D(3, 4, 2), Pose2D(6, 8, 0)}));
  ASSERT_EQ(along.size(), 4u);
  EXPECT_DOUBLE_EQ(along[0], 0.0);
  EXPECT_DOUBLE_EQ(along[1], 5.0);
  EXPECT_DOUBLE_EQ(along[2], 5.0);  // a turn on the spot travels nothing
  EXPECT_DOUBLE_EQ(along[3], 10.0);
  EXPECT_TRUE(pathLengths({}).empty());
}

// Without closures the uncertainty is the path back; an accepted closure is a
// short cut worth 5 cm of drift (1 m of path at 5 cm per m); partial and
// disabled closures, and ones to nodes not yet there, are no short cut.
TEST(LoopSearchSteps, PathUncertaintyFollowsThePathAndItsShortCuts) {
  std::vector<double> along;
  for (int i = 0; i <= 10; ++i)
    along.push_back(i);
  const auto plain = pathUncertainty(along, {}, 10, 0.05);
  for (int i = 0; i <= 10; ++i)
    EXPECT_DOUBLE_EQ(plain[static_cast<size_t>(i)], 10.0 - i) << i;
  const auto tied = pathUncertainty(along, {closureBetween(0, 10)}, 10, 0.05);
  EXPECT_DOUBLE_EQ(tied[0], 1.0);
  EXPECT_DOUBLE_EQ(tied[1], 2.0);
  EXPECT_DOUBLE_EQ(tied[5], 5.0);  // as near back along the path as through the tie
  EXPECT_DOUBLE_EQ(tied[9], 1.0);
  LoopClosure partial = closureBetween(0, 10), disabled = closureBetween(0, 10);
  partial.partial = true;
  disabled.enabled = false;
  const auto untied = pathUncertainty(along, {partial, disabled, closureBetween(0, 11)}, 10, 0.05);
  EXPECT_EQ(untied, plain);
  const auto none = pathUncertainty(along, {}, 11, 0.05);
  EXPECT_TRUE(std::isinf(none[0]));
}

TEST(LoopSearchSteps, TheWindowGrowsWithTheUncertaintyWithinItsBounds) {
  LoopClosureOptions o;
  const Pose2D centre(1, 2, 3);
  const WindowSearch at0 = searchWindowFor(o, centre, 0.0);
  EXPECT_DOUBLE_EQ(at0.xy, o.min_xy);
  EXPECT_DOUBLE_EQ(at0.theta, o.min_theta);
  EXPECT_DOUBLE_EQ(at0.min_score, o.min_score);
  EXPECT_DOUBLE_EQ(at0.centre.y, 2.0);
  const WindowSearch at10 = searchWindowFor(o, centre, 10.0);
  EXPECT_DOUBLE_EQ(at10.xy, o.min_xy + 10.0 * o.growth_xy);
  EXPECT_DOUBLE_EQ(at10.theta, o.min_theta + 10.0 * o.growth_theta);
  const WindowSearch far = searchWindowFor(o, centre, std::numeric_limits<double>::infinity());
  EXPECT_DOUBLE_EQ(far.xy, o.max_xy);
  EXPECT_DOUBLE_EQ(far.theta, o.max_theta);
}

// Out 30 m along a line and back near the start: the complete submaps far
// enough back along the path whose nearest node is within the window plus the
// scan's reach, nearest first, at most max_candidates.
TEST(LoopSearchSteps, CandidatesAreTheNearestCompleteSubmapsFarEnoughBack) {
  std::vector<Pose2D> poses;
  for (int i = 0; i < 30; ++i)
    poses.push_back(Pose2D(i, 0, 0));
  poses.push_back(Pose2D(0.5, 0.2, 0));
  const auto nodes = nodesAt(poses);
  LoopClosureOptions o;
  o.submap_size = 5;
  o.min_travel = 5.0;
  o.max_candidates = 3;
  const auto along = pathLengths(nodes);
  const auto uncertainty = pathUncertainty(along, {}, 30, o.growth_xy);
  // Window 3 m (the path back is long) plus 4 m of reach: submaps 0 (0.5 m
  // away) and 1 (4.5 m); submap 2 is 9.5 m away.
  auto got = selectCandidates(nodes, 30, along, uncertainty, 4.0, o);
  ASSERT_EQ(got.size(), 2u);
  EXPECT_EQ(got[0].submap, 0);
  EXPECT_EQ(got[1].submap, 1);
  EXPECT_NEAR(got[0].distance, std::hypot(0.5, 0.2), 1e-12);
  EXPECT_DOUBLE_EQ(got[0].uncertain, along[30] - along[4]);
  o.max_candidates = 1;
  got = selectCandidates(nodes, 30, along, uncertainty, 4.0, o);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].submap, 0);
  // Tied to node 0 by a closure, with 3.5 m of reach: submap 0 is 1 m of path
  // away, submap 1 6 m (a 0.6 m window, 4.1 m in all): out of reach; untied,
  // both are in.
  o.max_candidates = 3;
  const auto tied = pathUncertainty(along, {closureBetween(0, 30)}, 30, o.growth_xy);
  EXPECT_EQ(selectCandidates(nodes, 30, along, uncertainty, 3.5, o).size(), 2u);
  got = selectCandidates(nodes, 30, along, tied, 3.5, o);
  ASSERT_EQ(got.size(), 1u);
  EXPECT_EQ(got[0].submap, 0);
  // Too little travel back to any submap: nothing.
  o.min_travel = 100.0;
  EXPECT_TRUE(selectCandidates(nodes, 30, along, uncertainty, 4.0, o).empty());
}

TEST(LoopSearchSteps, TheEdgeIsTheOuterFifthOfTheWindow) {
  WindowSearch w;
  w.centre = Pose2D(1.0, 1.0, 0.5);
  w.xy = 1.0;
  w.theta = 0.2;
  WindowMatch m;
  m.pose = Pose2D(1.79, 0.21, 0.5 + 0.159);
  EXPECT_FALSE(onWindowEdge(m, w));
  m.pose.x = 1.81;
  EXPECT_TRUE(onWindowEdge(m, w));
  m.pose = Pose2D(1.0, 0.19, 0.5);
  EXPECT_TRUE(onWindowEdge(m, w));
  m.pose = Pose2D(1.0, 1.0, 0.5 - 0.161);
  EXPECT_TRUE(onWindowEdge(m, w));
}

// The scan lies 0.5 m beyond a 0.3 m window: the window doubles until the best
// lies inside it, and the match is found; with no room to widen, the best stays
// on the edge.
TEST(LoopSearchSteps, TheWindowWidensWhileTheBestIsOnItsEdge) {
  const std::vector<Point2D> points = matchPattern();
  const Pose2D truth(0.5, 0.0, 0.0);
  OccupancyGrid g(0.05);
  markPattern(points, truth, 0, &g);
  const MatchGrid grid(g, 7);
  WindowSearch w;
  w.centre = Pose2D();
  w.xy = 0.3;
  w.theta = 0.05;
  w.min_score = 0.05;
  WindowSearch narrow = w;
  const WindowMatch stuck = searchWidening(grid, points, 0.3, 0.05, &narrow);
  ASSERT_TRUE(stuck.found);
  EXPECT_TRUE(onWindowEdge(stuck, narrow));
  EXPECT_DOUBLE_EQ(narrow.xy, 0.3);
  const WindowMatch m = searchWidening(grid, points, 3.0, 0.35, &w);
  ASSERT_TRUE(m.found);
  EXPECT_FALSE(onWindowEdge(m, w));
  EXPECT_DOUBLE_EQ(w.xy, 1.2);  // 0.3, 0.6 (0.5 m is beyond 80 % of it), 1.2
  EXPECT_DOUBLE_EQ(w.theta, 0.2);
  EXPECT_LT(std::hypot(m.pose.x - truth.x, m.pose.y - truth.y), 0.06);
}

// The refinement takes a match a few centimetres off to within a centimetre or
// two of the truth, and the same seed gives the same pose.
TEST(LoopSearchSteps, RefinementGoesBelowTheSearchGrid) {
  const SyntheticWorld w = furnishedRoom();
  Rng rng(21);
  std::vector<PosedScan> scans;
  for (int i = 0; i < 20; ++i) {
    const Pose2D p(-2.0 + 0.15 * i, -1.0, 0.05 * i);
    scans.push_back({p, keep(w, p, &rng)});
  }
  const Submap sub = buildSubmap(scans, 25.0, 0.05);
  const Pose2D truth(1.0, 1.2, 0.2);  // in the first scan's frame
  const auto points = scanPointsWithin(*keep(w, scans[0].pose.compose(truth), &rng), 25.0, 0.1);
  const Pose2D start = truth.compose(Pose2D(0.04, -0.03, 0.02));
  const MatchResult a = refineMatch(sub.field, points, start, 7);
  const MatchResult b = refineMatch(sub.field, points, start, 7);
  EXPECT_LT(std::hypot(a.pose.x - truth.x, a.pose.y - truth.y), 0.02);
  EXPECT_LT(std::abs(normalizeAngle(a.pose.theta - truth.theta)), 0.01);
  EXPECT_EQ(a.pose.x, b.pose.x);
  EXPECT_EQ(a.pose.theta, b.pose.theta);
}

// The overlap is the share of points in cells the submap's rays reached.
TEST(LoopSearchSteps, OverlapIsTheShareOfPointsWhereTheSubmapHasSeen) {
  auto scan = std::make_shared<CompactScan>();
  for (int i = 0; i < 10; ++i) {
    scan->hits.push_back(2.0f);
    scan->hits.push_back(-0.5f + 0.1f * static_cast<float>(i));
  }
  const Submap sub = buildSubmap({{Pose2D(), scan}}, 25.0, 0.05);
  std::vector<Point2D> points = {{1.0, 0.0}, {1.5, 0.1}, {2.0, 0.0}, {1.2, -0.3}};
  EXPECT_DOUBLE_EQ(overlapShare(sub.reach, points, Pose2D()), 1.0);
  points.push_back({-3.0, 0.0});
  points.push_back({10.0, 4.0});
  points.push_back({1.0, 3.0});
  points.push_back({5.0, 0.0});
  EXPECT_DOUBLE_EQ(overlapShare(sub.reach, points, Pose2D()), 0.5);
  EXPECT_DOUBLE_EQ(overlapShare(sub.reach, points, Pose2D(50.0, 0.0, 0.0)), 0.0);
  EXPECT_DOUBLE_EQ(overlapShare(sub.reach, {}, Pose2D()), 0.0);
}

// Two copies of a pattern 1.5 m apart, a valley between them: a match on either
// is ambiguous. One copy alone is not.
TEST(LoopSearchSteps, ATwinBeyondAValleyIsAmbiguous) {
  const std::vector<Point2D> points = matchPattern();
  WindowSearch w;
  w.centre = Pose2D(0.75, 0.0, 0.0);
  w.xy = 1.0;
  w.theta = 0.05;
  w.min_score = 0.5;
  OccupancyGrid one(0.05);
  markPattern(points, Pose2D(), 0, &one);
  const MatchGrid single(one, 7);
  const WindowMatch alone = searchWindow(single, points, w);
  ASSERT_TRUE(alone.found);
  EXPECT_FALSE(isAmbiguous(single, points, w, alone, 0.9));
  OccupancyGrid two = one;
  markPattern(points, Pose2D(1.5, 0.0, 0.0), 0, &two);
  const MatchGrid twins(two, 7);
  const WindowMatch best = searchWindow(twins, points, w);
  ASSERT_TRUE(best.found);
  EXPECT_TRUE(isAmbiguous(twins, points, w, best, 0.9));
}

// A closure pinned in both directions of the plane is kept as it is; one pinned
// in neither ties nothing; one pinned across a corridor only keeps its
// information across and in heading, takes the floor along, and lies where the
// graph's guess has it along the corridor.
TEST(LoopSearchSteps, AClosureTiesOnlyTheDirectionsItPins) {
  const Pose2D guess(4.0, 0.3, 0.1);
  LoopClosure full;
  full.measurement = Pose2D(3.5, 0.2, 0.05);
  full.information = Eigen::Vector3d(1e4, 1e4, 1e3).asDiagonal();
  LoopClosure kept = full;
  EXPECT_EQ(tiePinnedDirections(guess, &kept), LoopVerdict::kAccepted);
  EXPECT_EQ(kept.information, full.information);
  EXPECT_EQ(kept.measurement.x, full.measurement.x);
  EXPECT_FALSE(kept.partial);

  LoopClosure loose = full;
  loose.information = Eigen::Vector3d(10.0, 20.0, 1e3).asDiagonal();
  EXPECT_EQ(tiePinnedDirections(guess, &loose), LoopVerdict::kUnpinned);

  // A corridor at 45 degrees: pinned across it, not along.
  const double c = std::sqrt(0.5);
  Eigen::Matrix3d r = Eigen::Matrix3d::Identity();
  r.topLeftCorner<2, 2>() << c, -c, c, c;  // columns: along, across
  LoopClosure corridor = full;
  corridor.information = r * Eigen::Vector3d(5.0, 1e4, 1e3).asDiagonal() * r.transpose();
  EXPECT_EQ(tiePinnedDirections(guess, &corridor), LoopVerdict::kPartial);
  EXPECT_TRUE(corridor.partial);
  const Eigen::Vector2d along(c, c), across(-c, c);
  const Eigen::Matrix2d plane = corridor.information.topLeftCorner<2, 2>();
  EXPECT_NEAR(along.dot(plane * along), 1.0 / 9.0, 1e-9);  // 3 m standard deviation
  EXPECT_NEAR(across.dot(plane * across), 1e4, 1e-6);
  EXPECT_NEAR(corridor.information(2, 2), 1e3, 1e-6);
  const Eigen::Vector2d moved(corridor.measurement.x, corridor.measurement.y);
  const Eigen::Vector2d m0(full.measurement.x, full.measurement.y), g(guess.x, guess.y);
  EXPECT_NEAR(along.dot(moved), along.dot(g), 1e-9);
  EXPECT_NEAR(across.dot(moved), across.dot(m0), 1e-9);
  EXPECT_EQ(corridor.measurement.theta, full.measurement.theta);
}

// Closures of one scan to three submaps: two move it alike, one a metre off is
// dropped; a partial one is compared in heading only, after the full ones.
TEST(LoopSearchSteps, ClosuresThatDisagreeWithTheOthersAreDropped) {
  const auto nodes = nodesAt({Pose2D(0, 0, 0), Pose2D(5, 0, 0), Pose2D(10, 0, 0), Pose2D(2, 1, 0)});
  auto closure = [&](int from, const Pose2D& correction, bool partial) {
    LoopClosure c = closureBetween(from, 3);
    c.measurement =
        nodes[static_cast<size_t>(from)].pose.between(nodes[3].pose.compose(correction));
    c.partial = partial;
    return c;
  };
  size_t dropped = 0;
  const auto kept = agreeingClosures(
      {closure(0, Pose2D(1.0, 0.0, 0.0), false), closure(1, Pose2D(0.05, 0.0, 0.01), false),
       closure(2, Pose2D(0.0, 0.1, 0.0), false), closure(0, Pose2D(3.0, 0.0, 0.02), true),
       closure(2, Pose2D(0.0, 0.0, 0.2), true)},
      nodes, 3, &dropped);
  EXPECT_EQ(dropped, 2u);
  ASSERT_EQ(kept.size(), 3u);
  EXPECT_EQ(kept[0].from, 1);  // the least correction is the reference
  EXPECT_FALSE(kept[0].partial);
  EXPECT_EQ(kept[1].from, 2);
  EXPECT_FALSE(kept[1].partial);
  EXPECT_EQ(kept[2].from, 0);
  EXPECT_TRUE(kept[2].partial);
  size_t none = 0;
  EXPECT_EQ(agreeingClosures({closure(0, Pose2D(1.0, 0.0, 0.0), false)}, nodes, 3, &none).size(),
            1u);
  EXPECT_EQ(none, 0u);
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
