// BagPlayer: a bag's scans handed on once tf covers the end of their sweep, tf
// inserted without the repeats tf2 drops, and bags that cannot serve refused
// with what they hold.
#include <gtest/gtest.h>

#include <string>
#include <vector>

#include <rosbag/bag.h>
#include <tf2_msgs/TFMessage.h>

#include "bag_player.h"
#include "temp_dir.h"

using namespace minor;

namespace {

geometry_msgs::TransformStamped odomToBase(double stamp, double x) {
  geometry_msgs::TransformStamped t;
  t.header.stamp.fromSec(stamp);
  t.header.frame_id = "odom";
  t.child_frame_id = "base_link";
  t.transform.translation.x = x;
  t.transform.rotation.w = 1.0;
  return t;
}

sensor_msgs::LaserScan scanAt(double stamp) {
  sensor_msgs::LaserScan s;
  s.header.stamp.fromSec(stamp);
  s.header.frame_id = "base_link";
  s.angle_min = -1.0;
  s.angle_increment = 0.5;
  s.angle_max = 1.0;
  s.time_increment = 0.01;  // the sweep ends 0.04 s after the stamp
  s.range_min = 0.1;
  s.range_max = 10.0;
  s.ranges = {1, 1, 1, 1, 1};
  return s;
}

void writeTf(rosbag::Bag* bag, const geometry_msgs::TransformStamped& t) {
  tf2_msgs::TFMessage m;
  m.transforms.push_back(t);
  bag->write("/tf", t.header.stamp, m);
}

}  // namespace

TEST(BagPlayer, AScanWaitsUntilTfCoversTheEndOfItsSweep) {
  const TempDir dir;
  const std::string path = dir.file("run.bag");
  {
    rosbag::Bag bag(path, rosbag::bagmode::Write);
    writeTf(&bag, odomToBase(10.00, 0.0));
    bag.write("/scan", ros::Time(10.01), scanAt(10.01));  // sweep ends at 10.05
    writeTf(&bag, odomToBase(10.03, 0.1));                // not yet
    writeTf(&bag, odomToBase(10.06, 0.2));                // now
    bag.write("/scan", ros::Time(10.07), scanAt(10.07));  // no tf after it: at the end
  }
  tf2::BufferCore tf;
  BagPlayer player(&tf);
  std::vector<double> handed;
  std::vector<bool> could_transform;
  std::string error;
  ASSERT_TRUE(player.play(
      path, "/scan",
      [&](const sensor_msgs::LaserScan& s) {
        handed.push_back(s.header.stamp.toSec());
        could_transform.push_back(
            tf.canTransform("odom", "base_link", s.header.stamp + ros::Duration(0.04)));
      },
      &error))
      << error;
  ASSERT_EQ(handed.size(), 2u);
  EXPECT_NEAR(handed[0], 10.01, 1e-9);
  EXPECT_NEAR(handed[1], 10.07, 1e-9);
  EXPECT_TRUE(could_transform[0]);   // released only once tf reached its sweep's end
  EXPECT_FALSE(could_transform[1]);  // the bag ended first: handed on all the same
}

TEST(BagPlayer, ARepeatedTransformIsLeftOutAndAStaticOneReplaced) {
  tf2::BufferCore tf;
  BagPlayer player(&tf);
  player.addTransform(odomToBase(5.0, 1.0), false);
  player.addTransform(odomToBase(5.0, 9.0), false);  // same frame and stamp: left out
  player.addTransform(odomToBase(6.0, 2.0), false);
  const auto at5 = tf.lookupTransform("odom", "base_link", ros::Time(5.0));
  EXPECT_DOUBLE_EQ(at5.transform.translation.x, 1.0);

  geometry_msgs::TransformStamped mount = odomToBase(0.0, 0.1);
  mount.header.frame_id = "base_link";
  mount.child_frame_id = "laser";
  player.addTransform(mount, true);
  mount.transform.translation.x = 0.3;  // the same static mount sent again, corrected
  player.addTransform(mount, true);
  EXPECT_DOUBLE_EQ(tf.lookupTransform("base_link", "laser", ros::Time(0)).transform.translation.x,
                   0.3);
}

TEST(BagPlayer, ABagWithoutTheScanTopicOrTfIsRefusedWithWhatItHolds) {
  const TempDir dir;
  const std::string no_tf = dir.file("no_tf.bag");
  {
    rosbag::Bag bag(no_tf, rosbag::bagmode::Write);
    bag.write("/scan", ros::Time(1.0), scanAt(1.0));
  }
  tf2::BufferCore tf;
  BagPlayer player(&tf);
  size_t handed = 0;
  const auto count = [&](const sensor_msgs::LaserScan&) { ++handed; };
  std::string error;
  EXPECT_FALSE(player.play(no_tf, "/scan", count, &error));
  EXPECT_NE(error.find("/tf"), std::string::npos) << error;
  EXPECT_NE(error.find("it has: /scan"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(player.play(no_tf, "/base_scan", count, &error));
  EXPECT_NE(error.find("/base_scan"), std::string::npos) << error;
  error.clear();
  EXPECT_FALSE(player.play(dir.file("missing.bag"), "/scan", count, &error));
  EXPECT_NE(error.find("cannot read bag"), std::string::npos) << error;
  EXPECT_EQ(handed, 0u);
}
