#pragma once
// The one reader of case-file expressions: Python's (and so SymPy's) grammar, producing GiNaC expressions.
//
//   sum    := term (('+' | '-') term)*
//   term   := unary (('*' | '/') unary)*
//   unary  := ('+' | '-') unary | power
//   power  := atom (('^' | '**') unary)?          right-associative: 2^3^2 = 2^9, a^-b = a^(-b), -a^2 = -(a^2)
//   atom   := number | name | name '(' sum (',' sum)* ')' | '(' sum ')'
//   number := digits ['.' [digits]] [('e' | 'E') ['+' | '-'] digits] | '.' digits [exponent]   (exact: 0.95 = 19/20)
//
// Names: `pi` is the constant; the functions are sqrt, sin, cos, tan, asin, acos, atan, atan2, sinh, cosh, tanh,
// asinh, acosh, atanh, exp, log, abs and sign; every other identifier is a symbol unless core/names refuses it
// (Python keywords, `e`/`E`, names SymPy's parser itself uses). Deliberately unlike Python: implicit
// multiplication (`2a`, `a b`), `//`, `%` and non-ASCII names are errors, and so is 0^0 (SymPy reads 1, GiNaC
// refuses it).
#include <ginac/ginac.h>

#include <string>
#include <vector>

namespace robosolve::core {

/// Reads a case-file expression (the grammar above). Throws InputError(where, ...) naming the column with a
/// caret under the offending character when it is not one, or when it cannot be evaluated (1/0, log(0), 0^0, a
/// number too large to compute exactly); a non-real constant or an expression over the term budget is refused too.
GiNaC::ex parseExpression(const std::string& text, const std::string& where);

/// Why base^exponent (numbers, or constants such as sqrt(2)) is too large to compute exactly (more than 10,000
/// digits), or "": the reader and the substitution of values both ask before GiNaC computes it.
std::string powerSizeProblem(const GiNaC::ex& base, const GiNaC::ex& exponent);

/// Whether e holds a power of a symbolic base whose exponent is beyond the grammar's limit (numerator or denominator
/// over 64), as GiNaC may build one by combining powers ((x^-29)^29 = x^-841).
bool hasLargeSymbolicPower(const GiNaC::ex& e);

/// e with the symbols of `values` replaced (GiNaC's subs), refusing what GiNaC would compute differently from
/// SymPy or not finish: 0^0 and atan2(0, 0) (std::domain_error), a power too large to compute (std::range_error).
GiNaC::ex substitute(const GiNaC::ex& e, const GiNaC::exmap& values);

/// The functions of the grammar, by name ("sin", ..., "sign"), and the number of arguments each takes.
int functionArity(const std::string& name);  // 0 when `name` is no function of the grammar
std::vector<std::string> functionNames();    // every function of the grammar, in the README's order

/// A decimal literal of the grammar ("0.95", "1e-3", "2.") as an exact rational. Throws std::range_error when it
/// has more than 60 digits or an exponent beyond 400, std::invalid_argument when it is no such literal.
GiNaC::ex exactDecimal(const std::string& literal);

}  // namespace robosolve::core
