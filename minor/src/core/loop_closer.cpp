#include "minor/loop_closer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>
#include <utility>

#include <Eigen/Eigenvalues>

#include "minor/pose_graph.h"
#include "minor/rng.h"

namespace minor {

namespace {

constexpr double kSearchSpacing = 0.1;        // m between the points a search uses
constexpr double kExcludeXy = 0.3;            // m: the best match's neighbourhood ...
constexpr double kExcludeTheta = 0.1;         // rad ... for the ambiguity check
constexpr double kClosureUncertainty = 0.05;  // m, of a path through a closure
// Share of the window beyond which a best match counts as on its edge.
constexpr double kEdge = 0.8;
// Closures of one scan to several submaps must move it alike, within this.
constexpr double kAgreeXy = 0.2;      // m
constexpr double kAgreeTheta = 0.05;  // rad
// Between two separate good poses the score falls below this share of the lesser.
constexpr double kValley = 0.9;
// A closure must pin its scan to this standard deviation or better in at least
// one direction of the plane; a direction pinned less well (along a corridor)
// is left free: the field's curvature along a ridge says little about where on
// the ridge the scan is.
constexpr double kMinClosureInformation = 1.0 / (0.1 * 0.1);
// Information bounds: a standard deviation of 3 mm at best, 3 m at worst.
constexpr double kMinInformation = 1.0 / (3.0 * 3.0);
constexpr double kMaxInformation = 1.0 / (0.003 * 0.003);

Eigen::Matrix3d toMatrix(const std::array<double, 9>& a) {
  Eigen::Matrix3d m;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c)
      m(r, c) = a[r * 3 + c];
  return m;
}

// The score of one pose on the match grid.
double scoreAt(const MatchGrid& grid, const std::vector<Point2D>& points, const Pose2D& pose) {
  WindowSearch one;
  one.centre = pose;
  one.xy = 0.0;
  one.theta = 0.0;
  one.min_score = -1.0;
  return searchWindow(grid, points, one).score;
}

// The kept scans of nodes [first, last], as a submap is built from them.
std::vector<PosedScan> submapScans(const std::vector<LoopNode>& nodes, int first, int last) {
  std::vector<PosedScan> scans;
  for (int i = first; i <= last; ++i)
    scans.push_back({nodes[static_cast<size_t>(i)].pose, nodes[static_cast<size_t>(i)].scan});
  return scans;
}

void count(LoopVerdict v, LoopStats* stats) {
  switch (v) {
    case LoopVerdict::kAccepted:
      break;
    case LoopVerdict::kPartial:
      ++stats->partial;
      break;
    case LoopVerdict::kLowScore:
      ++stats->rejected_score;
      break;
    case LoopVerdict::kOnEdge:
      ++stats->rejected_edge;
      break;
    case LoopVerdict::kLowOverlap:
      ++stats->rejected_overlap;
      break;
    case LoopVerdict::kAmbiguous:
    case LoopVerdict::kUnpinned:
      ++stats->rejected_ambiguous;
      break;
  }
}

}  // namespace

std::vector<double> pathLengths(const std::vector<LoopNode>& nodes) {
  std::vector<double> along(nodes.size(), 0.0);
  for (size_t i = 1; i < nodes.size(); ++i) {
    const Pose2D& a = nodes[i - 1].pose;
    const Pose2D& b = nodes[i].pose;
    along[i] = along[i - 1] + std::hypot(b.x - a.x, b.y - a.y);
  }
  return along;
}

std::vector<double> pathUncertainty(const std::vector<double>& along,
                                    const std::vector<LoopClosure>& closures, int j,
                                    double growth_xy) {
  const int n = static_cast<int>(along.size());
  std::vector<std::vector<std::pair<int, double>>> shortcuts(static_cast<size_t>(n));
  for (const LoopClosure& c : closures)
    if (c.enabled && !c.partial && c.from < n && c.to < n) {
      shortcuts[static_cast<size_t>(c.from)].push_back({c.to, kClosureUncertainty});
      shortcuts[static_cast<size_t>(c.to)].push_back({c.from, kClosureUncertainty});
    }
  std::vector<double> travelled(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
  if (j < 0 || j >= n)
    return travelled;
  using Item = std::pair<double, int>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> queue;
  travelled[static_cast<size_t>(j)] = 0.0;
  queue.push({0.0, j});
  while (!queue.empty()) {
    const auto [d, i] = queue.top();
    queue.pop();
    if (d > travelled[static_cast<size_t>(i)])
      continue;
    auto relax = [&](int k, double w) {
      if (k < 0 || k >= n || d + w >= travelled[static_cast<size_t>(k)])
        return;
      travelled[static_cast<size_t>(k)] = d + w;
      queue.push({d + w, k});
    };
    if (i > 0)
      relax(i - 1, along[static_cast<size_t>(i)] - along[static_cast<size_t>(i - 1)]);
    if (i + 1 < n)
      relax(i + 1, along[static_cast<size_t>(i + 1)] - along[static_cast<size_t>(i)]);
    for (const auto& s : shortcuts[static_cast<size_t>(i)])
      relax(s.first, s.second / std::max(growth_xy, 1e-6));
  }
  return travelled;
}

WindowSearch searchWindowFor(const LoopClosureOptions& options, const Pose2D& centre,
                             double uncertain) {
  WindowSearch w;
  w.centre = centre;
  w.xy = std::clamp(options.min_xy + options.growth_xy * uncertain, options.min_xy, options.max_xy);
  w.theta = std::clamp(options.min_theta + options.growth_theta * uncertain, options.min_theta,
                       options.max_theta);
  w.min_score = options.min_score;
  return w;
}

double scanReach(const std::vector<Point2D>& points, const CompactScan& scan) {
  double reach = 0.0;
  for (const Point2D& p : points)
    reach = std::max(reach, std::hypot(p.x - scan.origin_x, p.y - scan.origin_y));
  return reach;
}

std::vector<LoopCandidate> selectCandidates(const std::vector<LoopNode>& nodes, int j,
                                            const std::vector<double>& along,
                                            const std::vector<double>& uncertainty, double reach,
                                            const LoopClosureOptions& options) {
  std::vector<LoopCandidate> candidates;
  const int n = static_cast<int>(nodes.size());
  const Pose2D& here = nodes[static_cast<size_t>(j)].pose;
  const int size = std::max(1, options.submap_size);
  for (int s = 0; (s + 1) * size <= n; ++s) {
    const int first = s * size, last = first + size - 1;
    if (along[static_cast<size_t>(j)] - along[static_cast<size_t>(last)] < options.min_travel)
      continue;
    double nearest = std::numeric_limits<double>::infinity();
    double uncertain = std::numeric_limits<double>::infinity();
    for (int i = first; i <= last; ++i) {
      const Pose2D& p = nodes[static_cast<size_t>(i)].pose;
      nearest = std::min(nearest, std::hypot(p.x - here.x, p.y - here.y));
      uncertain = std::min(uncertain, uncertainty[static_cast<size_t>(i)]);
    }
    if (nearest <= searchWindowFor(options, Pose2D(), uncertain).xy + reach)
      candidates.push_back({s, nearest, uncertain});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const LoopCandidate& a, const LoopCandidate& b) { return a.distance < b.distance; });
  if (static_cast<int>(candidates.size()) > options.max_candidates)
    candidates.resize(static_cast<size_t>(std::max(0, options.max_candidates)));
  return candidates;
}

bool onWindowEdge(const WindowMatch& m, const WindowSearch& w) {
  return std::abs(m.pose.x - w.centre.x) > kEdge * w.xy ||
         std::abs(m.pose.y - w.centre.y) > kEdge * w.xy ||
         std::abs(normalizeAngle(m.pose.theta - w.centre.theta)) > kEdge * w.theta;
}

WindowMatch searchWidening(const MatchGrid& grid, const std::vector<Point2D>& points, double max_xy,
                           double max_theta, WindowSearch* w) {
  WindowMatch best = searchWindow(grid, points, *w);
  while (best.found && onWindowEdge(best, *w) && (w->xy < max_xy || w->theta < max_theta)) {
    w->xy = std::min(max_xy, 2.0 * w->xy);
    w->theta = std::min(max_theta, 2.0 * w->theta);
    best = searchWindow(grid, points, *w);
  }
  return best;
}

MatchResult refineMatch(const OccupancyGrid& field, const std::vector<Point2D>& points,
                        const Pose2D& start, uint64_t seed) {
  ScanMatcherOptions refine;
  refine.sigma_xy = field.resolution() * 0.5;
  refine.sigma_theta = 0.005;
  refine.max_iterations = 200;
  refine.failures_before_halving = 20;
  refine.max_halvings = 3;
  refine.coarse_halvings = 0;
  Rng rng(seed);
  return matchScan(field, points, start, refine, &rng, nullptr);
}

double overlapShare(const RenderGrid& reach, const std::vector<Point2D>& points,
                    const Pose2D& pose) {
  if (points.empty())
    return 0.0;
  int known = 0;
  const double inv = 1.0 / reach.resolution();
  for (const Point2D& p : points) {
    const Point2D q = pose.transform(p);
    known += reach.visits(static_cast<int>(std::floor(q.x * inv)),
                          static_cast<int>(std::floor(q.y * inv))) > 0;
  }
  return static_cast<double>(known) / static_cast<double>(points.size());
}

bool isAmbiguous(const MatchGrid& grid, const std::vector<Point2D>& points,
                 const WindowSearch& window, const WindowMatch& best, double ambiguity) {
  WindowSearch second = window;
  second.min_score = ambiguity * best.score;
  second.exclude = best.pose;
  second.exclude_xy = std::max(kExcludeXy, 3.0 * grid.resolution());
  second.exclude_theta = kExcludeTheta;
  const WindowMatch other = searchWindow(grid, points, second);
  if (!other.found)
    return false;
  const Pose2D mid(0.5 * (best.pose.x + other.pose.x), 0.5 * (best.pose.y + other.pose.y),
                   best.pose.theta + 0.5 * normalizeAngle(other.pose.theta - best.pose.theta));
  return scoreAt(grid, points, mid) < kValley * other.score;
}

Eigen::Matrix3d matchInformation(const OccupancyGrid& field, const std::vector<Point2D>& points,
                                 const Pose2D& pose, double temperature) {
  const double fit_weight = static_cast<double>(points.size()) / temperature;
  return boundedInformation(toMatrix(matchHessian(field, points, pose, fit_weight, nullptr)),
                            kMinInformation, kMaxInformation);
}

LoopVerdict tiePinnedDirections(const Pose2D& guess, LoopClosure* closure) {
  const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> plane(
      closure->information.topLeftCorner<2, 2>());
  if (plane.eigenvalues()[1] < kMinClosureInformation)
    return LoopVerdict::kUnpinned;
  if (plane.eigenvalues()[0] >= kMinClosureInformation)
    return LoopVerdict::kAccepted;
  Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();  // columns: weak, strong, theta
  basis.topLeftCorner<2, 2>() = plane.eigenvectors();
  Eigen::Matrix3d rotated = basis.transpose() * closure->information * basis;
  rotated.row(0).setZero();
  rotated.col(0).setZero();
  rotated(0, 0) = kMinInformation;
  closure->information = basis * rotated * basis.transpose();
  // Along its weak direction the match says nothing, and a corridor's chain of
  // scan matches is weak that way too: even a floor of information there would
  // pull the graph to an arbitrary point of the ridge. It is given the graph's
  // own guess there instead.
  const Eigen::Vector2d weak = plane.eigenvectors().col(0);
  const Pose2D& m = closure->measurement;
  const double off = weak.dot(Eigen::Vector2d(guess.x - m.x, guess.y - m.y));
  closure->measurement.x += off * weak.x();
  closure->measurement.y += off * weak.y();
  closure->partial = true;
  return LoopVerdict::kPartial;
}

std::vector<LoopClosure> agreeingClosures(std::vector<LoopClosure> found,
                                          const std::vector<LoopNode>& nodes, int j,
                                          size_t* disagreeing) {
  if (found.size() <= 1)
    return found;
  // The submaps' own poses agree to within what the filter keeps: a closure
  // that moves the scan otherwise than the others is a false one.
  const Pose2D& here = nodes[static_cast<size_t>(j)].pose;
  auto correction = [&](const LoopClosure& c) {
    return here.between(nodes[static_cast<size_t>(c.from)].pose.compose(c.measurement));
  };
  std::sort(found.begin(), found.end(), [&](const LoopClosure& a, const LoopClosure& b) {
    if (a.partial != b.partial)
      return !a.partial;
    const Pose2D ca = correction(a), cb = correction(b);
    return std::hypot(ca.x, ca.y) < std::hypot(cb.x, cb.y);
  });
  const LoopClosure& reference = found.front();
  const Pose2D ref = correction(reference);
  std::vector<LoopClosure> agreeing;
  for (const LoopClosure& c : found) {
    const Pose2D d = ref.between(correction(c));
    const bool xy_ok = c.partial || reference.partial || std::hypot(d.x, d.y) <= kAgreeXy;
    if (xy_ok && std::abs(d.theta) <= kAgreeTheta)
      agreeing.push_back(c);
    else
      ++*disagreeing;
  }
  return agreeing;
}

LoopCloser::LoopCloser(const LoopClosureOptions& options, const MapUpdateOptions& map,
                       double resolution)
    : options_(options),
      map_(map),
      resolution_(resolution),
      cache_(resolution, options.max_range) {}

Submap LoopCloser::buildSubmap(const std::vector<LoopNode>& nodes, int s) const {
  const int first = s * options_.submap_size;
  const int last = std::min(static_cast<int>(nodes.size()), first + options_.submap_size) - 1;
  return minor::buildSubmap(submapScans(nodes, first, last), options_.max_range, resolution_);
}

LoopVerdict LoopCloser::closeOn(const std::vector<LoopNode>& nodes, int j,
                                const std::vector<Point2D>& points, const LoopCandidate& c,
                                const CachedSubmap& sub, LoopClosure* closure) const {
  const int anchor = c.submap * std::max(1, options_.submap_size);
  const Pose2D guess =
      nodes[static_cast<size_t>(anchor)].pose.between(nodes[static_cast<size_t>(j)].pose);
  // An optimum on the window's edge may be the slope of one outside it: the
  // window is widened (the drift was more than the growth allowed for), up to
  // its largest; an optimum still on the edge then is refused.
  WindowSearch w = searchWindowFor(options_, guess, c.uncertain);
  const WindowMatch best =
      searchWidening(*sub.match, points, options_.max_xy, options_.max_theta, &w);
  if (!best.found)
    return LoopVerdict::kLowScore;
  if (onWindowEdge(best, w))
    return LoopVerdict::kOnEdge;
  const uint64_t seed = mixSeed(static_cast<uint64_t>(j) * 7919 + static_cast<uint64_t>(c.submap));
  const MatchResult m = refineMatch(sub.grids.field, points, best.pose, seed);
  const double overlap = overlapShare(sub.grids.reach, points, m.pose);
  if (overlap < options_.min_overlap)
    return LoopVerdict::kLowOverlap;
  if (isAmbiguous(*sub.match, points, w, best, options_.ambiguity))
    return LoopVerdict::kAmbiguous;
  closure->from = anchor;
  closure->to = j;
  closure->measurement = m.pose;
  closure->score = best.score;
  closure->overlap = overlap;
  closure->information =
      matchInformation(sub.grids.field, points, m.pose, options_.match_temperature);
  return tiePinnedDirections(guess, closure);
}

std::vector<LoopClosure> LoopCloser::search(const std::vector<LoopNode>& nodes, int j,
                                            const std::vector<LoopClosure>& closures,
                                            LoopStats* stats) {
  std::vector<LoopClosure> found;
  ++stats->searches;
  const int n = static_cast<int>(nodes.size());
  if (j <= 0 || j >= n || !nodes[static_cast<size_t>(j)].scan)
    return found;
  const std::vector<double> along = pathLengths(nodes);
  const std::vector<double> uncertainty = pathUncertainty(along, closures, j, options_.growth_xy);
  const CompactScan& scan = *nodes[static_cast<size_t>(j)].scan;
  const std::vector<Point2D> points = scanPointsWithin(scan, options_.max_range, kSearchSpacing);
  if (points.size() < 10)
    return found;
  const int size = std::max(1, options_.submap_size);
  for (const LoopCandidate& c :
       selectCandidates(nodes, j, along, uncertainty, scanReach(points, scan), options_)) {
    ++stats->candidates;
    bool built = false;
    const CachedSubmap& sub = cache_.get(
        c.submap, submapScans(nodes, c.submap * size, c.submap * size + size - 1), &built);
    stats->submaps_built += built;
    LoopClosure closure;
    const LoopVerdict v = closeOn(nodes, j, points, c, sub, &closure);
    count(v, stats);
    if (v == LoopVerdict::kAccepted || v == LoopVerdict::kPartial)
      found.push_back(closure);
  }
  found = agreeingClosures(std::move(found), nodes, j, &stats->rejected_disagree);
  stats->accepted += found.size();
  return found;
}

bool LoopCloser::optimize(const std::vector<LoopNode>& nodes, std::vector<LoopClosure>* closures,
                          std::vector<Pose2D>* poses, LoopStats* stats) const {
  PoseGraph graph;
  for (const LoopNode& n : nodes)
    graph.addNode(n.pose);
  for (size_t i = 1; i < nodes.size(); ++i) {
    PoseGraphEdge e;
    e.from = static_cast<int>(i - 1);
    e.to = static_cast<int>(i);
    const Pose2D& a = nodes[i - 1].pose;
    e.measurement = a.between(nodes[i].pose);
    // The match's curvature is in the map frame; the edge's error in a's.
    Eigen::Matrix3d j = Eigen::Matrix3d::Identity();
    const double c = std::cos(a.theta), s = std::sin(a.theta);
    j(0, 0) = c, j(0, 1) = s, j(1, 0) = -s, j(1, 1) = c;
    e.information = boundedInformation(j * toMatrix(nodes[i].information) * j.transpose(),
                                       kMinInformation, kMaxInformation);
    graph.addEdge(e);
  }
  const size_t first_closure = graph.edges().size();
  for (const LoopClosure& lc : *closures) {
    PoseGraphEdge e;
    e.from = lc.from;
    e.to = lc.to;
    e.measurement = lc.measurement;
    e.information = lc.information;
    e.kind = PoseGraphEdge::Kind::kClosure;
    e.enabled = lc.enabled && lc.from < static_cast<int>(nodes.size()) &&
                lc.to < static_cast<int>(nodes.size());
    graph.addEdge(e);
  }
  OptimizeOptions oo;
  oo.closure_loss_scale = options_.loss_scale;
  stats->disagree = false;
  for (int round = 0; round < 5; ++round) {
    ++stats->optimizations;
    if (!graph.optimize(oo).ok)
      return false;
    // The worst closure that disagrees with the rest goes, and the graph again.
    size_t worst = 0;
    double worst_residual = 0.0;
    for (size_t k = first_closure; k < graph.edges().size(); ++k) {
      const PoseGraphEdge& e = graph.edges()[k];
      const double r = e.enabled ? graph.residual(e) : 0.0;
      (*closures)[k - first_closure].residual = r;
      if (r > worst_residual) {
        worst_residual = r;
        worst = k;
      }
    }
    stats->max_residual = worst_residual;
    if (worst_residual <= options_.max_residual)
      break;
    graph.edges()[worst].enabled = false;
    (*closures)[worst - first_closure].enabled = false;
    ++stats->rejected_residual;
    stats->disagree = true;
  }
  *poses = graph.poses();
  return true;
}

void LoopStats::accumulate(const LoopStats& s) {
  searches += s.searches;
  candidates += s.candidates;
  accepted += s.accepted;
  rejected_score += s.rejected_score;
  rejected_edge += s.rejected_edge;
  rejected_overlap += s.rejected_overlap;
  rejected_ambiguous += s.rejected_ambiguous;
  rejected_disagree += s.rejected_disagree;
  rejected_residual += s.rejected_residual;
  partial += s.partial;
  optimizations += s.optimizations;
  corrections += s.corrections;
  submaps_built += s.submaps_built;
  if (s.optimizations > 0) {
    max_residual = s.max_residual;
    disagree = s.disagree;
  }
  if (s.corrections > 0)
    last_correction = s.last_correction;
}

}  // namespace minor
