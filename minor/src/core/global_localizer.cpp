#include "minor/global_localizer.h"

#include <algorithm>
#include <cmath>
#include <unordered_set>

#include "minor/rng.h"
#include "minor/scan_matcher.h"
#include "minor/sensor_model.h"

namespace minor {

namespace {

constexpr int kCoarseLevels = 7;  // blocks of up to 64 coarse cells
constexpr int kFineLevels = 3;
constexpr double kUnknownFit = 0.5;  // the fit score of points on never-seen cells

}  // namespace

const char* toString(GlobalResult::Status status) {
  switch (status) {
    case GlobalResult::Status::kFound:
      return "found";
    case GlobalResult::Status::kAmbiguous:
      return "ambiguous";
    case GlobalResult::Status::kNoMatch:
      return "no match";
    case GlobalResult::Status::kNoData:
      return "no data";
  }
  return "?";
}

OccupancyGrid downsampleDarkest(const OccupancyGrid& grid, int factor) {
  factor = std::max(1, factor);
  OccupancyGrid out(grid.resolution() * factor);
  int x0, y0, x1, y1;
  if (!grid.bounds(&x0, &y0, &x1, &y1))
    return out;
  auto down = [&](int c) { return c >= 0 ? c / factor : -((-c + factor - 1) / factor); };
  for (int y = y0; y <= y1; ++y)
    for (int x = x0; x <= x1; ++x) {
      if (!grid.observed(x, y))
        continue;
      const int cx = down(x), cy = down(y);
      const bool seen = out.observed(cx, cy);
      uint16_t* cell = out.mutableCell(cx, cy);
      *cell = seen ? std::min(*cell, grid.value(x, y)) : grid.value(x, y);
    }
  return out;
}

// What every search reads and nobody writes: shared by the jobs.
struct GlobalSearchContext {
  GlobalSearchContext(const OccupancyGrid& m, const GlobalLocalizerOptions& o)
      : map(m), options(o) {}
  const OccupancyGrid& map;
  GlobalLocalizerOptions options;
  OccupancyGrid coarse_grid;
  std::unique_ptr<MatchGrid> coarse, fine;
  double min_x = 0, min_y = 0, max_x = 0, max_y = 0;  // the map's bounds, m
};

GlobalLocalizer::GlobalLocalizer(const OccupancyGrid& map, const GlobalLocalizerOptions& options)
    : options_(options) {
  auto c = std::make_shared<GlobalSearchContext>(map, options);
  const int factor =
      std::max(1, static_cast<int>(std::lround(options_.search_resolution / map.resolution())));
  c->coarse_grid = downsampleDarkest(map, factor);
  c->coarse = std::make_unique<MatchGrid>(c->coarse_grid, kCoarseLevels);
  c->fine = std::make_unique<MatchGrid>(map, kFineLevels);
  int x0, y0, x1, y1;
  if (map.bounds(&x0, &y0, &x1, &y1)) {
    c->min_x = x0 * map.resolution();
    c->min_y = y0 * map.resolution();
    c->max_x = (x1 + 1) * map.resolution();
    c->max_y = (y1 + 1) * map.resolution();
  }
  context_ = std::move(c);
}

GlobalLocalizer::~GlobalLocalizer() = default;

void GlobalLocalizer::addScan(const std::vector<Point2D>& hits, const Pose2D& odom) {
  if (hits.empty())
    return;
  if (!window_.empty()) {
    const Pose2D d = window_.back().odom.between(odom);
    if (std::hypot(d.x, d.y) < options_.window_spacing &&
        std::abs(d.theta) < options_.window_spacing)
      return;
  }
  window_.push_back({odom, hits});
  while (static_cast<int>(window_.size()) > std::max(1, options_.window_scans))
    window_.pop_front();
}

void GlobalLocalizer::clearScans() {
  window_.clear();
}

std::vector<Point2D> GlobalLocalizer::joinedPoints(int scans) const {
  std::vector<Point2D> out;
  if (window_.empty())
    return out;
  const Pose2D newest = window_.back().odom;
  const double r2 = options_.max_range * options_.max_range;
  const double cell = std::max(options_.point_spacing, 1e-3);
  // One point per cell of `point_spacing`: the joined scans overlap, and the
  // search's cost grows with its points.
  std::unordered_set<long long> taken;
  int joined = 0;
  for (auto it = window_.rbegin(); it != window_.rend(); ++it) {
    if (scans > 0 && joined++ >= scans)
      break;
    const Pose2D rel = newest.between(it->odom);
    for (const Point2D& h : it->hits) {
      const Point2D p = rel.transform(h);
      if (p.x * p.x + p.y * p.y > r2)
        continue;
      const long long key = (static_cast<long long>(std::floor(p.x / cell)) << 32) ^
                            (static_cast<long long>(std::floor(p.y / cell)) & 0xffffffffLL);
      if (taken.insert(key).second)
        out.push_back(p);
    }
  }
  if (static_cast<int>(out.size()) > options_.max_points && options_.max_points > 0) {
    // An even thinning keeps the scan's shape.
    std::vector<Point2D> thin;
    const double step = static_cast<double>(out.size()) / options_.max_points;
    for (int k = 0; k < options_.max_points; ++k)
      thin.push_back(out[static_cast<size_t>(k * step)]);
    out.swap(thin);
  }
  return out;
}

GlobalSearchJob GlobalLocalizer::job(bool newest_alone) const {
  GlobalSearchJob j;
  j.context_ = context_;
  j.points_ = joinedPoints();
  j.scans_ = static_cast<int>(window_.size());
  if (newest_alone && j.scans_ > 1)
    j.newest_points_ = joinedPoints(1);
  if (!window_.empty())
    j.odom_ = window_.back().odom;
  return j;
}

GlobalResult GlobalSearchJob::run() const {
  GlobalResult joined = runOn(points_, scans_);
  if (joined.status != GlobalResult::Status::kNoMatch || newest_points_.empty())
    return joined;
  GlobalResult alone = runOn(newest_points_, 1);
  alone.evaluated += joined.evaluated;
  return alone.status == GlobalResult::Status::kNoMatch ? joined : alone;
}

GlobalResult GlobalSearchJob::runOn(const std::vector<Point2D>& points, int scans) const {
  GlobalResult result;
  result.odom = odom_;
  result.points = static_cast<int>(points.size());
  result.scans = scans;
  if (points.empty() || !context_)
    return result;
  const GlobalSearchContext& ctx = *context_;
  const GlobalLocalizerOptions& options = ctx.options;
  WindowSearch w;
  w.centre = Pose2D(0.5 * (ctx.min_x + ctx.max_x), 0.5 * (ctx.min_y + ctx.max_y), 0.0);
  w.xy = 0.5 * std::max(ctx.max_x - ctx.min_x, ctx.max_y - ctx.min_y);
  w.theta = kPi;
  w.min_score = options.min_score;
  const WindowMatch best = searchWindow(*ctx.coarse, points, w);
  result.evaluated += best.evaluated;
  if (!best.found) {
    result.status = GlobalResult::Status::kNoMatch;
    return result;
  }
  result.coarse_best = best.score;
  // The coarse grid finds candidates; the map's own cells judge them. Every
  // place clearly apart from those found already (in position or in heading)
  // that scores near the best on the coarse grid is one.
  std::vector<Pose2D> candidates = {best.pose};
  std::vector<double> coarse_scores = {best.score};
  for (int k = 1; k < options.candidates; ++k) {
    WindowSearch other = w;
    other.min_score = std::max(options.min_score, options.candidate_ratio * best.score);
    other.exclude_also = candidates;
    other.exclude_xy = options.distinct_xy;
    other.exclude_theta = options.distinct_theta;
    const WindowMatch m = searchWindow(*ctx.coarse, points, other);
    result.evaluated += m.evaluated;
    if (!m.found)
      break;
    candidates.push_back(m.pose);
    coarse_scores.push_back(m.score);
  }
  if (coarse_scores.size() > 1)
    result.coarse_second = coarse_scores[1];
  ScanMatcherOptions refine;
  refine.sigma_xy = ctx.map.resolution() * 0.5;
  refine.sigma_theta = 0.005;
  refine.max_iterations = 300;
  refine.failures_before_halving = 20;
  refine.max_halvings = 3;
  refine.coarse_halvings = 0;
  for (size_t k = 0; k < candidates.size(); ++k) {
    WindowSearch fine;
    fine.centre = candidates[k];
    fine.xy = 1.5 * ctx.coarse->resolution();
    fine.theta = 0.03;
    fine.min_score = -1.0;
    const WindowMatch f = searchWindow(*ctx.fine, points, fine);
    result.evaluated += f.evaluated;
    Rng rng(mixSeed(static_cast<uint64_t>(points.size() + k)));
    const MatchResult m =
        matchScan(ctx.map, points, f.found ? f.pose : candidates[k], refine, &rng);
    // Judged by the matcher's own fit, which tells free space (a point where
    // the map saw through) from unknown: a wrong place puts points in rooms.
    result.candidates.push_back(
        {m.pose, coarse_scores[k], 1.0 - scoreScan(ctx.map, points, m.pose).normalized()});
  }
  std::vector<GlobalCandidate>& refined = result.candidates;
  // Two places alike already on the coarse grid: the scans do not tell them
  // apart (two alike rooms, a long corridor), whatever the refinement says.
  if (candidates.size() > 1 && coarse_scores[1] >= options.coarse_ambiguity * best.score) {
    result.status = GlobalResult::Status::kAmbiguous;
    result.score = best.score;
    result.pose = refined[0].pose;
    result.second = refined[1].pose;
    result.second_score = coarse_scores[1];
    std::stable_sort(
        refined.begin(), refined.end(),
        [](const GlobalCandidate& a, const GlobalCandidate& b) { return a.fit > b.fit; });
    return result;
  }
  std::stable_sort(
      refined.begin(), refined.end(),
      [](const GlobalCandidate& a, const GlobalCandidate& b) { return a.fit > b.fit; });
  result.pose = refined[0].pose;
  result.score = refined[0].fit;
  if (result.score < options.min_fine_score) {
    result.status = GlobalResult::Status::kNoMatch;
    return result;
  }
  for (size_t k = 1; k < refined.size(); ++k) {
    const Pose2D& p = refined[k].pose;
    const bool apart =
        std::hypot(p.x - result.pose.x, p.y - result.pose.y) >= options.distinct_xy ||
        std::abs(normalizeAngle(p.theta - result.pose.theta)) >= options.distinct_theta;
    // Nearly as good, counted above what a scan lying wholly in unknown space
    // would score (0.5): that much any pose gets for nothing.
    if (apart && refined[k].fit - kUnknownFit >= options.ambiguity * (result.score - kUnknownFit)) {
      result.status = GlobalResult::Status::kAmbiguous;
      result.second = p;
      result.second_score = refined[k].fit;
      return result;
    }
  }
  result.status = GlobalResult::Status::kFound;
  return result;
}

}  // namespace minor
