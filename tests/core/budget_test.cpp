// core/budget: the term estimate against GiNaC's own expand (an independent count), the budget scope,
// and the parse-time refusal of an expression whose expansion is huge.
#include <catch2/catch.hpp>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/trig.hpp"

using namespace robosolve;
using core::ex;
using core::sym;

namespace {

double expandedTerms(const ex& e) {
  ex x = e.expand();
  return GiNaC::is_a<GiNaC::add>(x) ? static_cast<double>(x.nops()) : 1.0;
}

}  // namespace

TEST_CASE("the estimate of a power of a sum of distinct symbols is the exact number of monomials", "[limits]") {
  const ex a = sym("a"), b = sym("b"), c = sym("c"), d = sym("d");
  for (int k = 1; k <= 8; ++k) {
    INFO("k = " << k);
    CHECK(core::estimatedTerms(GiNaC::pow(a + b + c, k)) == Approx(expandedTerms(GiNaC::pow(a + b + c, k))));
    CHECK(core::estimatedTerms(GiNaC::pow(a + b + c + d, k)) == Approx(expandedTerms(GiNaC::pow(a + b + c + d, k))));
  }
}

TEST_CASE("the estimate never falls below the expanded size of products, sums and nested powers", "[limits]") {
  const ex a = sym("a"), b = sym("b"), c = sym("c"), d = sym("d");
  const std::vector<ex> es = {(a + b) * (c + d), GiNaC::pow((a + b) * (c + d), 3), a * b + GiNaC::pow(a - b, 4),
                              GiNaC::pow(GiNaC::pow(a + b, 2) + c, 3), (a + 1) * (a - 1) * (b + c + d),
                              GiNaC::sin(GiNaC::pow(a + b + c, 5)) * (a + b)};
  for (const ex& e : es) {
    INFO(e);
    CHECK(core::estimatedTerms(e) >= expandedTerms(e));
  }
}

TEST_CASE("(a+b+c+d+f+g+h+k)^64 is estimated at C(71, 7) terms without expanding it", "[limits]") {
  ex s = 0;
  for (const char* n : {"a", "b", "c", "d", "f", "g", "h", "k"}) s += sym(n);
  const double t = core::estimatedTerms(GiNaC::pow(s, 64));
  CHECK(t == Approx(1329890705.0).epsilon(1e-9));  // C(71, 7)
}

TEST_CASE("a term budget throws past its limit, only inside its scope, and the innermost scope counts", "[limits]") {
  core::TermBudget::charge(1e12);  // no scope: nothing happens
  {
    core::TermBudget outer(100);
    core::TermBudget::charge(60);
    CHECK(outer.used() == 60);
    {
      core::TermBudget inner(10);
      CHECK_THROWS_AS(core::TermBudget::charge(11), core::TermBudgetExceeded);
    }
    CHECK(outer.used() == 60);
    CHECK_THROWS_AS(core::TermBudget::charge(41), core::TermBudgetExceeded);
  }
  core::TermBudget::charge(1e12);
}

TEST_CASE("a trigonometric product past the budget throws before it is expanded", "[limits]") {
  ex s = 0;
  for (const char* n : {"a", "b", "c", "d"}) s += sym(n);
  const ex big = GiNaC::pow(s, 40).expand();  // C(43, 3) = 12341 terms
  auto p = core::TrigPoly::wave({1}, core::Wave::Cos, big);
  core::TermBudget budget(100000);
  CHECK_THROWS_AS(p * p, core::TermBudgetExceeded);  // 12341^2 = 1.5e8 products
}

TEST_CASE("an expression whose expansion exceeds the budget is refused where it is parsed, naming the field", "[limits]") {
  try {
    core::parseExpression("(a+b+c+d+f+g+h+k)^64", "robot.joints[0].dc");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == "robot.joints[0].dc");
    CHECK_THAT(e.message(), Catch::StartsWith("the symbolic model would exceed 200000 terms (expression too large"));
    CHECK_THAT(e.message(), Catch::Contains("give numbers in values"));
  }
  CHECK_NOTHROW(core::parseExpression("(a+b)^20", "x"));  // 21 terms
}
