#pragma once
// Max(a, b): the larger of two values that no sign decides (alpha over blocks, a prismatic limit's magnitude),
// as a GiNaC function printed Max(a, b) (SymPy's name) and \max in LaTeX. It evaluates on two real numbers (and
// on equal arguments) and stays unevaluated otherwise.
#include <ginac/ginac.h>

namespace robosolve::core {

DECLARE_FUNCTION_2P(Max)

}  // namespace robosolve::core
