// Random-mutation hill climbing over the sensor model (report Algorithm 4).
#pragma once

#include <array>
#include <vector>

#include "minor/occupancy_grid.h"
#include "minor/pose2d.h"
#include "minor/rng.h"
#include "minor/sensor_model.h"

namespace minor {

struct ScanMatcherOptions {
  double sigma_xy = 0.045;                  // m, std of translation mutations
  double sigma_theta = 20.0 * kPi / 180.0;  // rad, std of rotation mutations
  int max_iterations = 1000;                // mutations tried per search
  /// TinySLAM's refinement: after this many failed mutations in a row the sigmas
  /// are halved (0 disables refinement).
  int failures_before_halving = 50;
  /// The search ends early after this many halvings followed by a failed run.
  int max_halvings = 4;
  /// Coarse-to-fine: the first `coarse_halvings` levels of the schedule score on
  /// the grid's coarse (dilated) level, for at most `coarse_iterations` mutations
  /// of the max_iterations budget, with every `coarse_point_stride`-th point.
  int coarse_halvings = 3;
  int coarse_iterations = 300;
  int coarse_point_stride = 2;
  /// Mutate translation, rotation and both in turn instead of always both.
  bool split_mutations = true;
};

/// What the particle filter knows before looking at the scan: the odometry's
/// prediction and its spread. With a prior the climb maximises the posterior,
/// fit_weight * fit + prior, instead of the fit alone, so that a scan which
/// fits about equally well anywhere (the robot turned to face unmapped space)
/// stays where odometry puts it rather than wherever the noise is lowest.
struct MatchPrior {
  Pose2D mean;
  double sigma_xy = 0.1;     // m
  double sigma_theta = 0.1;  // rad
  /// Negative log-likelihood per unit of normalised fit (points / temperature).
  double fit_weight = 1.0;

  /// -log prior of `pose`, up to a constant.
  double cost(const Pose2D& pose) const;
};

struct MatchResult {
  Pose2D pose;
  ScanFit fit;
  int iterations = 0;  // mutations evaluated
  int improvements = 0;
  /// fit_weight * normalised fit + prior cost at `pose` (with a prior), else
  /// the normalised fit.
  double cost = 0.0;
};

/// Climbs from `start`: each mutation is a Gaussian step around the best pose so
/// far, kept only when it fits better (best = current, the report's intent), or
/// with a `prior`, when it lowers the posterior cost.
MatchResult matchScan(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                      const Pose2D& start, const ScanMatcherOptions& options, Rng* rng,
                      const MatchPrior* prior = nullptr);

/// How sharply the scan pins the pose: the Hessian (row-major 3x3, in x, y,
/// theta of the map frame) of the match cost, fit_weight * normalised fit plus
/// the prior's cost if there is one, by central differences of `step_xy` (0:
/// one cell) and `step_theta`. An information matrix for a pose graph, once
/// made positive. Only meaningful at the bottom of the match's valley: TinySLAM's
/// V-shaped holes are straight on their flanks, so a few centimetres off the
/// curvature across a wall, and with it the heading's, nearly vanishes.
std::array<double, 9> matchHessian(const OccupancyGrid& grid, const std::vector<Point2D>& points,
                                   const Pose2D& pose, double fit_weight, const MatchPrior* prior,
                                   double step_theta = 0.01, double step_xy = 0.0);

/// How the scan's end points pin the pose, from how their map values change when
/// the pose moves: Q(d), the mean over points of the squared one-sided change of a
/// point's value for a displacement +-d of (x, y, theta), is d^T M d when the
/// values rise linearly away from each wall; M (row-major 3x3, times fit_weight)
/// follows by polarisation over the axes, their sums and differences, with steps
/// of `step` (0: one cell) in x and y and step / 1 m in heading. Unlike
/// matchHessian, whose finite differences of the saturating V-shaped holes are
/// not rotation-covariant (a featureless corridor at 0.5 rad across the grid
/// measured 365 along against 539 across), its weakest direction is along a
/// corridor whichever way the corridor runs.
std::array<double, 9> matchSecantInformation(const OccupancyGrid& grid,
                                             const std::vector<Point2D>& points, const Pose2D& pose,
                                             double fit_weight, double step = 0.0);

}  // namespace minor
