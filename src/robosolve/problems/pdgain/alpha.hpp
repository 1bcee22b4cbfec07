#pragma once
// alpha = max_x ||H(x)||_2 over a box of periodic and interval coordinates, by a branch and bound that
// cannot miss the global maximum: on a box with half-widths h_j,
//
//   sup_box ||H||  <=  max over the 2^d vertices of ||H(v)||  +  1/2 sum_j c_j h_j^2,
//
// where c_j >= sup ||d^2 H / dx_j^2||_2 (given by the caller). Proof: H minus its multilinear interpolant
// I[H] is a telescoping sum of one-dimensional linear-interpolation errors, each bounded by
// (h_j^2 - t_j^2)/2 sup ||d^2 H/dx_j^2|| (Peano kernel), the interpolation operators being convex
// combinations; and ||I[H](x)|| <= max_v ||H(v)|| because I[H](x) is a convex combination of the H(v) and
// the norm is convex. Boxes whose bound is below the best value found (plus the tolerance) are dropped;
// the others are bisected, so the bound of every remaining box converges quadratically to the maximum
// of H on it. The result is a value actually attained (alpha, at `at`) and a certified upper bound for
// the whole domain (upperBound); `converged` says they agree to the tolerance.
//
// Nothing here knows about JSON or robots: pdgain builds H from dg/dq (maximizeTrigNorm below).
#include <array>
#include <functional>
#include <optional>
#include <string>
#include <stdexcept>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig.hpp"

namespace robosolve::pdgain {

struct SearchCoordinate {
  enum class Kind { Periodic, Interval };
  Kind kind = Kind::Periodic;
  double lo = -3.14159265358979323846, hi = 3.14159265358979323846;  // Periodic: one period [lo, hi]
  double curvature = 0.0;  // c_j >= sup over the domain of ||d^2 H / dx_j^2||_2 (c_j = 0: H affine in x_j)
};

struct AlphaOptions {
  double relTol = 1e-9;          // stop when upper bound - best <= relTol * best + absTol
  double absTol = 1e-300;
  long maxEvaluations = 2000000;  // budget of H evaluations (then converged = false)
  int initialCellsLog2 = -1;      // initial grid: 2^k cells per coordinate (-1: automatic, <= ~1000 vertices)
  bool polish = true;             // local refinement (quasi-Newton + compass search) of new best points
  int maxPolish = 40;
  bool symmetric = true;          // H(x) symmetric: ||H|| = max |eigenvalue| (else the largest singular value)
};

struct AlphaResult {
  double alpha = 0.0;        // the largest ||H(x)|| found, attained at `at`
  Eigen::VectorXd at;        // a maximiser (periodic coordinates wrapped into [lo, hi))
  double upperBound = 0.0;   // certified: ||H(x)|| <= upperBound on the whole domain
  long evaluations = 0;      // calls of H (vertices and local refinement)
  long boxes = 0;            // boxes bounded
  int polishes = 0;          // local refinements run
  bool converged = false;    // upperBound - alpha within the tolerance
};

using MatrixFunction = std::function<void(const Eigen::VectorXd& x, Eigen::MatrixXd& H)>;

/// The largest number of search coordinates (every box has 2^d vertices).
constexpr int kMaxSearchCoordinates = 16;

/// More than kMaxSearchCoordinates coordinates: the search is not attempted.
class TooManyCoordinatesError : public std::invalid_argument {
 public:
  using std::invalid_argument::invalid_argument;
};

/// max_x ||H(x)||_2 over the box of `coords` (none: H is evaluated once). Throws std::invalid_argument
/// for an empty or non-finite interval or a negative or non-finite curvature, TooManyCoordinatesError for
/// more than kMaxSearchCoordinates coordinates.
AlphaResult maximizeSpectralNorm(const MatrixFunction& H, const std::vector<SearchCoordinate>& coords,
                                 const AlphaOptions& opt = {});

/// ||H||_2 for a symmetric (eigenvalues) or general (singular values) matrix; 0 for an empty one.
double spectralNorm(const Eigen::MatrixXd& H, bool symmetric);

constexpr double kPi = 3.14159265358979323846;
/// x wrapped into (-pi, pi].
double wrapAngle(double x);

// ------------------------------------------------------------------------------------------------
// Trigonometric matrices with numeric coefficients, as dg/dq of a planar chain once every parameter has a
// value:  H(q) = sum_t C_t prod_k q_k^e_tk {cos|sin}(a_t . q). The a_t are integer combinations of the
// angle variables; the e_t are exponents of the polynomial variables (prismatic positions, which then
// need a range). A variable is either an angle or a polynomial variable, never both.

struct TrigTerm {
  std::vector<int> angle;   // a_t (one entry per variable; all zero: no trigonometric factor)
  bool sine = false;        // sin(a_t . q), else cos
  std::vector<int> powers;  // e_t (one entry per variable)
  Eigen::MatrixXd C;
};

struct NumericTrigMatrix {
  int variables = 0, rows = 0, cols = 0;
  std::vector<TrigTerm> terms;
  void evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd& H) const;
  Eigen::MatrixXd operator()(const Eigen::VectorXd& q) const;
};

struct TrigAlphaResult {
  AlphaResult search;            // in the search coordinates (search.at is not q)
  Eigen::VectorXd q;             // a maximiser in q: revolute angles in (-pi, pi], unused variables 0
  std::vector<bool> relevant;    // q_j enters H
  bool angleCoordinates = false; // searched over the independent angles theta_t = a_t . q instead of q
  int dimension = 0;             // number of search coordinates (summed over the blocks)
  int blocks = 1;                // independent diagonal blocks of H (each searched on its own variables)
};

/// dg/dq with the case's values as a numeric trigonometric matrix; nullopt (and the symbols without a
/// value in `missing`) when a coefficient is not a number once the prismatic positions are factored out.
std::optional<NumericTrigMatrix> numericMatrix(const core::TrigMatrix& H, const core::Values& values,
                                               std::vector<std::string>& missing);

/// max_q ||H(q)||_2 for every angle variable over the circle and every polynomial variable over its
/// range. A square H that is block diagonal (after a permutation) with blocks on disjoint variables is
/// split: ||H|| is the largest block norm, and each block is searched over its own variables. When the distinct angles a_t are linearly independent the search runs over theta_t = a_t . q
/// (H is then a function of each theta_t separately, d^2H/dtheta_t^2 = -(its theta_t part)), else over the
/// angle variables that appear; the curvature bounds come from the norms of the C_t. Variables that do
/// not appear are not searched. Throws std::invalid_argument when a polynomial variable of H has no range
/// or a variable is both an angle and a polynomial variable.
TrigAlphaResult maximizeTrigNorm(const NumericTrigMatrix& H,
                                 const std::vector<std::optional<std::array<double, 2>>>& ranges,
                                 const AlphaOptions& opt = {});

}  // namespace robosolve::pdgain
