// The saved-state glue of both front ends: an initial pose as text, a state
// written and read back and checked against the run's options, and the one line
// the node logs once the first scan after a resume has placed the robot.
#include <gtest/gtest.h>

#include <cmath>

#include "room_laps.h"
#include "slam_state_io.h"
#include "temp_dir.h"

using namespace minor;

TEST(SlamStateIo, AnInitialPoseIsThreeNumbersInMetresAndRadians) {
  Pose2D p;
  std::string error;
  ASSERT_TRUE(parsePose("1.5,-2,0.25", &p, &error)) << error;
  EXPECT_DOUBLE_EQ(p.x, 1.5);
  EXPECT_DOUBLE_EQ(p.y, -2.0);
  EXPECT_DOUBLE_EQ(p.theta, 0.25);
  for (const char* bad : {"", "1,2", "1,2,3,4", "a,b,c", "1,2,nan"}) {
    error.clear();
    EXPECT_FALSE(parsePose(bad, &p, &error)) << bad;
    EXPECT_FALSE(error.empty()) << bad;
  }
}

TEST(SlamStateIo, AWrittenStateResumesAndSaysOnceWhereTheFirstScanPutTheRobot) {
  const SlamOptions o = roomLapsOptions();
  const std::vector<RoomStep> steps = roomLaps(1, o.scan);
  Mapper a(o);
  for (size_t i = 0; i < steps.size() / 2; ++i)
    a.addScan(steps[i].input);
  const TempDir dir;
  const std::string path = dir.file("sub/run.state");  // the folder is made
  std::string message;
  ASSERT_TRUE(writeState(a.captureState(), path, &message)) << message;
  EXPECT_NE(message.find(path), std::string::npos) << message;

  ResumeSource source;
  std::string error;
  ASSERT_TRUE(loadResumeSource(path, o, &source, &error)) << error;
  Mapper b(o);
  ASSERT_TRUE(resumeMapper(source, std::nullopt, &b, &error)) << error;
  std::string from = describeSource(source);
  EXPECT_NE(from.find(path), std::string::npos) << from;
  // Nothing to say until a scan has placed the robot.
  EXPECT_FALSE(resumeLine(b, &from).has_value());
  EXPECT_FALSE(from.empty());
  b.addScan(steps[steps.size() / 2].input);
  const std::optional<std::string> line = resumeLine(b, &from);
  ASSERT_TRUE(line.has_value());
  EXPECT_FALSE(line->empty());
  EXPECT_TRUE(from.empty());
  b.addScan(steps[steps.size() / 2 + 1].input);
  EXPECT_FALSE(resumeLine(b, &from).has_value());  // said once
}

TEST(SlamStateIo, AStateOfAnotherResolutionIsRefusedBeforeAnythingIsResumed) {
  const SlamOptions o = roomLapsOptions();
  const std::vector<RoomStep> steps = roomLaps(1, o.scan);
  Mapper a(o);
  for (size_t i = 0; i < 20; ++i)
    a.addScan(steps[i].input);
  const TempDir dir;
  std::string message;
  ASSERT_TRUE(writeState(a.captureState(), dir.file("run.state"), &message)) << message;
  SlamOptions other = o;
  other.resolution = o.resolution * 2.0;
  ResumeSource source;
  std::string error;
  EXPECT_FALSE(loadResumeSource(dir.file("run.state"), other, &source, &error));
  EXPECT_NE(error.find("resolution"), std::string::npos) << error;
  EXPECT_FALSE(loadResumeSource(dir.file("missing.state"), o, &source, &error));
  EXPECT_FALSE(error.empty());
}
