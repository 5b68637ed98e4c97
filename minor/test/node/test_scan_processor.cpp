// ScanProcessor: LaserScan messages plus tf in, mapper updates out. The tf tree is
// filled by hand in a tf2::BufferCore, as the offline runner fills it from a bag.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include <tf2/LinearMath/Quaternion.h>

#include "msg_conversion.h"
#include "scan_processor.h"
#include "synthetic_world.h"

using namespace minor;

namespace {

constexpr double kDt = 0.2;  // s between scans
constexpr double kT0 = 1.0;  // s, the first stamp (tf reads a stamp of 0 as "the latest")

geometry_msgs::TransformStamped stamped(const std::string& parent, const std::string& child,
                                        double t, const Pose2D& p, double roll = 0.0) {
  geometry_msgs::TransformStamped ts;
  ts.header.frame_id = parent;
  ts.child_frame_id = child;
  ts.header.stamp.fromSec(t);
  ts.transform = toTransform(p);
  if (roll != 0.0) {
    tf2::Quaternion q;
    q.setRPY(roll, 0.0, p.theta);
    ts.transform.rotation.x = q.x();
    ts.transform.rotation.y = q.y();
    ts.transform.rotation.z = q.z();
    ts.transform.rotation.w = q.w();
  }
  return ts;
}

SyntheticWorld room() {
  SyntheticWorld w;
  w.addPolygon({{-3.0, -2.0}, {6.0, -2.0}, {6.0, 2.5}, {-3.0, 2.5}});
  w.addBox(1.0, 1.0, 0.3, 0.2);
  w.addBox(3.5, -1.0, 0.2, 0.4);
  return w;
}

sensor_msgs::LaserScan toMsg(const LaserScan& s, double t, const std::string& frame = "laser") {
  sensor_msgs::LaserScan m;
  m.header.frame_id = frame;
  m.header.stamp.fromSec(t);
  m.angle_min = static_cast<float>(s.angle_min);
  m.angle_max = static_cast<float>(s.angle_max);
  m.angle_increment = static_cast<float>(s.angle_increment);
  m.range_min = static_cast<float>(s.range_min);
  m.range_max = static_cast<float>(s.range_max);
  m.ranges = s.ranges;
  return m;
}

// The robot drives along x at 0.3 m/s from (0, 0); scans every kDt; odometry is
// exact and tf has base_footprint -> laser (static) and odom -> base_footprint.
struct Drive {
  SyntheticWorld world = room();
  tf2::BufferCore tf{ros::Duration(1000.0)};
  double speed = 0.3;  // m/s: 0.06 m per scan

  // odom_scale: odometry that counts this share of the true travel.
  explicit Drive(bool with_odom = true, double odom_scale = 1.0) {
    tf.setTransform(stamped("base_footprint", "laser", 0.0, Pose2D(0.1, 0.0, 0.0)), "test", true);
    if (with_odom)
      for (int i = 0; i <= 400; ++i)
        tf.setTransform(stamped("odom", "base_footprint", kT0 + 0.05 * i,
                                Pose2D(odom_scale * speed * 0.05 * i, 0.0, 0.0)),
                        "test");
  }
  Pose2D truth(double t) const { return Pose2D(speed * t, 0.0, 0.0); }
  sensor_msgs::LaserScan scanAt(double t) const {
    const Pose2D laser = truth(t).compose(Pose2D(0.1, 0.0, 0.0));
    return toMsg(world.scan(laser, 180, -kPi / 2, kPi / 179, 0.05, 20.0), kT0 + t);
  }
};

NodeParams testParams() {
  NodeParams p;
  p.slam.particles = 3;
  p.slam.threads = 1;
  p.slam.track_skipped_scans = false;
  return p;
}

}  // namespace

TEST(ScanProcessor, UpdatesAfterTravelAndGatesTheScansBetween) {
  Drive d;
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kOffline);
  // 0.06 m per scan and a 0.2 m gate: every fourth scan updates.
  for (int i = 0; i < 13; ++i) {
    const auto outcome = proc.process(d.scanAt(kDt * i), d.tf);
    EXPECT_EQ(outcome,
              i % 4 == 0 ? ScanProcessor::Outcome::kProcessed : ScanProcessor::Outcome::kSkipped)
        << "scan " << i << ": " << proc.message();
  }
  EXPECT_EQ(proc.filter().scanCount(), 4u);
  EXPECT_TRUE(proc.usingOdom());
  // Every scan has a pose, on the true path within a few centimetres.
  const auto traj = proc.mapper().trajectory();
  ASSERT_EQ(traj.size(), 13u);
  for (size_t i = 0; i < traj.size(); ++i)
    EXPECT_NEAR(traj[i].pose.x, 0.06 * i, 0.03) << "scan " << i;
}

// Malformed scans are refused whether or not the travel gate would have let them
// through, with the cause named, and leave the mapper exactly as it was.
TEST(ScanProcessor, MalformedScansAreRejectedBeforeTheGateAndChangeNothing) {
  Drive d;
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kOffline);
  for (int i = 0; i <= 8; ++i)
    proc.process(d.scanAt(kDt * i), d.tf);
  const size_t updates = proc.filter().scanCount();
  const size_t poses = proc.mapper().trajectory().size();
  const Pose2D best = proc.filter().bestPose();

  auto variants = [&](double t) {
    std::vector<sensor_msgs::LaserScan> bad(5, d.scanAt(t));
    bad[0].ranges.clear();
    bad[1].ranges.assign(bad[1].ranges.size(), std::numeric_limits<float>::quiet_NaN());
    bad[2].angle_increment = std::numeric_limits<float>::quiet_NaN();
    bad[3].ranges.resize(40);
    bad[4].range_max = -1.0f;
    return bad;
  };
  // One stamp the gate would skip (0.06 m on), one it would let through (0.3 m on).
  for (double t : {kDt * 9, kDt * 13}) {
    for (const auto& msg : variants(t)) {
      EXPECT_EQ(proc.process(msg, d.tf), ScanProcessor::Outcome::kRejected) << "at " << t;
      EXPECT_NE(proc.message().find("scan rejected"), std::string::npos) << proc.message();
    }
  }
  EXPECT_EQ(proc.filter().scanCount(), updates);
  EXPECT_EQ(proc.mapper().trajectory().size(), poses);
  EXPECT_EQ(proc.filter().bestPose().x, best.x);
  // And a good scan afterwards is taken as usual.
  EXPECT_EQ(proc.process(d.scanAt(kDt * 13), d.tf), ScanProcessor::Outcome::kProcessed);
}

TEST(ScanProcessor, AScanInAnUnknownFrameHasNoTransform) {
  Drive d;
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kOffline);
  sensor_msgs::LaserScan m = d.scanAt(0.0);
  m.header.frame_id = "nowhere";
  EXPECT_EQ(proc.process(m, d.tf), ScanProcessor::Outcome::kNoTransform);
  EXPECT_NE(proc.message().find("nowhere"), std::string::npos) << proc.message();
  EXPECT_FALSE(proc.filter().initialized());
}

TEST(ScanProcessor, WithoutAnOdomFrameItMapsOnScansAlone) {
  Drive d(false);
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kOffline);
  for (int i = 0; i < 5; ++i)
    EXPECT_EQ(proc.process(d.scanAt(kDt * i), d.tf), ScanProcessor::Outcome::kProcessed)
        << proc.message();
  EXPECT_FALSE(proc.usingOdom());
  EXPECT_EQ(proc.filter().scanCount(), 5u);
}

// The mount comes from tf: a laser rolled upside down sees its left on the
// robot's right, and the points the filter keeps say so.
TEST(ScanProcessor, AnUpsideDownLaserIsMirroredFromTf) {
  Drive up, down;
  down.tf.setTransform(stamped("base_footprint", "laser", 0.0, Pose2D(0.1, 0.0, 0.0), kPi), "test",
                       true);
  ScanProcessor a(testParams(), ScanProcessor::Mode::kOffline),
      b(testParams(), ScanProcessor::Mode::kOffline);
  sensor_msgs::LaserScan m = up.scanAt(0.0);
  ASSERT_EQ(a.process(m, up.tf), ScanProcessor::Outcome::kProcessed);
  // The same ranges read in reverse order by a laser mounted upside down.
  std::reverse(m.ranges.begin(), m.ranges.end());
  ASSERT_EQ(b.process(m, down.tf), ScanProcessor::Outcome::kProcessed);
  const auto& ha = a.filter().bestScans().front().scan->hits;
  const auto& hb = b.filter().bestScans().front().scan->hits;
  ASSERT_EQ(ha.size(), hb.size());
  // Beam k of one is beam n-1-k of the other, the same point in the base frame.
  const size_t n = ha.size() / 2;
  for (size_t k = 0; k < n; k += 17) {
    EXPECT_NEAR(ha[2 * k], hb[2 * (n - 1 - k)], 1e-4);
    EXPECT_NEAR(ha[2 * k + 1], hb[2 * (n - 1 - k) + 1], 1e-4);
  }
}

// A scan taken while the base turns is deskewed with odometry: its last beam is
// placed from the pose at the end of the sweep.
TEST(ScanProcessor, OdometryDeskewsASweep) {
  Drive d;
  const double omega = 1.0;  // rad/s while the scan is taken
  tf2::BufferCore tf(ros::Duration(100.0));
  tf.setTransform(stamped("base_footprint", "laser", 0.0, Pose2D()), "test", true);
  for (int i = 0; i <= 20; ++i)
    tf.setTransform(
        stamped("odom", "base_footprint", kT0 + 0.01 * i, Pose2D(0, 0, omega * 0.01 * i)), "test");
  sensor_msgs::LaserScan m;
  m.header.frame_id = "laser";
  m.header.stamp.fromSec(kT0);
  m.angle_min = 0.0f;
  m.angle_increment = 0.1f;
  m.angle_max = 0.1f;
  m.range_min = 0.05f;
  m.range_max = 10.0f;
  m.time_increment = 0.1f;  // the second beam 0.1 s after the first
  m.ranges = {2.0f, 2.0f};
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kOffline);
  ASSERT_EQ(proc.process(m, tf), ScanProcessor::Outcome::kProcessed) << proc.message();
  const auto& h = proc.filter().bestScans().front().scan->hits;
  ASSERT_EQ(h.size(), 4u);
  // Beam 1 at 0.1 rad in the laser frame, which had turned 0.1 rad by then.
  EXPECT_NEAR(h[2], 2.0 * std::cos(0.2), 1e-4);
  EXPECT_NEAR(h[3], 2.0 * std::sin(0.2), 1e-4);
}

// One stale scan (5 s old, or stamped 0) used to be taken for a
// clock jump back and wipe the map. It is dropped, whatever the clock policy.
TEST(ScanProcessor, OneStaleScanDoesNotWipeTheMap) {
  for (auto policy : {ScanProcessor::Mode::kLive, ScanProcessor::Mode::kOffline}) {
    Drive d;
    ScanProcessor proc(testParams(), policy);
    for (int i = 0; i <= 40; ++i)
      proc.process(d.scanAt(kDt * i), d.tf);
    const size_t updates = proc.filter().scanCount();
    ASSERT_GT(updates, 5u);
    sensor_msgs::LaserScan old = d.scanAt(kDt * 40 - 5.0);
    EXPECT_EQ(proc.process(old, d.tf), policy == ScanProcessor::Mode::kOffline
                                           ? ScanProcessor::Outcome::kHeld
                                           : ScanProcessor::Outcome::kStale);
    sensor_msgs::LaserScan zero = d.scanAt(kDt * 41);
    zero.header.stamp = ros::Time();
    EXPECT_EQ(proc.process(zero, d.tf), ScanProcessor::Outcome::kRejected);
    EXPECT_NE(proc.message().find("stamp is zero"), std::string::npos);
    for (int i = 41; i <= 44; ++i)
      proc.process(d.scanAt(kDt * i), d.tf);
    EXPECT_GE(proc.filter().scanCount(), updates);
    EXPECT_EQ(proc.counts().time_jumps, 0u);
    EXPECT_EQ(proc.counts().stale, 1u);
  }
}

// After a gap in tf, held scans can arrive out of stamp order. Live
// (time jumps only from the clock) they are dropped as stale, never a reset.
TEST(ScanProcessor, ScansReleasedOutOfOrderAfterATfGapDoNotReset) {
  Drive d;
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kLive);
  for (int i = 0; i <= 40; ++i)
    proc.process(d.scanAt(kDt * i), d.tf);
  proc.process(d.scanAt(kDt * 60), d.tf);  // the newest came out first
  const size_t updates = proc.filter().scanCount();
  for (int i = 41; i < 60; ++i)
    EXPECT_EQ(proc.process(d.scanAt(kDt * i), d.tf), ScanProcessor::Outcome::kStale);
  EXPECT_EQ(proc.filter().scanCount(), updates);
  EXPECT_EQ(proc.counts().time_jumps, 0u);
  EXPECT_EQ(proc.counts().stale, 19u);
}

// A bag played again (offline) is a new run once five consecutive scans went
// back, in order; the five are then the new run's first scans.
TEST(ScanProcessor, ABagPlayedAgainStartsOverWithTheScansThatWentBack) {
  Drive d;
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kOffline);
  for (int i = 0; i <= 40; ++i)
    proc.process(d.scanAt(kDt * i), d.tf);
  for (int i = 0; i < 4; ++i)
    EXPECT_EQ(proc.process(d.scanAt(kDt * i), d.tf), ScanProcessor::Outcome::kHeld);
  EXPECT_EQ(proc.process(d.scanAt(kDt * 4), d.tf), ScanProcessor::Outcome::kTimeJump);
  EXPECT_EQ(proc.counts().time_jumps, 1u);
  EXPECT_EQ(proc.mapper().trajectory().size(), 5u);
  EXPECT_EQ(proc.filter().scanCount(), 2u);  // scans 0 and 4 (0.24 m apart) update
  // Stale scans between good ones never add up to a jump.
  for (int i = 20; i < 60; ++i) {
    proc.process(d.scanAt(kDt * i), d.tf);
    proc.process(d.scanAt(kDt * i - 3.0), d.tf);
  }
  EXPECT_EQ(proc.counts().time_jumps, 1u);
}

// Live, the ROS clock going back (rosbag play -l) is the evidence.
TEST(ScanProcessor, TheClockGoingBackStartsOver) {
  Drive d;
  ScanProcessor proc(testParams(), ScanProcessor::Mode::kLive);
  for (int i = 0; i <= 40; ++i)
    proc.process(d.scanAt(kDt * i), d.tf);
  ASSERT_GT(proc.filter().scanCount(), 5u);
  EXPECT_EQ(proc.process(d.scanAt(0.0), d.tf), ScanProcessor::Outcome::kStale);
  proc.noteClockJump();
  EXPECT_EQ(proc.process(d.scanAt(0.0), d.tf), ScanProcessor::Outcome::kTimeJump);
  EXPECT_EQ(proc.filter().scanCount(), 1u);
  EXPECT_EQ(proc.mapper().trajectory().size(), 1u);
}

// Live, the scans the travel gate skips are tracked as they come, so
// that map->odom follows every scan; offline they wait for the next update. The
// trajectory is the same either way.
TEST(ScanProcessor, LiveTracksEveryScanAndMatchesOffline) {
  Drive d(true, 0.8);  // odometry counts 80 % of the travel: tracking must correct it
  NodeParams params = testParams();
  params.slam.track_skipped_scans = true;
  ScanProcessor live(params, ScanProcessor::Mode::kLive);
  ScanProcessor offline(params, ScanProcessor::Mode::kOffline);
  int moved_live = 0, moved_offline = 0;
  for (int i = 0; i < 40; ++i) {
    const Pose2D live_before = live.mapToOdom(), offline_before = offline.mapToOdom();
    const auto outcome = live.process(d.scanAt(kDt * i), d.tf);
    ASSERT_EQ(outcome, offline.process(d.scanAt(kDt * i), d.tf)) << "scan " << i;
    if (outcome != ScanProcessor::Outcome::kSkipped)
      continue;
    moved_live += std::abs(live.mapToOdom().x - live_before.x) > 1e-4;
    moved_offline += std::abs(offline.mapToOdom().x - offline_before.x) > 1e-4;
  }
  EXPECT_GT(moved_live, 10) << "live map->odom stood still between updates";
  EXPECT_EQ(moved_offline, 0);
  // Live map->odom takes odometry's 0.8 to the truth: at the last scan, on the
  // true pose within a few centimetres.
  const double t = kDt * 39;
  EXPECT_NEAR(live.mapToOdom().compose(Pose2D(0.8 * d.speed * t, 0.0, 0.0)).x, d.speed * t, 0.05);
  const auto a = live.mapper().trajectory(), b = offline.mapper().trajectory();
  ASSERT_EQ(a.size(), b.size());
  for (size_t i = 0; i < a.size(); ++i) {
    EXPECT_DOUBLE_EQ(a[i].pose.x, b[i].pose.x) << "scan " << i;
    EXPECT_DOUBLE_EQ(a[i].pose.y, b[i].pose.y) << "scan " << i;
    EXPECT_DOUBLE_EQ(a[i].pose.theta, b[i].pose.theta) << "scan " << i;
  }
}
