// The contact force from the residual: r = tau_ext = J_k(s)^T F in steady state.
#include <cmath>

#include <Eigen/Dense>

#include "robosolve/core/linalg.hpp"
#include "robosolve/problems/collision/collision.hpp"

namespace robosolve::collision {

namespace {

double rankTolerance(const Eigen::MatrixXd& X) { return core::defaultRankTolerance(core::largestSingularValue(X)); }

/// R(phi): x along the link, y along its normal.
Eigen::Matrix2d planarRotation(double phi) {
  Eigen::Matrix2d R;
  R << std::cos(phi), -std::sin(phi), std::sin(phi), std::cos(phi);
  return R;
}

}  // namespace

// F = (J^T)^# r: the minimum-norm force that explains r; rank J^T < rows leaves F along the null space unknown.
ForceEstimate estimateAtPoint(const Eigen::MatrixXd& J, const Eigen::MatrixXd& R, const Eigen::VectorXd& r) {
  ForceEstimate e;
  e.J = J;
  const Eigen::MatrixXd JT = J.transpose();
  const core::Pinv p = core::pseudoInverse(JT, rankTolerance(JT));
  e.rank = p.rank;
  e.F = p.pinv * r;
  e.Flink = R.transpose() * e.F;
  e.fitError = (JT * e.F - r).stableNorm();
  return e;
}

ForceEstimate estimateAtDistance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double s, double phi,
                                 const Eigen::VectorXd& r) {
  ForceEstimate e = estimateAtPoint(A + s * B, planarRotation(phi), r);
  e.at = s;
  return e;
}

std::vector<ForceEstimate> estimateWithUnknownDistance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double phi,
                                                       double length, const Eigen::VectorXd& r) {
  const Eigen::Index n = A.cols();
  const Eigen::Vector2d normal(-std::sin(phi), std::cos(phi));
  // B's columns are a_j n(phi): B^T F = a (n . F), so (A + s B)^T F = A^T F + a z with z = s (n . F).
  Eigen::MatrixXd G(n, 3);
  G.leftCols(2) = A.transpose();
  G.col(2) = B.transpose() * normal;
  const core::Pinv p = core::pseudoInverse(G, rankTolerance(G));
  if (p.rank < 3) return {};
  const Eigen::Vector3d x = p.pinv * r;
  const Eigen::Vector2d F = x.head<2>();
  const double w = normal.dot(F);
  if (std::fabs(w) <= 1e-9 * std::max(1.0, F.norm())) return {};  // F along the link: s is not seen by r
  ForceEstimate e = estimateAtDistance(A, B, x[2] / w, phi, r);
  e.onLink = e.at >= -1e-9 * std::max(1.0, length) && e.at <= length * (1 + 1e-9) + 1e-9;
  return {e};
}

}  // namespace robosolve::collision
