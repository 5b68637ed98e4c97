#include "particle_publisher.h"

#include <geometry_msgs/PoseArray.h>
#include <geometry_msgs/PoseWithCovarianceStamped.h>

#include "msg_conversion.h"

namespace minor {

ParticlePublisher::ParticlePublisher(ros::NodeHandle nh, const std::string& frame)
    : frame_(frame),
      particles_pub_(nh.advertise<geometry_msgs::PoseArray>("particles", 1)),
      pose_pub_(nh.advertise<geometry_msgs::PoseWithCovarianceStamped>("pose", 1)) {}

void ParticlePublisher::publish(const ParticleFilter& pf, const ros::Time& stamp) {
  if (particles_pub_.getNumSubscribers() > 0) {
    geometry_msgs::PoseArray cloud;
    cloud.header.frame_id = frame_;
    cloud.header.stamp = stamp;
    for (const Particle& p : pf.particles())
      cloud.poses.push_back(toPose(p.pose));
    particles_pub_.publish(cloud);
  }
  if (pose_pub_.getNumSubscribers() > 0) {
    geometry_msgs::PoseWithCovarianceStamped pose;
    pose.header.frame_id = frame_;
    pose.header.stamp = stamp;
    pose.pose.pose = toPose(pf.bestPose());
    const auto c = pf.covariance();
    const int idx[3] = {0, 1, 5};  // x, y, yaw in the 6x6 covariance
    for (int r = 0; r < 3; ++r)
      for (int k = 0; k < 3; ++k)
        pose.pose.covariance[idx[r] * 6 + idx[k]] = c[r * 3 + k];
    pose_pub_.publish(pose);
  }
}

}  // namespace minor
