// The pose graph: optimisation with sequential and robust closure edges.
#include <gtest/gtest.h>

#include <cmath>

#include "minor/pose_graph.h"
#include "minor/rng.h"

using namespace minor;

namespace {

double angleDeg(double a) {
  return std::abs(normalizeAngle(a)) * 180.0 / kPi;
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
