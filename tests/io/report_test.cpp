#include <catch2/catch.hpp>

#include <random>

#include "robosolve/core/reader.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/io/report.hpp"

using namespace robosolve;
using core::ex;

TEST_CASE("JSON strings use SymPy's spelling without touching names", "[report]") {
  ex a2 = core::sym("a_2"), pi1 = core::sym("Pi_1");
  auto s3 = io::sympyString(GiNaC::sqrt(ex(3)) * core::sym("x"));
  CHECK((s3 == "x*sqrt(3)" || s3 == "sqrt(3)*x"));
  CHECK(io::sympyString(GiNaC::sqrt(a2)) == "a_2**(1/2)");
  auto sp = io::sympyString(GiNaC::Pi * pi1);
  CHECK((sp == "pi*Pi_1" || sp == "Pi_1*pi"));
  CHECK(io::sympyString(GiNaC::pow(core::sym("x"), 2)) == "x**2");
}

TEST_CASE("text expressions read as an examiner writes them", "[report]") {
  ex m1 = core::sym("m1"), m2 = core::sym("m2"), l1 = core::sym("l1");
  CHECK(io::formatText(GiNaC::Pi / 6) == "pi/6");
  CHECK(io::formatText((m1 + 3 * m2) * GiNaC::pow(l1, 2) / 3) == "1/3*(m1 + 3*m2)*l1^2");
  CHECK(io::formatLatex(GiNaC::Pi / 6) == "\\frac{\\pi}{6}");
}

TEST_CASE("an item marked jsonOnly is in the JSON output and printed in neither text nor LaTeX", "[report]") {
  io::Report r;
  r.problem = "trajectory";
  r.add("Minimum time", io::Item{"/minimum_time/joints/0/joint", "joint 1: joint", io::Value::integer(1), true, "", true});
  r.add("Minimum time", io::Item{"/minimum_time/joints/0/T", "joint 1: T", io::Value::number(2.5), true, ""});
  const std::string text = io::toText(r, {}), latex = io::toLatex(r, {});
  CHECK(text.find("joint 1: T = 2.5000") != std::string::npos);
  CHECK(text.find("joint 1: joint") == std::string::npos);
  CHECK(latex.find("joint") != std::string::npos);  // the T line
  CHECK(latex.find("joint 1: joint") == std::string::npos);
  CHECK(latex.find("\\text{joint}") == std::string::npos);
  CHECK(io::toJson(r)["numeric"]["minimum_time"]["joints"][0]["joint"] == 1);
}

TEST_CASE("text takes quarter turns and a leading minus out of cos and sin, and the printed form reads back equal",
          "[report]") {
  const ex t = core::sym("t"), a = core::sym("a");
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> at(-2, 2);
  const std::vector<ex> xs = {t, -t, 2 * t - 3 * a, (3 * GiNaC::pow(t, 2) - 2 * GiNaC::pow(t, 3)) * GiNaC::Pi / 2,
                              (2 * GiNaC::pow(t, 3) - 3 * GiNaC::pow(t, 2)) * GiNaC::Pi / 2, a - t, -t - a,
                              -2 * t - 3 * a, -t - GiNaC::Pi / 3};  // the last three: no term to open the angle with a plus
  int checked = 0;
  for (const auto& x : xs)
    for (int k = -5; k <= 5; ++k)
      for (int f = 0; f < 2; ++f) {
        const ex arg = x + k * GiNaC::Pi / 2;
        const ex e = a * (f ? GiNaC::cos(arg) : GiNaC::sin(arg)) + t;
        for (bool full : {false, true}) {
          io::Report r;
          r.problem = "trajectory";
          r.add("S", io::Item{"/e", "e", io::Value::expr(e), false, ""});
          io::PrintOptions opt;
          opt.fullNotation = full;
          std::string text = io::toText(r, opt);
          const size_t from = text.find("e = ") + 4;
          text = text.substr(from, text.find('\n', from) - from);
          INFO(text);
          CHECK(text.find("pi/2") == std::string::npos);  // no quarter turn left in an argument
          CHECK(text.find("(-") == std::string::npos);    // cos(-x), sin(-x), sin(-t - a)
          const ex back = core::parseExpression(text, "e");
          for (int s = 0; s < 3; ++s) {
            GiNaC::exmap v{{t, at(rng)}, {a, at(rng)}};
            const double want = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(e.subs(v))).to_double();
            const double got = GiNaC::ex_to<GiNaC::numeric>(GiNaC::evalf(back.subs(v))).to_double();
            CHECK(got == Approx(want).margin(1e-12));
          }
          ++checked;
        }
      }
  CHECK(checked == 9 * 11 * 2 * 2);
}
