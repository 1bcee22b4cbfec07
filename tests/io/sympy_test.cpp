// io::sympyString walks GiNaC's stored pairs itself (for speed); it must print what GiNaC's own Python
// printer prints, up to SymPy's two spellings (sqrt(3) for 3**(1/2), pi for Pi).
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <regex>
#include <sstream>

#include "robosolve/core/error.hpp"
#include "robosolve/core/sign.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"

namespace fs = std::filesystem;
using namespace robosolve;
using core::ex;

namespace {

std::string ginacPython(const ex& e) {
  std::ostringstream os;
  os << GiNaC::python << e;
  return os.str();
}

// SymPy's spellings back to GiNaC's: sqrt(12) -> 12**(1/2), pi -> Pi.
std::string ginacSpelling(const std::string& s) {
  static const std::regex root(R"(sqrt\((\d+)\))"), pi(R"(\bpi\b)");
  return std::regex_replace(std::regex_replace(s, root, "$1**(1/2)"), pi, "Pi");
}

void checkPrintsAsGiNaC(const ex& e) {
  INFO("GiNaC: " << ginacPython(e));
  CHECK(ginacSpelling(io::sympyString(e)) == ginacPython(e));
}

}  // namespace

TEST_CASE("sympyString prints every expression of every bundled case as GiNaC's Python printer does", "[report]") {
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
            checkPrintsAsGiNaC(e);
            ++exprs;
          }
    }
  CHECK(exprs > 1000);
}

TEST_CASE("sympyString prints signs, fractions, floats, powers and functions as GiNaC does", "[report]") {
  const ex x = core::sym("x"), y = core::sym("y"), m2 = core::sym("m2");
  const ex half = GiNaC::numeric(1, 2);
  for (const ex& e : std::vector<ex>{
           -x, -x / 2, 3 * x / 4 - y, x - 2 * y + 1, -3 - x, -(x + y) * m2, ex(-5) / 3, 1 / x, pow(x, -2) * y,
           pow(x + y, -1), pow(x + y, half), pow(x, half) * 3, pow(ex(3), half) * x - pow(ex(2), half),
           pow(GiNaC::numeric(3, 2), half) * x, pow(ex(-3), half) * x, pow(pow(ex(3), half), x), ex(1.5) * x,
           ex(-2.25) * x + y, ex(1e-30) * x, ex(1e300) * x, GiNaC::I * x, (1 + 2 * GiNaC::I) * x - y,
           GiNaC::cos(x - y) * GiNaC::sin(2 * x), GiNaC::atan2(y, x), GiNaC::exp(-x) * GiNaC::abs(y), GiNaC::Pi * x / 6,
           GiNaC::Euler * x, core::sign(x) * y, pow(ex(10), 40) * x + pow(ex(7), 30), GiNaC::numeric(1, 3) * pow(x, 3),
           -GiNaC::numeric(7, 2) * pow(x + 1, 2) * GiNaC::cos(y)})
    checkPrintsAsGiNaC(e);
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
