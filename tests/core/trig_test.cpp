#include <catch2/catch.hpp>

#include <random>

#include "robosolve/core/present.hpp"
#include "robosolve/core/trig.hpp"

using namespace robosolve;
using core::ex;
using core::TrigPoly;

namespace {

double at(const ex& e, const std::vector<core::symbol>& vars, const std::vector<double>& x) {
  GiNaC::exmap m;
  for (size_t i = 0; i < vars.size(); ++i) m[vars[i]] = x[i];
  m[core::sym("a")] = 0.7;
  m[core::sym("b")] = -1.3;
  double v;
  REQUIRE(core::toDouble(e.subs(m), v));
  return v;
}

ex randomTrigExpr(std::mt19937& rng, const std::vector<core::symbol>& q) {
  std::uniform_int_distribution<int> k(-2, 2), pick(0, 3);
  ex e = 0;
  for (int t = 0; t < 4; ++t) {
    ex arg = 0;
    for (const auto& s : q) arg += k(rng) * s;
    ex f = pick(rng) % 2 ? GiNaC::cos(arg) : GiNaC::sin(arg + GiNaC::Pi / 6);
    e += (k(rng) + core::sym("a")) * f * (pick(rng) == 0 ? ex(core::sym("b")) : ex(1));
  }
  return e;
}

}  // namespace

TEST_CASE("cos(q2 - q1) and cos(q1 - q2) have the same canonical key", "[trig]") {
  auto q = core::qSymbols(2);
  TrigPoly a = TrigPoly::fromEx(GiNaC::cos(q[1] - q[0]), q), b = TrigPoly::fromEx(GiNaC::cos(q[0] - q[1]), q);
  CHECK((a - b).isZero());
  REQUIRE(a.terms().size() == 1);
  CHECK(a.terms().begin()->first.angle == core::AngleCoeffs{-1, 1});  // last entry positive: q2 - q1
  TrigPoly s = TrigPoly::fromEx(GiNaC::sin(q[0] - q[1]), q);
  CHECK(s.terms().begin()->second.is_equal(-1));  // sin(q1 - q2) = -sin(q2 - q1)
}

TEST_CASE("products, sums and derivatives of trigonometric polynomials agree with the expressions", "[trig]") {
  std::mt19937 rng(7);
  auto q = core::qSymbols(3);
  std::uniform_real_distribution<double> u(-3, 3);
  for (int trial = 0; trial < 20; ++trial) {
    ex e1 = randomTrigExpr(rng, q), e2 = randomTrigExpr(rng, q);
    TrigPoly p1 = TrigPoly::fromEx(e1, q), p2 = TrigPoly::fromEx(e2, q);
    std::vector<double> x = {u(rng), u(rng), u(rng)};
    CHECK(at((p1 * p2).toEx(q), q, x) == Approx(at(e1 * e2, q, x)).margin(1e-9));
    CHECK(at((p1 - p2).toEx(q), q, x) == Approx(at(e1 - e2, q, x)).margin(1e-9));
    CHECK(at(p1.diff(1, q[1]).toEx(q), q, x) == Approx(at(e1.diff(q[1]), q, x)).margin(1e-9));
    CHECK(at(core::presentTrig(p1, q, GiNaC::lst{core::sym("a")}), q, x) == Approx(at(e1, q, x)).margin(1e-9));
  }
}

TEST_CASE("a canonical polynomial is zero exactly when its expression is an identity", "[trig]") {
  auto q = core::qSymbols(2);
  ex identity = GiNaC::cos(q[0] + q[1]) - (GiNaC::cos(q[0]) * GiNaC::cos(q[1]) - GiNaC::sin(q[0]) * GiNaC::sin(q[1]));
  CHECK(TrigPoly::fromEx(identity, q).isZero());
  ex pythagoras = GiNaC::pow(GiNaC::sin(q[0]), 2) + GiNaC::pow(GiNaC::cos(q[0]), 2) - 1;
  CHECK(TrigPoly::fromEx(pythagoras, q).isZero());
  CHECK_FALSE(TrigPoly::fromEx(GiNaC::cos(q[0] + q[1]) - GiNaC::cos(q[0] - q[1]), q).isZero());
}

TEST_CASE("expressions that are not trigonometric polynomials are refused", "[trig]") {
  auto q = core::qSymbols(2);
  CHECK_THROWS_AS(TrigPoly::fromEx(GiNaC::cos(q[0] * q[1]), q), std::domain_error);
  CHECK_THROWS_AS(TrigPoly::fromEx(1 / GiNaC::cos(q[0]), q), std::domain_error);
  CHECK_THROWS_AS(TrigPoly::fromEx(GiNaC::cos(q[0] / 2), q), std::domain_error);
}

TEST_CASE("rate monomials live in the key and multiply out in toEx", "[trig]") {
  auto q = core::qSymbols(2);
  TrigPoly p = TrigPoly::fromEx(core::sym("a") * GiNaC::cos(q[1]), q).timesRate(0).timesRate(1);
  CHECK((p.toEx(q) - core::sym("a") * GiNaC::cos(q[1]) * core::dq(0) * core::dq(1)).expand().is_zero());
}

TEST_CASE("the exam's coefficients are presented factored and collected", "[present]") {
  ex l1 = core::sym("l1"), l2 = core::sym("l2"), dc2 = core::sym("dc2"), m2 = core::sym("m2"), m3 = core::sym("m3"),
     m4 = core::sym("m4");
  ex poly = (l1 * m2 * dc2 + l1 * l2 * m3 + l1 * l2 * m4).expand();
  ex shown = core::presentPolynomial(poly, GiNaC::lst{l1, l2});
  CHECK((shown - l1 * (m2 * dc2 + (m3 + m4) * l2)).expand().is_zero());
  REQUIRE(GiNaC::is_a<GiNaC::mul>(shown));  // l1 * (...)
  CHECK(shown.has(l1 * 0 + (m3 + m4)));     // (m3 + m4) collected
}

TEST_CASE("angle labels follow the exam notation", "[trig]") {
  CHECK(core::angleIndexLabel({1, 1, 0}) == "12");
  CHECK(core::angleIndexLabel({-1, 1, 0}) == "2-1");
  CHECK(core::angleIndexLabel({0, 1, 1, 1}) == "234");
  CHECK(core::angleIndexLabel({2, 1}) == "2*1,2");
}

TEST_CASE("equal constant phases are equal expressions", "[trig]") {
  auto q = core::qSymbols(1);
  ex a = core::sym("a");
  // cos(q1 - a) and cos(a - q1) are the same polynomial; so are a quarter turn and the swapped wave
  CHECK((TrigPoly::fromEx(GiNaC::cos(q[0] - a), q) - TrigPoly::fromEx(GiNaC::cos(a - q[0]), q)).isZero());
  ex x = GiNaC::numeric(2, 5);
  CHECK((TrigPoly::fromEx(GiNaC::cos(q[0] + GiNaC::Pi / 2 - x), q) - TrigPoly::fromEx(-GiNaC::sin(q[0] - x), q)).isZero());
  CHECK((TrigPoly::fromEx(GiNaC::sin(q[0] + 3 * GiNaC::Pi / 2), q) + TrigPoly::fromEx(GiNaC::cos(q[0]), q)).isZero());
}
