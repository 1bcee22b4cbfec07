#pragma once
// Square roots of numbers in exam form.
#include "robosolve/core/expr.hpp"

namespace robosolve::core {

/// Square roots of positive rationals in a product as one root with its square factors taken out, exactly:
/// sqrt(3) sqrt(6) = sqrt(18) = 3 sqrt(2), sqrt(2)/sqrt(8) = 1/2, sqrt(12) = 2 sqrt(3) (GiNaC keeps
/// sqrt(3)*sqrt(6) as it is), everywhere in e; like terms then add up (sqrt(2)*sqrt(3) + sqrt(6) = 2 sqrt(6)).
/// presentPolynomial and the text and LaTeX printers apply it.
ex combineSurds(const ex& e);

/// sqrt(r) or 1/sqrt(r) for a positive rational r; tidy: sqrt(n) of a square-free integer n.
bool isNumberRoot(const ex& f);
bool isTidyRoot(const ex& f);

}  // namespace robosolve::core
