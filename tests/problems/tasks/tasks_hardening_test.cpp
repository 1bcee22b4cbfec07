// tasks on Jacobians whose squares overflow: the task is still solved exactly, not answered with qdot = 0.
#include <catch2/catch.hpp>

#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;

namespace {

nlohmann::json solveJson(const std::string& text) {
  const nlohmann::json j = nlohmann::json::parse(text);
  return io::toJson(problems::solveCase(io::Node(j, ""), "", {}).report);
}

}  // namespace

TEST_CASE("J = [1e160 1e160], v = 1 gives qdot = (0.5e-160, 0.5e-160) and no task error, damped or not",
          "[hardening][tasks]") {
  for (const char* damping : {"", R"(, "damping": 0.1)"}) {
    INFO("damping" << damping);
    const nlohmann::json out = solveJson(std::string(R"({"problem": "tasks", "tasks": [{"name": "a", "J": [[1e160, 1e160]], "v": [1]}])") +
                                         damping + "}");
    const auto& sol = out["numeric"]["solutions"][0];
    // J qdot = v: 1e160 (qdot1 + qdot2) = 1 (lambda = 0.1 is nothing next to sigma = 1.4e160)
    CHECK(sol["qdot"][0].get<double>() == Approx(0.5e-160).epsilon(1e-9));
    CHECK(sol["qdot"][1].get<double>() == Approx(0.5e-160).epsilon(1e-9));
    CHECK(std::abs(sol["errors"]["a"][0].get<double>()) < 1e-9);
  }
}

TEST_CASE("a negative mass is refused naming the field where tasks weigh by M", "[tasks][hardening]") {
  const nlohmann::json j = nlohmann::json::parse(R"({"problem": "tasks",
      "robot": {"joints": [{"l": 1, "m": -1}, {"l": 1, "m": 1}, {"l": 1, "m": 1}]}, "q": [0.2, 0.8, -0.5],
      "tasks": [{"name": "e", "link": 3, "v": [0.4, -0.3]}], "solve": ["e"], "weights": "M"})");
  CHECK(testing::solveError(j, "tasks") == "robot.joints[0].m: expected a nonnegative finite mass, got -1");
}

TEST_CASE("weights that are not positive definite or too ill-conditioned are refused naming the field",
          "[tasks][hardening]") {
  nlohmann::json j = nlohmann::json::parse(R"({"problem": "tasks", "robot": {"joints": [{"l": 1}, {"l": 1}, {"l": 1}]},
      "q": [0.2, 0.8, -0.5], "tasks": [{"name": "e", "link": 3, "v": [0.4, -0.3]}], "solve": ["e"],
      "weights": [1e300, 1e-300, 1]})");
  CHECK(testing::solveError(j, "tasks") ==
        "weights: weight matrix is too ill-conditioned for double precision (its eigenvalues span at least 1e600; at "
        "most 1e14): rescale the weights");
  j["weights"] = {1, -1, 1};
  CHECK(testing::solveError(j, "tasks") == "weights[1]: expected a positive weight, got -1");
}
