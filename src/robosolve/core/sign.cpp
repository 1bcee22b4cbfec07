#include "robosolve/core/sign.hpp"

#include "robosolve/core/expr.hpp"

namespace robosolve::core {

namespace {

GiNaC::ex signEval(const GiNaC::ex& x) {
  double v;
  if (freeSymbols(x).empty() && toDouble(x, v)) return (v > 0) - (v < 0);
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
