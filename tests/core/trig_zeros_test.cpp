// core/trig_zeros: factorizations give p back and find the factors a product was built from; every closed-form
// zero is a zero and none is missed (against a sign-change scan on a fine grid); the common zeros of a planar
// chain's tip Jacobian minors are the stretched and folded configurations an exam names.
#include <catch2/catch.hpp>

#include <cmath>
#include <algorithm>
#include <random>

#include <fmt/format.h>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/core/trig_zeros.hpp"

using namespace robosolve;
using core::ex;
using core::TrigPoly;

namespace {

ex expr(const std::string& text) { return core::parseExpression(text, "test"); }

const std::vector<GiNaC::symbol>& vars3() {
  static const auto v = core::qSymbols(3);
  return v;
}

TrigPoly poly(const std::string& text) { return TrigPoly::fromEx(expr(text), vars3()); }

double valueAt(const TrigPoly& p, const std::vector<double>& q, const GiNaC::exmap& params = {}) {
  GiNaC::exmap at = params;
  for (std::size_t i = 0; i < q.size(); ++i) at[vars3()[i]] = q[i];
  return GiNaC::ex_to<GiNaC::numeric>(p.toEx(vars3()).subs(at).evalf()).to_double();
}

TrigPoly rebuilt(const core::TrigFactorization& f) {
  TrigPoly out = TrigPoly::constant(3, f.constant);
  for (const auto& x : f.factors)
    for (int k = 0; k < x.power; ++k) out = out * x.poly;
  return out;
}

}  // namespace

TEST_CASE("the 2R determinant l1 l2 sin(q2) factors into l1 l2 and sin(q2)", "[trig_zeros]") {
  const auto f = core::factorTrig(poly("l1*cos(q1)*l2*sin(q1+q2) - l1*sin(q1)*l2*cos(q1+q2)"), vars3());
  REQUIRE(f.factors.size() == 1);
  CHECK(f.factors[0].power == 1);
  CHECK(((f.constant * f.factors[0].poly.toEx(vars3())) - expr("l1*l2*sin(q2)")).expand().is_zero());
}

TEST_CASE("the anthropomorphic arm's determinant keeps a2 cos(q2) + a3 cos(q2 + q3) as one factor", "[trig_zeros]") {
  const TrigPoly p = poly("-a2*a3*sin(q3)*(a2*cos(q2) + a3*cos(q2 + q3))");
  const auto f = core::factorTrig(p, vars3());
  CHECK((rebuilt(f) - p).isZero());
  REQUIRE(f.factors.size() == 2);
  bool sawSine = false, sawSum = false;
  for (const auto& x : f.factors) {
    const ex e = x.poly.toEx(vars3());
    sawSine = sawSine || (e - GiNaC::sin(vars3()[2])).expand().is_zero() || (e + GiNaC::sin(vars3()[2])).expand().is_zero();
    const ex sum = expr("a2*cos(q2) + a3*cos(q2 + q3)");
    sawSum = sawSum || (e - sum).expand().is_zero() || (e + sum).expand().is_zero();
  }
  CHECK(sawSine);
  CHECK(sawSum);
}

TEST_CASE("a product of factors in different joints is factored back into at least as many factors", "[trig_zeros]") {
  std::mt19937 rng(7);
  // one pool per joint: q1 and q2 angles, q3 a prismatic position (in coefficients only)
  const std::vector<std::vector<std::string>> pools{
      {"sin(q1)", "2 + cos(q1)", "l1*cos(q1) + l2", "cos(q1) - sin(q1)", "cos(q1)"},
      {"sin(q2)", "cos(q2)", "a2*cos(q2) + a3", "3*sin(q2) + 1"},
      {"q3", "q3 - l1", "2*q3 + d"}};
  const std::vector<GiNaC::symbol> angles{vars3()[0], vars3()[1], GiNaC::symbol("unused")};
  std::uniform_int_distribution<int> use(0, 1);
  for (int trial = 0; trial < 80; ++trial) {
    ex product = core::sym("m2");
    int count = 0;
    for (const auto& pool : pools) {
      if (!use(rng)) continue;
      product *= expr(pool[std::uniform_int_distribution<std::size_t>(0, pool.size() - 1)(rng)]);
      ++count;
    }
    const TrigPoly p = TrigPoly::fromEx(product.expand(), angles);
    const auto f = core::factorTrig(p, vars3());
    INFO(product);
    CHECK((rebuilt(f) - p).isZero());
    int found = 0;
    for (const auto& x : f.factors) found += x.power;
    CHECK(found == count);
  }
}

TEST_CASE("closed-form zeros are zeros, and a fine scan finds no other sign change", "[trig_zeros]") {
  std::mt19937 rng(11);
  std::uniform_int_distribution<int> coef(-3, 3), shape(0, 3);
  const double pi = 3.14159265358979323846;
  int solved = 0;
  for (int trial = 0; trial < 300; ++trial) {
    int a = coef(rng), b = coef(rng), d = coef(rng);
    switch (shape(rng)) {  // the closed forms: a + b cos, a + d sin, b cos + d sin, a + b cos + d sin
      case 0: d = 0; break;
      case 1: b = 0; break;
      case 2: a = 0; break;
      default: break;
    }
    if (b == 0 && d == 0) continue;
    const TrigPoly f = poly(fmt::format("{} + {}*cos(q2) + {}*sin(q2)", a, b, d));
    const auto z = core::closedFormZeros(f, vars3());
    REQUIRE(z);
    CHECK(z->joint == 1);
    INFO(fmt::format("{} + {} cos + {} sin", a, b, d));
    for (const ex& v : z->values) {
      const double x = GiNaC::ex_to<GiNaC::numeric>(v.evalf()).to_double();
      CHECK(x > -pi);
      CHECK(x <= pi + 1e-12);
      CHECK(std::abs(valueAt(f, {0, x, 0})) < 1e-9);
    }
    // every sign change on a fine grid of (-pi, pi] lies next to a value found
    const int N = 20000;
    auto at = [&](double x) { return a + b * std::cos(x) + d * std::sin(x); };  // f in doubles, not through f's terms
    for (int k = 0; k < N; ++k) {
      const double x0 = -pi + 2 * pi * k / N, x1 = -pi + 2 * pi * (k + 1) / N;
      if (at(x0) * at(x1) >= 0) continue;
      bool near = false;
      for (const ex& v : z->values) {
        const double x = GiNaC::ex_to<GiNaC::numeric>(v.evalf()).to_double();
        near = near || (x >= x0 - 1e-9 && x <= x1 + 1e-9);
      }
      CHECK(near);
    }
    if (z->never) CHECK(z->values.empty());
    ++solved;
  }
  CHECK(solved > 250);
}

TEST_CASE("a symbolic l1 cos(q2) + l2 = 0 gives q2 = +-acos(-l2/l1) where |l2| <= |l1|", "[trig_zeros]") {
  const auto z = core::closedFormZeros(poly("l1*cos(q2) + l2"), vars3());
  REQUIRE(z);
  REQUIRE(z->values.size() == 2);
  CHECK((z->values[0] - expr("acos(-l2/l1)")).expand().is_zero());
  REQUIRE(z->domain.size() == 1);
  CHECK(z->domain[0].rel == "<=");
}

TEST_CASE("two variables have no closed form of one joint", "[trig_zeros]") {
  CHECK_FALSE(core::closedFormZeros(poly("a2*cos(q2) + a3*cos(q2 + q3)"), vars3()));
}

TEST_CASE("the 3R tip Jacobian loses rank exactly at q2, q3 in {0, pi}", "[trig_zeros]") {
  // the three 2x2 minors of the planar 3R tip Jacobian
  const ex J11 = expr("-l1*sin(q1) - l2*sin(q1+q2) - l3*sin(q1+q2+q3)");
  const ex J12 = expr("-l2*sin(q1+q2) - l3*sin(q1+q2+q3)");
  const ex J13 = expr("-l3*sin(q1+q2+q3)");
  const ex J21 = expr("l1*cos(q1) + l2*cos(q1+q2) + l3*cos(q1+q2+q3)");
  const ex J22 = expr("l2*cos(q1+q2) + l3*cos(q1+q2+q3)");
  const ex J23 = expr("l3*cos(q1+q2+q3)");
  std::vector<TrigPoly> minors;
  for (const ex& m : {J11 * J22 - J12 * J21, J11 * J23 - J13 * J21, J12 * J23 - J13 * J22})
    minors.push_back(TrigPoly::fromEx(m.expand(), vars3()));
  const auto zeros = core::commonZeros(minors, vars3());
  REQUIRE(zeros.branches.size() == 4);
  for (const auto& b : zeros.branches) {
    CHECK(b.unsolved.empty());
    REQUIRE(b.fixed.size() == 2);
    std::vector<double> q{0.3, 0, 0};
    for (const auto& [j, v] : b.fixed) q[static_cast<std::size_t>(j)] = GiNaC::ex_to<GiNaC::numeric>(v.evalf()).to_double();
    GiNaC::exmap lengths{{core::sym("l1"), 1.1}, {core::sym("l2"), 0.7}, {core::sym("l3"), 0.4}};
    for (const auto& m : minors) CHECK(std::abs(valueAt(m, q, lengths)) < 1e-12);
  }
  CHECK_FALSE(zeros.assumedNonzero.empty());  // l2 - l3 (folded) and l2 + l3 (stretched) taken as nonzero
}
