#pragma once
// One home for the names robosolve gives things and the names a case may not use.
//  - joint variables q1.., rates dq1.., accelerations ddq1.., DH angles th1.., desired values qd1..,
//    reference rates dqr1.. and accelerations ddqr1.. (Slotine-Li), pseudo-accelerations vdot_d1..;
//  - time t of motion expressions;
//  - exam notation of the output: c2 = cos(q2), s12 = sin(q1 + q2), c_{2-1} = cos(q2 - q1);
//  - names that cannot be symbols because SymPy's parser, which reads the JSON output, reads them otherwise.
#include <string>
#include <string_view>

namespace robosolve::core {

/// A name as letters followed by decimal digits: "dq12" -> {"dq", "12"}; both parts are non-empty,
/// or the name has no such split (then `stem` is empty). Replaces regular expressions in hot paths.
struct IndexedName {
  std::string_view stem, digits;
};
IndexedName splitIndexed(std::string_view name);

/// [A-Za-z_][A-Za-z0-9_]*: task names, request names, symbol names.
bool isIdentifier(const std::string& s);
bool isIdentifierStart(char c);
bool isIdentifierChar(char c);

/// q3, dq1, ddq2, th2, qd4, dqr1, ddqr1: the names robosolve gives joint variables and their relatives.
bool isJointVariable(const std::string& name);

/// c2, s12, c123 (digits 1-9): how the output writes cos/sin of joint-angle sums. A parameter with such a name would
/// print ambiguously ("2*m2*d2*c2*c2 where c2 = cos(q2)"), so it is refused.
bool isExamNotation(const std::string& name);

/// Names that cannot be symbols: Python keywords (lambda, None, ...), e and E (Euler's number for SymPy), the
/// names SymPy's parse_expr writes into its own code (Integer, Float, Rational, Symbol, Function), and the
/// grammar's constant and functions (pi, sin, sqrt, ...). Every other identifier is a symbol (I, S, beta, gamma,
/// max): scripts read the JSON output exactly with parse_expr and the result's "symbols" list.
bool isReservedName(const std::string& name);

/// Why `name` cannot be a symbol of an expression (reserved by SymPy, or exam notation), or "".
std::string symbolNameProblem(const std::string& name);
/// Why `name` cannot be a parameter (a key of "values"): not an identifier, pi, or symbolNameProblem; or "".
std::string parameterNameProblem(const std::string& name);

}  // namespace robosolve::core
