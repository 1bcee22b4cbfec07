#pragma once
// Expressions printed as a person writes them: numbers first, then sums in parentheses, then masses
// and inertias, lengths, joint rates, and trigonometric factors last (m4 dc4 l1 c_{4-1}); terms of a
// sum from the simplest up; " + " and " - " spaced at the top level.
#include <string>

#include "robosolve/core/expr.hpp"

namespace robosolve::io {

std::string formatText(const core::ex& e);
std::string formatLatex(const core::ex& e);

/// A number with `decimals` decimals; tiny values print as 0, huge ones in scientific notation.
std::string formatNumber(double x, int decimals);

}  // namespace robosolve::io
