// "units": "SI": each numeric result gets its unit by quantity and joint type; without the field, none.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/problems/units.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {
const json kRp = json::parse(R"J({"problem": "inertia", "units": "SI", "dynamics": true, "q": [0.3, 0.5], "qdot": [1, 2],
  "robot": {"joints": [{"type": "R", "l": 1, "m": 2, "dc": 0.5, "I": 0.1}, {"type": "P", "l": 1, "m": 1, "dc": 0.3, "I": 0.05}]}})J");

std::string textOf(const json& j) {
  io::Node root(j, "");
  return io::toText(problems::solveCase(root, "", {}).report, {});
}
}  // namespace

TEST_CASE("M's entries are in kg m^2, kg m and kg by the joint types of their row and column", "[units]") {
  const auto u = problems::unitsOf("M", io::Value::numberMatrix(Eigen::Matrix2d::Identity()), {false, true}, "inertia");
  CHECK(u == std::vector<std::string>{"kg m^2", "kg m", "kg m", "kg"});
}

TEST_CASE("joint quantities take the joint's unit: N m or N, rad/s or m/s, N m/rad or N/m", "[units]") {
  const io::Value v = io::Value::numberVector(Eigen::Vector2d(1, 2));
  CHECK(problems::unitsOf("tau", v, {false, true}, "acceleration") == std::vector<std::string>{"N m", "N"});
  CHECK(problems::unitsOf("qdot", v, {true, false}, "tasks") == std::vector<std::string>{"m/s", "rad/s"});
  CHECK(problems::unitsOf("qddot", v, {false, false}, "acceleration") == std::vector<std::string>{"rad/s^2", "rad/s^2"});
  CHECK(problems::unitsOf("kp", v, {false, true}, "pdgain") == std::vector<std::string>{"N m/rad", "N/m"});
  // a vector that is not one entry per joint, or unknown joint types: no unit rather than a wrong one
  CHECK(problems::unitsOf("tau", io::Value::numberVector(Eigen::Vector3d(1, 2, 3)), {false, true}, "acceleration").empty());
  CHECK(problems::unitsOf("tau", v, {}, "acceleration").empty());
  // a bound on dg/dq has one unit only when the joints agree
  CHECK(problems::unitsOf("alpha", io::Value::number(3), {false, false}, "pdgain") == std::vector<std::string>{"N m/rad"});
  CHECK(problems::unitsOf("alpha", io::Value::number(3), {false, true}, "pdgain").empty());
  // T is a time in trajectory and the kinetic energy's total is an energy
  CHECK(problems::unitsOf("T", io::Value::number(3), {false}, "trajectory") == std::vector<std::string>{"s"});
  CHECK(problems::unitsOf("total", io::Value::number(3), {false}, "inertia") == std::vector<std::string>{"J"});
}

TEST_CASE("A case with units SI prints the units in text and LaTeX; without the field it prints none", "[units][cli]") {
  const std::string text = textOf(kRp);
  CHECK_THAT(text, Catch::Contains("units by entry: [kg m^2, kg m; kg m, kg]"));
  CHECK_THAT(text, Catch::Contains("T at (q, qdot) = 3.9450 J"));
  CHECK_THAT(text, Catch::Matches("(.|\n)*g at q = \\([-0-9.]+ N m, [-0-9.]+ N\\)(.|\n)*"));
  io::Node root(kRp, "");
  const std::string latex = io::toLatex(problems::solveCase(root, "", {}).report, {});
  CHECK_THAT(latex, Catch::Contains("\\,\\mathrm{N\\,m}"));
  CHECK_THAT(latex, Catch::Contains("3.9450\\,\\mathrm{J}"));
  json plain = kRp;
  plain.erase("units");
  const std::string bare = textOf(plain);
  CHECK_THAT(bare, Catch::Contains("T at (q, qdot) = 3.9450\n"));
  CHECK_THAT(bare, !Catch::Contains(" N m"));
  CHECK_THAT(bare, !Catch::Contains("units by entry"));
  // JSON stays numbers
  CHECK(io::toJson(problems::solveCase(root, "", {}).report)["numeric"]["kinetic_energy"]["total"].is_number());
}

TEST_CASE("units other than SI are refused naming the field", "[units]") {
  json bad = kRp;
  bad["units"] = "cgs";
  CHECK_THAT(testing::solveError(bad, "inertia"), Catch::StartsWith("units: "));
}
