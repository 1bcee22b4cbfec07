#include "robosolve/core/sign.hpp"

#include "robosolve/core/expr.hpp"

namespace robosolve::core {

namespace {

GiNaC::ex signEval(const GiNaC::ex& x) {
  // the sign of the number itself, not of its double: sign(-exp(-1000)) is -1, though the double is -0
  if (freeSymbols(x).empty() && hugeArgumentProblem(x).empty()) {
    const GiNaC::ex v = stableValue(x);
    if (GiNaC::is_exactly_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_real())
      return GiNaC::ex_to<GiNaC::numeric>(v).csgn();
  }
  return sign(x).hold();
}

GiNaC::ex signEvalf(const GiNaC::ex& x) {
  GiNaC::ex v = x.evalf();
  if (GiNaC::is_exactly_a<GiNaC::numeric>(v)) return signEval(v);
  return sign(x).hold();
}

}  // namespace

REGISTER_FUNCTION(sign, eval_func(signEval).evalf_func(signEvalf))

bool isSign(const GiNaC::ex& e) { return GiNaC::is_the_function<sign_SERIAL>(e); }

}  // namespace robosolve::core
