// io::sympyString walks GiNaC's stored pairs itself (for speed) and prints SymPy's syntax (x**2, sqrt(3),
// pi) in an order of its own: the text reads back to the same expression, and equal expressions print
// alike whatever order GiNaC stores their terms in (GiNaC orders by hash values that depend on the order
// symbols were made in and on the build; the JSON answers must not).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <map>
#include <random>
#include <sstream>

#include "robosolve/check/same_function.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/reader.hpp"
#include "robosolve/core/sign.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/random_expression.hpp"

namespace fs = std::filesystem;
using namespace robosolve;
using core::ex;
using testing::randomExpression;
using testing::symbolsMadeIn;
using testing::withSymbolsMadeAgain;

namespace {

void checkReadsBack(const ex& e) {
  const std::string text = io::sympyString(e);
  INFO("printed: " << text);
  const check::Sameness same = check::sameFunction(core::parseExpression(text, "printed"), e, 1e-12, 3);
  CHECK((same == check::Sameness::Exact || same == check::Sameness::Numeric));
}

}  // namespace

TEST_CASE("sympyString prints an expression alike whatever order its symbols were made in", "[report]") {
  const auto first = symbolsMadeIn({"a", "b", "c", "d", "f"}, 0),  // not e: Euler's number to SymPy
             second = symbolsMadeIn({"f", "d", "c", "b", "a"}, 7), third = symbolsMadeIn({"c", "a", "d", "f", "b"}, 3);
  int differentStorage = 0;
  for (unsigned seed = 0; seed < 3000; ++seed) {
    std::mt19937 r1(seed), r2(seed), r3(seed);
    ex e1, e2, e3;
    try {
      e1 = randomExpression(r1, first, 3), e2 = randomExpression(r2, second, 3), e3 = randomExpression(r3, third, 3);
    } catch (const std::exception&) {  // 1/0
      continue;
    }
    std::ostringstream g1, g2;
    g1 << GiNaC::python << e1;
    g2 << GiNaC::python << e2;
    if (g1.str() != g2.str()) ++differentStorage;
    INFO("seed " << seed << ": GiNaC prints " << g1.str() << " and " << g2.str());
    const std::string s1 = io::sympyString(e1);
    CHECK(s1 == io::sympyString(e2));
    CHECK(s1 == io::sympyString(e3));
  }
  CHECK(differentStorage > 100);  // the test sees GiNaC's own order differ
}

TEST_CASE("sympyString writes random expressions that read back to themselves", "[report]") {
  const auto syms = symbolsMadeIn({"a", "b", "c", "d", "f"}, 0);
  std::map<std::string, ex> named;
  for (const auto& [name, s] : syms) named.emplace(name, core::sym(name));  // the reader's own symbols
  for (unsigned seed = 0; seed < 1000; ++seed) {
    std::mt19937 rng(seed);
    INFO("seed " << seed);
    ex e;
    try {
      e = randomExpression(rng, named, 3);
    } catch (const std::exception&) {  // 1/0
      continue;
    }
    checkReadsBack(e);
  }
}

TEST_CASE("sympyString prints every expression of every bundled case alike over symbols made in another order", "[report]") {
  const fs::path root(ROBOSOLVE_SOURCE_DIR);
  int exprs = 0;
  for (const char* dir : {"cases", "bench/cases"})
    for (const auto& f : fs::recursive_directory_iterator(root / dir)) {
      if (f.path().extension() != ".json") continue;
      INFO("case " << f.path().string());
      std::ifstream in(f.path());
      const nlohmann::json j = nlohmann::json::parse(in);
      io::Node node(j, "");
      problems::Solution s;
      try {
        s = problems::solveCase(node, "", {});
      } catch (const Error&) {  // a bench case past the symbolic limits
        continue;
      }
      for (const auto& section : s.report.sections)
        for (const auto& item : section.items)
          for (const auto& e : item.value.exprs) {
            INFO(io::sympyString(e));
            CHECK(io::sympyString(e) == io::sympyString(withSymbolsMadeAgain(e)));
            ++exprs;
          }
    }
  CHECK(exprs > 1000);
}

TEST_CASE("sympyString prints signs, fractions, floats, powers and functions that read back", "[report]") {
  const ex x = core::sym("x"), y = core::sym("y"), m2 = core::sym("m2");
  const ex half = GiNaC::numeric(1, 2);
  for (const ex& e : std::vector<ex>{
           -x, -x / 2, 3 * x / 4 - y, x - 2 * y + 1, -3 - x, -(x + y) * m2, ex(-5) / 3, 1 / x, pow(x, -2) * y,
           pow(x + y, -1), pow(x - y, 3), -pow(y - x, 3) * m2, pow(x + y, half), pow(x, half) * 3,
           pow(ex(3), half) * x - pow(ex(2), half), pow(GiNaC::numeric(3, 2), half) * x, ex(1.5) * x,
           ex(-2.25) * x + y, ex(1e-30) * x, ex(1e300) * x, GiNaC::cos(x - y) * GiNaC::sin(2 * x), GiNaC::atan2(y, x),
           GiNaC::exp(-x) * GiNaC::abs(y), GiNaC::Pi * x / 6, pow(ex(10), 40) * x + pow(ex(7), 30),
           GiNaC::numeric(1, 3) * pow(x, 3), -GiNaC::numeric(7, 2) * pow(x + 1, 2) * GiNaC::cos(y)})
    checkReadsBack(e);
  CHECK(io::sympyString(-x / 2) == "-1/2*x");
  CHECK(io::sympyString(x - 2 * y + 1) == "1+x-2*y");
  CHECK(io::sympyString(pow(y - x, 3) * m2) == "-m2*(x-y)**3");
  CHECK(io::sympyString(pow(y - x, 2)) == "(x-y)**2");
  CHECK(io::sympyString(pow(y - x, -1)) == "-(x-y)**(-1)");
}

TEST_CASE("sympyString writes square roots of integers as sqrt and only those", "[report]") {
  const ex x = core::sym("x");
  const std::string s3 = io::sympyString(pow(ex(3), GiNaC::numeric(1, 2)) * x);
  CHECK((s3 == "sqrt(3)*x" || s3 == "x*sqrt(3)"));
  // (3/2)^(1/2) is no 3/sqrt(2), (-3)^(1/2) no -sqrt(3)
  const std::string s32 = io::sympyString(pow(GiNaC::numeric(3, 2), GiNaC::numeric(1, 2)) * x);
  INFO(s32);
  CHECK(s32.find("/sqrt(2)") == std::string::npos);
  CHECK(io::sympyString(pow(ex(-3), GiNaC::numeric(1, 2)) * x).find("(-3)**(1/2)") != std::string::npos);
  // also inside what GiNaC prints itself (functions of its own printing, sign here)
  const std::string sg = io::sympyString(core::sign(x - pow(ex(2), GiNaC::numeric(1, 2))));
  INFO(sg);
  CHECK(sg.find("sqrt(2)") != std::string::npos);
  CHECK(sg.find("**(1/2)") == std::string::npos);
}
