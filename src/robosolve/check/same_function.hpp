#pragma once
// Are two expressions the same function? Never by their strings: an exact test first (the difference
// expands, or reduces as a canonical trigonometric polynomial, to 0), then evaluation of both at random
// points of all their free symbols with a relative tolerance.
#include <string>

#include "robosolve/core/expr.hpp"

namespace robosolve::check {

/// How two expressions compare.
enum class Sameness {
  Exact,      // a - b is 0 after expansion or as a trigonometric polynomial in the joint angles
  Numeric,    // |a - b| <= rtol max(|a|, |b|) (or below 1e-12 where both nearly vanish) at every point
  Different,  // some point tells them apart
  Undecided,  // no point where both have a real value
};

/// Compares a and b at `points` random points: joint angles (q1.., th1.., qd1..) uniform in [-pi, pi]
/// (every angle, so trigonometric identities are tested), every other symbol uniform in [0.5, 2]
/// (parameters are lengths and masses: sqrt(m1) stays real). The generator has a fixed seed.
Sameness sameFunction(const core::ex& a, const core::ex& b, double rtol, int points = 8);

/// An expression as a case or a student writes it: GiNaC syntax, SymPy's `**` for powers, and the
/// exam notation c1, s12, c123 (cos/sin of the sum of those joint angles: c12 = cos(q1 + q2)).
/// InputError(where, ...) when it is not an expression.
core::ex parseAnswer(const std::string& text, const std::string& where);

}  // namespace robosolve::check
