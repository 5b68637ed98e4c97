// Mapper::restore, resuming a saved run: the restored mapper is the saved one, a run mapped in
// two halves with a save and a load between them ends where one uninterrupted
// run does, new scans close loops onto the old graph, and a robot restarted at
// a given pose is found in the loaded map.
#include <gtest/gtest.h>

#include <cmath>

#include "minor/mapper.h"
#include "minor/slam_state.h"
#include "minor/state_file.h"
#include "room_laps.h"

using namespace minor;

namespace {

// Mean distance of the trajectory from the truth, both taken relative to their
// first pose (the map frame starts at the robot's first pose).
double meanError(const std::vector<StampedPose>& traj, const std::vector<RoomStep>& steps) {
  EXPECT_EQ(traj.size(), steps.size());
  const Pose2D origin = steps.front().truth;
  double sum = 0.0;
  size_t n = 0;
  for (size_t i = 0; i < traj.size() && i < steps.size(); ++i) {
    const Pose2D t = origin.between(steps[i].truth);
    sum += std::hypot(traj[i].pose.x - t.x, traj[i].pose.y - t.y);
    ++n;
  }
  return n ? sum / n : 1e9;
}

SlamState roundTrip(const SlamState& s) {
  SlamState out;
  std::string error;
  EXPECT_TRUE(decodeState(encodeState(s), &out, &error)) << error;
  return out;
}

}  // namespace

TEST(MapperResume, ARestoredMapperIsTheSavedOne) {
  const SlamOptions o = roomLapsOptions();
  std::vector<RoomStep> steps = roomLaps(1, o.scan);
  Mapper a(o);
  for (size_t i = 0; i < steps.size() / 2; ++i)
    a.addScan(steps[i].input);
  const SlamState state = roundTrip(a.captureState());
  Mapper b(o);
  std::vector<std::string> differences;
  std::string error;
  ASSERT_TRUE(b.restore(state, std::nullopt, &differences, &error)) << error;
  EXPECT_TRUE(differences.empty());
  EXPECT_EQ(b.filter().scanCount(), a.filter().scanCount());
  const auto ta = a.trajectory(), tb = b.trajectory();
  ASSERT_EQ(ta.size(), tb.size());
  for (size_t i = 0; i < ta.size(); ++i) {
    EXPECT_EQ(ta[i].stamp, tb[i].stamp);
    EXPECT_EQ(ta[i].pose.x, tb[i].pose.x);
    EXPECT_EQ(ta[i].pose.theta, tb[i].pose.theta);
  }
  const auto ga = a.globalHistory(), gb = b.globalHistory();
  ASSERT_EQ(ga.size(), gb.size());
  for (size_t i = 0; i < ga.size(); ++i) {
    EXPECT_EQ(ga[i].pose.y, gb[i].pose.y);
    EXPECT_EQ(ga[i].scan->hits, gb[i].scan->hits);
  }
  EXPECT_EQ(b.mapToOdom().x, a.mapToOdom().x);
  for (const Particle& p : b.filter().particles()) {
    EXPECT_EQ(p.pose.x, a.filter().bestPose().x);
    EXPECT_EQ(p.map.tileCount(), a.filter().best().map.tileCount());
  }
  EXPECT_TRUE(b.resumeReport().pending);
}

// The second half of the laps after a save and a load: the same accuracy as one
// uninterrupted run, and the closures of the second half tie into nodes mapped
// before the save.
TEST(MapperResume, TwoHalvesWithASaveBetweenMatchOneRun) {
  const SlamOptions o = roomLapsOptions();
  const std::vector<RoomStep> steps = roomLaps(2, o.scan);
  const size_t half = steps.size() / 2;

  Mapper whole(o);
  for (const RoomStep& s : steps)
    whole.addScan(s.input);
  whole.finish();
  const double whole_error = meanError(whole.trajectory(), steps);

  size_t saved_nodes = 0;
  SlamState state;
  {
    Mapper first(o);
    for (size_t i = 0; i < half; ++i)
      first.addScan(steps[i].input);
    state = roundTrip(first.captureState());
    saved_nodes = state.nodes.size();
  }
  Mapper second(o);
  std::string error;
  ASSERT_TRUE(second.restore(state, std::nullopt, nullptr, &error)) << error;
  for (size_t i = half; i < steps.size(); ++i)
    second.addScan(steps[i].input);
  second.finish();
  EXPECT_TRUE(second.resumeReport().continued);
  const double halves_error = meanError(second.trajectory(), steps);

  size_t into_old = 0;
  for (const LoopClosure& c : second.loopClosures())
    into_old += c.enabled && static_cast<size_t>(c.from) < saved_nodes &&
                static_cast<size_t>(c.to) >= saved_nodes;
  EXPECT_GT(into_old, 0U);
  EXPECT_LT(whole_error, 0.05);
  EXPECT_LT(halves_error, 0.05);
  EXPECT_NEAR(halves_error, whole_error, 0.01);
  // The two end where the one does.
  const Pose2D a = whole.trajectory().back().pose, b = second.trajectory().back().pose;
  EXPECT_LT(std::hypot(a.x - b.x, a.y - b.y), 0.05);
  std::cout << "mean error: one run " << whole_error << " m, two halves " << halves_error
            << " m; closures into the saved graph " << into_old << "\n";
}

// A robot restarted later (odometry from zero, a minute on) at a pose given
// roughly: its first scan is matched on the loaded grid, the particles start
// there and mapping goes on in the saved map's frame.
TEST(MapperResume, ARestartedRobotIsFoundAroundTheGivenPose) {
  const SlamOptions o = roomLapsOptions();
  std::vector<RoomStep> steps = roomLaps(2, o.scan);
  const size_t half = steps.size() / 2;
  Mapper first(o);
  for (size_t i = 0; i < half; ++i)
    first.addScan(steps[i].input);
  const SlamState state = roundTrip(first.captureState());

  // The second part: odometry restarted from its origin, stamps 60 s later.
  const Pose2D origin = steps.front().truth;
  const Pose2D odom0 = *steps[half].input.odom;
  std::vector<ScanInput> later;
  for (size_t i = half; i < steps.size(); ++i) {
    ScanInput in = steps[i].input;
    in.stamp += 60.0;
    in.odom = odom0.between(*in.odom);
    later.push_back(std::move(in));
  }
  const Pose2D truth = origin.between(steps[half].truth);
  const Pose2D given = truth.compose(Pose2D(0.15, -0.1, 0.08));

  Mapper second(o);
  std::string error;
  ASSERT_TRUE(second.restore(state, given, nullptr, &error)) << error;
  for (ScanInput& in : later)
    second.addScan(std::move(in));
  const Mapper::ResumeReport& r = second.resumeReport();
  EXPECT_FALSE(r.continued);
  ASSERT_TRUE(r.fit.has_value());
  EXPECT_LT(std::hypot(r.localized.x - truth.x, r.localized.y - truth.y), 0.05);
  EXPECT_LT(std::abs(normalizeAngle(r.localized.theta - truth.theta)), 0.03);
  // Mapping went on from there, in the saved frame: the second part's
  // trajectory is where the robot truly was.
  second.finish();
  const std::vector<StampedPose> traj = second.trajectory();
  ASSERT_EQ(traj.size(), steps.size());
  double sum = 0.0;
  for (size_t i = half; i < steps.size(); ++i) {
    const Pose2D t = origin.between(steps[i].truth);
    sum += std::hypot(traj[i].pose.x - t.x, traj[i].pose.y - t.y);
  }
  EXPECT_LT(sum / (steps.size() - half), 0.05);
  EXPECT_GT(second.filter().scanCount(), state.nodes.size() + 50);
}

// A clock that started over (a simulator restarted at zero): the saved part's
// stamps move back before the new ones, so that the trajectory stays in time
// order and each part keeps its poses.
TEST(MapperResume, AClockThatStartedOverKeepsTheTrajectoryInOrder) {
  const SlamOptions o = roomLapsOptions();
  std::vector<RoomStep> steps = roomLaps(1, o.scan);
  const size_t half = steps.size() / 2;
  Mapper first(o);
  for (size_t i = 0; i < half; ++i)
    first.addScan(steps[i].input);
  const SlamState state = roundTrip(first.captureState());
  const std::vector<StampedPose> saved = first.trajectory();

  Mapper second(o);
  std::string error;
  ASSERT_TRUE(second.restore(state, std::nullopt, nullptr, &error)) << error;
  const double t0 = steps[half].input.stamp;
  for (size_t i = half; i < steps.size(); ++i) {
    ScanInput in = steps[i].input;
    in.stamp -= t0 - 1.0;  // the new clock starts at 1 s
    second.addScan(std::move(in));
  }
  const double shift = second.resumeReport().stamp_shift;
  EXPECT_LT(shift, 0.0);
  const std::vector<StampedPose> traj = second.trajectory();
  ASSERT_EQ(traj.size(), steps.size());
  for (size_t i = 1; i < traj.size(); ++i)
    ASSERT_LT(traj[i - 1].stamp, traj[i].stamp) << i;
  EXPECT_NEAR(traj[half - 1].stamp, 1.0 - Mapper::kResumeMaxGap, 1e-9);
  // The saved part as it was up to its last update (the scans after it are bent
  // to meet the next update, as in any run).
  size_t last_update = 0;
  for (size_t i = 0; i < state.scans.size(); ++i)
    if (state.scans[i].updated)
      last_update = i;
  for (size_t i = 0; i < half; ++i) {
    EXPECT_NEAR(traj[i].stamp, saved[i].stamp + shift, 1e-9);
    if (i <= last_update) {
      EXPECT_EQ(traj[i].pose.x, saved[i].pose.x) << i;
    }
  }
  const Pose2D origin = steps.front().truth;
  double sum = 0.0;
  for (size_t i = half; i < steps.size(); ++i) {
    const Pose2D t = origin.between(steps[i].truth);
    sum += std::hypot(traj[i].pose.x - t.x, traj[i].pose.y - t.y);
  }
  EXPECT_LT(sum / (steps.size() - half), 0.05);
}
