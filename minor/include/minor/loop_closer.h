// Loop closure over the best particle's history: submaps of consecutive filter
// updates, a branch-and-bound search of the newest scan against the old submaps
// near it (the window grown with the uncertainty accumulated since the graph last
// tied the two together), each candidate verified (score, overlap, ambiguity, and
// after optimisation its agreement with the rest of the graph), and the pose graph
// optimised with Ceres.
#pragma once

#include <array>
#include <list>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "minor/branch_and_bound.h"
#include "minor/map_update.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/render_grid.h"
#include "minor/trajectory_map.h"

namespace minor {

struct LoopClosureOptions {
  bool enabled = true;
  int search_interval = 10;  // filter updates between two searches
  int submap_size = 30;      // filter updates per submap
  /// Only submaps at least this far back along the path are searched: nearer
  /// ones the particle filter keeps consistent by itself.
  double min_travel = 5.0;  // m
  /// The search window's half-width grows with the path since the graph last tied
  /// the scan to the submap (through earlier closures, if any): by `growth_xy` per
  /// metre, between min_xy and max_xy; likewise the heading.
  double growth_xy = 0.05;                   // m per m
  double min_xy = 0.3, max_xy = 3.0;         // m
  double growth_theta = 0.005;               // rad per m
  double min_theta = 0.1, max_theta = 0.35;  // rad
  double min_score = 0.55;                   // mean cell value (0..1) at the scan's points
  double min_overlap = 0.6;  // share of the scan's points that fall on the submap's known cells
  /// A match is ambiguous, and refused, when another pose outside its
  /// neighbourhood scores at least this share of it (a featureless corridor).
  double ambiguity = 0.9;
  double loss_scale = 3.0;    // Huber loss on closure edges, standard deviations
  double max_residual = 4.0;  // closures farther off after optimisation are dropped
  double max_range = 25.0;    // m: hits used for submaps and searches
  int max_candidates = 2;     // submaps searched per search
  /// Filter updates between a search and the moment its result changes the
  /// filter: live the search runs meanwhile on its own thread; offline the run
  /// waits for it there, so that live and offline give the same map.
  int apply_delay = 8;
  /// The filter is corrected (its history moved to the optimised poses, its
  /// grid rebuilt from them, its particles drawn from the result) only when the
  /// optimisation moves its newest pose this far; otherwise the published map
  /// and the trajectory follow the optimised graph and the filter its own map.
  double min_correction_xy = 0.1;       // m
  double min_correction_theta = 0.035;  // rad
  /// The temperature of the match cost whose curvature gives edge information.
  double match_temperature = 7.0;
};

/// One filter update of the best particle's history, as the graph sees it.
struct LoopNode {
  double stamp = 0.0;
  Pose2D pose;  // base in the map frame
  std::shared_ptr<const CompactScan> scan;
  /// The curvature of the filter's match at this update (x, y, theta of the map
  /// frame, row-major): the information of the edge from the previous node.
  std::array<double, 9> information{};
};

struct LoopClosure {
  int from = 0, to = 0;  // node indices: the submap's anchor, the scan's node
  Pose2D measurement;    // the scan's pose in the anchor's frame
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  double score = 0.0, overlap = 0.0;
  bool enabled = true;
  double residual = 0.0;  // after the last optimisation, standard deviations
  /// Ties the scan across a corridor and in heading only: along it, the match
  /// said nothing (its information there is the floor).
  bool partial = false;
};

/// What the searches and optimisations did, for /diagnostics and the summary.
struct LoopStats {
  size_t searches = 0, candidates = 0, accepted = 0;
  size_t rejected_score = 0, rejected_edge = 0, rejected_overlap = 0, rejected_ambiguous = 0;
  size_t rejected_disagree = 0;  // with another closure of the same scan
  size_t rejected_residual = 0;  // after optimisation
  size_t partial = 0;            // accepted, tying only across a corridor and in heading
  size_t optimizations = 0, corrections = 0;
  size_t submaps_built = 0;      // built for a search (the rest came from the cache)
  double max_residual = 0.0;     // of the enabled closures after the last optimisation
  double last_correction = 0.0;  // m, of the newest pose
  bool disagree = false;         // closures were dropped for disagreeing with the rest

  /// Adds a later search's (or optimisation's) figures to these: counts add up,
  /// the residual and the disagreement are the latest optimisation's, the
  /// correction the latest correction's. A new field belongs here too.
  void accumulate(const LoopStats& later);
};

class LoopCloser {
 public:
  LoopCloser(const LoopClosureOptions& options, const MapUpdateOptions& map, double resolution);

  const LoopClosureOptions& options() const { return options_; }

  /// Closures of node `j` against the old submaps near it. `closures` are the
  /// ones accepted so far (they shorten the graph's paths).
  std::vector<LoopClosure> search(const std::vector<LoopNode>& nodes, int j,
                                  const std::vector<LoopClosure>& closures, LoopStats* stats);

  /// Optimises the graph of `nodes` (sequential edges) and `closures`; closures
  /// that still disagree after it are disabled, worst first, and the graph
  /// optimised again. Fills `poses` (one per node); false if the solver failed.
  bool optimize(const std::vector<LoopNode>& nodes, std::vector<LoopClosure>* closures,
                std::vector<Pose2D>* poses, LoopStats* stats) const;

  /// Submap `s` (nodes s * submap_size ...) in the frame of its first node: the
  /// likelihood field of its hits, as a grid whose cells are 0 on a hit and rise to
  /// unknown a few centimetres away (what the search and the refinement match
  /// against), and the counts of its rays (what it has seen).
  struct Submap {
    OccupancyGrid field;
    RenderGrid reach;
  };
  Submap buildSubmap(const std::vector<LoopNode>& nodes, int s) const;

 private:
  struct Cached {
    int submap;
    std::vector<Pose2D> built_from;  // the nodes' poses in the anchor's frame
    Submap grids;
    std::unique_ptr<MatchGrid> match;
  };
  const Cached& submap(const std::vector<LoopNode>& nodes, int s, LoopStats* stats);

  LoopClosureOptions options_;
  MapUpdateOptions map_;
  double resolution_;
  std::list<Cached> cache_;  // most recently used first
};

/// The points of a kept scan within `max_range` of the laser, at least
/// `spacing` apart (base frame).
std::vector<Point2D> scanPointsWithin(const CompactScan& scan, double max_range, double spacing);

/// A kept scan as the map update takes it.
ScanPoints toScanPoints(const CompactScan& scan);

}  // namespace minor
