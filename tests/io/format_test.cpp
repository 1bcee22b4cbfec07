#include <catch2/catch.hpp>

#include <cstdlib>
#include <random>
#include <sstream>
#include <string>

#include "robosolve/core/expr.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/io/report.hpp"
#include "support/random_expression.hpp"

using namespace robosolve;
using core::ex;

namespace {

// A factor in parentheses that opens with a minus sign: -(...) is fine, (-a - b) is not.
bool hasDoubleNegative(const std::string& s) {
  for (size_t i = 0; i + 1 < s.size(); ++i)
    if (s[i] == '(' && s[i + 1] == '-' && (i == 0 || s[i - 1] != '\\')) return true;
  return false;
}

bool parsesBackEqual(const ex& e, const std::string& text) {
  return (core::parseExpression(text, "printed") - e).normal().is_zero();
}

}  // namespace

TEST_CASE("a sum factor whose terms are all negative prints as a positive sum behind the coefficient", "[format]") {
  ex I2 = core::sym("I2"), m2 = core::sym("m2"), mp = core::sym("mp"), q2 = core::sym("q2"), dq1 = core::sym("dq1");
  ex l2 = core::sym("l2"), d2 = core::sym("d2");
  // the user reports: T2 = ... - 1/2*(-I2 - (m2 + mp)*q2^2 ...), c = -2*(-(m2 + mp)*q2 + ...)
  ex t2 = GiNaC::mul(GiNaC::exvector{GiNaC::numeric(-1, 2), -I2 - (m2 + mp) * GiNaC::pow(q2, 2), GiNaC::pow(dq1, 2)});
  ex c = GiNaC::mul(GiNaC::exvector{ex(-2), -(m2 + mp) * q2 + m2 * d2 - mp * l2, dq1});
  for (const ex& e : {t2, c, ex(t2 + c)}) {
    std::string s = io::formatText(e);
    INFO(s);
    CHECK_FALSE(hasDoubleNegative(s));
    CHECK(parsesBackEqual(e, s));
    CHECK_FALSE(hasDoubleNegative(io::formatLatex(e)));
  }
  CHECK(io::formatText(t2) == "1/2*(I2 + (m2 + mp)*q2^2)*dq1^2");
  CHECK(io::formatText(c) == "2*((m2 + mp)*q2 - m2*d2 + mp*l2)*dq1");
  ex square = GiNaC::pow(-I2 - m2 * q2, 2), cube = GiNaC::pow(-I2 - m2 * q2, 3) * dq1;
  CHECK(io::formatText(square) == "(I2 + m2*q2)^2");
  CHECK(io::formatText(cube) == "-(I2 + m2*q2)^3*dq1");
}

TEST_CASE("random signed products print without double negatives and parse back equal", "[format]") {
  std::mt19937 rng(11);
  const std::vector<ex> syms = {core::sym("m1"), core::sym("m2"), core::sym("l1"), core::sym("dc2"),
                                core::sym("I2"), core::sym("q2"), core::sym("dq1"), core::sym("g0")};
  std::uniform_int_distribution<int> pick(0, static_cast<int>(syms.size()) - 1), coeff(-6, 6), count(1, 4);
  auto monomial = [&] {
    ex t = 1;
    for (int k = count(rng) - 1; k-- > 0;) t *= syms[pick(rng)];
    int c = coeff(rng);
    return (c == 0 ? 1 : c) * t * syms[pick(rng)];
  };
  for (int trial = 0; trial < 300; ++trial) {
    GiNaC::exvector factors{GiNaC::numeric(coeff(rng), 1 + std::abs(coeff(rng)))};
    for (int f = count(rng); f-- > 0;) {
      GiNaC::exvector terms;
      for (int k = 1 + count(rng); k-- > 0;) terms.push_back(monomial());
      int power = count(rng) - 2;  // -1 .. 2: sums in the denominator, squared
      factors.push_back(GiNaC::pow(GiNaC::add(terms), power == 0 ? 1 : power));
    }
    factors.push_back(syms[pick(rng)]);
    ex e = GiNaC::mul(factors) + monomial();
    std::string s = io::formatText(e);
    INFO(e << "  printed  " << s);
    CHECK_FALSE(hasDoubleNegative(s));
    CHECK(parsesBackEqual(e, s));
  }
}

TEST_CASE("square roots of numbers are combined when printed", "[format]") {
  ex m2 = core::sym("m2"), dc2 = core::sym("dc2");
  CHECK(io::formatText(GiNaC::sqrt(ex(3)) * GiNaC::sqrt(ex(6))) == "3*sqrt(2)");
  CHECK(io::formatText(m2 * dc2 * GiNaC::sqrt(ex(3)) * GiNaC::sqrt(ex(6)) / 12) == "1/4*sqrt(2)*m2*dc2");
  CHECK(io::formatText(GiNaC::sqrt(ex(3)) * GiNaC::sqrt(ex(6)) / 12) == "sqrt(2)/4");
  CHECK(io::formatLatex(GiNaC::sqrt(ex(3)) * GiNaC::sqrt(ex(6))) == "3 \\sqrt{2}");
}

TEST_CASE("floats inside expressions get the requested decimals", "[format]") {
  ex m2 = core::sym("m2"), l1 = core::sym("l1");
  ex c = GiNaC::cos(GiNaC::numeric(7, 10)).evalf();  // 0.76484218728448842626
  CHECK(io::formatText(c * m2 * l1) == "0.7648*m2*l1");
  CHECK(io::formatText(c * m2 * l1, 8) == "0.76484219*m2*l1");
  CHECK(io::formatText(GiNaC::numeric(0.5) * m2) == "0.5*m2");
  CHECK(io::formatText(c + m2, 2) == "0.76 + m2");
  CHECK(io::formatText(c * m2 / l1) == "0.7648*m2/l1");
}

TEST_CASE("numbers keep their decimals and print the shortest round trip from 15 decimals on", "[format]") {
  CHECK(io::formatNumber(250, 4) == "250.0000");
  CHECK(io::formatNumber(0.32, 4) == "0.3200");
  CHECK(io::formatNumber(-1e-17, 4) == "-1.0000e-17");  // a residual is said, not rounded to 0
  CHECK(io::formatNumber(8.128e-12, 4) == "8.1280e-12");
  CHECK(io::formatNumber(-1e-17, 4, 1.0) == "0.0000");  // rounding noise beside an entry of 1
  CHECK(io::formatNumber(-0.0, 4) == "0.0000");
  CHECK(io::formatNumber(2e-5, 4, 1.0) == "2.0000e-05");
  CHECK(io::formatNumber(-0.0039, 2) == "-3.90e-03");  // not -0.00 at --precision 2
  CHECK(io::formatNumber(0.3, 0) == "3e-01");
  CHECK(io::formatNumber(0.0039, 2, 1.0) == "3.90e-03");
  CHECK(io::formatNumber(0.32, 17) == "0.32");
  CHECK(io::formatNumber(0.1 + 0.2, 17) == "0.30000000000000004");
  CHECK(io::formatNumber(1.0 / 3.0, 15) == "0.333333333333333");
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-1000, 1000);
  for (int i = 0; i < 1000; ++i) {
    double x = u(rng);
    CHECK(std::strtod(io::formatNumber(x, 17).c_str(), nullptr) == x);
  }
}

TEST_CASE("huge and tiny numbers print in scientific notation", "[format]") {
  CHECK(io::formatNumber(1.23456e308, 4) == "1.2346e+308");
  CHECK(io::formatNumber(2.5e6, 4) == "2.5000e+06");
  CHECK(io::formatNumber(999999.5, 4) == "999999.5000");
  CHECK(io::formatNumber(6e-5, 4) == "6.0000e-05");
  ex m1 = core::sym("m1");
  ex huge = core::exactNumber(1e308);  // an exact 309-digit integer
  CHECK(io::formatText(huge) == "1e+308");
  CHECK(io::formatText(huge * m1) == "1e+308*m1");
  CHECK(io::formatText(GiNaC::numeric(123456789012345LL) * m1) == "123456789012345*m1");  // 15 digits: exact
  CHECK(io::formatLatex(huge * m1) == "1 \\cdot 10^{308} m_{1}");
  CHECK(io::formatText(huge * huge / 3 * m1) == "3.3333e+615*m1");  // beyond the range of a double
  CHECK(io::formatText(1 / huge) == "1e-308");
  CHECK(io::formatText((huge * huge + GiNaC::numeric(0.5)) * m1) == "1e+616*m1");  // a float past a double's range
  // the JSON symbolic strings stay exact
  CHECK(io::sympyString(huge).size() == 309);
}

TEST_CASE("a text or LaTeX item with an exact number printed rounded says so; 15 digits print exact", "[format]") {
  ex m1 = core::sym("m1");
  bool rounded = false;
  io::formatText(GiNaC::numeric(123456789012345LL) * m1, 4, &rounded);
  CHECK_FALSE(rounded);
  io::formatText(GiNaC::numeric("1234567890123456789") * m1, 4, &rounded);
  CHECK(rounded);
  io::Report r;
  r.problem = "inertia";
  r.add("Inertia matrix", io::Item{"/M", "M(q)", io::Value::expr(GiNaC::numeric("1234567890123456789") * m1), false, ""});
  r.add("Inertia matrix", io::Item{"/T", "T", io::Value::expr(GiNaC::numeric(12) * m1), false, ""});
  const std::string text = io::toText(r, {}), note = "exact numbers of more than 15 digits are printed rounded";
  CHECK(text.find(note) != std::string::npos);
  CHECK(text.find(note) == text.rfind(note));  // under M(q) only
  CHECK(io::toLatex(r, {}).find(note) != std::string::npos);
  CHECK(io::toJson(r).dump().find("1234567890123456789") != std::string::npos);
}

TEST_CASE("a tiny float factor in an expression is not printed as zero", "[format]") {
  CHECK(io::formatText(GiNaC::numeric(1e-17) * core::sym("m2")) == "1e-17*m2");
  CHECK(io::formatFloat(0.0, 4) == "0");
  CHECK(io::formatFloat(-2.5, 4) == "-2.5");
}

TEST_CASE("text and LaTeX print an expression alike whatever order its symbols were made in", "[format]") {
  // exam-notation names (c1, s12) too: their order in a sum has its own key
  const auto first = testing::symbolsMadeIn({"a", "c1", "s12", "m2", "dq1"}, 0),
             second = testing::symbolsMadeIn({"dq1", "m2", "s12", "c1", "a"}, 5);
  int differentStorage = 0;
  for (unsigned seed = 0; seed < 2000; ++seed) {
    std::mt19937 r1(seed), r2(seed);
    ex e1, e2;
    try {
      e1 = testing::randomExpression(r1, first, 3), e2 = testing::randomExpression(r2, second, 3);
    } catch (const std::exception&) {  // 1/0
      continue;
    }
    std::ostringstream g1, g2;
    g1 << e1;
    g2 << e2;
    if (g1.str() != g2.str()) ++differentStorage;
    INFO("seed " << seed << ": GiNaC prints " << g1.str() << " and " << g2.str());
    CHECK(io::formatText(e1) == io::formatText(e2));
    CHECK(io::formatLatex(e1) == io::formatLatex(e2));
  }
  CHECK(differentStorage > 100);
}

TEST_CASE("a number beside a single sum in a LaTeX fraction keeps the sum's parentheses", "[format][latex]") {
  auto P = [](const char* s) { return core::parseExpression(s, "test"); };
  CHECK(io::formatLatex(P("1/(a + b)")) == "\\frac{1}{a + b}");
  CHECK(io::formatLatex(P("(a + b)/c")) == "\\frac{a + b}{c}");
  const std::string twoHundred = io::formatLatex(P("(a + b)/(200*(c + d))"));
  CHECK(twoHundred.find("{200 (c + d)}") != std::string::npos);
  const std::string three = io::formatLatex(P("3*(a + b)/c"));
  CHECK(three.find("3 (a + b)") != std::string::npos);
}

TEST_CASE("a number in a sentence is printed at the report's precision, and with 6 digits in JSON", "[format]") {
  const std::string s = "kp_min = " + io::proseNumber(60.82201234) + " < " + io::proseNumber(150) + " = K_P,min";
  CHECK(io::withNumbers(s, 2) == "kp_min = 60.82 < 150 = K_P,min");
  CHECK(io::withNumbers(s, 6) == "kp_min = 60.822012 < 150 = K_P,min");
  CHECK(io::withNumbers(s, -1) == "kp_min = 60.822 < 150 = K_P,min");
  CHECK(io::withNumbers("residual " + io::proseNumber(1.5e-13), 4) == "residual 1.5e-13");
  // a marker that is not a number (a case's own control characters) is left for the printer to escape
  const std::string foreign = std::string("name \x02") + "abc\x03";
  CHECK(io::withNumbers(foreign, 4) == foreign);
  CHECK(io::withNumbers("no number", 4) == "no number");
}

TEST_CASE("a cancelled fraction prints alike whatever order its symbols were made in", "[format]") {
  // GiNaC's normal form picks the signs of numerator and denominator by storage order; the printed choice must not
  const auto first = testing::symbolsMadeIn({"a", "c1", "s12", "m2", "dq1"}, 0),
             second = testing::symbolsMadeIn({"dq1", "m2", "s12", "c1", "a"}, 5);
  const std::vector<std::string> names = {"a", "c1", "s12", "m2", "dq1"};
  int cancelledOnes = 0;
  for (unsigned seed = 0; seed < 500; ++seed) {
    auto fraction = [&](const std::map<std::string, ex>& syms) {
      std::mt19937 rng(seed);
      auto poly = [&]() {
        ex p = 0;
        for (int k = 0; k < 1 + static_cast<int>(rng() % 3); ++k)
          p += GiNaC::numeric(static_cast<int>(rng() % 7) - 3) * syms.at(names[rng() % 5]) * syms.at(names[rng() % 5]);
        return p.is_zero() ? syms.at("a") : p;
      };
      const ex P = poly(), Q = poly(), R = poly();
      return std::make_pair((P * Q).expand() / (P * R).expand(), R);
    };
    const auto [e1, r1] = fraction(first);
    const auto [e2, r2] = fraction(second);
    if (r1.is_zero()) continue;
    INFO("seed " << seed << ": " << e1 << " and " << e2);
    const std::string t1 = io::formatText(e1);
    CHECK(t1 == io::formatText(e2));
    CHECK(io::formatLatex(e1) == io::formatLatex(e2));
    std::ostringstream g;
    g << e1;
    if (t1.size() + 4 < g.str().size()) ++cancelledOnes;
  }
  CHECK(cancelledOnes > 100);
}
