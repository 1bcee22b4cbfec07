#include "robosolve/core/linalg.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

#include <fmt/format.h>
#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <Eigen/SVD>

namespace robosolve::core {

namespace {

void checkTolerance(double absTol) {
  if (!(absTol >= 0.0) || !std::isfinite(absTol))
    throw std::invalid_argument("rank tolerance must be a finite non-negative number, got " +
                                std::to_string(absTol));
}

/// sum_{sigma_i > absTol} f(sigma_i) v_i u_i^T, with f(sigma) = sigma / (sigma^2 + lambda^2).
Pinv filteredInverse(const Eigen::MatrixXd& A, double lambda, double absTol) {
  checkTolerance(absTol);
  Pinv out;
  out.pinv = Eigen::MatrixXd::Zero(A.cols(), A.rows());
  if (A.size() == 0) return out;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A, Eigen::ComputeThinU | Eigen::ComputeThinV);
  out.singularValues = svd.singularValues();
  const Eigen::Index k = out.singularValues.size();
  Eigen::Index r = 0;
  while (r < k && out.singularValues(r) > absTol) ++r;  // singular values are sorted, descending
  out.rank = static_cast<int>(r);
  if (r == 0) return out;
  // sigma / (sigma^2 + lambda^2) without forming sigma^2 (it overflows for sigma > 1e154, giving 0):
  // 1 / (sigma (1 + (lambda/sigma)^2)) for sigma >= lambda, sigma/lambda^2 / (1 + (sigma/lambda)^2) below.
  Eigen::VectorXd f(r);
  for (Eigen::Index i = 0; i < r; ++i) {
    const double s = out.singularValues(i);
    f(i) = s >= lambda ? 1.0 / (s * (1.0 + (lambda / s) * (lambda / s)))
                       : (s / lambda) / (lambda * (1.0 + (s / lambda) * (s / lambda)));
  }
  out.pinv.noalias() = svd.matrixV().leftCols(r) * f.asDiagonal() * svd.matrixU().leftCols(r).transpose();
  return out;
}

}  // namespace

Pinv pseudoInverse(const Eigen::MatrixXd& A, double absTol) { return filteredInverse(A, 0.0, absTol); }

double defaultRankTolerance(double sigmaMaxReference) { return 1e-9 * std::max(1.0, sigmaMaxReference); }

double largestSingularValue(const Eigen::MatrixXd& A) {
  if (A.size() == 0) return 0.0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  return svd.singularValues()(0);
}

int numericalRank(const Eigen::MatrixXd& A, double absTol) {
  checkTolerance(absTol);
  if (A.size() == 0) return 0;
  const Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  return static_cast<int>((svd.singularValues().array() > absTol).count());
}

Eigen::MatrixXd dampedPseudoInverse(const Eigen::MatrixXd& A, double lambda) {
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    throw std::invalid_argument("damping factor must be a finite non-negative number, got " +
                                std::to_string(lambda));
  if (A.size() == 0) return Eigen::MatrixXd::Zero(A.cols(), A.rows());
  // Scaled by c = max |a_ij| so that A A^T cannot overflow: A^T (A A^T + lambda^2 I)^-1
  // = (1/c) B^T (B B^T + (lambda/c)^2 I)^-1 with B = A / c.
  const double c = A.cwiseAbs().maxCoeff();
  if (!(c > 0.0)) return Eigen::MatrixXd::Zero(A.cols(), A.rows());  // A = 0 (or NaN: no inverse)
  const Eigen::MatrixXd B = A / c;
  Eigen::MatrixXd G = B * B.transpose();
  G.diagonal().array() += (lambda / c) * (lambda / c);
  // (B B^T + mu^2 I) X = B  =>  X^T = B^T (B B^T + mu^2 I)^-1  (G is symmetric)
  return G.ldlt().solve(B).transpose() / c;
}

Pinv truncatedDampedPseudoInverse(const Eigen::MatrixXd& A, double lambda, double absTol) {
  if (!(lambda >= 0.0) || !std::isfinite(lambda))
    throw std::invalid_argument("damping factor must be a finite non-negative number, got " +
                                std::to_string(lambda));
  return filteredInverse(A, lambda, absTol);
}

Eigen::MatrixXd inverseSquareRoot(const Eigen::MatrixXd& W) {
  if (W.rows() != W.cols() || W.size() == 0)
    throw std::invalid_argument("weight matrix must be square and non-empty, got " + std::to_string(W.rows()) +
                                "x" + std::to_string(W.cols()));
  if (!W.allFinite()) throw std::invalid_argument("weight matrix has non-finite entries");
  const double scale = std::max(1.0, W.cwiseAbs().maxCoeff());
  if ((W - W.transpose()).cwiseAbs().maxCoeff() > 1e-12 * scale)
    throw std::invalid_argument("weight matrix is not symmetric");
  const Eigen::MatrixXd Ws = 0.5 * (W + W.transpose());
  const Eigen::LLT<Eigen::MatrixXd> llt(Ws);
  if (llt.info() != Eigen::Success) throw std::invalid_argument("weight matrix is not positive definite");
  // (max L_ii / min L_ii)^2 bounds cond(W) from below: beyond 1e14 no rank in the weighted metric is reliable
  const Eigen::VectorXd l = Eigen::MatrixXd(llt.matrixL()).diagonal();
  const double digits = 2 * (std::log10(l.maxCoeff()) - std::log10(l.minCoeff()));  // of the spread, no overflow
  if (!(digits <= 14))
    throw std::invalid_argument(fmt::format("weight matrix is too ill-conditioned for double precision (its "
                                            "eigenvalues span at least 1e{:.0f}; at most 1e14): rescale the weights",
                                            std::floor(digits)));
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Ws);
  if (eig.info() != Eigen::Success || !(eig.eigenvalues().minCoeff() > 0.0))
    throw std::invalid_argument("weight matrix is not positive definite");
  const Eigen::VectorXd d = eig.eigenvalues().array().rsqrt().matrix();
  return eig.eigenvectors() * d.asDiagonal() * eig.eigenvectors().transpose();
}

Definiteness definiteness(const Eigen::MatrixXd& A) {
  Definiteness d;
  d.scale = A.cwiseAbs().maxCoeff();
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(A, Eigen::EigenvaluesOnly);
  d.smallest = eig.eigenvalues().minCoeff();
  d.largest = eig.eigenvalues().maxCoeff();
  d.positive = d.scale > 0 && d.smallest > 1e-12 * d.scale;
  return d;
}

Pinv weightedPseudoInverse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W, double absTol) {
  if (W.rows() != A.cols())
    throw std::invalid_argument("weight matrix is " + std::to_string(W.rows()) + "x" + std::to_string(W.cols()) +
                                " but the matrix has " + std::to_string(A.cols()) + " columns");
  const Eigen::MatrixXd Wih = inverseSquareRoot(W);
  Pinv out = pseudoInverse(A * Wih, absTol);
  out.pinv = Wih * out.pinv;
  return out;
}

Eigen::MatrixXd nullSpaceProjector(const Eigen::MatrixXd& A, const Pinv& Ainv) {
  if (Ainv.pinv.rows() != A.cols() || Ainv.pinv.cols() != A.rows())
    throw std::invalid_argument("nullSpaceProjector: the inverse is not the size of A^T");
  Eigen::MatrixXd P = Eigen::MatrixXd::Identity(A.cols(), A.cols());
  P.noalias() -= Ainv.pinv * A;
  return P;
}

}  // namespace robosolve::core
