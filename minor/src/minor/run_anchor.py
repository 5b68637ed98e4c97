"""Where a run's map frame is in the world: the ground truth recorded in a bag,
and the stamp of the first processed scan that the saved files carry.

The map frame of minor is the robot's base pose at the first scan it processed
(not the world's start pose: the robot may have moved, or SLAM started late).
The saved map's YAML says when that was (``first_scan_stamp``, a key
map_server ignores) and the trajectory's first row is that scan; the ground
truth at that stamp is the map frame's pose in the world.

Reading a bag needs the rosbag Python module (a ROS install); the rest is
numpy and PyYAML only.
"""

import os

import numpy as np
import yaml

from minor.trajectory import Trajectory, load_trajectory, quaternion_yaw

GROUND_TRUTH_TOPIC = "/ground_truth/odom"
FIRST_SCAN_KEY = "first_scan_stamp"


def load_bag_truth(bag_path, topic=GROUND_TRUTH_TOPIC):
    """The planar poses of a nav_msgs/Odometry topic of a bag as a Trajectory
    (header stamps; the pose of child_frame_id in header.frame_id). Raises
    ValueError naming the bag's Odometry topics when the topic is not there."""
    try:
        import rosbag
    except ImportError as e:
        raise ValueError("reading a bag needs ROS's rosbag module (source the ROS "
                         "set-up and use the system python3): %s" % e)
    topic = "/" + topic.lstrip("/")
    try:
        bag = rosbag.Bag(bag_path)
    except (OSError, rosbag.ROSBagException) as e:
        raise ValueError("cannot read bag %s: %s" % (bag_path, e))
    rows = []
    with bag:
        info = bag.get_type_and_topic_info().topics
        odometry = sorted(t for t, i in info.items() if i.msg_type == "nav_msgs/Odometry")
        if topic not in info or info[topic].msg_type != "nav_msgs/Odometry":
            raise ValueError("%s has no nav_msgs/Odometry topic %s; its Odometry topics: %s"
                             % (bag_path, topic, ", ".join(odometry) or "none"))
        for _, msg, _ in bag.read_messages(topics=[topic]):
            p, q = msg.pose.pose.position, msg.pose.pose.orientation
            rows.append((msg.header.stamp.to_sec(), p.x, p.y,
                         float(quaternion_yaw(q.x, q.y, q.z, q.w))))
    if not rows:
        raise ValueError("%s: topic %s has no messages" % (bag_path, topic))
    arr = np.array(rows, dtype=float)
    return Trajectory(arr[:, 0], arr[:, 1:4])


def map_yaml_stamp(map_yaml):
    """The map YAML's first_scan_stamp (s), or None when it has none."""
    with open(map_yaml) as f:
        meta = yaml.safe_load(f) or {}
    value = meta.get(FIRST_SCAN_KEY)
    return float(value) if value is not None else None


def trajectory_beside(map_yaml):
    """The trajectory saved with a map, if there is one: ``trajectory.csv`` in
    slam_offline's folder, ``BASE_trajectory.csv`` beside the node's BASE.yaml."""
    base = os.path.splitext(os.path.abspath(map_yaml))[0]
    for path in (base + "_trajectory.csv",
                 os.path.join(os.path.dirname(base), "trajectory.csv")):
        if os.path.isfile(path):
            return path
    return None


def first_scan_stamp(map_yaml=None, traj=None):
    """(stamp, where it came from) of the first processed scan: the estimated
    trajectory's first stamp, else the map YAML's first_scan_stamp, else the
    first stamp of the trajectory saved beside the map; (None, None) if none."""
    if traj is not None and len(traj):
        return float(traj.t[0]), "the trajectory's first stamp"
    if map_yaml:
        t = map_yaml_stamp(map_yaml)
        if t is not None:
            return t, "%s of %s" % (FIRST_SCAN_KEY, os.path.basename(map_yaml))
        beside = trajectory_beside(map_yaml)
        if beside:
            found = load_trajectory(beside)
            if len(found):
                return float(found.t[0]), "the first stamp of %s" % beside
    return None, None
