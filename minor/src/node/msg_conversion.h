// Every conversion between ROS messages/tf and the core's types lives here.
#pragma once

#include <geometry_msgs/Pose.h>
#include <geometry_msgs/Transform.h>
#include <nav_msgs/OccupancyGrid.h>
#include <sensor_msgs/LaserScan.h>

#include "minor/laser_scan.h"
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

}  // namespace minor
