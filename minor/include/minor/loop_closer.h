// Loop closure over the best particle's history: submaps of consecutive filter
// updates (submap_builder.h, cached in submap_cache.h), a branch-and-bound search
// of the newest scan against the old submaps near it, and the pose graph
// optimised with Ceres. The search runs in steps, each a function below: the
// path's uncertainty back to every node, the candidate submaps within reach, the
// window search widened while its best lies on the edge, the refinement, and the
// verification (overlap, ambiguity, the directions the match pins, agreement
// with the scan's other closures); after optimisation a closure must also agree
// with the rest of the graph.
#pragma once

#include <array>
#include <memory>
#include <vector>

#include <Eigen/Core>

#include "minor/branch_and_bound.h"
#include "minor/map_update.h"
#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/render_grid.h"
#include "minor/scan_matcher.h"
#include "minor/submap_builder.h"
#include "minor/submap_cache.h"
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

/// Where a scan's search may look in each old submap.
struct LoopCandidate {
  int submap = 0;
  double distance = 0.0;   // m from the scan's node to the submap's nearest node
  double uncertain = 0.0;  // m of path from the scan to the submap without a tie
};

/// What became of one candidate (the stats count each kind).
enum class LoopVerdict {
  kAccepted,    // a full closure
  kPartial,     // a closure that ties across a corridor and in heading only
  kLowScore,    // nothing in the window scored min_score
  kOnEdge,      // the best match stayed on the edge of the widest window
  kLowOverlap,  // too few of the scan's points fell where the submap has seen
  kAmbiguous,   // another pose fits nearly as well, beyond a valley
  kUnpinned,    // the match pins the scan in no direction of the plane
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

  /// Submap `s` (nodes s * submap_size ...) in the frame of its first node.
  Submap buildSubmap(const std::vector<LoopNode>& nodes, int s) const;

 private:
  /// The search of node `j`'s scan (its `points`) on one candidate, and the
  /// verification of its best match: the closure in `*closure` unless refused.
  LoopVerdict closeOn(const std::vector<LoopNode>& nodes, int j, const std::vector<Point2D>& points,
                      const LoopCandidate& c, const CachedSubmap& sub, LoopClosure* closure) const;

  LoopClosureOptions options_;
  MapUpdateOptions map_;
  double resolution_;
  SubmapCache cache_;
};

// The steps of the search, in the order it takes them; each can be run alone.

/// The path length along the history at every node, from node 0 (m).
std::vector<double> pathLengths(const std::vector<LoopNode>& nodes);

/// The uncertainty accumulated on the way from node `j` to every node, as metres
/// of path without a tie: Dijkstra over the sequential steps (`along`, from
/// pathLengths) and the closures accepted so far, short cuts whose own
/// uncertainty is worth a few centimetres of drift at `growth_xy` m per m.
/// Infinite for nodes out of reach.
std::vector<double> pathUncertainty(const std::vector<double>& along,
                                    const std::vector<LoopClosure>& closures, int j,
                                    double growth_xy);

/// The search window around `centre` for a path of `uncertain` m without a tie:
/// half-widths grown by growth_xy and growth_theta per metre, within their bounds.
WindowSearch searchWindowFor(const LoopClosureOptions& options, const Pose2D& centre,
                             double uncertain);

/// How far the scan's points reach from its laser (m).
double scanReach(const std::vector<Point2D>& points, const CompactScan& scan);

/// The submaps node `j`'s scan is searched against: complete ones, at least
/// min_travel back along the path, whose nearest node lies within the search
/// window plus the scan's `reach` of the scan's node; the max_candidates
/// nearest, nearest first.
std::vector<LoopCandidate> selectCandidates(const std::vector<LoopNode>& nodes, int j,
                                            const std::vector<double>& along,
                                            const std::vector<double>& uncertainty, double reach,
                                            const LoopClosureOptions& options);

/// True when `m` lies in the outer share of `window` (beyond 80 % of a half-width).
bool onWindowEdge(const WindowMatch& m, const WindowSearch& window);

/// searchWindow, with the window doubled (up to max_xy and max_theta) while the
/// best match lies on its edge: such an optimum may be the slope of one outside
/// it. `*window` ends as the last window searched.
WindowMatch searchWidening(const MatchGrid& grid, const std::vector<Point2D>& points, double max_xy,
                           double max_theta, WindowSearch* window);

/// The best match refined below the search grid's cell and step, on the submap's
/// field itself; `seed` makes the refinement's draws repeatable.
MatchResult refineMatch(const OccupancyGrid& field, const std::vector<Point2D>& points,
                        const Pose2D& start, uint64_t seed);

/// The share of `points`, placed at `pose`, in cells the submap's rays reached.
double overlapShare(const RenderGrid& reach, const std::vector<Point2D>& points,
                    const Pose2D& pose);

/// Another pose in `window`, away from `best` (0.3 m or three cells, 0.1 rad),
/// scoring at least `ambiguity` of it with a valley between them: aliasing (two
/// alike rooms, a corridor's repeated doors). A second pose on the same ridge is
/// not another place: the match is only weak that way.
bool isAmbiguous(const MatchGrid& grid, const std::vector<Point2D>& points,
                 const WindowSearch& window, const WindowMatch& best, double ambiguity);

/// The information of a match at `pose` on `field`: the curvature of its cost at
/// the given temperature, bounded (3 mm to 3 m standard deviations).
Eigen::Matrix3d matchInformation(const OccupancyGrid& field, const std::vector<Point2D>& points,
                                 const Pose2D& pose, double temperature);

/// What `closure`'s information ties. A scan that pins its pose in no direction
/// of the plane (to 0.1 m) ties nothing: kUnpinned. One pinned across but not
/// along (a corridor) ties only across and in heading: the weak direction's
/// information drops to the floor and the measurement takes `guess`'s place
/// along it (the graph's own guess, so that the closure pulls the graph nowhere
/// along the ridge); kPartial, and closure->partial set. Otherwise kAccepted.
LoopVerdict tiePinnedDirections(const Pose2D& guess, LoopClosure* closure);

/// The closures of node `j` to several submaps that agree on where it is (0.2 m,
/// 0.05 rad): the one that moves it least is trusted, full closures before
/// partial ones, whose correction along their corridor is arbitrary and is
/// compared in heading only. `*disagreeing` counts the ones dropped.
std::vector<LoopClosure> agreeingClosures(std::vector<LoopClosure> found,
                                          const std::vector<LoopNode>& nodes, int j,
                                          size_t* disagreeing);

}  // namespace minor
