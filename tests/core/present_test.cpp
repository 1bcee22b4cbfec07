#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include "robosolve/core/present.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/surd.hpp"

using namespace robosolve;
using core::ex;

namespace {

double valueOf(const ex& e) { return GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e)).to_double(); }

bool squareFree(long n) {
  for (long k = 2; k * k <= n; ++k)
    if (n % (k * k) == 0) return false;
  return true;
}

// Every square root in e: of a square-free integer, and at most one in each product.
bool tidyRoots(const ex& e) {
  auto isRoot = [](const ex& f) { return GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(0)); };
  auto tidyRoot = [](const ex& f) {
    const auto& b = GiNaC::ex_to<GiNaC::numeric>(f.op(0));
    return f.op(1).is_equal(GiNaC::numeric(1, 2)) && b.is_pos_integer() && squareFree(b.to_long());
  };
  if (isRoot(e)) return tidyRoot(e);
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    int roots = 0;
    for (const auto& f : e) {
      if (!isRoot(f)) continue;
      if (!tidyRoot(f)) return false;
      ++roots;
    }
    if (roots > 1) return false;
  }
  for (const auto& f : e)
    if (!tidyRoots(f)) return false;
  return true;
}

}  // namespace

TEST_CASE("a product of square roots of integers is one root of a square-free integer", "[format]") {
  CHECK(core::combineSurds(GiNaC::sqrt(ex(3)) * GiNaC::sqrt(ex(6))).is_equal(3 * GiNaC::sqrt(ex(2))));
  CHECK(core::combineSurds(GiNaC::sqrt(ex(12))).is_equal(2 * GiNaC::sqrt(ex(3))));
  CHECK(core::combineSurds(GiNaC::sqrt(ex(2)) / GiNaC::sqrt(ex(8))).is_equal(GiNaC::numeric(1, 2)));
  CHECK(core::combineSurds(GiNaC::sqrt(ex(2)) * GiNaC::sqrt(ex(3)) + GiNaC::sqrt(ex(6))).is_equal(2 * GiNaC::sqrt(ex(6))));
  ex m2 = core::sym("m2"), dc2 = core::sym("dc2");
  CHECK(core::combineSurds(m2 * dc2 * GiNaC::sqrt(ex(3)) * GiNaC::sqrt(ex(6)) / 12)
            .is_equal(m2 * dc2 * GiNaC::sqrt(ex(2)) / 4));
}

TEST_CASE("combined square roots keep the value of random products of roots", "[format]") {
  std::mt19937 rng(7);
  std::uniform_int_distribution<int> radicand(1, 300), coeff(-9, 9), count(1, 4);
  ex x = core::sym("x");
  for (int trial = 0; trial < 300; ++trial) {
    ex e = 1;
    double expected = 1;
    for (int k = count(rng); k-- > 0;) {
      int r = radicand(rng);
      bool inverse = coeff(rng) < -5;
      e *= inverse ? 1 / GiNaC::sqrt(ex(r)) : GiNaC::sqrt(ex(r));
      expected *= inverse ? 1 / std::sqrt(double(r)) : std::sqrt(double(r));
    }
    int c = coeff(rng);
    ex term = c * e * x;
    ex shown = core::combineSurds(term);
    INFO(term << " -> " << shown);
    CHECK(tidyRoots(shown));
    CHECK(valueOf(shown.subs(x == 1)) == Approx(c * expected).margin(1e-12));
  }
}

TEST_CASE("a presented polynomial has its roots of numbers combined", "[format]") {
  ex m2 = core::sym("m2"), dc2 = core::sym("dc2"), g0 = core::sym("g0");
  ex p = (m2 * GiNaC::sqrt(ex(3)) * GiNaC::sqrt(ex(6)) + 3 * m2 * GiNaC::sqrt(ex(6))) * dc2 * g0 / 12;
  ex shown = core::presentPolynomial(p.expand(), GiNaC::lst{dc2});
  CHECK(tidyRoots(shown));
  CHECK(core::combineSurds((shown - p).expand()).is_zero());
  CHECK(valueOf((shown - p).subs(GiNaC::lst{m2 == 2, dc2 == 3, g0 == 5})) == Approx(0).margin(1e-12));
}

TEST_CASE("the terms grouped on a symbol have the symbols they all share taken out", "[format]") {
  // g(qd) of the vertical 2R: (sqrt(2) m2 + sqrt(6) m2) dc2 reads (sqrt(2) + sqrt(6)) m2 dc2
  ex m1 = core::sym("m1"), m2 = core::sym("m2"), dc1 = core::sym("dc1"), dc2 = core::sym("dc2"), l1 = core::sym("l1");
  const ex r2 = GiNaC::sqrt(ex(2)), r6 = GiNaC::sqrt(ex(6));
  ex p = ((r2 * m2 + r6 * m2) * dc2 + 2 * r2 * m1 * dc1 + 2 * r2 * m2 * l1).expand();
  ex shown = core::presentPolynomial(p, GiNaC::lst{dc2});
  INFO(shown);
  bool found = false;  // a term dc2 * m2 * (sqrt(2) + sqrt(6)), m2 once
  for (const auto& t : GiNaC::is_a<GiNaC::add>(shown) ? GiNaC::exvector(shown.begin(), shown.end()) : GiNaC::exvector{shown})
    if (t.has(dc2)) found = GiNaC::is_a<GiNaC::mul>(t) && t.degree(m2) == 1 && t.has(r2 + r6);
  CHECK(found);
  CHECK((shown - p).expand().is_zero());
}

TEST_CASE("squaresOfSums writes the square of a linear form as that square and leaves every other sum, equal to it",
          "[present]") {
  const std::vector<ex> x = {core::sym("dq1"), core::sym("dq2"), core::sym("dq3"), core::sym("m2")};
  std::mt19937 rng(3);
  std::uniform_int_distribution<int> coeff(-4, 4), pick(0, 3), count(2, 4);
  int squares = 0, others = 0;
  for (int trial = 0; trial < 2000; ++trial) {
    ex L = 0;
    for (int k = count(rng); k-- > 0;) L += GiNaC::numeric(coeff(rng), 1 + pick(rng)) * x[static_cast<size_t>(pick(rng))];
    const int sign = trial % 2 ? 1 : -1;
    ex e = (sign * GiNaC::pow(L, 2)).expand();
    const bool perturbed = trial % 3 == 0;  // one coefficient off: no square
    if (perturbed) e = (e + x[0] * x[1]).expand();
    const ex shown = core::squaresOfSums(e);
    INFO(e << " -> " << shown);
    CHECK((shown - e).expand().is_zero());
    const bool asSquare = GiNaC::is_a<GiNaC::power>(shown) || (GiNaC::is_a<GiNaC::mul>(shown) && shown.nops() == 2 &&
                                                                GiNaC::is_a<GiNaC::power>(shown.op(0)));
    if (GiNaC::is_a<GiNaC::add>(e) && e.nops() >= 3 && !perturbed) {
      CHECK(asSquare);
      ++squares;
    } else if (perturbed && GiNaC::is_a<GiNaC::add>(e)) {
      // x0 x1 added to s L^2: a square only if the sum is again one (checked by expanding it back above)
      if (!asSquare) ++others;
    }
  }
  CHECK(squares > 300);
  CHECK(others > 300);
  // inside a product, in the exam's Coriolis term
  const ex c = core::sym("m2") * (2 * x[0] * x[1] + GiNaC::pow(x[0], 2) + GiNaC::pow(x[1], 2)) * core::sym("s2");
  CHECK(core::squaresOfSums(c).is_equal(core::sym("m2") * GiNaC::pow(x[0] + x[1], 2) * core::sym("s2")));
  const ex notSquare = 2 * x[0] * x[1] + GiNaC::pow(x[1], 2);  // dq2 (2 dq1 + dq2)
  CHECK(core::squaresOfSums(notSquare).is_equal(notSquare));
}

TEST_CASE("cancelFractions divides out common factors, keeps the value of random fractions and never prints longer",
          "[present]") {
  const std::function<std::string(const ex&)> printed = [](const ex& x) { return core::toString(x); };
  const ex vd = core::sym("vdot_d"), s2 = GiNaC::sin(core::q(1)), s12 = GiNaC::sin(core::q(0) + core::q(1));
  const ex l1 = core::sym("l1"), l2 = core::sym("l2"), d1 = core::sym("dq1"), d2 = core::sym("dq2");
  // the constrained 2R's qdd_d, in functions and in shorthand symbols
  CHECK(core::cancelFractions((vd * s2 - vd * s12) / (s2 - s12), printed).is_equal(vd));
  const ex s2sym = core::sym("s2"), s12sym = core::sym("s12");
  CHECK(core::cancelFractions((vd * s2sym - vd * s12sym) / (s2sym - s12sym), printed).is_equal(vd));
  // a monomial out of both, the square kept: ((dq1 + dq2)^2 l2^2 + l2 x)/(l1 l2 s2)
  const ex x = core::sym("x");
  const ex mono = (GiNaC::pow(d1 + d2, 2) * GiNaC::pow(l2, 2) + l2 * x) / (l1 * l2 * s2);
  CHECK(core::cancelFractions(mono, printed).is_equal((GiNaC::pow(d1 + d2, 2) * l2 + x) / (l1 * s2)));
  // a part of the numerator divisible by the denominator comes out
  const ex part = (2 * vd * (s2 - s12) + x) / (s2 - s12);
  CHECK(core::cancelFractions(part, printed).is_equal(2 * vd + x / (s2 - s12)));
  // no common factor: unchanged
  const ex plain = (x + l1) / (s2 - s12);
  CHECK(core::cancelFractions(plain, printed).is_equal(plain));

  // random fractions P Q / (P R): equal to the input at random points, never printed longer
  const std::vector<ex> v = {core::sym("a"), core::sym("b"), GiNaC::cos(core::q(0)), GiNaC::sin(core::q(1)), l1};
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coeff(-3, 3), pick(0, 4), count(1, 3);
  auto poly = [&]() {
    ex p = 0;
    for (int k = count(rng); k-- > 0;) p += GiNaC::numeric(coeff(rng) == 0 ? 1 : coeff(rng)) * v[pick(rng)] * (pick(rng) < 2 ? v[pick(rng)] : ex(1));
    return p.is_zero() ? ex(v[0]) : p;
  };
  std::uniform_real_distribution<double> at(-2, 2);
  int shorter = 0;
  for (int trial = 0; trial < 1000; ++trial) {
    const ex P = poly(), Q = poly(), R = poly();
    const ex e = (P * Q).expand() / (P * R).expand();
    const ex c = core::cancelFractions(e, printed);
    INFO(e << " -> " << c);
    CHECK(core::toString(c).size() <= core::toString(e).size());
    if (core::toString(c).size() < core::toString(e).size()) ++shorter;
    for (int k = 0; k < 3; ++k) {
      GiNaC::exmap point = {{v[0], at(rng)}, {v[1], at(rng)}, {core::q(0), at(rng)}, {core::q(1), at(rng)}, {l1, at(rng)}};
      const ex den = (P * R).subs(point).evalf();
      if (std::fabs(GiNaC::ex_to<GiNaC::numeric>(den).to_double()) < 1e-3) continue;
      const double a = valueOf(e.subs(point)), b = valueOf(c.subs(point));
      CHECK(b == Approx(a).epsilon(1e-9).margin(1e-9));
    }
  }
  CHECK(shorter > 500);
}
