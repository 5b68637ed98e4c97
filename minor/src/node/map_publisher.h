// Draws, publishes and saves a map: the latched `map` and `map_metadata`,
// `dynamic_map`, `trajectory`, `loop_graph`, `~save_map`, `~save_trajectory`.
// A topic is drawn and sent only when what it shows changed AND someone
// subscribes; a subscriber arriving after a change gets it at once (it is
// latched too, so one arriving later still gets the last one sent).
//
// Threads: everything runs on the publisher's own callback queue and QueueThread
// (the render thread), but markChanged() and stats(), which any thread may call,
// and saveAll(), for the owner once stop() has returned. The render thread alone
// touches renderer_ and the *_dirty_ flags.
#pragma once

#include <atomic>
#include <memory>
#include <mutex>
#include <string>
#include <vector>

#include <nav_msgs/GetMap.h>
#include <ros/callback_queue.h>
#include <ros/ros.h>
#include <std_srvs/Trigger.h>

#include "latency_window.h"
#include "minor/loop_closer.h"
#include "minor/map_renderer.h"
#include "minor/particle_filter.h"
#include "queue_thread.h"

namespace minor {

/// What a MapPublisher draws; called on the render thread.
class MapSource {
 public:
  virtual ~MapSource() = default;
  /// The scans to draw, with their current poses, oldest first.
  virtual std::vector<PosedScan> mapScans() = 0;
  /// The path `trajectory` shows, stamped.
  virtual std::vector<StampedPose> path() = 0;
  /// The loop closures `loop_graph` shows.
  virtual std::vector<LoopClosure> closures() { return {}; }
  /// Readies the map for a save (a SLAM source finishes its graph) and gives the
  /// grid to write; false, with why, when there is none.
  virtual bool mapToSave(OccupancyGrid* grid, std::string* message) = 0;
  /// The trajectory a save writes (empty: none yet).
  virtual std::vector<StampedPose> trajectoryToSave() = 0;
};

/// How long drawing the map took, for diagnostics.
struct MapUpdateStats {
  double p50 = 0.0, max = 0.0, last = 0.0;  // s, over the last 200 updates
  size_t renders = 0;                       // maps drawn and sent
};

class MapPublisher {
 public:
  struct Options {
    std::string map_frame = "map";
    std::string map_file;  // base path of the saved files
    double resolution = 0.05;
    RenderOptions render;
    double update_interval = 2.0;  // s (wall): how often a change is looked for
    bool loop_graph = false;       // advertise loop_graph
  };

  MapPublisher(ros::NodeHandle nh, ros::NodeHandle pnh, const Options& options, MapSource& source);
  ~MapPublisher();
  MapPublisher(const MapPublisher&) = delete;
  MapPublisher& operator=(const MapPublisher&) = delete;

  /// What is drawn changed (any thread).
  void markChanged() { changed_ = true; }
  /// Stops the render thread (its services and timer).
  void stop();
  /// Saves map and trajectory as ~save_map does, logging the files (after stop()).
  bool saveAll(std::string* message);
  MapUpdateStats stats();

 private:
  void onTimer(const ros::WallTimerEvent&);
  void onSubscriber(const ros::SingleSubscriberPublisher&);
  /// Sends every changed topic that has a subscriber.
  void publishDirty();
  void publishMap();
  void publishTrajectory();
  void publishGraph();
  void header(nav_msgs::OccupancyGrid* map) const;
  bool saveMap(std::string* message);
  bool saveTrajectory(std::string* message);
  bool dynamicMap(nav_msgs::GetMap::Request&, nav_msgs::GetMap::Response& res);
  bool saveMapService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);
  bool saveTrajectoryService(std_srvs::Trigger::Request&, std_srvs::Trigger::Response& res);

  Options options_;
  MapSource& source_;
  ros::CallbackQueue queue_;
  std::unique_ptr<QueueThread> queue_thread_;
  ros::Publisher map_pub_, metadata_pub_, trajectory_pub_, graph_pub_;
  ros::ServiceServer dynamic_map_srv_, save_srv_, save_trajectory_srv_;
  ros::WallTimer timer_;

  std::atomic<bool> changed_{false};
  MapRenderer renderer_;                                                     // render thread
  bool map_dirty_ = false, trajectory_dirty_ = false, graph_dirty_ = false;  // render thread

  std::mutex stats_mutex_;
  LatencyWindow update_times_{200};  // GUARDED_BY(stats_mutex_)
  MapUpdateStats stats_;             // GUARDED_BY(stats_mutex_)
};

}  // namespace minor
