#pragma once
// Expressions printed as a person writes them: numbers first, then sums in parentheses, then masses
// and inertias, lengths, joint rates, and trigonometric factors last (m4 dc4 l1 c_{4-1}); terms of a
// sum from the simplest up; " + " and " - " spaced at the top level.
#include <string>

#include "robosolve/core/expr.hpp"

namespace robosolve::io {

/// Square roots of numbers are combined (sqrt(3)*sqrt(6) -> 3*sqrt(2)); floating-point numbers inside e get
/// `decimals` decimals at most (formatFloat); exact numbers of more than 15 digits print as floats too, and
/// then *roundedExact (when given) is set.
std::string formatText(const core::ex& e, int decimals = 4, bool* roundedExact = nullptr);
std::string formatLatex(const core::ex& e, int decimals = 4, bool* roundedExact = nullptr);

/// A number with `decimals` decimals (trailing zeros kept: 250.0000); |x| >= 1e6 and nonzero |x| < 1e-4 in
/// scientific notation (a residual 8.1281e-12 is not 0.0000); 0 for |x| <= 1e-12 scale, the rounding noise of
/// an entry of a matrix whose largest entry is `scale`; from 15 decimals on, the shortest decimal that reads back
/// as x when it is shorter (0.32, not 0.32000000000000001).
std::string formatNumber(double x, int decimals, double scale = 0);

/// The scale of formatNumber for the entries of a vector or matrix: the largest finite |entry|; 0 for a single
/// number (a number alone is never noise).
double noiseScale(const double* entries, long count);

/// A number inside a sentence (a note, a verdict's reason) that follows --precision: a marker that
/// withNumbers replaces when the sentence is printed ("kp_min = " + proseNumber(97.73) + " < 100").
std::string proseNumber(double x);

/// s with each proseNumber in it printed by formatFloat(x, decimals) (no trailing zeros: 60.822, 100); decimals < 0: with 6 significant
/// digits, as JSON's notes have them.
std::string withNumbers(const std::string& s, int decimals);

/// A number inside an expression: as formatNumber without trailing zeros (0.5*m2, 1.2346e+08*m1), and
/// nonzero numbers that would round to 0 in scientific notation (1e-17*m2, not 0*m2).
std::string formatFloat(double x, int decimals);

}  // namespace robosolve::io
