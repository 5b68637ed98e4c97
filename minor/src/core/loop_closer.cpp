#include "minor/loop_closer.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <queue>

#include <Eigen/Eigenvalues>

#include "minor/pose_graph.h"
#include "minor/rng.h"
#include "minor/scan_matcher.h"

namespace minor {

namespace {

constexpr size_t kCachedSubmaps = 3;
constexpr int kMatchLevels = 7;               // blocks of up to 64 cells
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

// The spread of a submap's likelihood field around each hit.
constexpr double kFieldSigma = 0.075;  // m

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

}  // namespace

std::vector<Point2D> scanPointsWithin(const CompactScan& scan, double max_range, double spacing) {
  std::vector<Point2D> out;
  const double r2 = max_range * max_range, s2 = spacing * spacing;
  for (size_t i = 0; i + 1 < scan.hits.size(); i += 2) {
    const Point2D p{scan.hits[i], scan.hits[i + 1]};
    const double dx = p.x - scan.origin_x, dy = p.y - scan.origin_y;
    if (dx * dx + dy * dy > r2)
      continue;
    if (!out.empty()) {
      const double ex = p.x - out.back().x, ey = p.y - out.back().y;
      if (ex * ex + ey * ey < s2)
        continue;
    }
    out.push_back(p);
  }
  return out;
}

ScanPoints toScanPoints(const CompactScan& scan) {
  ScanPoints p;
  p.origin = {scan.origin_x, scan.origin_y};
  for (size_t i = 0; i + 1 < scan.hits.size(); i += 2)
    p.hits.push_back({scan.hits[i], scan.hits[i + 1]});
  for (size_t i = 0; i + 1 < scan.clears.size(); i += 2)
    p.clear_ends.push_back({scan.clears[i], scan.clears[i + 1]});
  return p;
}

LoopCloser::LoopCloser(const LoopClosureOptions& options, const MapUpdateOptions& map,
                       double resolution)
    : options_(options), map_(map), resolution_(resolution) {}

LoopCloser::Submap LoopCloser::buildSubmap(const std::vector<LoopNode>& nodes, int s) const {
  const int first = s * options_.submap_size;
  const int last = std::min(static_cast<int>(nodes.size()), first + options_.submap_size) - 1;
  Submap sub{OccupancyGrid(resolution_), RenderGrid(resolution_, RenderOptions())};
  const Pose2D anchor = nodes[static_cast<size_t>(first)].pose;
  // The rays of the submap's scans, near hits only: far ones are noisy, and a
  // submap must stay small.
  for (int i = first; i <= last; ++i) {
    const LoopNode& n = nodes[static_cast<size_t>(i)];
    if (!n.scan)
      continue;
    CompactScan near;
    near.origin_x = n.scan->origin_x;
    near.origin_y = n.scan->origin_y;
    for (const Point2D& p : scanPointsWithin(*n.scan, options_.max_range, 0.0)) {
      near.hits.push_back(static_cast<float>(p.x));
      near.hits.push_back(static_cast<float>(p.y));
    }
    sub.reach.add(anchor.between(n.pose), near);
  }
  // A likelihood field of the hits (Thrun's end-point model): how close each
  // cell is to a cell where beams ended, as a Gaussian of that distance. The
  // submap's scans are few and a far wall is hit sparsely: the field gives the
  // search a smooth, wide enough target where a grid of hits would be a sieve.
  const int radius = static_cast<int>(std::ceil(3.0 * kFieldSigma / resolution_));
  const double inv2s2 = resolution_ * resolution_ / (2.0 * kFieldSigma * kFieldSigma);
  std::vector<uint16_t> profile;
  for (int d2 = 0; d2 <= 2 * radius * radius; ++d2)
    profile.push_back(static_cast<uint16_t>(
        std::lround(static_cast<double>(kCellUnknown) * (1.0 - std::exp(-d2 * inv2s2)))));
  sub.reach.forEachTile([&](int tx, int ty) {
    for (int c = 0; c < kTileCells; ++c) {
      const int cx = (tx << kTileBits) | (c & kTileMask), cy = (ty << kTileBits) | (c >> kTileBits);
      if (sub.reach.hits(cx, cy) == 0)
        continue;
      for (int dy = -radius; dy <= radius; ++dy)
        for (int dx = -radius; dx <= radius; ++dx) {
          const int d2 = dx * dx + dy * dy;
          if (d2 > radius * radius)
            continue;
          uint16_t* v = sub.field.mutableCell(cx + dx, cy + dy);
          *v = std::min(*v, profile[static_cast<size_t>(d2)]);
        }
    }
  });
  return sub;
}

const LoopCloser::Cached& LoopCloser::submap(const std::vector<LoopNode>& nodes, int s,
                                             LoopStats* stats) {
  const int first = s * options_.submap_size;
  const int last = std::min(static_cast<int>(nodes.size()), first + options_.submap_size) - 1;
  std::vector<Pose2D> rel;
  const Pose2D anchor = nodes[static_cast<size_t>(first)].pose;
  for (int i = first; i <= last; ++i)
    rel.push_back(anchor.between(nodes[static_cast<size_t>(i)].pose));
  for (auto it = cache_.begin(); it != cache_.end(); ++it) {
    if (it->submap != s)
      continue;
    bool same = it->built_from.size() == rel.size();
    for (size_t k = 0; same && k < rel.size(); ++k)
      same = std::hypot(rel[k].x - it->built_from[k].x, rel[k].y - it->built_from[k].y) < 0.01 &&
             std::abs(normalizeAngle(rel[k].theta - it->built_from[k].theta)) < 0.002;
    if (same) {
      cache_.splice(cache_.begin(), cache_, it);
      return cache_.front();
    }
    cache_.erase(it);  // an optimisation moved its nodes: built again below
    break;
  }
  ++stats->submaps_built;
  Cached c{s, rel, buildSubmap(nodes, s), nullptr};
  c.match = std::make_unique<MatchGrid>(c.grids.field, kMatchLevels);
  cache_.push_front(std::move(c));
  while (cache_.size() > kCachedSubmaps)
    cache_.pop_back();
  return cache_.front();
}

std::vector<LoopClosure> LoopCloser::search(const std::vector<LoopNode>& nodes, int j,
                                            const std::vector<LoopClosure>& closures,
                                            LoopStats* stats) {
  std::vector<LoopClosure> found;
  ++stats->searches;
  const int n = static_cast<int>(nodes.size());
  if (j <= 0 || j >= n || !nodes[static_cast<size_t>(j)].scan)
    return found;
  // Path length along the history, and the uncertainty accumulated from j to
  // every node: Dijkstra over sequential steps (growing with distance) and the
  // closures accepted so far (short cuts of small, fixed uncertainty).
  std::vector<double> along(static_cast<size_t>(n), 0.0);
  for (int i = 1; i < n; ++i) {
    const Pose2D& a = nodes[static_cast<size_t>(i - 1)].pose;
    const Pose2D& b = nodes[static_cast<size_t>(i)].pose;
    along[static_cast<size_t>(i)] =
        along[static_cast<size_t>(i - 1)] + std::hypot(b.x - a.x, b.y - a.y);
  }
  std::vector<std::vector<std::pair<int, double>>> shortcuts(static_cast<size_t>(n));
  for (const LoopClosure& c : closures)
    if (c.enabled && !c.partial && c.from < n && c.to < n) {
      shortcuts[static_cast<size_t>(c.from)].push_back({c.to, kClosureUncertainty});
      shortcuts[static_cast<size_t>(c.to)].push_back({c.from, kClosureUncertainty});
    }
  std::vector<double> travelled(static_cast<size_t>(n), std::numeric_limits<double>::infinity());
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
      relax(s.first, s.second / std::max(options_.growth_xy, 1e-6));
  }

  // Candidate submaps: complete, far enough back along the path, near the scan
  // (within what its laser reaches of one of their nodes).
  const LoopNode& node = nodes[static_cast<size_t>(j)];
  const std::vector<Point2D> points =
      scanPointsWithin(*node.scan, options_.max_range, kSearchSpacing);
  if (points.size() < 10)
    return found;
  double reach = 0.0;
  for (const Point2D& p : points)
    reach = std::max(reach, std::hypot(p.x - node.scan->origin_x, p.y - node.scan->origin_y));
  struct Candidate {
    int submap;
    double distance, uncertain;  // m to the nearest node; m of path without a tie
  };
  std::vector<Candidate> candidates;
  const int size = std::max(1, options_.submap_size);
  for (int s = 0; (s + 1) * size <= n; ++s) {
    const int first = s * size, last = first + size - 1;
    if (along[static_cast<size_t>(j)] - along[static_cast<size_t>(last)] < options_.min_travel)
      continue;
    double nearest = std::numeric_limits<double>::infinity();
    double uncertain = std::numeric_limits<double>::infinity();
    for (int i = first; i <= last; ++i) {
      const Pose2D& p = nodes[static_cast<size_t>(i)].pose;
      nearest = std::min(nearest, std::hypot(p.x - node.pose.x, p.y - node.pose.y));
      uncertain = std::min(uncertain, travelled[static_cast<size_t>(i)]);
    }
    const double window = std::clamp(options_.min_xy + options_.growth_xy * uncertain,
                                     options_.min_xy, options_.max_xy);
    if (nearest <= window + reach)
      candidates.push_back({s, nearest, uncertain});
  }
  std::sort(candidates.begin(), candidates.end(),
            [](const Candidate& a, const Candidate& b) { return a.distance < b.distance; });
  if (static_cast<int>(candidates.size()) > options_.max_candidates)
    candidates.resize(static_cast<size_t>(options_.max_candidates));

  for (const Candidate& c : candidates) {
    ++stats->candidates;
    const Cached& sub = submap(nodes, c.submap, stats);
    const int anchor = c.submap * size;
    WindowSearch w;
    w.centre = nodes[static_cast<size_t>(anchor)].pose.between(node.pose);
    w.xy = std::clamp(options_.min_xy + options_.growth_xy * c.uncertain, options_.min_xy,
                      options_.max_xy);
    w.theta = std::clamp(options_.min_theta + options_.growth_theta * c.uncertain,
                         options_.min_theta, options_.max_theta);
    w.min_score = options_.min_score;
    // An optimum on the window's edge may be the slope of one outside it: the
    // window is widened (the drift was more than the growth allowed for), up to
    // its largest; an optimum still on the edge then is refused.
    WindowMatch best = searchWindow(*sub.match, points, w);
    auto onEdge = [&](const WindowMatch& m) {
      return std::abs(m.pose.x - w.centre.x) > kEdge * w.xy ||
             std::abs(m.pose.y - w.centre.y) > kEdge * w.xy ||
             std::abs(normalizeAngle(m.pose.theta - w.centre.theta)) > kEdge * w.theta;
    };
    while (best.found && onEdge(best) && (w.xy < options_.max_xy || w.theta < options_.max_theta)) {
      w.xy = std::min(options_.max_xy, 2.0 * w.xy);
      w.theta = std::min(options_.max_theta, 2.0 * w.theta);
      best = searchWindow(*sub.match, points, w);
    }
    if (!best.found) {
      ++stats->rejected_score;
      continue;
    }
    if (onEdge(best)) {
      ++stats->rejected_edge;
      continue;
    }
    // Refine below the search grid's cell and step on the submap itself.
    ScanMatcherOptions refine;
    refine.sigma_xy = resolution_ * 0.5;
    refine.sigma_theta = 0.005;
    refine.max_iterations = 200;
    refine.failures_before_halving = 20;
    refine.max_halvings = 3;
    refine.coarse_halvings = 0;
    Rng rng(mixSeed(static_cast<uint64_t>(j) * 7919 + static_cast<uint64_t>(c.submap)));
    const MatchResult m = matchScan(sub.grids.field, points, best.pose, refine, &rng, nullptr);
    // Overlap: the share of the scan's points in cells the submap's rays reached.
    int known = 0;
    const double inv = 1.0 / resolution_;
    for (const Point2D& p : points) {
      const Point2D q = m.pose.transform(p);
      known += sub.grids.reach.visits(static_cast<int>(std::floor(q.x * inv)),
                                      static_cast<int>(std::floor(q.y * inv))) > 0;
    }
    const double overlap = static_cast<double>(known) / static_cast<double>(points.size());
    if (overlap < options_.min_overlap) {
      ++stats->rejected_overlap;
      continue;
    }
    // Another pose that fits nearly as well, away from this one and with a
    // valley between them: aliasing (two alike rooms, a corridor's repeated
    // doors). A second pose on the same ridge is not another place: the match
    // is only weak that way, as its information says (checked below).
    WindowSearch second = w;
    second.min_score = options_.ambiguity * best.score;
    second.exclude = best.pose;
    second.exclude_xy = std::max(kExcludeXy, 3.0 * resolution_);
    second.exclude_theta = kExcludeTheta;
    const WindowMatch other = searchWindow(*sub.match, points, second);
    if (other.found) {
      const Pose2D mid(0.5 * (best.pose.x + other.pose.x), 0.5 * (best.pose.y + other.pose.y),
                       best.pose.theta + 0.5 * normalizeAngle(other.pose.theta - best.pose.theta));
      if (scoreAt(*sub.match, points, mid) < kValley * other.score) {
        ++stats->rejected_ambiguous;
        continue;
      }
    }
    LoopClosure closure;
    closure.from = anchor;
    closure.to = j;
    closure.measurement = m.pose;
    closure.score = best.score;
    closure.overlap = overlap;
    const double fit_weight = static_cast<double>(points.size()) / options_.match_temperature;
    closure.information = boundedInformation(
        toMatrix(matchHessian(sub.grids.field, points, m.pose, fit_weight, nullptr)),
        kMinInformation, kMaxInformation);
    // A scan that pins its pose in no direction at all ties nothing: refused.
    // One pinned across but not along (a corridor) ties only across and in
    // heading: the weak direction's information is dropped to the floor.
    const Eigen::SelfAdjointEigenSolver<Eigen::Matrix2d> plane(
        closure.information.topLeftCorner<2, 2>());
    if (plane.eigenvalues()[1] < kMinClosureInformation) {
      ++stats->rejected_ambiguous;
      continue;
    }
    if (plane.eigenvalues()[0] < kMinClosureInformation) {
      Eigen::Matrix3d basis = Eigen::Matrix3d::Identity();  // columns: weak, strong, theta
      basis.topLeftCorner<2, 2>() = plane.eigenvectors();
      Eigen::Matrix3d rotated = basis.transpose() * closure.information * basis;
      rotated.row(0).setZero();
      rotated.col(0).setZero();
      rotated(0, 0) = kMinInformation;
      closure.information = basis * rotated * basis.transpose();
      // Along its weak direction the match says nothing, and a corridor's chain of
      // scan matches is weak that way too: even a floor of information there
      // would pull the graph to an arbitrary point of the ridge. It is given the
      // graph's own guess there instead.
      const Eigen::Vector2d weak = plane.eigenvectors().col(0);
      const Pose2D guess = nodes[static_cast<size_t>(anchor)].pose.between(node.pose);
      const double off = weak.dot(Eigen::Vector2d(guess.x - m.pose.x, guess.y - m.pose.y));
      closure.measurement.x += off * weak.x();
      closure.measurement.y += off * weak.y();
      closure.partial = true;
      ++stats->partial;
    }
    found.push_back(closure);
  }
  // Closures of this scan to several submaps say where it is; one that moves it
  // otherwise than the others is a false one (the submaps' own poses agree to
  // within what the filter keeps). The one that moves it least is trusted.
  if (found.size() > 1) {
    auto correction = [&](const LoopClosure& c) {
      return node.pose.between(nodes[static_cast<size_t>(c.from)].pose.compose(c.measurement));
    };
    // Full closures first: a partial one's correction along its corridor is
    // arbitrary, so it is compared in heading only.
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
        ++stats->rejected_disagree;
    }
    found.swap(agreeing);
  }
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
