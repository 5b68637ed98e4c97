#include "gmapping_names.h"

#include <sstream>

namespace minor {

namespace {

constexpr const char* kNoMapSize =
    "the map grows in 64x64-cell tiles where the robot goes: no "
    "initial size";
constexpr const char* kNoSampling =
    "GMapping's likelihood sampling around the match: minor's "
    "climb has none";

}  // namespace

const std::vector<GmappingName>& gmappingNames() {
  // slam_gmapping's parameters (its documentation and src/slam_gmapping.cpp).
  // srt and str are mapped by what GMapping's motion model does with them
  // (motionmodel.cpp: srt scales the rotation noise by the distance travelled).
  static const std::vector<GmappingName> names = {
      {"inverted_laser", "",
       "removed from GMapping in 1.1.1; minor reads the laser's mounting (upside down too) from "
       "tf"},
      {"throttle_scans", "",
       "minor takes every scan; the travel gate (minimum_travel_distance, "
       "minimum_travel_heading) decides which update the filter"},
      {"base_frame", "base_frame",
       "the same (GMapping's default base_link, minor's base_footprint)"},
      {"map_frame", "map_frame", "the same"},
      {"odom_frame", "odom_frame", "the same"},
      {"map_update_interval", "map_update_interval", "the same (GMapping 5 s, minor 2 s)"},
      {"maxRange", "",
       "minor takes the laser's range_max: readings beyond it are no return, which clear "
       "no_return_clear_range of free space"},
      {"maxUrange", "max_range", "hits farther than this are used as free space only"},
      {"sigma", "",
       "GMapping's endpoint matcher; minor's climb scores end points on the TinySLAM map, where "
       "hole_width sets how far a hit pulls"},
      {"kernelSize", "", "no correspondence window: each end point is scored where it falls"},
      {"lstep", "sigma_xy", "the climb's translation step (m), a std of its random mutations"},
      {"astep", "sigma_theta", "the climb's rotation step (rad), a std of its random mutations"},
      {"iterations", "max_halvings",
       "refinements of the step, each halving it (max_iterations caps the mutations)"},
      {"lsigma", "",
       "the beam likelihood's std; minor's weights come from the map fit, scaled by "
       "weight_temperature"},
      {"ogain", "weight_temperature",
       "flattens the particle weights (a temperature: higher, flatter), not on GMapping's scale"},
      {"lskip", "match_point_spacing",
       "thins the hits used for matching, by a spacing in metres instead of a count of beams"},
      {"minimumScore", "",
       "no score threshold: with odometry the motion prior holds the climb near the prediction "
       "(match_prior, prior_min_xy, prior_min_theta)"},
      {"srr", "odom_alpha3",
       "translation noise from translation; minor's alphas are variances (about srr squared), "
       "GMapping's standard deviations"},
      {"srt", "odom_alpha2",
       "rotation noise from translation, as GMapping's motion model applies srt; a variance"},
      {"str", "odom_alpha4",
       "translation noise from rotation, as GMapping's motion model applies str; a variance"},
      {"stt", "odom_alpha1", "rotation noise from rotation; a variance"},
      {"linearUpdate", "minimum_travel_distance", "odometry travel between filter updates (m)"},
      {"angularUpdate", "minimum_travel_heading", "odometry rotation between filter updates (rad)"},
      {"temporalUpdate", "", "no update on time alone: a robot standing still updates nothing"},
      {"resampleThreshold", "resample_threshold",
       "the same: resample when N_eff is below this share of the particles"},
      {"particles", "particles", "the same (GMapping 30, minor 10)"},
      {"xmin", "", kNoMapSize},
      {"ymin", "", kNoMapSize},
      {"xmax", "", kNoMapSize},
      {"ymax", "", kNoMapSize},
      {"delta", "resolution", "map cell size (m)"},
      {"occ_thresh", "occupied_threshold",
       "the same: occupied where this share of the beams reaching a cell ended in it"},
      {"llsamplerange", "", kNoSampling},
      {"llsamplestep", "", kNoSampling},
      {"lasamplerange", "", kNoSampling},
      {"lasamplestep", "", kNoSampling},
      {"transform_publish_period", "transform_publish_period", "the same"},
      {"tf_delay", "transform_tolerance", "how far map->odom is future-dated (s)"},
  };
  return names;
}

const GmappingName* findGmappingName(const std::string& name) {
  for (const GmappingName& g : gmappingNames())
    if (name == g.gmapping)
      return &g;
  return nullptr;
}

std::string gmappingHint(const std::string& name) {
  const GmappingName* g = findGmappingName(name);
  if (!g)
    return "";
  if (*g->minor)
    return std::string("GMapping's '") + g->gmapping + "' is minor's '" + g->minor + "' (" +
           g->note + ")";
  return std::string("GMapping's '") + g->gmapping + "' has no equivalent in minor (" + g->note +
         ")";
}

std::string formatGmappingMarkdown() {
  std::ostringstream out;
  for (const GmappingName& g : gmappingNames())
    out << "| `" << g.gmapping << "` | " << (*g.minor ? std::string("`") + g.minor + "`" : "none")
        << " | " << g.note << " |\n";
  return out.str();
}

}  // namespace minor
