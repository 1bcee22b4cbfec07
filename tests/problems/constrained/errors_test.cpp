// Bad input and unsolvable motions: one error naming the JSON path, never a crash or a wrong answer.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "support/run.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;

namespace {

const std::string kRobot = R"J("robot": {"joints": [{"l": 1, "dc": 0.5, "m": 1, "I": 0.1}, {"l": 1, "dc": 0.5, "m": 1, "I": 0.1}],
                                        "gravity": [0, -9.81]})J";

// The error a whole case gives, "(no error)" when it solves.
std::string caseError(const std::string& json) {
  nlohmann::json j = nlohmann::json::parse(json);
  try {
    io::Node root(j, "");
    constrained::solveConstrained(constrained::readConstrainedCase(root), {});
  } catch (const Error& e) {
    return e.what();
  }
  return "(no error)";
}

// The error of a case on the standard 2R robot with these other fields.
std::string errorOf(const std::string& body) { return caseError("{\"problem\": \"constrained\", " + kRobot + ", " + body + "}"); }

}  // namespace

TEST_CASE("constraint errors name the field: too many constraints, no robot for a line, q-free h", "[constrained]") {
  CHECK(errorOf(R"J("constraint": {"h": ["cos(q1)", "sin(q2)"]})J") ==
        "constraint: 2 constraints on 2 joints leave no motion (k < n needed)");
  CHECK(errorOf(R"J("constraint": {"h": "a + b"})J") == "constraint.h: this constraint does not depend on q (A has a zero row)");
  CHECK(errorOf(R"J("constraint": {"link": 3, "axis": "x"})J") == "constraint.link: expected a link number from 1 to 2, got 3");
  CHECK(errorOf(R"J("constraint": {"link": 2, "axis": "z"})J") == "constraint.axis: expected \"x\" or \"y\", got \"z\"");
  CHECK(errorOf(R"J("constraint": {"h": "q1*cos(q2)"})J").find("constraint.h: ") == 0);
  CHECK(errorOf(R"J("constraint": {"h": "q1"})J") == "(no error)");  // joint 1 locked: linear in the angles
  CHECK(errorOf(R"J("constraint": {"link": 2, "axis": "x", "extra": 1})J").find("constraint.extra") == 0);
  nlohmann::json j = nlohmann::json::parse(R"J({"problem": "constrained", "model": {"M": [["a", 0], [0, "b"]]},
                                               "constraint": {"link": 2, "axis": "x"}})J");
  io::Node root(j, "");
  CHECK_THROWS_WITH(constrained::readConstrainedCase(root),
                    "constraint: a geometric constraint needs the case's \"robot\" (or give \"h\")");
}

TEST_CASE("a completion must have n - k rows and make [A; D] nonsingular", "[constrained]") {
  CHECK(errorOf(R"J("constraint": {"link": 2, "axis": "x"}, "completion": {"D": [[1, 0], [0, 1]]})J") ==
        "completion.D: expected 1 rows (n - k = 2 - 1), got 2");
  CHECK(errorOf(R"J("constraint": {"link": 2, "axis": "x"}, "completion": {"D": [1]})J") ==
        "completion.D: expected 2 entries (one per joint), got 1");
  CHECK(errorOf(R"J("constraint": {"link": 2, "axis": "x"},
                   "completion": {"D": ["-sin(q1) - sin(q1+q2)", "-sin(q1+q2)"]})J") ==
        "completion.D: det [A; D] = 0 identically: D does not complete A");
}

TEST_CASE("trajectory and lambda_d errors name the field", "[constrained]") {
  const std::string guide = R"J("constraint": {"link": 2, "axis": "x"}, )J";
  CHECK(errorOf(guide + R"J("trajectory": {"type": "cubic", "axis": "y", "from": 1, "to": 1.2, "period": 1})J") ==
        "trajectory.type: expected \"quintic-cycle\" or \"quintic\", got \"cubic\"");
  CHECK(errorOf(guide + R"J("trajectory": {"type": "quintic", "axis": "y", "from": 1, "to": 1.2, "period": 1})J") ==
        "trajectory.period: a \"quintic\" has a \"duration\"");
  CHECK(errorOf(guide + R"J("trajectory": {"type": "quintic", "axis": "q3", "from": 1, "to": 1.2, "duration": 1})J") ==
        "trajectory.axis: expected q1..q2, got \"q3\"");
  CHECK(errorOf(guide + R"J("lambda_d": [1, 2])J") == "lambda_d: expected 1 entries (one per constraint), got 2");
  CHECK(errorOf(guide + R"J("simulate": {})J") == "simulate: a simulation follows the \"trajectory\": give one");
}

TEST_CASE("a motion that leaves the workspace is reported with its time and configuration, not integrated", "[constrained]") {
  const std::string e = errorOf(R"J("constraint": {"link": 2, "axis": "x"}, "q": [0.5, 2.1],
    "trajectory": {"type": "quintic", "axis": "y", "from": 1, "to": 2.5, "duration": 1}, "simulate": {})J");
  CHECK(e.find("trajectory: the motion leaves the workspace at t = ") == 0);  // the field to change
  CHECK(e.find("last configuration q = (") != std::string::npos);
  const std::string start = errorOf(R"J("constraint": {"link": 2, "axis": "x"}, "q": [0.5, 2.1],
    "trajectory": {"type": "quintic", "axis": "y", "from": 2.5, "to": 1, "duration": 1}, "simulate": {})J");
  CHECK(start.find("trajectory.from: no configuration near the guess") == 0);
  CHECK(start.find("the start of the trajectory is outside the workspace") != std::string::npos);
}

TEST_CASE("a simulation with a parameter without a value lists the missing names", "[constrained]") {
  CHECK(errorOf(R"J("constraint": {"link": 2, "axis": "x", "value": "c0"}, "q": [0.5, 2.1],
    "trajectory": {"type": "quintic", "axis": "y", "from": 1, "to": 1.2, "duration": "T"}, "simulate": {})J") ==
        "values: the motion needs a value for every parameter (missing: c0)");
  CHECK(errorOf(R"J("constraint": {"link": 2, "axis": "x"},
    "trajectory": {"type": "quintic", "axis": "y", "from": 1, "to": 1.2, "duration": 1}, "simulate": {})J")
            .find("simulate.q0: missing field") == 0);
}

TEST_CASE("the command line reports a bad constrained case in one line with exit status 1", "[constrained]") {
  const std::string path = testing::tempCase("constrained_bad", R"J({"problem": "constrained", "model": {"M": [["a", 0], [0, "b"]]},
    "constraint": {"h": "cos(q1) + cos(q1+q2)"}, "completion": {"D": [0, 0]}})J");
  auto r = testing::runRobosolve("constrained " + path);
  CHECK(r.status == 1);
  CHECK(r.err == path + ": completion.D: det [A; D] = 0 identically: D does not complete A\n");
}

namespace {

const std::string kGuide = R"J("constraint": {"link": 2, "axis": "y", "value": 0.5},
    "trajectory": {"type": "quintic-cycle", "axis": "x", "from": 0.4, "to": 1.1, "period": 2}, "q": [0.2, 1.2])J";

}  // namespace

TEST_CASE("a massless robot is never simulated under a constraint: M is singular on the allowed motions", "[constrained][hardening]") {
  const std::string massless = R"J({"problem": "constrained", "robot": {"joints": [{"l": 1, "m": 0}, {"l": 1, "m": 0}],
                                    "gravity": [0, -9.81]}, )J" + kGuide;
  CHECK(caseError(massless + R"J(, "simulate": {"q0": [0.2, 1.8]}})J") ==
        "simulate: M is not positive definite on the motions the constraint allows at t = 0 s (N^T M N has the eigenvalue "
        "0): a massless robot cannot be simulated");
  // one massless link still leaves inertia along the guide only if the other moves: link 1 without mass, link 2 with
  const std::string oneMass = R"J({"problem": "constrained", "robot": {"joints": [{"l": 1, "m": 0}, {"l": 1, "m": 1, "I": 0.1}],
                                   "gravity": [0, -9.81]}, )J" + kGuide + R"J(, "simulate": {"q0": [0.2, 1.8]}})J";
  CHECK(caseError(oneMass) == "(no error)");
  CHECK(caseError(massless + "}") == "(no error)");  // without a simulation: F^T M F = 0 is said in the results
}

TEST_CASE("a model without g takes g from a robot with gravity and masses, and needs no masses otherwise", "[constrained][hardening]") {
  const std::string model = R"J("model": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)"], ["a3 + a2*cos(q2)", "a3"]]},
                                "constraint": {"link": 2, "axis": "x", "value": 0})J";
  CHECK(caseError(R"J({"problem": "constrained", "robot": {"joints": [{"l": 1}, {"l": 1}]}, )J" + model + "}") == "(no error)");
  CHECK(caseError(R"J({"problem": "constrained", "robot": {"joints": [{"l": 1}, {"l": 1}], "gravity": [0, "-g0"]}, )J" + model + "}") ==
        "robot.joints[0].m: missing mass (the problem needs every link's mass)");
  CHECK(caseError(R"J({"problem": "constrained", "robot": {"joints": [{"l": 1, "m": 1}, {"l": 1, "m": 2}], "gravity": [0, "-g0"]}, )J" +
                  model + "}") == "(no error)");
}

TEST_CASE("a squared constraint is said to have A = 0 on h = 0, not a start outside the workspace", "[constrained][hardening]") {
  const std::string robot = R"J({"problem": "constrained", "robot": {"joints": [{"l": 1, "m": 1}, {"l": 1, "m": 1}]}, )J";
  const std::string squared = R"J("constraint": {"h": "(cos(q1) + cos(q1 + q2) - 1)^2"})J";
  CHECK_THAT(caseError(robot + squared + R"J(, "q": [0, 1.0471975511965976],
      "trajectory": {"type": "quintic-cycle", "axis": "y", "from": 0.4, "to": 0.8, "period": 2}, "simulate": {"q0": [0.2, 1.8]}})J"),
             Catch::StartsWith("constraint: A = dh/dq is 0 where h(q) = 0 is reached from the guess (at q = (") &&
                 Catch::Contains("as for a squared h = p^2 (A = 2 p dp/dq: write it as p = 0)"));
  CHECK(caseError(robot + squared + R"J(, "q": [0, "pi/2"]})J") ==
        "constraint: the constraints are dependent: rank A = 0 < 1 at q (A = 0 there; a squared h = p^2 has A = 2 p dp/dq = 0 "
        "wherever h = 0: write it as p = 0)");
  // the same constraint written as p = 0 starts on the curve
  CHECK(caseError(robot + R"J("constraint": {"h": "cos(q1) + cos(q1 + q2) - 1"}, "q": [0, 1.0471975511965976],
      "trajectory": {"type": "quintic-cycle", "axis": "y", "from": 0.4, "to": 0.8, "period": 2}, "simulate": {"q0": [0.2, 1.8]}})J") ==
        "(no error)");
}

TEST_CASE("a constrained robot beyond the term budget is refused at once naming the joints, not told to give numbers",
          "[constrained][hardening]") {
  nlohmann::json j = {{"problem", "constrained"}, {"constraint", {{"link", 7}, {"axis", "y"}, {"value", 0.5}}}};
  for (int i = 0; i < 7; ++i) {
    j["robot"]["joints"].push_back({{"l", 1}, {"m", 1}, {"dc", 0.5}, {"I", 0.1}});
    j["q"].push_back(0.1 * (i + 1));
  }
  CHECK(testing::solveError(j) ==
        "robot.joints: the symbolic model would exceed 200000 terms (expression too large): A, D, E, F and the control law are "
        "derived in q even when every value is a number; use fewer joints (7 given)");
}

TEST_CASE("a period outside [1e-6, 1e6] s, also through the simulation's values, is refused naming trajectory.period",
          "[constrained][hardening]") {
  nlohmann::json j = nlohmann::json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex4-constrained.json"));
  for (const char* T : {"1e-300", "1e-12", "1e300"}) {
    INFO(T);
    j["simulate"]["values"]["T"] = T;  // it said "p_y = -nan" and "leaves the workspace"
    CHECK_THAT(testing::solveError(j), Catch::StartsWith("trajectory.period: expected a duration in [1e-6, 1e6] s, got ") &&
                                           Catch::EndsWith(" (with the simulation's values)"));
  }
  j["simulate"]["values"]["T"] = 1;
  CHECK(testing::solveError(j) == "(no error)");
}

TEST_CASE("with a given model and D, trajectory.axis v tracks the coordinate whose rate is v: vdot_d = s_d''", "[constrained]") {
  nlohmann::json j = nlohmann::json::parse(R"J({"problem": "constrained",
    "model": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)"], ["a3 + a2*cos(q2)", "a3"]], "g": ["0", "0"]},
    "constraint": {"h": "cos(q1) + cos(q1 + q2)"}, "completion": {"D": [["cos(q1) + cos(q1 + q2)", "cos(q1 + q2)"]]},
    "trajectory": {"type": "quintic", "axis": "v", "from": 0, "to": 1, "duration": 2}})J");
  io::Node root(j, "");
  const auto out = io::toJson(constrained::solveConstrained(constrained::readConstrainedCase(root), {}).report);
  CHECK(out.dump().find("J_s F = 1 and J_s (E A_dot + F D_dot) qdot = J_s_dot qdot identically (J_s = D)") != std::string::npos);
  constrained::ConstrainedOptions sim;
  sim.simulate = true;
  CHECK_THROWS_WITH(constrained::solveConstrained(constrained::readConstrainedCase(root), sim),
                    Catch::StartsWith("trajectory.axis: the motion needs the tracked coordinate as a function of q"));
  // the case's own "simulate" is refused when the case is read, so that check (which only reads) agrees with solve
  nlohmann::json withSim = j;
  withSim["simulate"] = nlohmann::json::object();
  io::Node simRoot(withSim, "");
  CHECK_THROWS_WITH(constrained::readConstrainedCase(simRoot),
                    Catch::StartsWith("trajectory.axis: the motion needs the tracked coordinate as a function of q"));
  j.erase("completion");
  io::Node noD(j, "");
  CHECK_THROWS_WITH(constrained::readConstrainedCase(noD), Catch::Contains("give the \"completion\" D"));
}
