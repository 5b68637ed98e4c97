// TfWaitQueue: scans wait for their transforms in stamp order and leave as soon
// as tf can place them; they are given up by the data's clock, never by wall time.
// The tf tree is filled by hand in a tf2::BufferCore.
#include <gtest/gtest.h>

#include <tf2/buffer_core.h>
#include <boost/make_shared.hpp>

#include "msg_conversion.h"
#include "tf_wait_queue.h"

using namespace minor;

namespace {

geometry_msgs::TransformStamped stamped(const std::string& parent, const std::string& child,
                                        double t, double x = 0.0) {
  geometry_msgs::TransformStamped ts;
  ts.header.frame_id = parent;
  ts.child_frame_id = child;
  ts.header.stamp.fromSec(t);
  ts.transform = toTransform(Pose2D{x, 0.0, 0.0});
  return ts;
}

// A scan in "laser" at `t`; its sweep takes 0.1 s unless `instant`.
TfWaitQueue::Scan scanAt(double t, bool instant = false) {
  auto s = boost::make_shared<sensor_msgs::LaserScan>();
  s->header.frame_id = "laser";
  s->header.stamp.fromSec(t);
  s->ranges.assign(11, 1.0f);
  s->time_increment = instant ? 0.0f : 0.01f;
  return s;
}

ros::Time at(double t) {
  ros::Time r;
  r.fromSec(t);
  return r;
}

class TfWaitQueueTest : public ::testing::Test {
 protected:
  TfWaitQueueTest() : tf_(ros::Duration(30.0)), queue_(TfWaitQueue::Options{}) {
    tf_.setTransform(stamped("base_footprint", "laser", 0.0), "test", true);
    queue_.setFrames({"base_footprint", "odom", true});
  }
  // Odometry from `t0` to `t1` every 0.02 s.
  void odom(double t0, double t1) {
    for (double t = t0; t <= t1 + 1e-9; t += 0.02)
      tf_.setTransform(stamped("odom", "base_footprint", t, 0.1 * t), "test");
  }
  std::vector<double> update(double data_now, double wall = 0.0) {
    std::vector<TfWaitQueue::Scan> ready;
    queue_.update(tf_, at(data_now), wall, &ready);
    std::vector<double> stamps;
    for (const auto& s : ready)
      stamps.push_back(s->header.stamp.toSec());
    return stamps;
  }

  tf2::BufferCore tf_;
  TfWaitQueue queue_;
};

TEST_F(TfWaitQueueTest, ScanBeforeItsTfLeavesAsSoonAsTheTfArrives) {
  odom(1.0, 2.0);
  queue_.add(scanAt(2.5));
  EXPECT_TRUE(update(2.5).empty());
  EXPECT_EQ(queue_.size(), 1u);
  odom(2.02, 2.56);  // covers the stamp, not yet the sweep end (2.6)
  EXPECT_TRUE(update(2.6).empty());
  odom(2.58, 2.7);
  EXPECT_EQ(update(2.7), std::vector<double>{2.5});
  EXPECT_TRUE(queue_.empty());
  EXPECT_EQ(queue_.drops().total(), 0u);
}

TEST_F(TfWaitQueueTest, ScanWhoseTfNeverComesIsDroppedByDataTimeNotWallTime) {
  odom(1.0, 2.0);
  queue_.add(scanAt(3.0));
  // However much wall time passes, the data's clock has not moved on.
  EXPECT_TRUE(update(3.0, 1000.0).empty());
  EXPECT_TRUE(update(3.0, 100000.0).empty());
  EXPECT_EQ(queue_.size(), 1u);
  // Within tf_wait_max_age of data time it waits; beyond it, it goes, counted.
  EXPECT_TRUE(update(7.9).empty());
  EXPECT_EQ(queue_.size(), 1u);
  EXPECT_TRUE(update(8.1).empty());
  EXPECT_TRUE(queue_.empty());
  EXPECT_EQ(queue_.drops().too_old, 1u);
  EXPECT_EQ(queue_.drops().total(), 1u);
}

TEST_F(TfWaitQueueTest, ScanOlderThanTfCanPlaceIsDroppedOnceTfPassedItsSweep) {
  odom(10.0, 10.4);
  queue_.add(scanAt(9.0));  // before the first odometry: tf cannot go back there
  EXPECT_TRUE(update(10.4).empty());
  EXPECT_EQ(queue_.drops().before_tf, 1u);
  EXPECT_EQ(queue_.drops().total(), 1u);
  EXPECT_TRUE(queue_.empty());
}

TEST_F(TfWaitQueueTest, ScanInAFrameTfNeverHeardOfIsDroppedOnceOdometryPassedIt) {
  auto scan = boost::make_shared<sensor_msgs::LaserScan>(*scanAt(1.0));
  scan->header.frame_id = "no_such_laser";
  queue_.add(scan);
  odom(0.5, 1.5);  // 0.4 s past the sweep end: within the tolerance
  EXPECT_TRUE(update(1.5).empty());
  EXPECT_EQ(queue_.size(), 1u);
  odom(1.52, 1.7);
  EXPECT_TRUE(update(1.7).empty());
  EXPECT_EQ(queue_.drops().tf_passed, 1u);
  EXPECT_TRUE(queue_.empty());
}

TEST_F(TfWaitQueueTest, ScansLeaveInStampOrderWhateverTheOrderTheyCameIn) {
  queue_.add(scanAt(1.3, true));
  queue_.add(scanAt(1.1, true));
  queue_.add(scanAt(1.2, true));
  EXPECT_TRUE(update(1.3).empty());
  odom(1.0, 1.2);  // places 1.1 and 1.2; 1.3 waits
  EXPECT_EQ(update(1.3), (std::vector<double>{1.1, 1.2}));
  odom(1.22, 1.4);
  EXPECT_EQ(update(1.4), std::vector<double>{1.3});
}

TEST_F(TfWaitQueueTest, AScanWaitsBehindAnOlderOneSoThatOrderIsKept) {
  queue_.add(scanAt(1.0, true));
  auto other = boost::make_shared<sensor_msgs::LaserScan>(*scanAt(1.2, true));
  other->header.frame_id = "laser2";  // has its tf; the older scan does not
  tf_.setTransform(stamped("base_footprint", "laser2", 0.0), "test", true);
  queue_.add(other);
  tf_.setTransform(stamped("odom", "base_footprint", 1.1), "test");
  tf_.setTransform(stamped("odom", "base_footprint", 1.3), "test");
  // 1.0 is before the first odometry, but tf has not passed it by much: 1.2 waits.
  EXPECT_TRUE(update(1.3).empty());
  odom(1.32, 1.8);  // tf now 0.8 s past 1.0: given up, and 1.2 leaves
  EXPECT_EQ(update(1.8), std::vector<double>{1.2});
  EXPECT_EQ(queue_.drops().before_tf, 1u);
}

TEST_F(TfWaitQueueTest, ChangedFramesApplyToTheScansWaiting) {
  queue_.add(scanAt(1.0));
  EXPECT_TRUE(update(1.0).empty());  // no odometry at all
  queue_.setFrames({"base_footprint", "odom", false});
  EXPECT_EQ(update(1.0), std::vector<double>{1.0});
  EXPECT_EQ(queue_.drops().total(), 0u);
}

TEST_F(TfWaitQueueTest, PlacedScanWaitsForItsSweepEndOnlyBriefly) {
  odom(1.0, 2.04);  // the stamp, not the sweep end: the last scan of a bag
  queue_.add(scanAt(2.0));
  EXPECT_TRUE(update(2.0, 50.0).empty());
  EXPECT_TRUE(update(2.0, 50.1).empty());
  EXPECT_EQ(update(2.0, 50.25), std::vector<double>{2.0});
}

TEST_F(TfWaitQueueTest, OverflowDropsTheOldestCounted) {
  TfWaitQueue::Options o;
  o.capacity = 2;
  TfWaitQueue q(o);
  q.setFrames({"base_footprint", "odom", true});
  q.add(scanAt(1.0));
  q.add(scanAt(1.1));
  q.add(scanAt(1.2));
  EXPECT_EQ(q.size(), 2u);
  EXPECT_EQ(q.drops().overflow, 1u);
  EXPECT_EQ(q.front()->header.stamp.toSec(), 1.1);
}

TEST_F(TfWaitQueueTest, ClearCountsEveryScanWaiting) {
  queue_.add(scanAt(1.0));
  queue_.add(scanAt(1.1));
  queue_.clear();
  EXPECT_TRUE(queue_.empty());
  EXPECT_EQ(queue_.drops().total(), 2u);
}

TEST_F(TfWaitQueueTest, NothingAgesWithoutADataClock) {
  queue_.add(scanAt(1.0));
  EXPECT_TRUE(update(0.0, 1e6).empty());
  EXPECT_EQ(queue_.size(), 1u);
}

}  // namespace
