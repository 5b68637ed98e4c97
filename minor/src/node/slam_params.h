// The node's parameters, declared once: name, field, unit, allowed values and
// meaning. Loading, checking, printing (`slam_offline --print-params`) and the
// docs' table (docs/ros_api.md) all come from visitParams, so they cannot drift apart.
#pragma once

#include <string>
#include <vector>

#include "declared_param.h"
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
  int scan_queue_size = 10;
  double tf_wait_max_age = 5.0;    // s (data time)
  double tf_wait_tolerance = 0.5;  // s (data time)
  double odom_wait = 3.0;          // s (data time)
  double occupied_threshold = 0.25;
  double occupied_peak_fraction = 0.4;
  int occupied_peak_radius = 2;
  std::string map_file = "~/minor_map";
  bool save_map_on_exit = false;
  std::string state_file;         // empty: a new map
  std::string resume_pose;        // "X,Y,YAW" in the loaded map; empty: found
  bool resume_check_pose = true;  // check the saved pose, search when it does not fit

  NodeParams();
};

/// Calls f(name, field, unit, limits, meaning) for every parameter, in table order.
template <typename F>
void visitParams(NodeParams& p, F&& f) {
  SlamOptions& s = p.slam;
  f("map_frame", p.map_frame, "", kAny, "frame of the map and the published poses");
  f("odom_frame", p.odom_frame, "", kAny, "odometry frame; map->odom is published");
  f("base_frame", p.base_frame, "", kAny, "robot base frame (REP 105)");
  f("use_odom", s.use_odom, "", kAny,
    "use odom->base tf as the motion prior; false maps on scans alone");
  f("predict_motion", s.predict_motion, "", kAny,
    "without odometry, start each search at constant velocity rather than standing still");
  f("particles", s.particles, "", closed(1, 10000), "number of particles, each with its own map");
  f("resolution", s.resolution, "m/cell", closed(0.005, 1.0), "map resolution");
  f("seed", p.seed, "", closed(0, 2147483647),
    "random seed; same input and seed give identical maps");
  f("threads", s.threads, "", closed(0, 256), "worker threads for the particles (0: one per core)");
  f("sigma_xy", s.matcher.sigma_xy, "m", positive(1.0),
    "std of hill-climbing translation mutations");
  f("sigma_theta", s.matcher.sigma_theta, "rad", positive(kPi),
    "std of hill-climbing rotation mutations");
  f("max_iterations", s.matcher.max_iterations, "", closed(0, 1000000),
    "mutations tried per particle and scan");
  f("failures_before_halving", s.matcher.failures_before_halving, "", closed(0, 1000000),
    "failed mutations in a row before the sigmas are halved (0: never)");
  f("max_halvings", s.matcher.max_halvings, "", closed(0, 30),
    "halvings before the search may stop early");
  f("hole_width", s.map.hole_width, "m", closed(0.0, 5.0),
    "width of TinySLAM's V-shaped hole around each hit");
  f("map_quality", s.map.quality, "", positive(1.0), "blend factor alpha of a hit ray");
  f("no_return_quality", s.map.no_return_quality, "", closed(0.0, 1.0),
    "blend factor of a no-return ray");
  f("max_range", s.scan.max_range, "m", positive(1000.0),
    "hits beyond this (or the laser's range_max) are used as free space only");
  f("no_return_clear_range", s.scan.no_return_clear_range, "m", closed(0.0, 1000.0),
    "length of free space a no-return beam clears (0: none)");
  f("match_point_spacing", s.scan.match_point_spacing, "m", closed(0.0, 10.0),
    "minimum spacing of the hits used for matching (0: all)");
  f("resample_threshold", s.resample_threshold, "", closed(0.0, 1.0),
    "resample when N_eff < this x particles");
  f("weight_temperature", s.weight_temperature, "", positive(1e6),
    "particle weights: log w -= n * fit / T (lower: fits tell particles apart more sharply)");
  f("match_temperature", s.match_temperature, "", positive(1e6),
    "the climb's fit against the motion prior: n * fit / T + prior (lower: fit pulls harder)");
  f("match_prior", s.match_prior, "", kAny,
    "with odometry, climb to the posterior (fit + motion prior); false: the fit alone");
  f("odom_fusion", s.odom_fusion, "", kAny,
    "with odometry, along a direction the scan leaves free (a featureless corridor) odometry "
    "decides");
  f("prior_min_xy", s.prior_min_xy, "m", positive(100.0),
    "motion prior: a match this far from the odometry prediction costs 1/2 (at least)");
  f("prior_min_theta", s.prior_min_theta, "rad", positive(kPi), "the same for the heading");
  f("odom_alpha1", s.motion.rot_from_rot, "(rad/rad)^2", closed(0.0, 10.0),
    "rotation noise from rotation (variance factor)");
  f("odom_alpha2", s.motion.rot_from_trans, "rad^2/m^2", closed(0.0, 10.0),
    "rotation noise from translation");
  f("odom_alpha3", s.motion.trans_from_trans, "(m/m)^2", closed(0.0, 10.0),
    "translation noise from translation");
  f("odom_alpha4", s.motion.trans_from_rot, "m^2/rad^2", closed(0.0, 10.0),
    "translation noise from rotation");
  f("minimum_travel_distance", s.minimum_travel_distance, "m", closed(0.0, 100.0),
    "odometry travel between filter updates (0: every scan)");
  f("minimum_travel_heading", s.minimum_travel_heading, "rad", closed(0.0, 2.0 * kPi),
    "odometry rotation between filter updates (0: every scan)");
  f("track_skipped_scans", s.track_skipped_scans, "", kAny,
    "slam_offline: match the scans between updates on the best map for the trajectory file");
  f("max_odom_speed", s.max_odom_speed, "m/s", positive(1000.0),
    "odometry faster than this between two scans is a fault: the scan is dropped");
  f("max_odom_turn_rate", s.max_odom_turn_rate, "rad/s", positive(1000.0),
    "the same for the heading");
  f("map_share_distance", s.map_share_distance, "m", closed(0.0, 100000.0),
    "particles share the best particle's map tiles farther than this from it (0: never)");
  LoopClosureOptions& l = s.loop;
  f("loop_closure", l.enabled, "", kAny,
    "close loops: search old submaps, optimise the pose graph, correct the filter");
  f("loop_search_interval", l.search_interval, "updates", closed(1, 100000),
    "filter updates between two loop-closure searches");
  f("loop_submap_size", l.submap_size, "updates", closed(2, 100000),
    "filter updates per submap searched for closures");
  f("loop_min_travel", l.min_travel, "m", closed(0.0, 1e6),
    "only submaps at least this far back along the path are searched");
  f("loop_search_growth", l.growth_xy, "m/m", closed(0.0, 10.0),
    "search window half-width added per metre travelled since the graph last tied the two");
  f("loop_search_min_xy", l.min_xy, "m", positive(100.0), "smallest search window half-width");
  f("loop_search_max_xy", l.max_xy, "m", positive(100.0), "largest search window half-width");
  f("loop_search_angle_growth", l.growth_theta, "rad/m", closed(0.0, 10.0),
    "heading window added per metre travelled since the graph last tied the two");
  f("loop_search_min_theta", l.min_theta, "rad", positive(kPi),
    "smallest heading window half-width");
  f("loop_search_max_theta", l.max_theta, "rad", positive(kPi),
    "largest heading window half-width");
  f("loop_min_score", l.min_score, "", closed(0.0, 1.0),
    "a closure's points must reach this mean likelihood on the submap (0..1)");
  f("loop_min_overlap", l.min_overlap, "", closed(0.0, 1.0),
    "share of a closure's points that must fall where the submap's rays reached");
  f("loop_ambiguity", l.ambiguity, "", positive(1.0),
    "refuse a closure when another pose away from it scores this share of it");
  f("loop_loss_scale", l.loss_scale, "sigma", positive(1000.0),
    "Huber loss on closure edges: beyond this residual a closure pulls no harder");
  f("loop_max_residual", l.max_residual, "sigma", positive(1000.0),
    "closures farther off than this after optimisation are dropped (and counted)");
  f("loop_max_range", l.max_range, "m", positive(1000.0),
    "hits farther than this are left out of submaps and closure searches");
  f("loop_max_candidates", l.max_candidates, "", closed(1, 1000),
    "submaps searched per search, nearest first");
  f("loop_apply_delay", l.apply_delay, "updates", closed(0, 100000),
    "updates between a search and its correction of the filter (offline waits for it)");
  f("loop_min_correction_xy", l.min_correction_xy, "m", closed(0.0, 1000.0),
    "an optimisation that moves no pose farther does not rebuild the filter's map");
  f("loop_min_correction_theta", l.min_correction_theta, "rad", closed(0.0, kPi),
    "the same for the heading");
  f("occupied_threshold", p.occupied_threshold, "", positive(1.0),
    "published map: occupied where this share of the beams reaching a cell ended in it");
  f("occupied_peak_fraction", p.occupied_peak_fraction, "", closed(0.0, 1.0),
    "published map: occupied cells need this share of the most hits nearby (0: off)");
  f("occupied_peak_radius", p.occupied_peak_radius, "cells", closed(0, 20),
    "neighbourhood of that peak");
  f("map_update_interval", p.map_update_interval, "s", positive(3600.0),
    "period of map publication (wall clock, also on simulated time): drawn and sent only when "
    "changed and subscribed");
  f("transform_publish_period", p.transform_publish_period, "s", positive(10.0),
    "period of the map->odom tf (wall clock, also on simulated time)");
  f("transform_tolerance", p.transform_tolerance, "s", closed(0.0, 10.0),
    "how far the map->odom tf is future-dated");
  f("scan_queue_size", p.scan_queue_size, "", closed(1, 1000),
    "scans waiting for processing (room for the burst a tf wait releases); older ones "
    "are dropped");
  f("tf_wait_max_age", p.tf_wait_max_age, "s", positive(25.0),
    "a scan waiting for its tf is dropped once the data's clock is this far past its stamp");
  f("tf_wait_tolerance", p.tf_wait_tolerance, "s", closed(0.0, 25.0),
    "a scan is dropped once tf for its frames is this far past its sweep and still cannot "
    "place it");
  f("odom_wait", p.odom_wait, "s", closed(0.0, 25.0),
    "at start, how long (data time) scans wait for the odometry tf before the node maps on "
    "scans alone");
  f("map_file", p.map_file, "", kAny,
    "base path that ~save_map writes (.pgm, .yaml, .png, .minorgrid, _trajectory.csv; ~ is home)");
  f("save_map_on_exit", p.save_map_on_exit, "", kAny,
    "save the map and the trajectory to map_file on shutdown");
  f("state_file", p.state_file, "", kOptional,
    "saved state to resume at start (~save_state or slam_offline --save-state; Cartographer's "
    "load_state_filename); ~save_state writes it too; empty: a new map, ~save_state writes "
    "map_file.state");
  f("resume_pose", p.resume_pose, "", kOptional,
    "X,Y,YAW (m, m, rad): where the robot stands in the loaded map when it resumes (as "
    "slam_offline --initial-pose); empty: the saved pose, checked as resume_check_pose says");
  f("resume_check_pose", p.resume_check_pose, "", kAny,
    "resuming without resume_pose: check the saved pose against the first scan and, when it "
    "does not fit, search the whole loaded map first (scans held meanwhile, mapped once found); "
    "false: take the saved pose as it is (a robot not moved since the save)");
}

/// Reads every parameter (missing ones keep their defaults), checks each against
/// its type and limits, and derives the core's options. Returns one message per
/// bad value ("particles: 0 is outside [1, 10000]"), empty when all are good.
std::vector<std::string> loadParams(const ParamSource& source, NodeParams* params);

/// The names `source` sets that are not parameters of ours.
std::vector<std::string> unknownParams(const ParamSource& source);

/// How the published map is drawn from the best particle's scans.
RenderOptions renderOptions(const NodeParams& params);

/// `name: value` lines of the given parameters, as a shipped YAML would hold them.
std::string formatParams(NodeParams params);

/// The rows of the parameter table in docs/ros_api.md:
/// | `~name` | type | default | unit | range | meaning |
std::string formatParamsMarkdown(NodeParams params);

}  // namespace minor
