// The one rule for "robot" or "model" (problems/given_model: robotOrModel), in every kind that takes either.
#include <catch2/catch.hpp>

#include "support/solve_error.hpp"

using namespace robosolve;

namespace {

std::string errorOf(const std::string& json) { return testing::solveError(nlohmann::json::parse(json)); }

const char* kRobot = R"("robot": {"gravity": [0, -9.81], "joints": [{"l": 1, "m": 1, "dc": 0.5}, {"l": 1, "m": 1, "dc": 0.5}]})";
const char* kModel = R"("model": {"M": [[2, 0], [0, 1]], "g": [0, 0], "joints": "RR"})";

}  // namespace

TEST_CASE("every kind that takes a robot or a model says the same when neither or both are given", "[given_model]") {
  for (const std::string kind : {"inertia", "regressor", "trajectory"}) {
    INFO(kind);
    const std::string extra = kind == "trajectory" ? R"(, "trajectory": {"T": 1, "joints": [0, 0]})" : "";
    CHECK(errorOf(R"({"problem": ")" + kind + "\"" + extra + "}") == "robot: missing field (or give a \"model\")");
    CHECK(errorOf(R"({"problem": ")" + kind + "\", " + kRobot + ", " + kModel + extra + "}") ==
          "model: give either \"robot\" or \"model\", not both");
    CHECK(errorOf(R"({"problem": ")" + kind + R"(", "coordinates": "absolute", )" + kModel + extra + "}") ==
          "coordinates: applies to a \"robot\", not to a \"model\"");
  }
}

TEST_CASE("constrained takes a robot, a model or both, and says so when it has neither", "[given_model]") {
  CHECK(errorOf(R"({"problem": "constrained", "constraint": {"h": "q1 - q2"}})") ==
        "robot: missing field (give a \"robot\", a \"model\" or both)");
}
