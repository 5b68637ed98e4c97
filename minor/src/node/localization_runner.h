// The offline localization run: plays recorded bags into a Localizer over a
// fixed map, as fast as it goes, without a ROS master, and writes the poses and
// a summary. slam_offline --localize is a short call into it.
#pragma once

#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <sensor_msgs/LaserScan.h>
#include <tf2/buffer_core.h>

#include "minor/fixed_map.h"
#include "minor/localizer.h"
#include "minor/particle_filter.h"
#include "slam_params.h"

namespace minor {

struct LocalizationCounts {
  size_t scans = 0;                              // read from the bags
  size_t localized = 0;                          // with a pose
  size_t no_tf = 0;                              // without base->laser or odom->base at the stamp
  size_t rejected = 0;                           // malformed
  size_t updates = 0;                            // particle updates
  double first_stamp = -1.0, last_stamp = -1.0;  // s
  double localized_at = -1.0;                    // s: stamp of the first scan with a verified pose
  double max_step_xy = 0.0;                      // m: largest map->odom step while tracking
  double max_step_theta = 0.0;                   // rad
  size_t searches_told = 0;                      // global searches reported on stderr
  std::vector<double> relocalized_at;            // s: every (re)seeding's stamp
};

class LocalizationRunner {
 public:
  LocalizationRunner(const NodeParams& params, const FixedMap& map,
                     const std::optional<Pose2D>& initial_pose);
  ~LocalizationRunner();

  bool play(const std::vector<std::string>& bags, const std::string& scan_topic,
            std::string* error);
  /// trajectory.csv (t,x,y,theta in the map frame, one row per scan with a pose)
  /// and summary.yaml into `out_dir`; `summary` receives the summary's text.
  bool writeOutputs(const std::string& out_dir, std::string* summary, std::string* error) const;

  const LocalizationCounts& counts() const { return counts_; }

 private:
  void processScan(const sensor_msgs::LaserScan& scan);

  NodeParams params_;
  const FixedMap& map_;
  std::optional<Pose2D> initial_pose_;
  tf2::BufferCore tf_;
  std::unique_ptr<Localizer> localizer_;
  std::vector<StampedPose> trajectory_;
  std::optional<Pose2D> last_map_to_odom_;
  LocalizationCounts counts_;
  double wall_time_ = 0.0, cpu_time_ = 0.0;
  double last_stamp_ = -1.0;
};

/// Runs `slam_offline --localize`: loads the map, plays the bags, writes the
/// outputs. Returns the process exit code (0 on success), having said why not.
int runOfflineLocalization(const NodeParams& params, const std::string& map_yaml,
                           const std::string& initial_pose, const std::vector<std::string>& bags,
                           const std::string& scan_topic, const std::string& out_dir);

}  // namespace minor
