// ResumeLocalization: a resumed run whose robot was carried elsewhere in the
// saved map is found there by a global search before mapping goes on, the scans
// of the search are mapped too, and mapping continues at the right place in the
// saved map's frame; a robot that was not moved is taken at the saved pose.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>

#include "minor/mapper.h"
#include "minor/resume_localization.h"
#include "minor/slam_state.h"
#include "room_laps.h"

using namespace minor;

namespace {

struct Resumed {
  std::vector<ScanInput> later;  // the second part as the robot sends it
  size_t start = 0;              // its first step
};

// The steps from `start` on, as a robot restarted later sends them: odometry
// from zero, stamps a minute on.
Resumed restartedAt(const std::vector<RoomStep>& steps, size_t start) {
  Resumed r;
  r.start = start;
  const Pose2D odom0 = *steps[start].input.odom;
  for (size_t i = start; i < steps.size(); ++i) {
    ScanInput in = steps[i].input;
    in.stamp += 60.0;
    in.odom = odom0.between(*in.odom);
    r.later.push_back(std::move(in));
  }
  return r;
}

ResumeLocalizationOptions optionsFor(const SlamOptions& o) {
  ResumeLocalizationOptions r;
  r.localizer = localizerOptions(o);
  r.min_fit = r.localizer.global.min_fine_score;
  return r;
}

// Feeds the second part through the resume's localization, then the mapper, as
// the scan processor does; the index (in `later`) of the scan that placed it.
size_t resume(const SlamState& state, std::vector<ScanInput> later, Mapper* mapper,
              ResumeLocalization* search) {
  size_t placed_at = later.size();
  for (size_t i = 0; i < later.size(); ++i) {
    if (placed_at == later.size()) {
      if (!search->addScan(later[i]))
        continue;
      placed_at = i;
      std::string error;
      EXPECT_TRUE(mapper->restore(state, search->startPose(), nullptr, &error)) << error;
      for (ScanInput& held : search->takeScans())
        mapper->addScan(std::move(held));
      continue;
    }
    mapper->addScan(std::move(later[i]));
  }
  return placed_at;
}

// Laps of the room mapped and saved halfway; the map frame is the first pose's.
struct SavedHalf {
  SlamOptions options = roomLapsOptions();
  std::vector<RoomStep> steps;
  size_t half = 0;
  SlamState state;
  Pose2D origin;
  double saved_mean = 0.0;  // m: the saved part's mean error before any resume

  explicit SavedHalf(int laps) : steps(roomLaps(laps, options.scan)), half(steps.size() / 2) {
    Mapper first(options);
    for (size_t i = 0; i < half; ++i)
      first.addScan(steps[i].input);
    state = first.captureState();
    origin = steps.front().truth;
    const std::vector<StampedPose> traj = first.trajectory();
    for (size_t i = 0; i < half; ++i)
      saved_mean += std::hypot(traj[i].pose.x - truth(i).x, traj[i].pose.y - truth(i).y);
    saved_mean /= static_cast<double>(half);
  }
  /// The true pose at step i in the map frame.
  Pose2D truth(size_t i) const { return origin.between(steps[i].truth); }
};

double distance(const Pose2D& a, const Pose2D& b) {
  return std::hypot(a.x - b.x, a.y - b.y);
}

}  // namespace

TEST(ResumeLocalization, ARobotCarriedElsewhereIsFoundAndMappingGoesOnThere) {
  const SavedHalf saved(2);
  const std::vector<RoomStep>& steps = saved.steps;
  const size_t half = saved.half;
  // Carried a quarter lap on: far from where the saved run stopped.
  const size_t start = half + half / 4;
  const Pose2D saved_truth = saved.truth(half - 1), truth0 = saved.truth(start);
  ASSERT_GT(distance(truth0, saved_truth), 3.0);
  const Resumed r = restartedAt(steps, start);

  const ResumeLocalizationOptions options = optionsFor(saved.options);
  ResumeLocalization search(saved.state, options, saved.options.use_odom);
  Mapper second(saved.options);
  const size_t placed_at = resume(saved.state, r.later, &second, &search);
  ASSERT_LT(placed_at, r.later.size()) << "never found after " << search.searches() << " searches";
  EXPECT_EQ(search.how(), ResumeLocalization::How::kSearched);
  ASSERT_TRUE(search.savedFit().has_value());
  EXPECT_LT(*search.savedFit(), options.min_fit);
  EXPECT_EQ(search.droppedScans(), 0u);
  EXPECT_EQ(search.placedHeld(), placed_at + 1);  // every scan of the search was held
  // The first held scan, placed by odometry from the verified pose (metres of
  // travel back: odometry's drift), then matched on the loaded grid.
  ASSERT_TRUE(search.startPose().has_value());
  const double start_error = distance(*search.startPose(), truth0);
  EXPECT_LT(start_error, 0.25);
  EXPECT_LT(distance(second.resumeReport().localized, truth0), 0.05);

  // Mapping went on in the saved map's frame, every scan of the second part
  // (those of the search too) where the robot truly was.
  second.finish();
  const std::vector<StampedPose> traj = second.trajectory();
  ASSERT_EQ(traj.size(), half + r.later.size());
  double sum = 0.0, worst = 0.0;
  for (size_t k = 0; k < r.later.size(); ++k) {
    const double e = distance(traj[half + k].pose, saved.truth(start + k));
    sum += e;
    worst = std::max(worst, e);
  }
  const double mean = sum / static_cast<double>(r.later.size());
  EXPECT_LT(mean, 0.05);
  const double end_error = distance(traj.back().pose, saved.truth(steps.size() - 1));
  EXPECT_LT(end_error, 0.05);
  // The saved part is not corrupted: its poses stay where they were saved (the
  // new closures into it may move them a little).
  double old_sum = 0.0;
  for (size_t i = 0; i < half; ++i)
    old_sum += distance(traj[i].pose, saved.truth(i));
  const double old_mean = old_sum / static_cast<double>(half);
  EXPECT_LT(old_mean, saved.saved_mean + 0.01);
  // The last scan fits the map where the trajectory puts it (1 - normalised fit,
  // as the search judges).
  const double fit =
      1.0 - scoreScan(second.filter().best().map, steps.back().input.points.match, traj.back().pose)
                .normalized();
  EXPECT_GT(fit, options.min_fit);
  std::cout << "carried " << distance(truth0, saved_truth) << " m: found after " << placed_at + 1
            << " scans (" << search.searches() << " searches), first held scan placed "
            << start_error << " m off; second part mean " << mean << " m, worst " << worst
            << " m, end " << end_error << " m; saved part mean " << old_mean << " m (saved "
            << saved.saved_mean << " m); last fit " << fit << "\n";
}

// The behaviour before the search existed, as a control: taking the saved pose
// for a robot carried elsewhere maps the second part at the wrong place.
TEST(ResumeLocalization, WithoutTheCheckACarriedRobotIsMappedAtTheWrongPlace) {
  const SavedHalf saved(2);
  const size_t start = saved.half + saved.half / 4;
  ResumeLocalizationOptions options = optionsFor(saved.options);
  options.check_saved_pose = false;
  ResumeLocalization search(saved.state, options, saved.options.use_odom);
  Mapper second(saved.options);
  EXPECT_EQ(resume(saved.state, restartedAt(saved.steps, start).later, &second, &search), 0u);
  EXPECT_EQ(search.how(), ResumeLocalization::How::kSavedPose);
  EXPECT_FALSE(search.savedFit().has_value());
  EXPECT_FALSE(search.startPose().has_value());
  EXPECT_GT(distance(second.trajectory()[saved.half].pose, saved.truth(start)), 1.0);
}

// A robot that was not moved (restarted where it stopped): the first scan fits
// the saved pose, no search runs, and mapping goes on from there.
TEST(ResumeLocalization, ARobotThatWasNotMovedIsTakenAtTheSavedPose) {
  const SavedHalf saved(2);
  const ResumeLocalizationOptions options = optionsFor(saved.options);
  ResumeLocalization search(saved.state, options, saved.options.use_odom);
  Mapper second(saved.options);
  EXPECT_EQ(resume(saved.state, restartedAt(saved.steps, saved.half).later, &second, &search), 0u);
  EXPECT_EQ(search.how(), ResumeLocalization::How::kSavedPose);
  EXPECT_EQ(search.searches(), 0u);
  ASSERT_TRUE(search.savedFit().has_value());
  EXPECT_GE(*search.savedFit(), options.min_fit);
  second.finish();
  EXPECT_LT(distance(second.trajectory().back().pose, saved.truth(saved.steps.size() - 1)), 0.05);
}

// The same run going on (a bag split in two): the saved odometry continues.
TEST(ResumeLocalization, TheSameRunGoingOnContinues) {
  const SavedHalf saved(1);
  ResumeLocalization search(saved.state, optionsFor(saved.options), saved.options.use_odom);
  EXPECT_TRUE(search.addScan(saved.steps[saved.half].input));
  EXPECT_EQ(search.how(), ResumeLocalization::How::kContinued);
  EXPECT_FALSE(search.savedFit().has_value());
  EXPECT_EQ(search.takeScans().size(), 1u);
}
