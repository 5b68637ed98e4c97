#include "minor/pose_graph.h"

#include <cmath>
#include <memory>

#include <ceres/ceres.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

namespace minor {

namespace {

template <typename T>
T wrap(const T& a) {
  // Into [-pi, pi): Jets have floor, so this differentiates.
  using std::floor;
  return a - T(2.0 * kPi) * floor((a + T(kPi)) / T(2.0 * kPi));
}

// The error of one edge, whitened by the square root of its information.
class RelativePoseCost {
 public:
  RelativePoseCost(const Pose2D& z, const Eigen::Matrix3d& information)
      : z_(z), sqrt_info_(information.llt().matrixU()) {}

  template <typename T>
  bool operator()(const T* a, const T* b, T* residual) const {
    using std::cos;
    using std::sin;
    const T c = cos(a[2]), s = sin(a[2]);
    const T dx = b[0] - a[0], dy = b[1] - a[1];
    const T e[3] = {c * dx + s * dy - T(z_.x), -s * dx + c * dy - T(z_.y),
                    wrap(b[2] - a[2] - T(z_.theta))};
    for (int r = 0; r < 3; ++r)
      residual[r] =
          T(sqrt_info_(r, 0)) * e[0] + T(sqrt_info_(r, 1)) * e[1] + T(sqrt_info_(r, 2)) * e[2];
    return true;
  }

 private:
  Pose2D z_;
  Eigen::Matrix3d sqrt_info_;  // upper triangular U with U^T U = information
};

ceres::LinearSolverType sparseSolver(ceres::SparseLinearAlgebraLibraryType* library) {
  for (auto lib : {ceres::SUITE_SPARSE, ceres::EIGEN_SPARSE, ceres::CX_SPARSE}) {
    if (ceres::IsSparseLinearAlgebraLibraryTypeAvailable(lib)) {
      *library = lib;
      return ceres::SPARSE_NORMAL_CHOLESKY;
    }
  }
  return ceres::DENSE_QR;  // no sparse library: slow, but right
}

}  // namespace

Eigen::Vector3d relativeError(const Pose2D& a, const Pose2D& b, const Pose2D& z) {
  const double c = std::cos(a.theta), s = std::sin(a.theta);
  const double dx = b.x - a.x, dy = b.y - a.y;
  return {c * dx + s * dy - z.x, -s * dx + c * dy - z.y,
          normalizeAngle(b.theta - a.theta - z.theta)};
}

Eigen::Matrix3d boundedInformation(const Eigen::Matrix3d& h, double min_eigen, double max_eigen) {
  const Eigen::Matrix3d sym = 0.5 * (h + h.transpose());
  Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d> es(sym);
  Eigen::Vector3d ev = es.eigenvalues();
  for (int i = 0; i < 3; ++i)
    ev[i] = std::min(max_eigen, std::max(min_eigen, std::isfinite(ev[i]) ? ev[i] : min_eigen));
  return es.eigenvectors() * ev.asDiagonal() * es.eigenvectors().transpose();
}

int PoseGraph::addNode(const Pose2D& estimate) {
  poses_.push_back(estimate);
  return static_cast<int>(poses_.size()) - 1;
}

void PoseGraph::addEdge(const PoseGraphEdge& edge) {
  edges_.push_back(edge);
}

double PoseGraph::residual(const PoseGraphEdge& e) const {
  const Eigen::Vector3d r = relativeError(poses_[e.from], poses_[e.to], e.measurement);
  return std::sqrt(std::max(0.0, r.dot(e.information * r)));
}

OptimizeResult PoseGraph::optimize(const OptimizeOptions& options) {
  OptimizeResult result;
  if (poses_.size() < 2)
    return result;
  std::vector<std::array<double, 3>> x(poses_.size());
  for (size_t i = 0; i < poses_.size(); ++i)
    x[i] = {poses_[i].x, poses_[i].y, poses_[i].theta};
  ceres::Problem problem;
  for (const PoseGraphEdge& e : edges_) {
    if (!e.enabled)
      continue;
    auto* cost = new ceres::AutoDiffCostFunction<RelativePoseCost, 3, 3, 3>(
        new RelativePoseCost(e.measurement, e.information));
    ceres::LossFunction* loss = e.kind == PoseGraphEdge::Kind::kClosure
                                    ? new ceres::HuberLoss(options.closure_loss_scale)
                                    : nullptr;
    problem.AddResidualBlock(cost, loss, x[e.from].data(), x[e.to].data());
  }
  if (!problem.HasParameterBlock(x[0].data()))
    return result;
  problem.SetParameterBlockConstant(x[0].data());  // the map frame
  ceres::Solver::Options so;
  so.linear_solver_type = sparseSolver(&so.sparse_linear_algebra_library_type);
  so.max_num_iterations = options.max_iterations;
  so.num_threads = 1;
  so.logging_type = ceres::SILENT;
  ceres::Solver::Summary summary;
  ceres::Solve(so, &problem, &summary);
  result.ok = summary.IsSolutionUsable();
  result.iterations = static_cast<int>(summary.iterations.size());
  result.initial_cost = summary.initial_cost;
  result.final_cost = summary.final_cost;
  if (result.ok)
    for (size_t i = 0; i < poses_.size(); ++i)
      poses_[i] = Pose2D(x[i][0], x[i][1], normalizeAngle(x[i][2]));
  return result;
}

}  // namespace minor
