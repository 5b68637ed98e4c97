#include "bag_player.h"

#include <algorithm>
#include <set>

#include <rosbag/bag.h>
#include <rosbag/view.h>
#include <tf2_msgs/TFMessage.h>

#include "scan_processor.h"

namespace minor {

namespace {
constexpr size_t kRecentStamps = 32;  // per child frame, to leave out repeated transforms
}  // namespace

bool BagPlayer::play(const std::string& path, const std::string& scan_topic,
                     const ScanHandler& on_scan, std::string* error) {
  rosbag::Bag bag;
  try {
    bag.open(path, rosbag::bagmode::Read);
  } catch (const rosbag::BagException& e) {
    *error = "cannot read bag " + path + ": " + e.what();
    return false;
  }
  std::set<std::string> topics;
  {
    rosbag::View all(bag);
    for (const rosbag::ConnectionInfo* c : all.getConnections())
      topics.insert(c->topic);
  }
  if (!topics.count(scan_topic) || (!topics.count("/tf") && !topics.count("/tf_static"))) {
    *error = path + " lacks the expected topics (" + scan_topic +
             " of sensor_msgs/LaserScan and /tf or /tf_static); it has:";
    for (const auto& t : topics)
      *error += " " + t;
    return false;
  }
  std::deque<sensor_msgs::LaserScan::ConstPtr> pending;
  double latest_tf = -1.0;
  rosbag::View view(bag, rosbag::TopicQuery({scan_topic, "/tf", "/tf_static"}));
  for (const rosbag::MessageInstance& m : view) {
    if (m.getTopic() == "/tf" || m.getTopic() == "/tf_static") {
      const auto msg = m.instantiate<tf2_msgs::TFMessage>();
      if (!msg)
        continue;
      const bool is_static = m.getTopic() == "/tf_static";
      for (const auto& t : msg->transforms) {
        addTransform(t, is_static);
        if (!is_static)
          latest_tf = std::max(latest_tf, t.header.stamp.toSec());
      }
    } else {
      const auto scan = m.instantiate<sensor_msgs::LaserScan>();
      if (!scan) {
        *error = scan_topic + " is not sensor_msgs/LaserScan in " + path;
        return false;
      }
      pending.push_back(scan);
    }
    // A scan waits until tf has caught up with the end of its sweep (tf may be
    // written after it).
    while (!pending.empty() && ScanProcessor::sweepEnd(*pending.front()).toSec() <= latest_tf) {
      on_scan(*pending.front());
      pending.pop_front();
    }
  }
  for (; !pending.empty(); pending.pop_front())
    on_scan(*pending.front());
  return true;
}

void BagPlayer::addTransform(const geometry_msgs::TransformStamped& t, bool is_static) {
  // tf2 keeps one transform per frame and stamp and warns (TF_REPEATED_DATA) about
  // the rest; a log that carries repeats (one on /tf and /tf_static, say) loses
  // nothing when they are left out here. A static one sent again just replaces it.
  std::deque<std::pair<ros::Time, bool>>& recent = recent_stamps_[t.child_frame_id];
  for (const auto& [stamp, was_static] : recent)
    if (stamp == t.header.stamp && !(was_static && is_static))
      return;
  recent.emplace_back(t.header.stamp, is_static);
  if (recent.size() > kRecentStamps)
    recent.pop_front();
  try {
    tf_->setTransform(t, "bag", is_static);
  } catch (const std::exception&) {
    // A transform tf2 refuses (NaN, an empty frame) is left out, as a live node's buffer would.
  }
}

}  // namespace minor
