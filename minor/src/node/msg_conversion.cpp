#include "msg_conversion.h"

#include <cmath>

#include <tf2/LinearMath/Matrix3x3.h>
#include <tf2/LinearMath/Quaternion.h>

namespace minor {

LaserScan fromMsg(const sensor_msgs::LaserScan& msg) {
  LaserScan s;
  s.angle_min = msg.angle_min;
  s.angle_max = msg.angle_max;
  s.angle_increment = msg.angle_increment;
  s.range_min = msg.range_min;
  s.range_max = msg.range_max;
  s.time_increment = msg.time_increment;
  s.ranges = msg.ranges;
  return s;
}

namespace {

tf2::Matrix3x3 rotation(const geometry_msgs::Quaternion& q) {
  tf2::Quaternion tq(q.x, q.y, q.z, q.w);
  if (tq.length2() < 1e-12)
    tq = tf2::Quaternion::getIdentity();
  tq.normalize();
  return tf2::Matrix3x3(tq);
}

}  // namespace

LaserMount mountFromTransform(const geometry_msgs::Transform& t) {
  const tf2::Matrix3x3 r = rotation(t.rotation);
  LaserMount m;
  // The laser's x axis seen from the base gives the yaw; its z axis, the side up.
  m.pose = Pose2D(t.translation.x, t.translation.y, std::atan2(r[1][0], r[0][0]));
  m.upside_down = r[2][2] < 0.0;
  return m;
}

Pose2D poseFromTransform(const geometry_msgs::Transform& t) {
  const tf2::Matrix3x3 r = rotation(t.rotation);
  return Pose2D(t.translation.x, t.translation.y, std::atan2(r[1][0], r[0][0]));
}

geometry_msgs::Transform toTransform(const Pose2D& p) {
  geometry_msgs::Transform t;
  t.translation.x = p.x;
  t.translation.y = p.y;
  t.translation.z = 0.0;
  t.rotation.z = std::sin(p.theta * 0.5);
  t.rotation.w = std::cos(p.theta * 0.5);
  return t;
}

geometry_msgs::Pose toPose(const Pose2D& p) {
  const geometry_msgs::Transform t = toTransform(p);
  geometry_msgs::Pose pose;
  pose.position.x = t.translation.x;
  pose.position.y = t.translation.y;
  pose.orientation = t.rotation;
  return pose;
}

void toOccupancyGrid(const DenseMap& map, nav_msgs::OccupancyGrid* msg, bool with_cells) {
  msg->info.resolution = static_cast<float>(map.resolution);
  msg->info.width = static_cast<uint32_t>(map.width);
  msg->info.height = static_cast<uint32_t>(map.height);
  msg->info.origin.position.x = map.origin_x;
  msg->info.origin.position.y = map.origin_y;
  msg->info.origin.orientation.w = 1.0;
  if (with_cells)
    msg->data.assign(map.occupancy.begin(), map.occupancy.end());
}

}  // namespace minor
