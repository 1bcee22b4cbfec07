// core/expr: a bad expression says where: the JSON path, the column, a caret under the character.
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"

using namespace robosolve;

namespace {

InputError errorOf(const std::string& text) {
  try {
    core::parseExpression(text, "values.l1");
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no error for " << text);
  return InputError("", "");
}

}  // namespace

TEST_CASE("a syntax error names the column and shows a caret under the offending character", "[hardening]") {
  const InputError e = errorOf("2*+*");
  CHECK(e.where() == "values.l1");
  CHECK(e.message() == "cannot parse expression '2*+*': unexpected '*' at column 4");
  CHECK(e.excerpt() == "  2*+*\n     ^");
  CHECK(std::string(e.what()) == "values.l1: cannot parse expression '2*+*': unexpected '*' at column 4\n  2*+*\n     ^");
}

TEST_CASE("a non-ASCII character is shown whole (UTF-8), its column counted in characters", "[hardening]") {
  const InputError e = errorOf("2*μ");
  CHECK(e.message() == "cannot parse expression '2*μ': unexpected 'μ' at column 3");
  CHECK(e.excerpt() == "  2*μ\n    ^");
  const InputError f = errorOf("μ*μ + é$");
  CHECK(f.message() == "cannot parse expression 'μ*μ + é$': unexpected 'μ' at column 1");
}

TEST_CASE("syntax errors are placed where they are: extra token, missing parenthesis, unknown function",
          "[hardening]") {
  CHECK(errorOf("a b").message() ==
        "cannot parse expression 'a b': expected an operator, got 'b' (a product is written with '*': 2*a) at column 3");
  CHECK(errorOf("2*").message() == "cannot parse expression '2*': the expression ends too early at column 3");
  CHECK(errorOf("a b").excerpt() == "  a b\n    ^");
  CHECK(errorOf("(a+b").message() ==
        "cannot parse expression '(a+b': expected ')', got the end of the expression at column 5");
  CHECK(errorOf("(a+b").excerpt() == "  (a+b\n      ^");
  CHECK(errorOf("a + 0.5 $ b").message() == "cannot parse expression 'a + 0.5 $ b': unexpected '$' at column 9");
  CHECK(errorOf("1 + foo(a)").message() ==
        "cannot parse expression '1 + foo(a)': unknown function 'foo' (the functions are sqrt, sin, cos, tan, asin, "
        "acos, atan, atan2, sinh, cosh, tanh, asinh, acosh, atanh, exp, log, abs, sign, Max) at column 5");
  CHECK(errorOf("1 + foo(a)").excerpt() == "  1 + foo(a)\n      ^");
}

TEST_CASE("a division by zero in an expression names the column of its '/'", "[hardening]") {
  const InputError e = errorOf("3 + 1/0");
  CHECK(e.message() == "cannot evaluate expression '3 + 1/0': division by zero at column 6");
  CHECK(e.excerpt() == "  3 + 1/0\n       ^");
}

TEST_CASE("an exponent over the limit is named with its column", "[hardening]") {
  const InputError e = errorOf("cos(q1)^200");
  CHECK(e.message() == "exponents larger than 64 are not supported: cos(q1)^200 (column 9)");
  CHECK(e.excerpt() == "  cos(q1)^200\n          ^");
}

TEST_CASE("control characters in an expression are escaped in the excerpt, the caret still under its character",
          "[hardening]") {
  const InputError e = errorOf("a\t+ *");
  CHECK(e.excerpt() == "  a\\t+ *\n       ^");
}

TEST_CASE("numberProblem names complex and overflowing numbers and accepts real ones", "[hardening]") {
  CHECK(core::numberProblem(core::parseExpression("asin(2)", "x")) ==
        "it is the complex number 1.5708-1.31696*I, not a real number");
  CHECK(core::numberProblem(core::parseExpression("exp(1000)", "x")) ==
        "it is too large for floating point (about 1e434)");
  CHECK(core::numberProblem(core::parseExpression("exp(-1000) + sqrt(2)", "x")).empty());
  CHECK(core::numberProblem(core::parseExpression("asin(a)", "x")).empty());  // symbolic: not decided here
}

TEST_CASE("a nonzero number below double precision is refused as too small, never printed as 0", "[hardening]") {
  // 2.5e-401 as a mass printed M = 0 in the numeric results; 1e-320 is subnormal (digits lost)
  CHECK(core::numberProblem(core::parseExpression("1e-400", "x")) == "it is too small for floating point (about 1e-400)");
  CHECK(core::numberProblem(core::parseExpression("-exp(-800)", "x")) == "it is too small for floating point (about 1e-348)");
  CHECK(core::numberProblem(core::parseExpression("1e-320", "x")) == "it is too small for floating point (about 1e-320)");
  double x = 1;
  CHECK_FALSE(core::toDouble(core::parseExpression("1e-320", "x"), x));
  CHECK_FALSE(core::toDouble(core::parseExpression("2^-1100", "x"), x));
  CHECK(core::toDouble(core::parseExpression("1e-300", "x"), x));
  CHECK(x == 1e-300);
  CHECK(core::toDouble(core::parseExpression("sin(pi)", "x"), x));  // an exact zero is a number
  CHECK(x == 0);
  CHECK(core::numberProblem(core::parseExpression("2.2250738585072014e-308", "x")).empty());  // DBL_MIN itself
}

TEST_CASE("sin of a number of billions of digits is refused before it is evaluated", "[hardening]") {
  // CLN reduced sin(17.6^(13^8.8)) with pi to 10^10 digits: 6.4 GB (found by the expression fuzzer)
  for (const char* text : {"sin((8.8+8.8)**13**8.8)", "cos(sin(17.6**13**8.8))", "tan(pi^(10^9)) + 1"}) {
    INFO(text);
    const core::ex e = core::parseExpression(text, "x");
    CHECK(core::numberProblem(e).rfind("its value depends on the floating-point precision", 0) == 0);
    double x = 0;
    CHECK_FALSE(core::toDouble(e, x));
  }
}

TEST_CASE("exp, sinh, cosh and powers beyond CLN's exponent range are refused, not wrapped into wrong numbers",
          "[hardening]") {
  // CLN's binary exponent wraps near 2^62: exp(1e30) was 2.9e1631971461401004736, cosh(4.6e284) and pi^(2e134)
  // were 1, atan(cosh(1e285)) was pi/4 (found by the 1,000,000-expression differential run)
  for (const char* text : {"exp(1e30)", "cosh(4.6e284)", "sinh(-1e100)", "pi^(2e134)", "pi^(-1e30)",
                           "atan(cosh(1e285))", "1/(1 + exp(10^20)^(1/2))"}) {
    INFO(text);
    const core::ex e = core::parseExpression(text, "x");
    CHECK(core::numberProblem(e).rfind("an intermediate value is beyond floating point (", 0) == 0);
    double x = 0;
    CHECK_FALSE(core::toDouble(e, x));
  }
  CHECK(core::numberProblem(core::parseExpression("exp(1e30)", "x")) ==
        "an intermediate value is beyond floating point (exp of a number of size 1e+30)");
  CHECK(core::numberProblem(core::parseExpression("pi^(-1e30)", "x")) ==
        "an intermediate value is beyond floating point (a power whose logarithm is about 1.1e+30)");
  // far beyond double precision, still within CLN's range: exact to the last digit
  double x = 0;
  CHECK(core::toDouble(core::parseExpression("exp(10^9)*exp(-10^9) + cosh(1e5)/cosh(1e5)", "x"), x));
  CHECK(x == 2);
  CHECK(core::toDouble(core::parseExpression("atan(exp(1e14))", "x"), x));
  CHECK(x == Approx(1.5707963267948966));
}

TEST_CASE("a value is computed in the reals: a complex intermediate is refused even when the result is real",
          "[hardening]") {
  // GiNaC's acosh(-40) is I*pi - acosh(40), mpmath's and SymPy's acosh(40) + I*pi: abs and squares of them differ
  // by nothing, but sign(acosh(-40)) and a following acosh do; GiNaC evaluates sign((-4)^(1/2)) = sign(2*I) = 1
  const core::Values values = core::resolveValues(
      {{"b", core::exactNumber(-40LL)}, {"a", core::exactDecimal("0.5")}, {"c", core::exactNumber(-4LL)}}, "values");
  const std::vector<std::pair<const char*, const char*>> refused = {
      {"abs(acosh(b))", "acosh(-40) is not a real number"},  {"sign(acosh(b))", "acosh(-40) is not a real number"},
      {"abs(log(b))", "log(-40) is not a real number"},      {"sign(c^a)", "(-4)^(1/2) is not a real number"},
      {"abs(c^a)^2 + 1", "(-4)^(1/2) is not a real number"}, {"abs(asin(b/a))", "asin(-80) is not a real number"},
      {"atanh(b)^2", "atanh(-40) is not a real number"},     {"acos(-b) + 1", "acos(40) is not a real number"},
      {"sign(log(b*a))", "log(-20) is not a real number"}};
  for (const auto& [text, message] : refused) {
    INFO(text);
    const core::ex e = core::parseExpression(text, "x");
    CHECK_THROWS_WITH(values.subs(e), message);
  }
  // real all the way: accepted, with the value Python's math module gives
  const std::vector<std::pair<const char*, double>> real = {{"acosh(-b)", 4.381870348040067},
                                                            {"log(-b) + sqrt(-b*a)", 8.161015409113515},
                                                            {"abs(b)^a", 6.324555320336759},
                                                            {"asin(1/b) + atanh(1/b)", -0.050007815186691826}};
  for (const auto& [text, value] : real) {
    INFO(text);
    double x = 0;
    CHECK(core::toDouble(values.subs(core::parseExpression(text, "x")), x));
    CHECK(x == Approx(value).epsilon(1e-14));
  }
}

TEST_CASE("columnOf counts UTF-8 characters; caretExcerpt windows long expressions", "[hardening]") {
  CHECK(core::columnOf("μμa", 4) == 3);
  CHECK(core::columnOf("abc", 10) == 4);
  const std::string longText = std::string(200, 'a') + "$" + std::string(200, 'b');
  const std::string ex = core::caretExcerpt(longText, 200);
  const auto nl = ex.find('\n');
  REQUIRE(nl != std::string::npos);
  CHECK(ex.substr(0, nl).size() < 120);
  CHECK(ex.substr(0, nl).find('$') == ex.substr(nl + 1).find('^'));
}

TEST_CASE("values that grow with each other stop at the limits, at the value that passes them", "[hardening]") {
  // a1 = a2*a2 + a2, ..., a20 = b ran past 15 s and 2 GB; a_i = a_{i+1}^2 gave GiNaC's "Not a 32-bit integer"
  const auto resolve = [](const std::function<std::string(int)>& value, int n, const std::string& last) {
    std::vector<std::pair<std::string, core::ex>> raw;
    for (int i = 1; i < n; ++i) raw.emplace_back("a" + std::to_string(i), core::parseExpression(value(i + 1), "v"));
    raw.emplace_back("a" + std::to_string(n), core::parseExpression(last, "v"));
    try {
      core::resolveValues(raw, "values");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const auto dag = [](int k) { return fmt::format("a{0}*a{0} + a{0}", k); };
  const auto square = [](int k) { return fmt::format("a{}^2", k); };
  CHECK_THAT(resolve(dag, 20, "b"), Catch::Matches("values\\.a1[0-9]: with the other values it would have about "
                                                    ".* terms \\(more than 200000\\): give numbers in values, or "
                                                    "fewer nested values"));
  CHECK_THAT(resolve(square, 40, "b"),
             Catch::Matches("values\\.a[0-9]+: with the other values it holds a power of a symbol beyond the exponent "
                            "limit \\(64\\)"));
  CHECK_THAT(resolve(square, 40, "3"), Catch::Contains("the power is too large to compute exactly"));
  CHECK(resolve(dag, 5, "b") == "(no error)");  // a few levels: a polynomial of degree 16
  CHECK(resolve(square, 6, "b") == "(no error)");  // b^32
}

TEST_CASE("an exact zero that GiNaC does not see is zero, not a precision-dependent refusal", "[hardening]") {
  // cos(pi/7) + cos(3 pi/7) + cos(5 pi/7) = 1/2: 1e-17, 1e-40, 1e-60 as the digits grow (g1 = 0 at an
  // inverse-kinematics q made a whole inertia case fail)
  double x = 1;
  CHECK(core::toDouble(core::parseExpression("cos(pi/7) + cos(3*pi/7) + cos(5*pi/7) - 1/2", "x"), x));
  CHECK(x == 0);
  CHECK(core::numberProblem(core::parseExpression("cos(pi/7) + cos(3*pi/7) + cos(5*pi/7) - 1/2", "x")).empty());
  // a cancellation 17 digits lose, with a value: 40 digits give it
  CHECK(core::toDouble(core::parseExpression("1 - cos(1/10^9)", "x"), x));
  CHECK(x == Approx(5e-19).epsilon(1e-12));
  CHECK_FALSE(core::toDouble(core::parseExpression("sin(10^20)", "x"), x));  // no digit known: refused
}

TEST_CASE("sign is the sign of the number, also below double precision and beside an integer", "[hardening]") {
  // sign(-exp(-1000)) was 0 (the sign of the double -0); tanh(27) = 1 - 7e-24 is no integer exponent
  double x = 0;
  CHECK(core::toDouble(core::parseExpression("sign(-exp(-1000)) + 2*sign(3^(-700))", "x"), x));
  CHECK(x == 1);
  CHECK_THROWS_WITH(core::substitute(core::parseExpression("(-2)^tanh(27)", "x"), {}),
                    "(-2)^(tanh(27)) is not a real number");
}

TEST_CASE("a root whose index is a power of two beyond 2^30 has its right value (CLN's is wrong)", "[hardening]") {
  // 2^(-1/2^37) was 0.99999998688 (it is 0.999999999995): found by the long differential run, in m1/-x^x^-37
  const std::vector<std::pair<const char*, double>> cases = {{"2^(-1/137438953472)", 0.99999999999495669049},
                                                             {"2^(-1/2147483648)", 0.99999999967722819166},
                                                             {"(1/2)^(3/2^40)", 0.99999999999810875894},
                                                             {"-21/5/(-(2^(2^(-37))))", 4.1999999999788181001}};
  for (const auto& [text, value] : cases) {
    INFO(text);
    double x = 0;
    CHECK(core::toDouble(core::parseExpression(text, "x"), x));
    CHECK(x == Approx(value).epsilon(1e-15));
  }
}

TEST_CASE("Max(a, b) reads as the larger of two numbers and stays Max on symbols", "[reader]") {
  double x = 0;
  REQUIRE(core::toDouble(core::parseExpression("Max(2, -3) + Max(-1/2, -1)", "t"), x));
  CHECK(x == Approx(1.5));
  const core::ex m = core::parseExpression("Max(a, b)", "t");
  CHECK(core::freeSymbols(m).size() == 2);
  REQUIRE(core::toDouble(m.subs(GiNaC::lst{core::sym("a") == 1, core::sym("b") == GiNaC::sqrt(core::ex(2))}), x));
  CHECK(x == Approx(std::sqrt(2.0)));
  CHECK(core::parseExpression("Max(a, a)", "t").is_equal(core::sym("a")));
}

TEST_CASE("an angle written in degrees gets the radians hint with the value to write", "[reader][errors]") {
  auto message = [](const char* text) {
    try {
      core::parseExpression(text, "q[0]");
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK_THAT(message("45deg"), Catch::Contains("angles are in radians (45deg: write pi/4)"));
  CHECK_THAT(message("30 deg"), Catch::Contains("angles are in radians (30deg: write pi/6)"));
  CHECK_THAT(message("120degrees"), Catch::Contains("write 2*pi/3"));
  CHECK_THAT(message("12.5deg"), Catch::Contains("write 5*pi/72"));
  CHECK_THAT(message("45\xC2\xB0"), Catch::Contains("write pi/4"));
  CHECK(message("45*deg") == "(no error)");  // a symbol named deg is a symbol
  CHECK_THAT(message("45degx"), Catch::Contains("expected an operator"));
}
