#include "robosolve/problems/regressor/sign.hpp"

namespace robosolve::regressor {

namespace {

GiNaC::ex signEval(const GiNaC::ex& x) {
  if (GiNaC::is_exactly_a<GiNaC::numeric>(x) && GiNaC::ex_to<GiNaC::numeric>(x).is_real()) {
    const auto& v = GiNaC::ex_to<GiNaC::numeric>(x);
    return v.is_zero() ? 0 : (v.is_positive() ? 1 : -1);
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

}  // namespace robosolve::regressor
