// Publishes a particle filter's state: `particles` (PoseArray) and `pose` (the
// best particle, with the filter's covariance), built only when someone listens.
//
// Thread: the caller's (the processing thread), which holds the filter still.
#pragma once

#include <string>

#include <ros/ros.h>

#include "minor/particle_filter.h"

namespace minor {

class ParticlePublisher {
 public:
  ParticlePublisher(ros::NodeHandle nh, const std::string& frame);
  ParticlePublisher(const ParticlePublisher&) = delete;
  ParticlePublisher& operator=(const ParticlePublisher&) = delete;

  void publish(const ParticleFilter& pf, const ros::Time& stamp);

 private:
  std::string frame_;
  ros::Publisher particles_pub_, pose_pub_;
};

}  // namespace minor
