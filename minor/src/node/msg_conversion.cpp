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

namespace {

visualization_msgs::Marker graphMarker(const std::string& ns, int type, const std::string& frame,
                                       const ros::Time& stamp, double width, float r, float g,
                                       float b) {
  visualization_msgs::Marker m;
  m.header.frame_id = frame;
  m.header.stamp = stamp;
  m.ns = ns;
  m.id = 0;
  m.type = type;
  m.action = visualization_msgs::Marker::ADD;
  m.pose.orientation.w = 1.0;
  m.scale.x = width;
  m.scale.y = width;
  m.color.r = r;
  m.color.g = g;
  m.color.b = b;
  m.color.a = 1.0f;
  return m;
}

geometry_msgs::Point point(const Pose2D& p) {
  geometry_msgs::Point q;
  q.x = p.x;
  q.y = p.y;
  return q;
}

}  // namespace

void toGraphMarkers(const std::vector<Pose2D>& nodes, const std::vector<LoopClosure>& closures,
                    const std::string& frame, const ros::Time& stamp,
                    visualization_msgs::MarkerArray* msg) {
  using visualization_msgs::Marker;
  msg->markers.clear();
  Marker points = graphMarker("nodes", Marker::POINTS, frame, stamp, 0.06, 0.2f, 0.4f, 1.0f);
  Marker strip = graphMarker("edges", Marker::LINE_STRIP, frame, stamp, 0.02, 0.3f, 0.5f, 0.9f);
  Marker closed = graphMarker("closures", Marker::LINE_LIST, frame, stamp, 0.04, 0.1f, 0.9f, 0.2f);
  Marker refused =
      graphMarker("closures_disabled", Marker::LINE_LIST, frame, stamp, 0.03, 1.0f, 0.2f, 0.1f);
  points.points.reserve(nodes.size());
  for (const Pose2D& p : nodes)
    points.points.push_back(point(p));
  strip.points = points.points;
  for (const LoopClosure& c : closures) {
    if (c.from < 0 || c.to < 0 || static_cast<size_t>(c.from) >= nodes.size() ||
        static_cast<size_t>(c.to) >= nodes.size())
      continue;
    Marker& m = c.enabled ? closed : refused;
    m.points.push_back(point(nodes[static_cast<size_t>(c.from)]));
    m.points.push_back(point(nodes[static_cast<size_t>(c.to)]));
  }
  // An empty marker is sent as DELETE, so that rviz drops what it showed before
  // (after ~reset, or when no closure is disabled any more).
  for (Marker* m : {&points, &strip, &closed, &refused}) {
    if (m->points.size() < (m->type == Marker::LINE_STRIP ? 2u : 1u)) {
      m->action = Marker::DELETE;
      m->points.clear();
    }
    msg->markers.push_back(*m);
  }
}

}  // namespace minor
