// compareExpect: an "expect" object against a --json output, entry by entry.
#include <catch2/catch.hpp>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "robosolve/check/compare.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {
const json kOutput = json::parse(R"J({
  "problem": "inertia", "name": "", "description": "", "source": "x.json", "notes": [],
  "symbolic": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)"], ["a3 + a2*cos(q2)", "a3"]],
               "T": "1/2*a3*dq2**2", "kinetic_energy": {"links": ["a", "b"], "total": "a + b"}},
  "numeric": {"qdot": [1.5, -2.0], "alpha": 12.25},
  "checks": {"kp": "holds"},
  "steps": {}
})J");
}  // namespace

TEST_CASE("an expect written differently but equal matches every entry", "[check]") {
  json expect = json::parse(R"J({"M": [["2*a2*c2 + a1", "a2*c2 + a3"], ["a3 + a2*cos(q2)", "a3"]],
                                "numeric": {"qdot": [1.5, -2], "alpha": "49/4"}, "kp": "holds"})J");
  auto r = check::compareExpect(expect, kOutput, 1e-6);
  CHECK(r.ok());
  CHECK(r.matches.size() == 8);
  CHECK(r.mismatches.empty());
  CHECK(r.notGiven == std::vector<std::string>{"symbolic.T", "symbolic.kinetic_energy"});
}

TEST_CASE("a wrong entry is reported with its paths and both values", "[check]") {
  json expect = json::parse(R"J({"M": [["a1 + 2*a2*c2", "a3 + a2*c2"], ["a3 + a2*c2", "a2"]]})J");
  auto r = check::compareExpect(expect, kOutput, 1e-6);
  REQUIRE(r.mismatches.size() == 1);
  const auto& m = r.mismatches[0];
  CHECK(m.expectPath == "expect.M[1][1]");
  CHECK(m.outputPath == "symbolic.M[1][1]");
  CHECK(m.expected == "a2");
  CHECK(m.got == "a3");
  CHECK(m.message == "expected by the case 'a2', robosolve gives 'a3' (symbolic.M[1][1])");
  CHECK(r.matches.size() == 3);
}

TEST_CASE("numbers match within rtol and differ outside it", "[check]") {
  json close = json::parse(R"J({"numeric": {"qdot": [1.5000001, -2]}})J");
  json far = json::parse(R"J({"numeric": {"qdot": [1.51, -2]}})J");
  CHECK(check::compareExpect(close, kOutput, 1e-6).ok());
  CHECK(!check::compareExpect(close, kOutput, 1e-9).ok());
  auto r = check::compareExpect(far, kOutput, 1e-6);
  REQUIRE(r.mismatches.size() == 1);
  CHECK(r.mismatches[0].expectPath == "expect.numeric.qdot[0]");
  CHECK(r.mismatches[0].got == "1.5");
  CHECK(check::compareExpect(far, kOutput, 0.1).ok());
  // a bare key that only numeric has goes there; an expression is evaluated against a number
  CHECK(check::compareExpect(json::parse(R"J({"alpha": "7^2/4"})J"), kOutput, 1e-6).ok());
  CHECK(!check::compareExpect(json::parse(R"J({"alpha": "7^2/5"})J"), kOutput, 1e-6).ok());
}

TEST_CASE("a shape that differs from the output's is one mismatch naming both shapes", "[check]") {
  auto r = check::compareExpect(json::parse(R"J({"M": [["a1", "a3", "0"], ["a3", "a3", "0"]]})J"), kOutput, 1e-6);
  REQUIRE(r.mismatches.size() == 1);
  CHECK(r.mismatches[0].expectPath == "expect.M");
  CHECK(r.mismatches[0].message == "expected by the case a 2x3 matrix, robosolve gives a 2x2 matrix (symbolic.M)");
  r = check::compareExpect(json::parse(R"J({"numeric": {"qdot": 1.5}})J"), kOutput, 1e-6);
  REQUIRE(r.mismatches.size() == 1);
  CHECK(r.mismatches[0].message == "expected by the case a scalar, robosolve gives a list of 2 (numeric.qdot)");
}

TEST_CASE("an expect key the output does not have is an error naming its path", "[check]") {
  auto r = check::compareExpect(json::parse(R"J({"foo": 1, "numeric": {"bar": 2}, "kinetic_energy": {"all": 1}})J"),
                                kOutput, 1e-6);
  REQUIRE(r.errors.size() == 3);
  CHECK(r.errors[0].expectPath == "expect.foo");
  CHECK(r.errors[0].message == "robosolve's output has no result 'foo' (in symbolic, numeric, checks, steps or descriptions)");
  std::vector<std::string> paths;
  for (const auto& e : r.errors) paths.push_back(e.expectPath);
  CHECK(std::count(paths.begin(), paths.end(), "expect.numeric.bar") == 1);
  CHECK(std::count(paths.begin(), paths.end(), "expect.kinetic_energy.all") == 1);
  CHECK(!r.ok());
}

TEST_CASE("a key given both bare and in its object is an error", "[check]") {
  auto r = check::compareExpect(json::parse(R"J({"T": "1/2*a3*dq2^2", "symbolic": {"T": "0"}})J"), kOutput, 1e-6);
  REQUIRE(r.errors.size() == 1);
  CHECK(r.errors[0].message.find("also given") != std::string::npos);
}

TEST_CASE("verdicts compare as verdicts: holds, yes and true agree; fails, no, false and other words do not", "[check]") {
  for (const char* same : {R"J("holds")J", R"J("Holds")J", R"J("yes")J", "true"})
    CHECK(check::compareExpect(json::parse(std::string(R"J({"checks": {"kp": )J") + same + "}}"), kOutput, 1e-6).ok());
  for (const char* other : {R"J("fails")J", R"J("no")J", "false", R"J("undecided")J"}) {
    auto r = check::compareExpect(json::parse(std::string(R"J({"checks": {"kp": )J") + other + "}}"), kOutput, 1e-6);
    REQUIRE(r.mismatches.size() == 1);
    CHECK(r.mismatches[0].message.find("robosolve's verdict is 'holds'") != std::string::npos);
  }
  auto r = check::compareExpect(json::parse(R"J({"checks": {"kp": "ok"}})J"), kOutput, 1e-6);
  REQUIRE(r.mismatches.size() == 1);
  CHECK(r.mismatches[0].message == "expected by the case 'ok', which is no verdict (holds, fails or undecided); robosolve says 'holds' (checks.kp)");
}
