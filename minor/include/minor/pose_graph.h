// A 2D pose graph: poses of the best particle at filter updates, tied by the
// filter's own matches (sequential edges) and by loop closures, optimised with
// Ceres (sparse Cholesky, a robust loss on the closures).
#pragma once

#include <vector>

#include <Eigen/Core>

#include "minor/pose2d.h"

namespace minor {

struct PoseGraphEdge {
  enum class Kind { kSequential, kClosure };
  int from = 0, to = 0;  // node indices
  Pose2D measurement;    // the pose of `to` in the frame of `from`
  /// Information (inverse covariance) of the measurement's (x, y, theta), in
  /// the frame of `from`.
  Eigen::Matrix3d information = Eigen::Matrix3d::Identity();
  Kind kind = Kind::kSequential;
  bool enabled = true;
};

struct OptimizeOptions {
  /// Huber loss on closure edges, in standard deviations of the whitened residual:
  /// a closure farther off than this pulls with constant, not growing, force.
  double closure_loss_scale = 3.0;
  int max_iterations = 100;
};

struct OptimizeResult {
  bool ok = false;  // the solver ran and reached a usable solution
  int iterations = 0;
  double initial_cost = 0.0, final_cost = 0.0;
};

class PoseGraph {
 public:
  /// Adds a node at `estimate` and returns its index.
  int addNode(const Pose2D& estimate);
  void addEdge(const PoseGraphEdge& edge);

  size_t nodeCount() const { return poses_.size(); }
  const std::vector<Pose2D>& poses() const { return poses_; }
  std::vector<PoseGraphEdge>& edges() { return edges_; }
  const std::vector<PoseGraphEdge>& edges() const { return edges_; }

  /// Moves every node but the first, which holds the map frame, to the poses
  /// that best agree with the enabled edges.
  OptimizeResult optimize(const OptimizeOptions& options);

  /// The whitened residual of an edge at the current poses: its Mahalanobis
  /// distance, about 1.7 on average for an edge that agrees (3 dimensions).
  double residual(const PoseGraphEdge& edge) const;

 private:
  std::vector<Pose2D> poses_;
  std::vector<PoseGraphEdge> edges_;
};

/// The relative pose error of `edge` for nodes at `a` and `b`, in a's frame:
/// (R_a^T (t_b - t_a) - z_t, wrap(theta_b - theta_a - z_theta)).
Eigen::Vector3d relativeError(const Pose2D& a, const Pose2D& b, const Pose2D& measurement);

/// The nearest positive-definite information matrix with eigenvalues in
/// [min_eigen, max_eigen] (a numerical Hessian can be indefinite or flat).
Eigen::Matrix3d boundedInformation(const Eigen::Matrix3d& h, double min_eigen, double max_eigen);

}  // namespace minor
