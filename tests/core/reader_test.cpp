// core/reader: Python's grammar, exactly. The table of signs after '*', '/', '^' that the former reader (GiNaC's
// parser) read wrongly, the grammar's corners, and random expression trees printed with the fewest parentheses
// the grammar allows, read back equal to the tree.
#include <catch2/catch.hpp>

#include <functional>
#include <random>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/reader.hpp"

using namespace robosolve;
using core::ex;
using GiNaC::numeric;

namespace {

// The value of `text` at a = 2, b = 3, c = 5.
double at235(const std::string& text) {
  const core::Values v = core::resolveValues({{"a", 2}, {"b", 3}, {"c", 5}}, "values");
  double x = 0;
  REQUIRE(core::toDouble(v.subs(core::parseExpression(text, "x")), x));
  return x;
}

std::string errorOf(const std::string& text) {
  try {
    core::parseExpression(text, "x");
  } catch (const InputError& e) {
    return e.message();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("a sign after '*', '/' or '^' applies to the next operand only, as in Python", "[reader]") {
  // Python's values at a = 2, b = 3, c = 5 (GiNaC's parser read a*-b - c as a*(-(b + c)) = -16)
  CHECK(at235("a*-b - c") == Approx(-11));
  CHECK(at235("a*-b + c") == Approx(-1));
  CHECK(at235("a/-b - c") == Approx(-17.0 / 3));
  CHECK(at235("b^-1*c") == Approx(5.0 / 3));
  CHECK(at235("a*-sin(b) - c") == Approx(-2 * std::sin(3.0) - 5));
  CHECK(at235("a*+b - c") == Approx(1));
  CHECK(at235("a*-1 - c") == Approx(-7));
  CHECK(at235("a**-b*c") == Approx(5.0 / 8));
  CHECK(at235("-a^2") == Approx(-4));
  CHECK(at235("-a**2 + -b") == Approx(-7));
  CHECK(at235("a - -b") == Approx(5));
  CHECK(at235("a*--b") == Approx(6));
  CHECK(at235("c/a/b") == Approx(5.0 / 6));
  CHECK(at235("c - a - b") == Approx(0));
}

TEST_CASE("powers are right-associative, written ^ or **, and take a signed exponent", "[reader]") {
  CHECK(at235("2^3^2") == Approx(512));
  CHECK(at235("2**3**2") == Approx(512));
  CHECK(at235("(2^3)^2") == Approx(64));
  CHECK(at235("a^-b^2") == Approx(std::pow(2.0, -9.0)));
  CHECK(at235("a**2") == Approx(4));
  CHECK(at235("a ** 2 * b") == Approx(12));
  CHECK(at235("2^-1^2") == Approx(0.5));
}

TEST_CASE("numbers are read as Python writes them, decimals exactly", "[reader]") {
  CHECK(core::parseExpression("2.", "x").is_equal(ex(2)));
  CHECK(core::parseExpression(".5", "x").is_equal(numeric(1, 2)));
  CHECK(core::parseExpression("1e-3", "x").is_equal(numeric(1, 1000)));
  CHECK(core::parseExpression("3E+2", "x").is_equal(ex(300)));
  CHECK(core::parseExpression("2.5e1", "x").is_equal(ex(25)));
  CHECK(core::parseExpression("0.95", "x").is_equal(numeric(19, 20)));
  CHECK(core::parseExpression("00", "x").is_equal(ex(0)));
  CHECK(core::parseExpression("007.5", "x").is_equal(numeric(15, 2)));  // a decimal may have leading zeros
  CHECK(errorOf("007") == "the number 007 has a leading zero, which Python refuses: write 7");
}

TEST_CASE("a function name followed by a space and '(' is a call, as in Python", "[reader]") {
  CHECK(at235("sin (b)") == Approx(std::sin(3.0)));
  CHECK(at235("atan2(a, b)") == Approx(std::atan2(2.0, 3.0)));
  CHECK(at235("abs(-a) + sign(-b) + sqrt(b) + exp(0) + log(c)") == Approx(2 - 1 + std::sqrt(3.0) + 1 + std::log(5.0)));
}

TEST_CASE("exam names are symbols: I, beta, S, Q, N, O, gamma, zeta, max", "[reader]") {
  for (const char* n : {"I", "beta", "S", "Q", "N", "O", "gamma", "zeta", "max", "len", "Si", "oo"})
    CHECK(core::parseExpression(std::string("2*") + n, "x").is_equal(2 * core::sym(n)));
}

TEST_CASE("the forms the grammar refuses get a one-line error at their column", "[reader]") {
  CHECK(errorOf("2a") == "cannot parse expression '2a': expected an operator, got 'a' (a product is written with '*': "
                         "2*a) at column 2");
  CHECK(errorOf("a//b") == "cannot parse expression 'a//b': '//' (floor division) is not supported at column 2");
  CHECK(errorOf("a % b") == "cannot parse expression 'a % b': unexpected '%' at column 3");
  CHECK(errorOf("0^0") ==
        "cannot evaluate expression '0^0': 0^0 is not defined (SymPy reads it as 1; write 1 or leave the power out) "
        "at column 2");
  CHECK(errorOf("atan2(0, 0)") ==
        "cannot evaluate expression 'atan2(0, 0)': atan2(0, 0) is not defined (SymPy reads nan, GiNaC 0) at column 1");
  CHECK(errorOf("binomial(4, 2)").rfind("cannot parse expression 'binomial(4, 2)': unknown function 'binomial'", 0) == 0);
  CHECK(errorOf("tgamma(3)").find("unknown function 'tgamma'") != std::string::npos);
  CHECK(errorOf("sin x") == "cannot parse expression 'sin x': 'sin' is a function: write sin(x) at column 1");
  CHECK(errorOf("atan2(a)") == "cannot parse expression 'atan2(a)': atan2 takes 2 arguments, got 1 at column 1");
  CHECK(errorOf("sin(a,)") == "(no error)");  // Python's trailing comma
  CHECK(errorOf("atan2(a, b,)") == "(no error)");
  CHECK(errorOf("sin(a,,)") == "cannot parse expression 'sin(a,,)': unexpected ',' at column 7");
  CHECK(errorOf("sin(,)").rfind("cannot parse expression 'sin(,)': unexpected ','", 0) == 0);
  CHECK(errorOf("sin(a, b)") == "cannot parse expression 'sin(a, b)': sin takes 1 argument, got 2 at column 1");
  CHECK(errorOf("log(0)") == "cannot evaluate expression 'log(0)': log of this argument is not defined at column 1");
  CHECK(errorOf("2^2^2^2^2").find("too large to compute exactly (about 10^19728)") != std::string::npos);
  // GiNaC raises a sum's numeric content on its own ((sin(1) + 1/5)^n = 5^-n (5 sin(1) + 1)^n): found by the fuzzer
  CHECK(errorOf("(sin(165) + 15.6)**10**20").find("too large to compute exactly") != std::string::npos);
  CHECK(errorOf("(sqrt(2) + 1/3)^(10^6)").find("too large to compute exactly") != std::string::npos);
  CHECK(errorOf("(sin(1) + 1)^100") == "(no error)");
  // a complex exact base: GiNaC computed (1.7 - (3i)^-263)^13000 exactly for 42 s (found by the fuzzer)
  CHECK(errorOf("(1.7-sqrt(-9)^-(11*22+21))**(13*1.0*10*10*10)").find("too large to compute exactly") !=
        std::string::npos);
  CHECK(errorOf("(1+sqrt(-1))^100000").find("too large to compute exactly") != std::string::npos);
  // GiNaC combines (x^-29)^29 into x^-841, and abs of it expanded for 14 s: the limit holds for the argument
  CHECK(errorOf("abs(5.6^-((I*q1)**-29)**29)").find("exponents larger than 64 are not supported") !=
        std::string::npos);
  CHECK(errorOf("sin(x^60*x^60)").find("the argument of sin at column 1 has one once its powers are combined") !=
        std::string::npos);
  CHECK(errorOf("sin(x^60)*x^4") == "(no error)");
  CHECK(errorOf("a**") == "cannot parse expression 'a**': the expression ends too early at column 4");
  CHECK(errorOf("a***b") == "cannot parse expression 'a***b': unexpected '*' at column 4");
  CHECK(errorOf("()") == "cannot parse expression '()': unexpected ')' at column 2");
  CHECK(errorOf("a)") == "cannot parse expression 'a)': unexpected ')' at column 2");
  CHECK(errorOf("Pi").rfind("'Pi' cannot be a symbol: pi is the constant", 0) == 0);
}

TEST_CASE("deep input is an error, never a stack overflow", "[reader]") {
  CHECK(errorOf(std::string(150, '(') + "a" + std::string(150, ')')).find("nested too deeply") != std::string::npos);
  std::string chain = "2";
  for (int i = 0; i < 5000; ++i) chain += "^1";
  CHECK(errorOf(chain) == "(no error)");  // a chain of 5,000 powers is a loop, not a recursion
  std::string signs = "a*" + std::string(99, '-') + "b";
  CHECK(errorOf(signs) == "(no error)");
  CHECK(errorOf("a*" + std::string(101, '-') + "b").find("too many signs in a row") != std::string::npos);
}

TEST_CASE("a substituted value that makes 0^0, atan2(0, 0) or a huge exact power is refused", "[reader]") {
  const ex a = core::sym("a"), b = core::sym("b");
  const core::Values zero = core::resolveValues({{"a", 0}, {"b", 0}}, "values");
  CHECK_THROWS_WITH(zero.subs(GiNaC::pow(a, b)), Catch::Contains("0^0 is not defined"));
  CHECK_THROWS_WITH(zero.subs(GiNaC::atan2(a, b)), Catch::Contains("atan2(0, 0) is not defined"));
  const core::Values big = core::resolveValues({{"a", 7}, {"b", core::parseExpression("10^8", "x")}}, "values");
  CHECK_THROWS_WITH(big.subs(GiNaC::pow(a, b)), Catch::Contains("too large to compute exactly"));
  CHECK(big.subs(GiNaC::pow(b, 2)).is_equal(core::parseExpression("10^16", "x")));
  const core::Values third = core::resolveValues({{"a", core::parseExpression("10^8", "x")}}, "values");
  CHECK_THROWS_WITH(third.subs(GiNaC::pow(GiNaC::sin(ex(1)) + GiNaC::numeric(1, 3), a)),
                    Catch::Contains("too large to compute exactly"));
}

TEST_CASE("a power of a power GiNaC combines into an exact power of 19 digits is refused, not computed", "[reader][hardening]") {
  // ((8.8^9.3)^cos(5.2))^(8.8^19/cos(5.2)) = 8.8^(9.3 * 8.8^19): GiNaC multiplied the exponents and computed the
  // exact power for minutes (found by the expression fuzzer; neither exponent is a number as written)
  for (const char* text : {"((8.8**9.3)^cos(5.2))^(8.8**19/cos(5.2))", "q1**((8.8**9.3)^cos(5.2))^(8.8**19/cos(5.2))",
                           "(cos(q1**abs(8.8))**((8.8**9.3)^cos(5.2))^(8.8**19/cos(5.2)))**(+15)"}) {
    INFO(text);
    CHECK_THROWS_WITH(core::parseExpression(text, "x"), Catch::Contains("the power is too large to compute exactly"));
  }
  // what GiNaC keeps as written is read: a constant to a large exponent that is no number
  CHECK_NOTHROW(core::parseExpression("1.0001^(2500*pi)", "x"));
  CHECK_NOTHROW(core::parseExpression("(2^(1/3))^(3*pi)", "x"));
  CHECK_NOTHROW(core::parseExpression("sin((8.8+8.8)**13**8.8)", "x"));
}

namespace {

// A random expression tree: its text with the fewest parentheses the grammar allows, and its value built
// directly with GiNaC's operators (no reader involved).
struct Tree {
  std::string text;
  ex value;
  int precedence;  // 1 sum, 2 term, 3 unary, 4 power, 5 atom
};

class TreeMaker {
 public:
  explicit TreeMaker(unsigned seed) : rng_(seed) {}

  Tree make(int depth) {
    const int k = pick(depth <= 0 ? 3 : 11);
    switch (k) {
      case 0: {
        const int n = pick(20);
        return {std::to_string(n), ex(n), 5};
      }
      case 1: {
        const int whole = pick(10), tenths = pick(10);
        return {std::to_string(whole) + "." + std::to_string(tenths), numeric(whole * 10 + tenths, 10), 5};
      }
      case 2: {
        static const char* names[] = {"a", "b", "c", "I", "beta", "S"};
        const char* n = names[pick(6)];
        return {n, core::sym(n), 5};
      }
      case 3: case 4: return binary(depth, pick(2) ? "+" : "-", 1);
      case 5: case 6: return binary(depth, pick(2) ? "*" : "/", 2);
      case 7: {
        const Tree x = make(depth - 1);
        const bool minus = pick(2);
        return {(minus ? "-" : "+") + space() + wrap(x, 3), minus ? -x.value : x.value, 3};
      }
      case 8: {
        const Tree b = make(depth - 1);
        const int e = static_cast<int>(pick(7)) - 3;
        const std::string et = e < 0 ? "-" + std::to_string(-e) : std::to_string(e);
        return {wrap(b, 5) + space() + (pick(2) ? "^" : "**") + space() + et, GiNaC::pow(b.value, e), 4};
      }
      case 9: {
        static const char* fs[] = {"sin", "cos", "exp", "atan", "sqrt"};
        const std::string f = fs[pick(5)];
        const Tree x = make(depth - 1);
        ex v = f == "sin" ? GiNaC::sin(x.value) : f == "cos" ? GiNaC::cos(x.value) : f == "exp" ? GiNaC::exp(x.value)
             : f == "atan" ? GiNaC::atan(x.value) : GiNaC::sqrt(x.value);
        return {f + "(" + x.text + ")", v, 5};
      }
      default: {  // a power chain with a signed exponent: b ^ -(c ^ d)
        const Tree b = make(0), c = make(0);
        const int d = static_cast<int>(pick(3)) + 1;
        return {wrap(b, 5) + "^-" + wrap(c, 5) + "^" + std::to_string(d),
                GiNaC::pow(b.value, -GiNaC::pow(c.value, d)), 4};
      }
    }
  }

 private:
  std::mt19937 rng_;
  unsigned pick(unsigned n) { return std::uniform_int_distribution<unsigned>(0, n - 1)(rng_); }
  std::string space() { return pick(3) == 0 ? " " : ""; }
  static std::string wrap(const Tree& t, int atLeast) { return t.precedence >= atLeast ? t.text : "(" + t.text + ")"; }

  Tree binary(int depth, const std::string& op, int precedence) {
    const Tree l = make(depth - 1), r = make(depth - 1);
    ex v = op == "+" ? l.value + r.value : op == "-" ? l.value - r.value : op == "*" ? l.value * r.value
                                                                           : l.value / r.value;
    return {wrap(l, precedence) + space() + op + space() + wrap(r, precedence + 1), v, precedence};
  }
};

}  // namespace

TEST_CASE("random expression trees printed with the fewest parentheses read back equal to the tree", "[reader]") {
  int compared = 0, refusedBoth = 0;
  for (unsigned seed = 1; seed <= 5000; ++seed) {
    TreeMaker maker(seed);
    Tree t;
    bool built = true;
    try {
      t = maker.make(4);
    } catch (const std::exception&) {
      built = false;  // 1/0, 0^-1: GiNaC refuses to build the tree
    }
    if (!built) continue;
    INFO(t.text);
    ex read;
    try {
      read = core::parseExpression(t.text, "x");
    } catch (const InputError& e) {
      // only what the tree itself cannot be: 0^0 and too large numbers are refused by both readings
      ++refusedBoth;
      CHECK_THAT(e.message(), Catch::Contains("0^0") || Catch::Contains("too large") ||
                                  Catch::Contains("exponents larger") || Catch::Contains("not a real") ||
                                  Catch::Contains("division by zero") || Catch::Contains("terms"));
      continue;
    }
    CHECK((read - t.value).is_zero());
    ++compared;
  }
  CHECK(compared > 4000);
}
