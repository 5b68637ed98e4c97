#include "minor/scan_matcher.h"

#include <algorithm>
#include <cmath>
#include <limits>

namespace minor {

double MatchPrior::cost(const Pose2D& pose) const {
  // The prior is isotropic in x and y, so the offset need not be rotated into
  // the predicted pose's frame: no trigonometry in the climb's inner loop.
  const double dx = pose.x - mean.x, dy = pose.y - mean.y;
  const double dt = normalizeAngle(pose.theta - mean.theta);
  return 0.5 *
         ((dx * dx + dy * dy) / (sigma_xy * sigma_xy) + dt * dt / (sigma_theta * sigma_theta));
}

namespace {

// What the climb minimises: the fit alone, or the posterior cost with a prior.
struct Objective {
  const MatchPrior* prior;
  double operator()(const Pose2D& pose, const ScanFit& fit) const {
    if (!fit.valid())
      return std::numeric_limits<double>::infinity();
    return prior ? prior->fit_weight * fit.normalized() + prior->cost(pose) : fit.normalized();
  }
};

// The climb's state, carried from the coarse stage into the fine one.
struct Climb {
  Pose2D pose;
  ScanFit fit;
  double cost = 0.0;
  double sigma_xy, sigma_theta;
  int halvings = 0;
  int failures = 0;
  int iterations = 0;
  int improvements = 0;
};

// TinySLAM's random-mutation hill climbing on `score` until `budget` mutations
// have been tried in all or the schedule reaches `last_halving` and then fails a
// whole run (`stop` is true then: the search has converged).
template <typename Score>
bool climb(const Score& score, const Objective& objective, const ScanMatcherOptions& o, int budget,
           int last_halving, Rng* rng, Climb* c) {
  while (c->iterations < budget) {
    Pose2D candidate = c->pose;
    // Alternate translation and rotation mutations: a wild turn would otherwise
    // spoil most good shifts while the rotation sigma is still large.
    const int kind = o.split_mutations ? c->iterations % 3 : 2;
    if (kind != 1) {
      candidate.x += rng->normal(c->sigma_xy);
      candidate.y += rng->normal(c->sigma_xy);
    }
    if (kind != 0)
      candidate.theta = normalizeAngle(candidate.theta + rng->normal(c->sigma_theta));
    const ScanFit fit = score(candidate);
    const double cost = objective(candidate, fit);
    ++c->iterations;
    if (cost < c->cost) {
      c->pose = candidate;  // best = current, as the report's Algorithm 4 intends
      c->fit = fit;
      c->cost = cost;
      ++c->improvements;
      c->failures = 0;
      continue;
    }
    if (o.failures_before_halving <= 0 || ++c->failures < o.failures_before_halving)
      continue;
    c->failures = 0;
    if (c->halvings >= last_halving)
      return true;
    c->sigma_xy *= 0.5;
    c->sigma_theta *= 0.5;
    ++c->halvings;
  }
  return false;
}

}  // namespace

MatchResult matchScan(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                      const Pose2D& start, const ScanMatcherOptions& options, Rng* rng,
                      const MatchPrior* prior) {
  const Objective objective{prior};
  MatchResult result;
  result.pose = start;
  result.fit = scoreScan(grid, points, start);
  result.cost = objective(start, result.fit);
  if (!result.fit.valid())
    return result;

  Climb c;
  c.pose = start;
  c.sigma_xy = options.sigma_xy;
  c.sigma_theta = options.sigma_theta;
  const int coarse_halvings = std::min(options.coarse_halvings, options.max_halvings);
  if (coarse_halvings > 0 && options.coarse_iterations > 0) {
    // Coarse stage: the first levels of the schedule climb the dilated map,
    // whose wide basin pulls in starts a few cells off.
    const int stride = std::max(1, options.coarse_point_stride);
    auto coarse = [&](const Pose2D& p) { return scoreScanCoarse(grid, points, p, stride); };
    c.fit = coarse(start);
    c.cost = objective(start, c.fit);
    climb(coarse, objective, options, std::min(options.coarse_iterations, options.max_iterations),
          coarse_halvings - 1, rng, &c);
    c.halvings = coarse_halvings;
    c.sigma_xy = options.sigma_xy / (1 << coarse_halvings);
    c.sigma_theta = options.sigma_theta / (1 << coarse_halvings);
    c.failures = 0;
    c.fit = scoreScan(grid, points, c.pose);
    c.cost = objective(c.pose, c.fit);
    // Never end worse than the start.
    if (!(c.cost < result.cost)) {
      c.pose = start;
      c.fit = result.fit;
      c.cost = result.cost;
    }
  } else {
    c.fit = result.fit;
    c.cost = result.cost;
  }
  auto fine = [&](const Pose2D& p) { return scoreScan(grid, points, p); };
  climb(fine, objective, options, options.max_iterations, options.max_halvings, rng, &c);
  result.pose = c.pose;
  result.fit = c.fit;
  result.cost = c.cost;
  result.iterations = c.iterations;
  result.improvements = c.improvements;
  return result;
}

std::array<double, 9> matchHessian(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                                   const Pose2D& pose, double fit_weight, const MatchPrior* prior,
                                   double step_theta, double step_xy) {
  const double xy = step_xy > 0.0 ? step_xy : grid.resolution();
  const double h[3] = {xy, xy, step_theta};
  auto cost = [&](const double d[3]) {
    const Pose2D p(pose.x + d[0], pose.y + d[1], normalizeAngle(pose.theta + d[2]));
    const ScanFit fit = scoreScan(grid, points, p);
    return fit_weight * fit.normalized() + (prior ? prior->cost(p) : 0.0);
  };
  const double zero[3] = {0, 0, 0};
  const double f0 = cost(zero);
  std::array<double, 9> out{};
  for (int i = 0; i < 3; ++i) {
    double plus[3] = {0, 0, 0}, minus[3] = {0, 0, 0};
    plus[i] = h[i];
    minus[i] = -h[i];
    out[i * 3 + i] = (cost(plus) - 2.0 * f0 + cost(minus)) / (h[i] * h[i]);
  }
  for (int i = 0; i < 3; ++i)
    for (int j = i + 1; j < 3; ++j) {
      double pp[3] = {0, 0, 0}, mm[3] = {0, 0, 0}, pm[3] = {0, 0, 0}, mp[3] = {0, 0, 0};
      pp[i] = h[i], pp[j] = h[j];
      mm[i] = -h[i], mm[j] = -h[j];
      pm[i] = h[i], pm[j] = -h[j];
      mp[i] = -h[i], mp[j] = h[j];
      out[i * 3 + j] = out[j * 3 + i] =
          (cost(pp) + cost(mm) - cost(pm) - cost(mp)) / (4.0 * h[i] * h[j]);
    }
  return out;
}

std::array<double, 9> matchSecantInformation(const OccupancyGrid& grid,
                                             const std::vector<Point2D>& points, const Pose2D& pose,
                                             double fit_weight, double step) {
  std::array<double, 9> out{};
  if (points.empty())
    return out;
  const double h = step > 0.0 ? step : grid.resolution();
  // The heading's step moves a point 1 m away by h.
  const double steps[3] = {h, h, h};  // m, m, rad
  const double c = std::cos(pose.theta), s = std::sin(pose.theta);
  // Pose displacements: the three axes and their pairwise sums and differences.
  // Q(d), the mean squared change of a point's value when the pose moves by +-d,
  // is d^T M d for a map whose values rise linearly away from each wall
  // (k |d . n| per point), so M follows from Q by polarisation. At the bottom
  // of a V both one-sided changes are large across the wall and small along it.
  double q_axis[3] = {0, 0, 0}, q_sum[3][3] = {}, q_diff[3][3] = {};
  for (const Point2D& p : points) {
    const double rx = c * p.x - s * p.y, ry = s * p.x + c * p.y;
    const double x = pose.x + rx, y = pose.y + ry;
    const double v0 = interpolatedValue(grid, x, y);
    // A displacement (dx, dy, dtheta) moves the point by (dx - ry dt, dy + rx dt).
    auto q = [&](const double d[3]) {
      const double mx = d[0] - ry * d[2], my = d[1] + rx * d[2];
      const double a = interpolatedValue(grid, x + mx, y + my) - v0;
      const double b = interpolatedValue(grid, x - mx, y - my) - v0;
      return 0.5 * (a * a + b * b);
    };
    for (int i = 0; i < 3; ++i) {
      double d[3] = {0, 0, 0};
      d[i] = steps[i];
      q_axis[i] += q(d);
      for (int j = i + 1; j < 3; ++j) {
        double dp[3] = {0, 0, 0}, dm[3] = {0, 0, 0};
        dp[i] = dm[i] = steps[i];
        dp[j] = steps[j];
        dm[j] = -steps[j];
        q_sum[i][j] += q(dp);
        q_diff[i][j] += q(dm);
      }
    }
  }
  const double scale = fit_weight / static_cast<double>(points.size());
  for (int i = 0; i < 3; ++i) {
    out[i * 3 + i] = scale * q_axis[i] / (steps[i] * steps[i]);
    for (int j = i + 1; j < 3; ++j)
      out[i * 3 + j] = out[j * 3 + i] =
          scale * (q_sum[i][j] - q_diff[i][j]) / (4.0 * steps[i] * steps[j]);
  }
  return out;
}

}  // namespace minor
