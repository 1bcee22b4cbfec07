#include "robosolve/core/max.hpp"

namespace robosolve::core {

namespace {

void maxPrint(const GiNaC::ex& a, const GiNaC::ex& b, const GiNaC::print_context& c) {
  c.s << "Max(";
  a.print(c);
  c.s << ", ";
  b.print(c);
  c.s << ")";
}

void maxPrintLatex(const GiNaC::ex& a, const GiNaC::ex& b, const GiNaC::print_context& c) {
  c.s << "\\max(";
  a.print(c);
  c.s << ", ";
  b.print(c);
  c.s << ")";
}

// Max of two real numbers is the larger; Max(a, a) = a; otherwise it stays.
GiNaC::ex maxEval(const GiNaC::ex& a, const GiNaC::ex& b) {
  if (a.is_equal(b)) return a;
  if (GiNaC::is_exactly_a<GiNaC::numeric>(a) && GiNaC::is_exactly_a<GiNaC::numeric>(b)) {
    const auto &x = GiNaC::ex_to<GiNaC::numeric>(a), &y = GiNaC::ex_to<GiNaC::numeric>(b);
    if (x.is_real() && y.is_real()) return x >= y ? a : b;
  }
  return Max(a, b).hold();
}

GiNaC::ex maxEvalf(const GiNaC::ex& a, const GiNaC::ex& b) { return maxEval(a.evalf(), b.evalf()); }

}  // namespace

REGISTER_FUNCTION(Max, eval_func(maxEval).evalf_func(maxEvalf).print_func<GiNaC::print_context>(maxPrint)
                           .print_func<GiNaC::print_latex>(maxPrintLatex))

}  // namespace robosolve::core
