// The ROS <-> core conversions (msg_conversion), after cartographer_ros's
// msg_conversion_test: every field, every laser geometry, every mounting.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <vector>

#include <tf2/LinearMath/Quaternion.h>

#include "msg_conversion.h"

using namespace minor;

namespace {

sensor_msgs::LaserScan makeMsg(int beams, double angle_min, double increment, float range) {
  sensor_msgs::LaserScan m;
  m.header.frame_id = "laser";
  m.angle_min = static_cast<float>(angle_min);
  m.angle_increment = static_cast<float>(increment);
  m.angle_max = static_cast<float>(angle_min + (beams - 1) * increment);
  m.range_min = 0.05f;
  m.range_max = 30.0f;
  m.time_increment = 1e-4f;
  m.ranges.assign(static_cast<size_t>(beams), range);
  return m;
}

geometry_msgs::Transform transformOf(double x, double y, double roll, double pitch, double yaw) {
  tf2::Quaternion q;
  q.setRPY(roll, pitch, yaw);
  geometry_msgs::Transform t;
  t.translation.x = x;
  t.translation.y = y;
  t.translation.z = 0.2;
  t.rotation.x = q.x();
  t.rotation.y = q.y();
  t.rotation.z = q.z();
  t.rotation.w = q.w();
  return t;
}

}  // namespace

TEST(MsgConversion, FromMsgCopiesEveryFieldTheCoreUses) {
  sensor_msgs::LaserScan m = makeMsg(5, -0.5, 0.25, 2.0f);
  m.ranges[2] = std::numeric_limits<float>::quiet_NaN();
  const LaserScan s = fromMsg(m);
  EXPECT_FLOAT_EQ(s.angle_min, -0.5);
  EXPECT_FLOAT_EQ(s.angle_max, 0.5);
  EXPECT_FLOAT_EQ(s.angle_increment, 0.25);
  EXPECT_FLOAT_EQ(s.range_min, 0.05);
  EXPECT_FLOAT_EQ(s.range_max, 30.0);
  EXPECT_FLOAT_EQ(s.time_increment, 1e-4);
  ASSERT_EQ(s.ranges.size(), 5u);
  EXPECT_TRUE(std::isnan(s.ranges[2]));
  EXPECT_EQ(s.ranges[0], 2.0f);
}

// Every beam at 2 m lands at angle_min + k * increment, whichever way the laser
// counts, for the beam counts of the lasers users have.
TEST(MsgConversion, BeamsLandWhereTheirAnglesSayForEveryGeometry) {
  struct Geometry {
    int beams;
    double angle_min, increment;
  };
  const Geometry geometries[] = {
      {360, -kPi, 2 * kPi / 360},        // LDS-01, the report's convention
      {360, 0.0, 2 * kPi / 360},         // LDS-01 driver: 0 .. 2 pi - inc
      {360, kPi, -2 * kPi / 360},        // clockwise
      {180, -kPi / 2, kPi / 180},        // SICK LMS, 1 degree
      {682, -2.0944, 4.18879 / 681},     // Hokuyo URG-04LX
      {1081, -2.35619, 4.71239 / 1080},  // Hokuyo UTM-30LX
      {1081, 2.35619, -4.71239 / 1080},  // the same, counting clockwise
  };
  for (const Geometry& g : geometries) {
    const sensor_msgs::LaserScan m = makeMsg(g.beams, g.angle_min, g.increment, 2.0f);
    ScanPoints pts;
    ASSERT_EQ(convertScan(fromMsg(m), LaserMount(), ScanOptions(), &pts), ScanStatus::kOk)
        << g.beams << " beams from " << g.angle_min;
    ASSERT_EQ(pts.hits.size(), static_cast<size_t>(g.beams));
    for (int k = 0; k < g.beams; k += 37) {
      // The message holds float angles: compare with what it holds.
      const double a =
          static_cast<double>(m.angle_min) + k * static_cast<double>(m.angle_increment);
      EXPECT_NEAR(pts.hits[k].x, 2.0 * std::cos(a), 1e-5) << g.beams << " beams, beam " << k;
      EXPECT_NEAR(pts.hits[k].y, 2.0 * std::sin(a), 1e-5) << g.beams << " beams, beam " << k;
    }
  }
}

TEST(MsgConversion, MountTakesYawOffsetAndUpsideDown) {
  for (double yaw = -3.0; yaw <= 3.0; yaw += 0.5) {
    const LaserMount up = mountFromTransform(transformOf(0.1, -0.05, 0.0, 0.0, yaw));
    EXPECT_NEAR(up.pose.x, 0.1, 1e-12);
    EXPECT_NEAR(up.pose.y, -0.05, 1e-12);
    EXPECT_NEAR(normalizeAngle(up.pose.theta - yaw), 0.0, 1e-9);
    EXPECT_FALSE(up.upside_down);
    // Rolled over: the z axis points down and the beams are mirrored.
    const LaserMount down = mountFromTransform(transformOf(0.1, -0.05, kPi, 0.0, yaw));
    EXPECT_TRUE(down.upside_down);
    EXPECT_NEAR(normalizeAngle(down.pose.theta - yaw), 0.0, 1e-9);
  }
  // An upside-down laser sees a point on its left on the robot's right.
  sensor_msgs::LaserScan m = makeMsg(1, kPi / 2, 0.1, 1.0f);
  ScanPoints pts;
  ASSERT_EQ(convertScan(fromMsg(m), mountFromTransform(transformOf(0, 0, kPi, 0, 0)), ScanOptions(),
                        &pts),
            ScanStatus::kOk);
  EXPECT_NEAR(pts.hits[0].y, -1.0, 1e-6);
}

TEST(MsgConversion, DegenerateQuaternionsAreReadAsNoRotation) {
  geometry_msgs::Transform t;  // all zero, including w
  EXPECT_EQ(poseFromTransform(t).theta, 0.0);
  t.rotation.z = 2.0 * std::sin(0.35);  // not normalised: twice a 0.7 rad yaw
  t.rotation.w = 2.0 * std::cos(0.35);
  EXPECT_NEAR(poseFromTransform(t).theta, 0.7, 1e-12);
}

TEST(MsgConversion, PosesRoundTripThroughTransformsAndPoses) {
  for (double yaw = -kPi + 0.01; yaw < kPi; yaw += 0.3) {
    const Pose2D p(1.25, -3.5, yaw);
    const Pose2D back = poseFromTransform(toTransform(p));
    EXPECT_NEAR(back.x, p.x, 1e-12);
    EXPECT_NEAR(back.y, p.y, 1e-12);
    EXPECT_NEAR(normalizeAngle(back.theta - p.theta), 0.0, 1e-12);
    const geometry_msgs::Pose pose = toPose(p);
    EXPECT_NEAR(pose.orientation.z * pose.orientation.z + pose.orientation.w * pose.orientation.w,
                1.0, 1e-12);
    EXPECT_EQ(pose.position.x, p.x);
  }
}

TEST(MsgConversion, OccupancyGridCarriesGeometryAndCells) {
  DenseMap m;
  m.width = 3;
  m.height = 2;
  m.resolution = 0.05;
  m.origin_x = -1.5;
  m.origin_y = 2.25;
  m.occupancy = {-1, 0, 100, 50, -1, 0};
  nav_msgs::OccupancyGrid g;
  toOccupancyGrid(m, &g);
  EXPECT_EQ(g.info.width, 3u);
  EXPECT_EQ(g.info.height, 2u);
  EXPECT_FLOAT_EQ(g.info.resolution, 0.05f);
  EXPECT_EQ(g.info.origin.position.x, -1.5);
  EXPECT_EQ(g.info.origin.position.y, 2.25);
  EXPECT_EQ(g.info.origin.orientation.w, 1.0);
  EXPECT_EQ(std::vector<int8_t>(g.data.begin(), g.data.end()), m.occupancy);
}

TEST(MsgConversion, GraphMarkersDrawNodesEdgesAndClosuresApart) {
  std::vector<Pose2D> nodes;
  for (int i = 0; i < 5; ++i)
    nodes.emplace_back(i * 1.0, 0.5 * i, 0.0);
  std::vector<LoopClosure> closures(3);
  closures[0].from = 0, closures[0].to = 4;
  closures[1].from = 1, closures[1].to = 3, closures[1].enabled = false;
  closures[2].from = 2, closures[2].to = 9;  // names a node the graph does not have
  visualization_msgs::MarkerArray msg;
  toGraphMarkers(nodes, closures, "map", ros::Time(5.0), &msg);
  std::map<std::string, visualization_msgs::Marker> by_ns;
  for (const auto& m : msg.markers)
    by_ns[m.ns] = m;
  ASSERT_EQ(by_ns.size(), 4u);
  EXPECT_EQ(by_ns["nodes"].points.size(), 5u);
  EXPECT_EQ(by_ns["nodes"].header.frame_id, "map");
  EXPECT_DOUBLE_EQ(by_ns["nodes"].points[3].x, 3.0);
  EXPECT_DOUBLE_EQ(by_ns["nodes"].points[3].y, 1.5);
  EXPECT_EQ(by_ns["edges"].type, visualization_msgs::Marker::LINE_STRIP);
  EXPECT_EQ(by_ns["edges"].points.size(), 5u);
  // One enabled closure from node 0 to node 4, one disabled from 1 to 3.
  ASSERT_EQ(by_ns["closures"].points.size(), 2u);
  EXPECT_DOUBLE_EQ(by_ns["closures"].points[1].x, 4.0);
  ASSERT_EQ(by_ns["closures_disabled"].points.size(), 2u);
  EXPECT_DOUBLE_EQ(by_ns["closures_disabled"].points[0].x, 1.0);
  EXPECT_NE(by_ns["closures"].color.g, by_ns["closures_disabled"].color.g);

  // Without closures (after ~reset): those markers are deleted, not left drawn.
  toGraphMarkers(nodes, {}, "map", ros::Time(6.0), &msg);
  for (const auto& m : msg.markers) {
    if (m.ns == "closures" || m.ns == "closures_disabled") {
      EXPECT_EQ(m.action, visualization_msgs::Marker::DELETE);
    }
  }
}
