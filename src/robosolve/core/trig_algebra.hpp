#pragma once
// Matrix algebra on canonical trigonometric polynomials, exact (no division): products, the determinant
// and the adjugate by cofactor expansion (adj(X) X = X adj(X) = det(X) I, so X^-1 = adj(X) / det(X) with the
// determinant factored out, as exams print inverses), Jacobians and time derivatives along qdot.
#include <vector>

#include "robosolve/core/trig.hpp"

namespace robosolve::core {

/// X Y (columns of X = rows of Y).
TrigMatrix multiply(const TrigMatrix& X, const TrigMatrix& Y);
TrigMatrix transpose(const TrigMatrix& X);
/// Rows of X then rows of Y (equal column counts).
TrigMatrix stackRows(const TrigMatrix& X, const TrigMatrix& Y);
/// Columns [from, from + count) of X.
TrigMatrix columns(const TrigMatrix& X, int from, int count);
/// One row per polynomial.
TrigMatrix rowMatrix(const std::vector<TrigPoly>& row);
/// A column vector (n x 1) from its entries, and back.
TrigMatrix columnMatrix(const std::vector<TrigPoly>& v);
std::vector<TrigPoly> columnOf(const TrigMatrix& X, int j);
/// Every entry times a constant factor.
TrigMatrix scaled(const TrigMatrix& X, const ex& factor);
TrigMatrix operator+(const TrigMatrix& X, const TrigMatrix& Y);
TrigMatrix operator-(const TrigMatrix& X, const TrigMatrix& Y);
bool isZero(const TrigMatrix& X);

/// det X (square) by cofactor expansion along the first row, minors shared through memoization.
TrigPoly determinant(const TrigMatrix& X);
/// adj(X)_ij = (-1)^(i+j) det X_(j,i) (the minor without row j and column i).
TrigMatrix adjugate(const TrigMatrix& X);

/// dh/dq: row i = the gradient of h_i; `inCoefficients[j]` when q_j may appear in coefficients (prismatic).
TrigMatrix jacobian(const std::vector<TrigPoly>& h, const std::vector<bool>& inCoefficients);
/// Xdot = sum_k dX/dq_k qdot_k, entry by entry (any shape).
TrigMatrix timeDerivative(const TrigMatrix& X, const std::vector<bool>& inCoefficients);
/// X qdot as a column (rows of X).
std::vector<TrigPoly> timesRates(const TrigMatrix& X);

}  // namespace robosolve::core
