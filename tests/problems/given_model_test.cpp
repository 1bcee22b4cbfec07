// The one rule for "robot" or "model" (problems/given_model: robotOrModel), in every kind that takes either.
#include <catch2/catch.hpp>

#include "support/solve_error.hpp"
#include <fmt/format.h>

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

TEST_CASE("a given M that is not positive definite with the values is refused naming model.M in every kind", "[given_model][hardening]") {
  const std::string constant = R"J("model": {"M": [[1, 2], [2, 1]]})J";
  const std::string inQ = R"J("model": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)"], ["a3 + a2*cos(q2)", "a3"]]})J";
  for (const std::string kind : {"inertia", "regressor", "trajectory", "constrained"}) {
    INFO(kind);
    const std::string extra = kind == "trajectory"    ? R"J(, "trajectory": {"T": 1, "joints": [0, 0]}, "at": [0])J"
                              : kind == "constrained" ? R"J(, "constraint": {"h": "q1 - q2"})J"
                                                      : "";
    const std::string head = R"J({"problem": ")J" + kind + "\", ";
    CHECK(errorOf(head + constant + extra + "}") ==
          "model.M: an inertia matrix is positive definite, but with the values M has the eigenvalue -1");
    // 2 x 2 with a1 a3 - (a3 + a2 c2)^2 < 0 at q = 0 (the case's q) and at every q for these values
    const std::string q = kind == "trajectory" ? "" : R"J(, "q": [0, 0])J";  // trajectory: q(t) = 0 from the motion
    if (kind != "trajectory")
      CHECK(errorOf(head + inQ + R"J(, "values": {"a1": 1, "a2": 2, "a3": 1})J" + q + extra + "}") ==
            "model.M: an inertia matrix is positive definite at every q, but with the values M at q = (0, 0) has the "
            "eigenvalue -0.6056");
    // without q: found at one of the sampled configurations
    CHECK_THAT(errorOf(head + inQ + R"J(, "values": {"a1": 1, "a2": 2, "a3": 1})J" + extra + "}"),
               Catch::StartsWith("model.M: an inertia matrix is positive definite at every q, but with the values M at q = ("));
    // positive definite at every q (a1 a3 > (a3 + a2)^2): no error from the check
    CHECK_THAT(errorOf(head + inQ + R"J(, "values": {"a1": 5, "a2": 0.5, "a3": 1})J" + q + extra + "}"),
               !Catch::Contains("positive definite"));
    // symbolic coefficients are not checked
    CHECK_THAT(errorOf(head + inQ + extra + "}"), !Catch::Contains("positive definite"));
  }
}

TEST_CASE("a q shorter than a given model is an error naming q in every kind, never a crash", "[given_model][hardening]") {
  const std::string M = R"J("model": {"M": [[1, 0], [0, 1]]})J";
  const std::string dh = R"J("robot": {"dh": [{"a": 1, "theta": "q1", "m": 1}, {"a": 1, "theta": "q2", "m": 1}]})J";
  const std::string h = R"J("constraint": {"h": "cos(q1)"})J";
  for (const std::string q : {"[0.3]", "[]"}) {
    const std::string expected = fmt::format("q: expected 2 entries (one per joint), got {}", q == "[]" ? 0 : 1);
    for (const std::string& body : {"\"inertia\", " + M, "\"regressor\", " + M, "\"constrained\", " + M + ", " + h,
                                    "\"constrained\", " + M + ", " + dh + ", " + h}) {
      INFO(body);
      CHECK(errorOf("{\"problem\": " + body + ", \"q\": " + q + "}") == expected);
    }
  }
}
