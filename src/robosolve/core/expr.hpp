#pragma once
// GiNaC glue: one symbol per name, values and their resolution (expressions are read by core/reader).
#include <ginac/ginac.h>

#include <map>
#include <string>
#include <vector>

#include "robosolve/core/names.hpp"
#include "robosolve/core/reader.hpp"  // parseExpression: the one reader of case-file expressions

namespace robosolve::core {

using GiNaC::ex;
using GiNaC::exmap;
using GiNaC::symbol;

/// The process-wide symbol of that name (GiNaC symbols are compared by identity, so a name must map to
/// one object). Names with trailing digits get a subscripted TeX name (dc2 -> dc_{2}).
const symbol& sym(const std::string& name);


/// Joint variable q_{i+1}, its rate dq_{i+1}, DH angle th_{i+1}, desired value qd_{i+1} (0-based i).
const symbol& q(int i);
const symbol& dq(int i);
const symbol& th(int i);
const symbol& qd(int i);
/// Acceleration ddq_{i+1}, reference rate dqr_{i+1} and reference acceleration ddqr_{i+1} (0-based i).
const symbol& ddq(int i);
const symbol& dqr(int i);
const symbol& ddqr(int i);
std::vector<symbol> qSymbols(int n);
std::vector<symbol> dqSymbols(int n);
std::vector<symbol> thSymbols(int n);

/// A JSON number as an exact value: integers stay integers, a double is read as its shortest decimal.
ex exactNumber(double value);
ex exactNumber(long long value);

/// Symbol -> value, each value fully resolved (it may still contain symbols that have no value).
struct Values {
  exmap map;
  /// e with every known symbol replaced by its value.
  ex subs(const ex& e) const;
  bool has(const symbol& s) const { return map.count(s) > 0; }
};

/// Resolves values that are expressions of other values, in any order. `raw` maps names to
/// expressions; `where` is the JSON path of the values object. A cycle is an InputError naming it.
Values resolveValues(const std::vector<std::pair<std::string, ex>>& raw, const std::string& where);

/// True when `value`, e evaluated at GiNaC's default precision, differs from e evaluated at 40 digits by more than
/// 1e-12 relative: its digits are not known (sin(1e20), tan of a huge number, a cancellation too large).
/// Where a number that is not real is born from real ones: base^exponent with a negative number base and an exponent
/// that is no integer ((-40)^(1/2), (-pi)^(1/3)); a call of asin, acos, acosh, atanh or log (outside their real
/// domain; GiNaC makes acosh(-40) = I*pi - acosh(40), mpmath 4.38 + pi*I). robosolve computes in the reals, as
/// Python's math module does: a complex intermediate is refused even where abs or a square brings it back.
bool isRootOfNegative(const ex& base, const ex& exponent);
/// A number without symbols whose value is not real (asin(2), acosh(-40)); refused unevaluated when its
/// argument is too large to evaluate (see hugeArgumentProblem).
bool isNonRealConstant(const ex& e);
bool canLeaveTheReals(const ex& e);

/// Why e cannot be evaluated in floating point, decided before evaluating it (inner parts first), or "": sin, cos
/// or tan of a number beyond 1e15 or tanh beyond 1e4 (no digit of the value is right; CLN would reduce such an
/// argument with pi to as many digits as it has), exp, sinh, cosh or a power whose log is beyond 1e15 (CLN's
/// exponent wraps: exp(1e30) would be a wrong number).
std::string hugeArgumentProblem(const ex& e);
bool precisionDependent(const ex& e, const ex& value);
/// e.evalf(), with the powers CLN gets wrong (a rational exponent whose denominator is beyond 2^30) evaluated as
/// exp(x log b): the one floating-point evaluation of numberProblem, toDouble and stableValue.
ex floatValue(const ex& e);
/// e's value with digits that do not depend on the precision: at GiNaC's default precision, or, where that loses
/// digits to a cancellation, at 40 digits when 60 confirm them; a symbol (no number) when no precision gives them
/// (sin(1e20)). The one numeric evaluation that toDouble and numberProblem share.
ex stableValue(const ex& e);

/// True when e evaluates to a real finite number whose digits do not depend on the precision and that a double
/// holds (0, or at least DBL_MIN in size: 1e-400 would be 0, 1e-320 loses digits); then `out` holds it.
bool toDouble(const ex& e, double& out);

/// Why e, an expression without symbols, is no real finite number: "it is the complex number 1.5708-1.317*I",
/// "it is too large for floating point (about 1e434)", "it is too small for floating point (about 1e-401)"; "" when
/// it is one. With symbols, only a complex
/// number or the root of a negative number in it is a problem.
std::string numberProblem(const ex& e);

/// What went wrong when GiNaC evaluated an expression, in a user's words ("division by zero", "an intermediate
/// value underflows floating point ..."), without GiNaC's function names.
std::string evaluationFailure(const std::exception& err);

/// The lines under an error about `text` at byte `at`: the text indented by two spaces (control
/// characters escaped) and a caret under the character that starts at `at` (the end of the text when
/// `at` is past it). "  2*μ\n    ^".
std::string caretExcerpt(const std::string& text, std::size_t at);
/// The 1-based column of byte `at` in `text`, counting UTF-8 characters.
std::size_t columnOf(const std::string& text, std::size_t at);

/// True when e holds a number that is not real: a complex number, a root of a negative number such as
/// sqrt(-3) or sqrt(-pi) (GiNaC keeps (-3)^(1/2) as it is, so it is no complex number to look for), or a
/// function of numbers that GiNaC leaves unevaluated and is not real (asin(2)).
bool hasNonRealNumber(const ex& e);

/// e in GiNaC's default notation.
std::string toString(const ex& e);

/// Of two equal forms, the one that prints shorter in that notation (a on a tie).
ex shorterPrinted(const ex& a, const ex& b);

/// The free symbols of e (no constants), sorted by name.
std::vector<symbol> freeSymbols(const ex& e);

}  // namespace robosolve::core
