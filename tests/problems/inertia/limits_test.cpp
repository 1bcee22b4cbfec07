// inertia beyond its limits: the numeric-only path equals the symbolic path at q on small robots (the CAS
// against the Eigen path), long numeric chains are solved, long symbolic chains and expressions that blow up
// are one-line errors naming the field (core/budget.hpp). Hostile robots are generated here, not bundled.
#include <catch2/catch.hpp>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "robosolve/core/budget.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/inertia/inertia.hpp"
#include "robosolve/problems/inertia/numeric.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

/// An n-joint chain: numbers, or symbols l<i>, dc<i>, m<i>, Ic<i> (without values).
json chain(int n, bool numeric, bool dynamics = true) {
  json j = {{"problem", "inertia"}, {"robot", {{"gravity", {0, "-g0"}}, {"joints", json::array()}}},
            {"values", {{"g0", 9.81}}}, {"q", json::array()}, {"qdot", json::array()}, {"dynamics", dynamics}};
  for (int i = 1; i <= n; ++i) {
    if (numeric)
      j["robot"]["joints"].push_back({{"l", 1 + 0.01 * i}, {"dc", 0.5}, {"m", 1 + 0.1 * i}, {"I", 0.1}});
    else
      j["robot"]["joints"].push_back({{"l", "l" + std::to_string(i)}, {"dc", "dc" + std::to_string(i)},
                                      {"m", "m" + std::to_string(i)}, {"I", "Ic" + std::to_string(i)}});
    j["q"].push_back(0.3 * i - 1);
    j["qdot"].push_back(0.2 * i - 0.5);
  }
  return j;
}

inertia::InertiaCase readCase(const json& j) { return inertia::readInertiaCase(io::Node(j, "")); }

const io::Item& numericItem(const io::Report& r, const std::string& pointer) {
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (it.pointer == pointer && it.numeric) return it;
  FAIL("no numeric item " << pointer);
  throw;
}

bool hasSymbolic(const io::Report& r) {
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (!it.numeric) return true;
  return false;
}

// Through the registry, as the CLI solves a case: the term budget is opened there, for every kind.
InputError errorOf(const json& j) {
  try {
    problems::solveCase(io::Node(j, ""), "inertia", {});
  } catch (const InputError& e) {
    return e;
  }
  FAIL("no InputError");
  throw;
}

}  // namespace

TEST_CASE("the numeric-only M, T, c and g equal the symbolic path's values at (q, qdot) on small robots", "[limits][inertia]") {
  for (const char* text : {R"({"problem": "inertia", "dynamics": true, "q": [0.4, -1.1, 0.7], "qdot": [0.3, -0.8, 1.5],
        "values": {"g0": 9.81}, "robot": {"gravity": [0, "-g0"], "joints": [
        {"l": 1, "dc": 0.4, "dcy": 0.1, "m": 3, "I": 0.2}, {"type": "P", "l": 0.5, "dc": 0.2, "m": 2, "I": 0.1},
        {"l": 0.7, "dc": 0.3, "m": 1.5, "I": 0.05}], "payload": {"m": 0.5, "I": 0.01}}})",
                           R"({"problem": "inertia", "dynamics": true, "coordinates": "absolute", "q": [0.2, 1.3],
        "qdot": [-0.6, 0.9], "robot": {"gravity": [1.5, -9.81], "joints": [
        {"l": 1, "dc": 0.5, "m": 2, "I": 0.3, "offset": 0.2}, {"l": 0.8, "dc": 0.4, "m": 1, "I": 0.1}]}})"}) {
    INFO(text);
    const json j = json::parse(text);
    const inertia::InertiaCase c = readCase(j);
    const io::Report sym = inertia::solveInertia(c, {}).report;
    const io::Report num = inertia::solveNumericOnly(c, *io::numericRobot(c.robot, c.common.values), true);
    CHECK_FALSE(hasSymbolic(num));
    for (const char* key : {"/M", "/kinetic_energy/total", "/c", "/g"}) {
      INFO(key);
      const Eigen::MatrixXd a = numericItem(sym, key).value.numbers, b = numericItem(num, key).value.numbers;
      REQUIRE(a.rows() == b.rows());
      REQUIRE(a.cols() == b.cols());
      CHECK((a - b).norm() <= 1e-10 * (1 + a.norm()));
    }
  }
}

TEST_CASE("a numeric chain of 50 joints gets numeric M, T, c, g and a note saying why there are no formulas", "[limits][inertia]") {
  const io::Report r = inertia::solveInertia(readCase(chain(50, true)), {}).report;
  CHECK(numericItem(r, "/M").value.numbers.rows() == 50);
  CHECK(numericItem(r, "/c").value.numbers.size() == 50);
  CHECK(numericItem(r, "/g").value.numbers.size() == 50);
  CHECK(numericItem(r, "/kinetic_energy/total").value.numbers(0, 0) > 0);
  CHECK_FALSE(hasSymbolic(r));
  CHECK(std::find(r.notes.begin(), r.notes.end(), inertia::numericOnlyNote(50)) != r.notes.end());
}

TEST_CASE("a numeric chain of 200 joints is solved, M symmetric positive definite", "[limits][inertia]") {
  const io::Report r = inertia::solveInertia(readCase(chain(200, true, false)), {}).report;
  const Eigen::MatrixXd M = numericItem(r, "/M").value.numbers;
  REQUIRE(M.rows() == 200);
  CHECK((M - M.transpose()).norm() <= 1e-12 * M.norm());
  CHECK(Eigen::LLT<Eigen::MatrixXd>(M).info() == Eigen::Success);
}

TEST_CASE("above 10 joints a symbolic parameter is an error naming robot.joints and the missing values", "[limits][inertia]") {
  const InputError e = errorOf(chain(32, false));
  CHECK(e.where() == "robot.joints");
  CHECK_THAT(e.message(), Catch::StartsWith("32 joints: symbolic results are given up to 10 joints"));
  CHECK_THAT(e.message(), Catch::Contains("missing: Ic1, Ic10,"));
}

TEST_CASE("numeric results only above 10 joints need q: its absence is an error naming q", "[limits][inertia]") {
  json j = chain(12, true);
  j.erase("q");
  const InputError e = errorOf(j);
  CHECK(e.where() == "q");
  CHECK_THAT(e.message(), Catch::Contains("numeric results only above 10 joints"));
}

TEST_CASE("a dc of (a+b+c+d+f+g+h+k)^64 is refused when the case is read, naming the field", "[limits][inertia]") {
  json j = chain(1, false);
  j["robot"]["joints"][0]["dc"] = "(a+b+c+d+f+g+h+k)^64";
  try {
    readCase(j);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "robot.joints[0].dc: the symbolic model would exceed 200000 terms (expression too "
                                   "large: expanded it has about 1.3e+09 terms); give numbers in values, or a smaller "
                                   "expression");
  }
}

TEST_CASE("a dc that only blows up inside M (dc^2 of 40000 terms) stops at the budget, naming that field", "[limits][inertia]") {
  json j = chain(3, false, false);
  j["robot"]["joints"][1]["dc"] = "(a+b+c+d)^60";  // C(63, 3) = 39711 terms: readable, but its square is not
  const InputError e = errorOf(j);
  CHECK(e.where() == "robot.joints[1].dc");
  CHECK(e.message() == "the symbolic model would exceed 200000 terms (expression too large); give numbers in values, or "
                       "fewer joints");
}

TEST_CASE("a symbolic chain at the joint limit is still solved within the budget", "[limits][inertia]") {
  const io::Report r = inertia::solveInertia(readCase(chain(core::kSymbolicJoints, false, false)), {}).report;
  CHECK(hasSymbolic(r));
}
