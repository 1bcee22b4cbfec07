#include <catch2/catch.hpp>

#include <sstream>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"

using namespace robosolve;
using core::ex;

TEST_CASE("decimals in expression strings are exact rationals", "[expr]") {
  CHECK((core::parseExpression("0.95", "x") - GiNaC::numeric(19, 20)).is_zero());
  CHECK((core::parseExpression("1.5e-3*m1", "x") - GiNaC::numeric(3, 2000) * core::sym("m1")).is_zero());
  CHECK((core::exactNumber(0.433) - GiNaC::numeric(433, 1000)).is_zero());
  CHECK((core::exactNumber(2.0) - 2).is_zero());
}

TEST_CASE("pi is the constant and other names are free symbols", "[expr]") {
  ex e = core::parseExpression("sqrt(3)/2 + cos(pi/3) + m2*dc2 + exp(1)", "x");
  CHECK((e - (GiNaC::sqrt(ex(3)) / 2 + GiNaC::numeric(1, 2) + core::sym("m2") * core::sym("dc2") + GiNaC::exp(ex(1))))
            .is_zero());
  CHECK(core::parseExpression("q1", "x").is_equal(core::q(0)));
}

TEST_CASE("an unparsable expression names its JSON path", "[expr]") {
  try {
    core::parseExpression("m1 +* 2", "robot.joints[0].m");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()).rfind("robot.joints[0].m: cannot parse expression 'm1 +* 2'", 0) == 0);
    CHECK(e.message().find('\n') == std::string::npos);  // one line; the caret excerpt follows in what()
    CHECK(e.excerpt() == "  m1 +* 2\n      ^");
  }
}

TEST_CASE("values are resolved in any order", "[expr]") {
  auto v = core::resolveValues({{"a2", core::parseExpression("m2*dc2 + mp", "")},
                                {"m2", 2},
                                {"dc2", core::parseExpression("l2/2", "")},
                                {"l2", 1}},
                               "values");
  CHECK((v.subs(core::sym("a2")) - (1 + core::sym("mp"))).is_zero());
  CHECK(v.has(core::sym("dc2")));
}

TEST_CASE("a cycle among values is an error naming it", "[expr]") {
  try {
    core::resolveValues({{"a", core::sym("b") + 1}, {"b", 2 * core::sym("a")}}, "values");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::Contains("values.a: values form a cycle: a -> b -> a"));
  }
}

TEST_CASE("joint symbols have single-level TeX subscripts", "[expr]") {
  std::ostringstream os;
  os << GiNaC::latex << core::ex(core::qd(1)) << " " << core::ex(core::dq(0)) << " " << core::ex(core::th(2));
  CHECK(os.str() == "q_{d,2} \\dot{q}_{1} \\theta_{3}");
}

TEST_CASE("expressions that would crash or hang the algebra are refused with their path", "[expr]") {
  auto msg = [](const std::string& text) {
    try {
      core::parseExpression(text, "robot.joints[0].m");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK_THAT(msg(std::string(500, '(') + "1" + std::string(500, ')')), Catch::Contains("nested too deeply"));
  CHECK_THAT(msg(std::string(30000, '1')), Catch::Contains("too long"));
  CHECK_THAT(msg(std::string(1000, '-') + "1"), Catch::Contains("too many signs"));
  CHECK_THAT(msg("2^(10^10)"), Catch::Contains("too large to compute exactly"));
  CHECK_THAT(msg("(a+b+c)^300"), Catch::Contains("exponents larger than 64"));
  CHECK_THAT(msg("1e999999999"), Catch::StartsWith("robot.joints[0].m: the number 1e999999999"));
  CHECK_THAT(msg("1e99999999999999999999"), Catch::StartsWith("robot.joints[0].m: the number"));
  CHECK_THAT(msg("lambda*2"), Catch::Contains("'lambda' cannot be a symbol"));
  CHECK(msg("(a+b)^2") == "(no error)");
}

TEST_CASE("a value that divides by zero names the value", "[expr]") {
  CHECK_THROWS_WITH(core::resolveValues({{"a", 1 / core::sym("b")}, {"b", 0}}, "values"),
                    Catch::StartsWith("values.a: cannot be evaluated"));
}

TEST_CASE("a chain of 30 000 values is resolved without exhausting the call stack", "[expr]") {
  std::vector<std::pair<std::string, core::ex>> raw;
  const int n = 30000;
  for (int i = 0; i < n; ++i) raw.emplace_back("a" + std::to_string(i), core::sym("a" + std::to_string(i + 1)) + 1);
  raw.emplace_back("a" + std::to_string(n), core::ex(5));
  core::Values v = core::resolveValues(raw, "values");
  CHECK(v.subs(core::sym("a0")) == core::ex(n + 5));
}
