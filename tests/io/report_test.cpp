#include <catch2/catch.hpp>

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
