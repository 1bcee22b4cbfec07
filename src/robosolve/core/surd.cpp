#include "robosolve/core/surd.hpp"

namespace robosolve::core {
namespace {

// sqrt(r) or 1/sqrt(r) for a positive rational r.
bool isSurd(const ex& f) {
  if (!GiNaC::is_a<GiNaC::power>(f) || !GiNaC::is_a<GiNaC::numeric>(f.op(0))) return false;
  const auto& b = GiNaC::ex_to<GiNaC::numeric>(f.op(0));
  return b.is_rational() && b.is_positive() && (f.op(1).is_equal(GiNaC::numeric(1, 2)) || f.op(1).is_equal(GiNaC::numeric(-1, 2)));
}

// n = s^2 f with f square-free, by trial division; radicands beyond 10^12 are left as they are (s = 1).
void splitSquare(const GiNaC::numeric& n, GiNaC::numeric& s, GiNaC::numeric& f) {
  s = 1;
  f = n;
  if (!n.is_pos_integer() || n > GiNaC::numeric(1000000000000LL)) return;
  long long rest = n.to_long(), root = 1;
  for (long long d = 2; d * d <= rest; ++d)
    while (rest % (d * d) == 0) {
      rest /= d * d;
      root *= d;
    }
  s = GiNaC::numeric(root);
  f = GiNaC::numeric(rest);
}

// sqrt(p/q) = sqrt(p q)/q = s/q sqrt(f) with p q = s^2 f.
ex rootOf(const GiNaC::numeric& r) {
  GiNaC::numeric s, f;
  splitSquare(r.numer() * r.denom(), s, f);
  return s / r.denom() * (f.is_equal(1) ? ex(1) : GiNaC::sqrt(ex(f)));
}

// The square-root factors of a product as one: prod sqrt(r_i)^(+-1) = sqrt(prod r_i^(+-1)).
ex combineProduct(const ex& m) {
  GiNaC::numeric radicand = 1;
  GiNaC::exvector rest;
  size_t roots = 0;
  for (size_t i = 0; i < m.nops(); ++i) {
    const ex f = m.op(i);
    if (isSurd(f)) {
      const auto& b = GiNaC::ex_to<GiNaC::numeric>(f.op(0));
      radicand *= f.op(1).info(GiNaC::info_flags::positive) ? b : b.inverse();
      ++roots;
    } else {
      rest.push_back(f);
    }
  }
  if (roots == 0) return m;
  if (roots == 1 && radicand.is_pos_integer()) {
    GiNaC::numeric s, f;
    splitSquare(radicand, s, f);
    if (s.is_equal(1)) return m;  // already sqrt(square-free)
  }
  rest.push_back(rootOf(radicand));
  return GiNaC::mul(rest);
}

// sqrt(n) for a square-free integer n: nothing to do.
bool tidyRoot(const ex& f) {
  const auto& b = GiNaC::ex_to<GiNaC::numeric>(f.op(0));
  if (!b.is_integer() || !f.op(1).info(GiNaC::info_flags::positive)) return false;
  GiNaC::numeric s, rest;
  splitSquare(b, s, rest);
  return s.is_equal(1);
}

// A product with two roots of numbers, or a root that is not tidy, somewhere in e. Only looks: GiNaC's map
// rebuilds every sum and product, which costs more than printing them.
bool untidy(const ex& e) {
  if (e.nops() == 0) return false;
  if (isSurd(e)) return !tidyRoot(e);
  const bool product = GiNaC::is_a<GiNaC::mul>(e);
  int roots = 0;
  for (size_t i = 0; i < e.nops(); ++i) {
    const ex f = e.op(i);
    if (product && isSurd(f)) {
      if (!tidyRoot(f) || ++roots > 1) return true;
    } else if (untidy(f)) {
      return true;
    }
  }
  return false;
}

struct CombineSurds : GiNaC::map_function {
  ex operator()(const ex& e) override {
    if (e.nops() == 0) return e;
    if (isSurd(e)) {  // sqrt(12) = 2 sqrt(3), 1/sqrt(2) = sqrt(2)/2
      const auto& b = GiNaC::ex_to<GiNaC::numeric>(e.op(0));
      GiNaC::numeric sq, f;
      splitSquare(b, sq, f);
      if (sq.is_equal(1) && b.is_integer() && e.op(1).info(GiNaC::info_flags::positive)) return e;
      return rootOf(e.op(1).info(GiNaC::info_flags::positive) ? b : b.inverse());
    }
    ex m = e.map(*this);
    return GiNaC::is_a<GiNaC::mul>(m) ? combineProduct(m) : m;
  }
};

}  // namespace

bool isNumberRoot(const ex& f) { return isSurd(f); }
bool isTidyRoot(const ex& f) { return isSurd(f) && tidyRoot(f); }

ex combineSurds(const ex& e) {
  if (!untidy(e)) return e;
  CombineSurds f;
  return f(e);
}

}  // namespace robosolve::core
