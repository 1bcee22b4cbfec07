// core/expr: a bad expression says where: the JSON path, the column, a caret under the character.
#include <catch2/catch.hpp>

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
        "acos, atan, atan2, sinh, cosh, tanh, asinh, acosh, atanh, exp, log, abs, sign) at column 5");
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
