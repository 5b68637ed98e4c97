#include "amcl_names.h"

#include <sstream>

namespace minor {

const std::vector<AmclName>& amclNames() {
  // amcl's parameters, in the order of its documentation.
  static const std::vector<AmclName> names = {
      {"min_particles", "localization_particles",
       "a fixed count: the global search, not a large cloud, finds the robot"},
      {"max_particles", "localization_particles", "the same: no KLD sampling"},
      {"kld_err", "", "no KLD sampling"},
      {"kld_z", "", "no KLD sampling"},
      {"update_min_d", "update_min_d", "the same (amcl 0.2 m)"},
      {"update_min_a", "update_min_a", "the same (amcl pi/6)"},
      {"resample_interval", "resample_threshold", "resampling when N_eff falls below a share"},
      {"transform_tolerance", "transform_tolerance", "the same"},
      {"recovery_alpha_slow", "", "recovery is the lost detector and the global search"},
      {"recovery_alpha_fast", "", "recovery is the lost detector and the global search"},
      {"initial_pose_x", "initial_pose_x", "the same; unset means a global search at start"},
      {"initial_pose_y", "initial_pose_y", "the same"},
      {"initial_pose_a", "initial_pose_a", "the same"},
      {"initial_cov_xx", "seed_sigma_xy", "a standard deviation (m), not a variance"},
      {"initial_cov_yy", "seed_sigma_xy", "a standard deviation (m), not a variance"},
      {"initial_cov_aa", "seed_sigma_theta", "a standard deviation (rad), not a variance"},
      {"gui_publish_rate", "", "particles are published at every particle update"},
      {"save_pose_rate", "", "no pose is saved to the parameter server"},
      {"use_map_topic", "", "the node reads its map from the file `map` and serves it itself"},
      {"first_map_only", "", "the map is the file's"},
      {"laser_min_range", "", "the scan's range_min is used (REP 117)"},
      {"laser_max_range", "max_range", "hits farther than this are free space only"},
      {"laser_max_beams", "match_point_spacing", "thins the hits by spacing, not by count"},
      {"laser_z_hit", "", "the matcher scores end points on TinySLAM's map (hole_width)"},
      {"laser_z_short", "", "no beam model"},
      {"laser_z_max", "", "no beam model"},
      {"laser_z_rand", "", "no beam model"},
      {"laser_sigma_hit", "hole_width", "how far a wall pulls an end point"},
      {"laser_lambda_short", "", "no beam model"},
      {"laser_likelihood_max_dist", "hole_width", "the hole dug around walls of a foreign map"},
      {"laser_model_type", "", "one model: TinySLAM's end-point fit"},
      {"odom_model_type", "", "differential drive (rot-trans-rot)"},
      {"odom_alpha1", "odom_alpha1", "the same meaning, as mapping's"},
      {"odom_alpha2", "odom_alpha2", "the same meaning, as mapping's"},
      {"odom_alpha3", "odom_alpha3", "the same meaning, as mapping's"},
      {"odom_alpha4", "odom_alpha4", "the same meaning, as mapping's"},
      {"odom_frame_id", "odom_frame", "renamed"},
      {"base_frame_id", "base_frame", "renamed"},
      {"global_frame_id", "map_frame", "renamed"},
      {"tf_broadcast", "", "map->odom is always published"},
  };
  return names;
}

std::string amclHint(const std::string& name) {
  for (const AmclName& n : amclNames()) {
    if (name != n.amcl)
      continue;
    if (*n.minor && name == n.minor)
      return "";
    return *n.minor ? std::string("amcl's '") + n.amcl + "' is minor's '" + n.minor + "': " + n.note
                    : std::string("amcl's '") + n.amcl + "' has no equivalent: " + n.note;
  }
  return "";
}

std::string formatAmclMarkdown() {
  std::ostringstream out;
  out << "| amcl | minor | note |\n|---|---|---|\n";
  for (const AmclName& n : amclNames())
    out << "| `" << n.amcl << "` | " << (*n.minor ? std::string("`") + n.minor + "`" : "none")
        << " | " << n.note << " |\n";
  return out.str();
}

}  // namespace minor
