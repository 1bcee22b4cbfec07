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

}  // namespace

REGISTER_FUNCTION(Max, print_func<GiNaC::print_context>(maxPrint).print_func<GiNaC::print_latex>(maxPrintLatex))

}  // namespace robosolve::core
