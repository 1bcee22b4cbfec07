// core::CompiledExpr against GiNaC's own numeric evaluation (subs + evalf at 40 digits) on random expressions
// over every function of the grammar, and its refusals.
#include <catch2/catch.hpp>

#include <cmath>
#include <optional>
#include <random>

#include "robosolve/core/compiled.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/reader.hpp"
#include "robosolve/core/sign.hpp"

using namespace robosolve;
using core::ex;

namespace {

// A random expression over x, y, z built with GiNaC's operators (not the reader), depth-bounded.
class RandomExpression {
 public:
  explicit RandomExpression(unsigned seed) : rng_(seed) {}
  ex operator()(int depth) {
    const int k = depth <= 0 ? pick(3) : pick(12);
    switch (k) {
      case 0: return GiNaC::numeric(pick(19) - 9, 1 + pick(4));
      case 1: case 2: return vars_[static_cast<std::size_t>(pick(3))];
      case 3: return (*this)(depth - 1) + (*this)(depth - 1);
      case 4: return (*this)(depth - 1) - (*this)(depth - 1);
      case 5: return (*this)(depth - 1) * (*this)(depth - 1);
      case 6: return (*this)(depth - 1) / (2 + GiNaC::pow((*this)(depth - 1), 2));
      case 7: return GiNaC::pow((*this)(depth - 1), pick(7) - 3);
      case 8: return GiNaC::pow(1 + GiNaC::pow((*this)(depth - 1), 2), GiNaC::numeric(pick(5) - 2, 2 + pick(2)));
      case 9: return GiNaC::atan2((*this)(depth - 1), (*this)(depth - 1));
      default: return function(pick(17), (*this)(depth - 1));
    }
  }
  std::vector<core::symbol> vars() const { return vars_; }
  double value() { return std::uniform_real_distribution<double>(-2, 2)(rng_); }

 private:
  int pick(int n) { return std::uniform_int_distribution<int>(0, n - 1)(rng_); }
  static ex function(int f, const ex& a) {
    switch (f) {
      case 0: return GiNaC::sin(a);
      case 1: return GiNaC::cos(a);
      case 2: return GiNaC::tan(a);
      case 3: return GiNaC::exp(a / 4);
      case 4: return GiNaC::log(1 + GiNaC::pow(a, 2));
      // arguments kept within [-1/2, 1/2]: near +-1 these are ill-conditioned, and double's answer is rounding
      case 5: return GiNaC::asin(GiNaC::sin(a) / 2);
      case 6: return GiNaC::acos(GiNaC::cos(a) / 2);
      case 7: return GiNaC::atan(a);
      case 8: return GiNaC::sinh(a / 4);
      case 9: return GiNaC::cosh(a / 4);
      case 10: return GiNaC::tanh(a);
      case 11: return GiNaC::asinh(a);
      case 12: return GiNaC::acosh(2 + GiNaC::pow(a, 2));
      case 13: return GiNaC::atanh(GiNaC::tanh(a) / 2);
      case 14: return GiNaC::abs(a);
      case 15: return core::sign(a);
      default: return GiNaC::sqrt(1 + GiNaC::pow(a, 2));
    }
  }
  std::mt19937 rng_;
  std::vector<core::symbol> vars_{core::sym("x"), core::sym("y"), core::sym("z")};
};

// GiNaC's value at 40 digits; nullopt when it is not a finite real number (a pole, 0^-1).
std::optional<double> ginacValue(const ex& e, const GiNaC::exmap& at) {
  const long digits = GiNaC::Digits;
  GiNaC::Digits = 40;
  std::optional<double> out;
  try {
    const ex v = e.subs(at).evalf();
    if (GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_real()) {
      const double d = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
      if (std::isfinite(d)) out = d;
    }
  } catch (const std::exception&) {
  }
  GiNaC::Digits = digits;
  return out;
}

}  // namespace

TEST_CASE("a compiled expression equals GiNaC's evaluation at 40 digits on 20,000 random expressions", "[compiled]") {
  RandomExpression random(20261224);
  int compared = 0;
  for (int i = 0; i < 20000; ++i) {
    ex e;
    try {
      e = random(4);
    } catch (const std::exception&) {  // GiNaC met 0^-2 while building the tree: no expression
      continue;
    }
    const core::CompiledExpr f(e, random.vars());
    for (int k = 0; k < 3; ++k) {
      const double x[3] = {random.value(), random.value(), random.value()};
      const GiNaC::exmap at = {{random.vars()[0], x[0]}, {random.vars()[1], x[1]}, {random.vars()[2], x[2]}};
      const auto want = ginacValue(e, at);
      if (!want || std::fabs(*want) > 1e8) continue;  // a pole: double's answer there is rounding
      // ill-conditioned there (sin of atan(z/4)^-2 near z = 0): a relative change of 1e-13 in the point moves
      // the value by more than double's rounding can be told from
      const GiNaC::exmap nudged = {{random.vars()[0], x[0] * (1 + 1e-13)},
                                   {random.vars()[1], x[1] * (1 + 1e-13)},
                                   {random.vars()[2], x[2] * (1 + 1e-13)}};
      const auto near = ginacValue(e, nudged);
      if (!near || std::fabs(*near - *want) > 1e-11 * (1 + std::fabs(*want))) continue;
      const double got = f(x);
      INFO(core::toString(e) << " at (" << x[0] << ", " << x[1] << ", " << x[2] << ")");
      CHECK(std::fabs(got - *want) <= 1e-9 * (1 + std::fabs(*want)));
      ++compared;
    }
  }
  CHECK(compared > 48000);  // most points are regular: the comparison is not vacuous
}

TEST_CASE("the compiled evaluator takes every function of the expression grammar", "[compiled]") {
  const std::vector<core::symbol> vars = {core::sym("x"), core::sym("y")};
  const double at[2] = {0.3, 0.7};
  for (const std::string& name : core::functionNames()) {
    INFO(name);
    const std::string text = core::functionArity(name) == 2 ? name + "(x, y)" : name + "(x)";
    const ex e = core::parseExpression(text, "f");
    const core::CompiledExpr f(e, vars);
    const auto want = ginacValue(e, {{vars[0], at[0]}, {vars[1], at[1]}});
    if (name == "acosh") {  // acosh(0.3) is not real: NaN in double, as std::acosh gives
      CHECK(std::isnan(f(at)));
      continue;
    }
    REQUIRE(want);
    CHECK(f(at) == Approx(*want).epsilon(1e-14));
  }
}

TEST_CASE("the compiled evaluator refuses a symbol without a variable, a function outside the grammar and a number "
          "no double holds",
          "[compiled]") {
  const core::symbol x = core::sym("x"), a = core::sym("a");
  CHECK_THROWS_WITH(core::CompiledExpr(x + a, {x}), "the symbol a has no value");
  CHECK_THROWS_AS(core::CompiledExpr(GiNaC::tgamma(x), {x}), std::domain_error);
  CHECK_THROWS_AS(core::CompiledExpr(GiNaC::zeta(x), {x}), std::domain_error);
  // a number no double holds: its own refusal (std::range_error), not a missing value
  CHECK_THROWS_AS(core::CompiledExpr(GiNaC::sqrt(ex(-2)) * x, {x}), std::range_error);  // not a real number
  CHECK_THROWS_WITH(core::CompiledExpr(GiNaC::exp(ex(1000)) * x, {x}),
                    "a number in it is no finite double: it is too large for floating point (about 1e434)");
}

TEST_CASE("a compiled constant is one instruction, and sign keeps NaN", "[compiled]") {
  const core::symbol x = core::sym("x");
  CHECK(core::CompiledExpr(GiNaC::sin(ex(1)) + 2, {x}).isConstant());
  const double nan = std::nan("");
  CHECK(std::isnan(core::CompiledExpr(core::sign(x), {x})(&nan)));
  const double minusTwo = -2;
  CHECK(core::CompiledExpr(core::sign(x), {x})(&minusTwo) == -1);
  CHECK(core::CompiledExpr(GiNaC::pow(x, -3), {x})(&minusTwo) == -0.125);
  CHECK(core::CompiledExpr(GiNaC::atan2(x, -1), {x})(&minusTwo) == Approx(std::atan2(-2.0, -1.0)));
}

TEST_CASE("a compiled expression deeper than its stack buffer evaluates right", "[compiled]") {
  const core::symbol x = core::sym("x");
  ex e = x;
  // right-nested, and a contraction (|d atan| <= 1, cos(x) < 1), so that double and 40 digits agree
  for (int i = 0; i < 200; ++i) e = GiNaC::sin(x * i) + GiNaC::cos(x) * GiNaC::atan(e);
  const double at = 0.25;
  const auto want = ginacValue(e, {{x, at}});
  REQUIRE(want);
  CHECK(core::CompiledExpr(e, {x})(&at) == Approx(*want).epsilon(1e-12));
}
