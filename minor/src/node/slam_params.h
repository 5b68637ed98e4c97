// The node's parameters, declared once: name, field, unit and meaning. Loading,
// printing (`slam_offline --print-params`) and the README table all come from
// visitParams, so defaults cannot drift apart.
#pragma once

#include <string>

#include "minor/slam_options.h"
#include "minor/trajectory_map.h"
#include "param_source.h"

namespace minor {

struct NodeParams {
  SlamOptions slam;
  int seed = 0;
  std::string map_frame = "map";
  std::string odom_frame = "odom";
  std::string base_frame = "base_footprint";
  double map_update_interval = 2.0;        // s
  double transform_publish_period = 0.05;  // s
  double transform_tolerance = 0.1;        // s
  int scan_queue_size = 2;
  double sigma_theta_deg = 20.0;
  double occupied_threshold = 0.25;
  double occupied_peak_fraction = 0.4;
  int occupied_peak_radius = 2;
  std::string map_file = "minor_map";
  bool save_map_on_exit = false;

  NodeParams();
};

/// Calls f(name, field, unit, meaning) for every parameter, in table order.
template <typename F>
void visitParams(NodeParams& p, F&& f) {
  SlamOptions& s = p.slam;
  f("map_frame", p.map_frame, "", "frame of the map and the published poses");
  f("odom_frame", p.odom_frame, "", "odometry frame; map->odom is published");
  f("base_frame", p.base_frame, "", "robot base frame (REP 105)");
  f("use_odom", s.use_odom, "", "use odom->base tf as the motion prior; false maps on scans alone");
  f("predict_motion", s.predict_motion, "",
    "without odometry, start each search at constant velocity rather than standing still");
  f("particles", s.particles, "", "number of particles, each with its own map");
  f("resolution", s.resolution, "m/cell", "map resolution");
  f("seed", p.seed, "", "random seed; same input and seed give identical maps");
  f("threads", s.threads, "", "worker threads for the particles (0: one per core)");
  f("sigma_xy", s.matcher.sigma_xy, "m", "std of hill-climbing translation mutations");
  f("sigma_theta", p.sigma_theta_deg, "deg", "std of hill-climbing rotation mutations");
  f("max_iterations", s.matcher.max_iterations, "", "mutations tried per particle and scan");
  f("failures_before_halving", s.matcher.failures_before_halving, "",
    "failed mutations in a row before the sigmas are halved (0: never)");
  f("max_halvings", s.matcher.max_halvings, "", "halvings before the search may stop early");
  f("hole_width", s.map.hole_width, "m", "width of TinySLAM's V-shaped hole around each hit");
  f("map_quality", s.map.quality, "", "blend factor alpha of a hit ray, 0..1");
  f("no_return_quality", s.map.no_return_quality, "", "blend factor of a no-return ray, 0..1");
  f("max_range", s.scan.max_range, "m",
    "hits beyond this are used as free space only (0: range_max)");
  f("no_return_clear_range", s.scan.no_return_clear_range, "m",
    "length of free space a no-return beam clears (0: none)");
  f("match_point_spacing", s.scan.match_point_spacing, "m",
    "minimum spacing of the hits used for matching (0: all)");
  f("resample_threshold", s.resample_threshold, "", "resample when N_eff < this x particles");
  f("weight_temperature", s.weight_temperature, "",
    "particle weights: log w -= n * fit / T (lower: fits tell particles apart more sharply)");
  f("match_temperature", s.match_temperature, "",
    "the climb's fit against the motion prior: n * fit / T + prior (lower: fit pulls harder)");
  f("match_prior", s.match_prior, "",
    "with odometry, climb to the posterior (fit + motion prior); false: the fit alone");
  f("prior_min_xy", s.prior_min_xy, "m",
    "motion prior: a match this far from the odometry prediction costs 1/2 (at least)");
  f("prior_min_theta", s.prior_min_theta, "rad", "the same for the heading");
  f("odom_alpha1", s.motion.rot_from_rot, "(rad/rad)^2",
    "rotation noise from rotation (variance factor)");
  f("odom_alpha2", s.motion.rot_from_trans, "rad^2/m^2", "rotation noise from translation");
  f("odom_alpha3", s.motion.trans_from_trans, "(m/m)^2", "translation noise from translation");
  f("odom_alpha4", s.motion.trans_from_rot, "m^2/rad^2", "translation noise from rotation");
  f("minimum_travel_distance", s.minimum_travel_distance, "m",
    "odometry travel between filter updates (0: every scan)");
  f("minimum_travel_heading", s.minimum_travel_heading, "rad",
    "odometry rotation between filter updates (0: every scan)");
  f("track_skipped_scans", s.track_skipped_scans, "",
    "slam_offline: match the scans between updates on the best map for the trajectory file");
  f("occupied_threshold", p.occupied_threshold, "",
    "published map: occupied where this share of the beams reaching a cell ended in it");
  f("occupied_peak_fraction", p.occupied_peak_fraction, "",
    "published map: occupied cells need this share of the most hits nearby (0: off)");
  f("occupied_peak_radius", p.occupied_peak_radius, "cells", "neighbourhood of that peak");
  f("map_update_interval", p.map_update_interval, "s", "period of map publication");
  f("transform_publish_period", p.transform_publish_period, "s", "period of the map->odom tf");
  f("transform_tolerance", p.transform_tolerance, "s", "how far the map->odom tf is future-dated");
  f("scan_queue_size", p.scan_queue_size, "",
    "scans waiting for processing; older ones are dropped");
  f("map_file", p.map_file, "", "base path that ~save_map writes (.pgm, .yaml, .minorgrid)");
  f("save_map_on_exit", p.save_map_on_exit, "", "save the map to map_file on shutdown");
}

/// Reads every parameter (missing ones keep their defaults) and derives the core's
/// options. Returns a message for values out of range, or "".
std::string loadParams(const ParamSource& source, NodeParams* params);

/// How the published map is drawn from the best particle's scans.
RenderOptions renderOptions(const NodeParams& params);

/// `name: value` lines of the given parameters, as a shipped YAML would hold them.
std::string formatParams(NodeParams params);

}  // namespace minor

namespace minor {
/// The README's parameter table rows: | `~name` | type | default | unit | meaning |
std::string formatParamsMarkdown(NodeParams params);
}  // namespace minor
