#pragma once
// Pseudoinverses, numerical ranks and null-space projectors: the one SVD toolbox every solver uses.
// Every tolerance here is ABSOLUTE: a singular value sigma <= absTol counts as zero. Callers choose it
// from the size of the matrices of their problem (see defaultRankTolerance), never from a matrix that
// may itself be numerically zero (a projected Jacobian J P with J P = 0 in exact arithmetic).
#include <Eigen/Core>

namespace robosolve::core {

/// A^# = V_r Sigma_r^-1 U_r^T, with r = #{sigma_i > absTol} and all singular values of A (descending).
struct Pinv {
  Eigen::MatrixXd pinv;  // cols(A) x rows(A)
  int rank = 0;
  Eigen::VectorXd singularValues;
};

/// Moore-Penrose pseudoinverse by SVD (JacobiSVD, thin U/V): A^# = sum_{sigma_i > absTol} v_i u_i^T / sigma_i.
Pinv pseudoInverse(const Eigen::MatrixXd& A, double absTol);

/// Absolute rank tolerance 1e-9 * max(1, sigma_max), sigma_max the largest singular value of the
/// matrices of the problem (the original Jacobians, not projected ones).
double defaultRankTolerance(double sigmaMaxReference);

/// sigma_max(A) = ||A||_2 (0 for an empty matrix).
double largestSingularValue(const Eigen::MatrixXd& A);

/// rank(A) = #{sigma_i > absTol}.
int numericalRank(const Eigen::MatrixXd& A, double absTol);

/// Damped least-squares inverse A^T (A A^T + lambda^2 I)^-1 (LDLT); lambda = 0 needs A full row rank.
Eigen::MatrixXd dampedPseudoInverse(const Eigen::MatrixXd& A, double lambda);

/// Damped inverse of the rank-r truncation of A: sum_{sigma_i > absTol} sigma_i / (sigma_i^2 + lambda^2) v_i u_i^T.
/// Equals dampedPseudoInverse of U_r Sigma_r V_r^T, tends to pseudoInverse(A, absTol) as lambda -> 0 and
/// never amplifies singular values at rounding level. `rank` and `singularValues` are those of A.
Pinv truncatedDampedPseudoInverse(const Eigen::MatrixXd& A, double lambda, double absTol);

/// W^-1/2 = Q D^-1/2 Q^T for W = Q D Q^T symmetric positive definite (checked by LLT). Throws
/// std::invalid_argument when W is not square, not symmetric, not positive definite, or so ill-conditioned that no
/// rank in its metric is reliable (eigenvalues spanning more than 1e14: [1e300, 1e-300] is positive definite, but
/// the eigen-solver loses 1e-300 and the weighted SVD every column but the cheapest).
Eigen::MatrixXd inverseSquareRoot(const Eigen::MatrixXd& W);

/// The eigenvalue range of a symmetric A, and whether A is positive definite in double precision: its smallest
/// eigenvalue above 1e-12 times the size of its largest entry (an inertia matrix with a massless link, or with
/// a mass of 1e20 beside 1, is not).
struct Definiteness {
  double smallest = 0, largest = 0, scale = 0;  // scale: max |A_ij|
  bool positive = false;
};
Definiteness definiteness(const Eigen::MatrixXd& A);

/// Weighted pseudoinverse A_W^# = W^-1/2 (A W^-1/2)^#: x = A_W^# b minimizes ||A x - b|| and, among the
/// minimizers, x^T W x (W symmetric positive definite, else std::invalid_argument). `rank` and
/// `singularValues` are those of A W^-1/2, the truncation at absTol is applied to them.
Pinv weightedPseudoInverse(const Eigen::MatrixXd& A, const Eigen::MatrixXd& W, double absTol);

/// Null-space projector P = I - A^# A (with a weighted inverse: I - A_W^# A, W-orthogonal).
Eigen::MatrixXd nullSpaceProjector(const Eigen::MatrixXd& A, const Pinv& Ainv);

}  // namespace robosolve::core
