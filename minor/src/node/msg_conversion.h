// Every conversion between ROS messages/tf and the core's types lives here.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>
#include <visualization_msgs/MarkerArray.h>

#include "minor/laser_scan.h"
#include "minor/loop_closer.h"
#include "minor/map_export.h"
#include "minor/pose2d.h"

namespace minor {

/// Copies the fields the core needs; validation is the core's (convertScan).
LaserScan fromMsg(const sensor_msgs::LaserScan& msg);

/// The laser's mounting in the base frame from the base->laser transform: its
/// planar pose, and upside-down when the laser's z axis points down.
LaserMount mountFromTransform(const geometry_msgs::Transform& base_to_laser);

/// The planar part (x, y, yaw) of a transform.
Pose2D poseFromTransform(const geometry_msgs::Transform& t);

geometry_msgs::Transform toTransform(const Pose2D& p);
geometry_msgs::Pose toPose(const Pose2D& p);

/// Fills info and (unless `with_cells` is false) data of an OccupancyGrid; the
/// header is left to the caller.
void toOccupancyGrid(const DenseMap& map, nav_msgs::OccupancyGrid* msg, bool with_cells = true);

/// The pose graph for rviz: its nodes (points), the sequential edges (a line
/// strip through them) and the loop closures (lines from the submap's anchor to
/// the scan's node; green when enabled, red when the optimisation disabled them).
/// Closures naming a node outside `nodes` are left out. The header is set here.
void toGraphMarkers(const std::vector<Pose2D>& nodes, const std::vector<LoopClosure>& closures,
                    const std::string& frame, const ros::Time& stamp,
                    visualization_msgs::MarkerArray* msg);

}  // namespace minor
