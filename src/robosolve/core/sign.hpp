#pragma once
// sign(x): the Coulomb friction factor sign(qdot_i), as a GiNaC function (printed sign(dq1), which is also
// SymPy's name). It evaluates when x is a real number or a constant expression (sign(40/3*pi) = 1,
// sign(0) = 0) and stays unevaluated on symbols.
#include <ginac/ginac.h>

namespace robosolve::core {

DECLARE_FUNCTION_1P(sign)

/// True for sign(...).
bool isSign(const GiNaC::ex& e);

}  // namespace robosolve::core
