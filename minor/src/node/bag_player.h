// Plays a bag's scans and tf as a live node meets them: every transform into a
// tf2::BufferCore (less the repeats tf2 would warn about and drop), and every
// scan handed on once tf has caught up with the end of its sweep. Shared by the
// offline mapper and the offline localizer, so both read a bag alike.
#pragma once

#include <deque>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include <geometry_msgs/TransformStamped.h>
#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

namespace minor {

class BagPlayer {
 public:
  using ScanHandler = std::function<void(const sensor_msgs::LaserScan&)>;

  /// Transforms go into `tf`, which must outlive the player.
  explicit BagPlayer(tf2::BufferCore* tf) : tf_(tf) {}
  BagPlayer(const BagPlayer&) = delete;
  BagPlayer& operator=(const BagPlayer&) = delete;

  /// Plays `path`: `on_scan` for every scan of `scan_topic`, in stamp order as
  /// tf allows. False, and why in `error`, when the bag cannot be read, lacks the
  /// scan topic or any tf, or carries another type on the scan topic.
  bool play(const std::string& path, const std::string& scan_topic, const ScanHandler& on_scan,
            std::string* error);

  /// One transform as the bag gives it (also for tests and other sources).
  void addTransform(const geometry_msgs::TransformStamped& t, bool is_static);

 private:
  tf2::BufferCore* tf_;
  // The stamps recently inserted per child frame, and whether from /tf_static.
  std::map<std::string, std::deque<std::pair<ros::Time, bool>>> recent_stamps_;
};

}  // namespace minor
