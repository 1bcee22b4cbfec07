// The distance task (docs/tasks.md): J_rho at q against central differences of rho(q) = ||p(q) - p_t||, with p(q)
// written here by hand for planar R chains, and its errors; weights "M" (of a robot and of a given model) and weights in q.
#include <catch2/catch.hpp>

#include <cmath>
#include <fstream>
#include <random>

#include <nlohmann/json.hpp>

#include "support/run.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

double rho(const std::vector<double>& l, const std::vector<double>& q, int link, double tx, double ty) {
  double x = 0, y = 0, phi = 0;
  for (int i = 0; i <= link; ++i) {
    phi += q[static_cast<std::size_t>(i)];
    x += l[static_cast<std::size_t>(i)] * std::cos(phi);
    y += l[static_cast<std::size_t>(i)] * std::sin(phi);
  }
  return std::hypot(x - tx, y - ty);
}

}  // namespace

TEST_CASE("the distance task's Jacobian is the gradient of the distance", "[tasks][distance]") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> len(0.3, 1.5), angle(-3, 3), point(-2, 2);
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 3, link = static_cast<int>(rng() % static_cast<unsigned>(n));
    std::vector<double> l(static_cast<std::size_t>(n)), q(static_cast<std::size_t>(n));
    json joints = json::array();
    for (int i = 0; i < n; ++i) {
      l[static_cast<std::size_t>(i)] = std::round(len(rng) * 1000) / 1000;
      q[static_cast<std::size_t>(i)] = std::round(angle(rng) * 1000) / 1000;
      joints.push_back({{"l", l[static_cast<std::size_t>(i)]}});
    }
    const double tx = std::round(point(rng) * 1000) / 1000, ty = std::round(point(rng) * 1000) / 1000;
    if (rho(l, q, link, tx, ty) < 1e-2) continue;
    const json cs = {{"problem", "tasks"}, {"robot", {{"joints", joints}}}, {"q", q}, {"solve", "d"},
                     {"tasks", {{{"name", "d"}, {"link", link + 1}, {"distance_to", {tx, ty}}, {"v", 0.3}}}}};
    const json out = testing::solvedReport(cs);
    const json& J = out["numeric"]["jacobians"]["d"][0];
    INFO(cs.dump());
    for (int j = 0; j < n; ++j) {
      auto qp = q, qm = q;
      qp[static_cast<std::size_t>(j)] += 1e-6;
      qm[static_cast<std::size_t>(j)] -= 1e-6;
      const double fd = (rho(l, qp, link, tx, ty) - rho(l, qm, link, tx, ty)) / 2e-6;
      CHECK(J[static_cast<std::size_t>(j)].get<double>() == Approx(fd).margin(1e-7));
    }
    // the task alone is met: J_rho qdot = v
    double achieved = 0;
    for (int j = 0; j < n; ++j)
      achieved += J[static_cast<std::size_t>(j)].get<double>() * out["numeric"]["solutions"][0]["qdot"][static_cast<std::size_t>(j)].get<double>();
    CHECK(achieved == Approx(0.3).margin(1e-9));
  }
}

TEST_CASE("a distance task is one row of a link point, at velocity level, with a numeric q", "[tasks][distance][errors]") {
  const json base = json::parse(R"J({"problem": "tasks", "robot": {"joints": [{"l": 1}, {"l": 1}]}, "q": [0.1, 0.2],
    "tasks": [{"name": "d", "link": 2, "distance_to": [1, 1], "v": 0.1}]})J");
  json axis = base;
  axis["tasks"][0]["axis"] = "x";
  CHECK(testing::solveError(axis) == "tasks[0].axis: a distance task has one row already (no \"axis\")");
  json size = base;
  size["tasks"][0]["distance_to"] = {1, 2, 3};
  CHECK(testing::solveError(size) == "tasks[0].distance_to: expected the point [x, y], got 3 entries");
  json v = base;
  v["tasks"][0]["v"] = {1, 2};
  CHECK(testing::solveError(v) == "tasks[0].v: expected 1 entry (the rate of the distance), got 2");
  json symbolic = base;
  symbolic.erase("q");
  CHECK_THAT(testing::solveError(symbolic), Catch::StartsWith("tasks[0]: a distance task's J"));
}

TEST_CASE("weights M are the inertia matrix at q, and weights may depend on q", "[tasks][weights]") {
  const json robot = json::parse(R"J({"joints": [{"l": 1, "m": 2, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.05},
                                               {"l": 0.5, "m": 0.5, "dc": 0.25, "I": 0.01}]})J");
  const json tasks = json::parse(R"J([{"name": "e", "link": 3, "v": [0.2, 0]}])J");
  const std::vector<double> q{0.3, 0.8, -0.4};
  // M(q) from the inertia kind (the symbolic model at q), given as an explicit matrix: the same qdot
  const json inertia = testing::solvedReport({{"problem", "inertia"}, {"robot", robot}, {"q", q}});
  const json M = inertia["numeric"]["M"];
  const json byName = testing::solvedReport({{"problem", "tasks"}, {"robot", robot}, {"q", q}, {"tasks", tasks}, {"solve", "e"}, {"weights", "M"}});
  const json byMatrix = testing::solvedReport({{"problem", "tasks"}, {"robot", robot}, {"q", q}, {"tasks", tasks}, {"solve", "e"}, {"weights", M}});
  for (int i = 0; i < 3; ++i)
    CHECK(byName["numeric"]["solutions"][0]["qdot"][i].get<double>() ==
          Approx(byMatrix["numeric"]["solutions"][0]["qdot"][i].get<double>()).margin(1e-12));
  // entries in q are taken at q
  const json inQ = testing::solvedReport({{"problem", "tasks"}, {"robot", robot}, {"q", q}, {"tasks", tasks}, {"solve", "e"},
                                          {"weights", {"1", "1 + q2^2", "2"}}});
  const json numbers = testing::solvedReport({{"problem", "tasks"}, {"robot", robot}, {"q", q}, {"tasks", tasks}, {"solve", "e"},
                                              {"weights", {1, 1 + 0.8 * 0.8, 2}}});
  for (int i = 0; i < 3; ++i)
    CHECK(inQ["numeric"]["solutions"][0]["qdot"][i].get<double>() ==
          Approx(numbers["numeric"]["solutions"][0]["qdot"][i].get<double>()).margin(1e-12));
  json massless = {{"problem", "tasks"}, {"robot", {{"joints", {{{"l", 1}}, {{"l", 1}}}}}}, {"q", {0.1, 0.2}},
                   {"tasks", tasks}, {"weights", "M"}};
  massless["tasks"][0]["link"] = 2;
  CHECK(testing::solveError(massless) == "robot.joints[0].m: missing field (weights \"M\" need every mass)");
}

TEST_CASE("weights M of a given model equal the robot's: the model written as the inertia kind's M(q) and g(q)",
          "[tasks][weights][acceleration]") {
  std::ifstream in(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/redundancy/3r-acceleration.json");
  const json robotCase = json::parse(in);
  const json inertia = testing::solvedReport({{"problem", "inertia"}, {"robot", robotCase["robot"]}, {"q", robotCase["q"]}, {"dynamics", true}});
  const json byRobot = testing::solvedReport(robotCase);
  // the same case with the model as expressions and the task's J written out: M, c (Christoffel), g from the strings
  json byModelCase = robotCase;
  byModelCase.erase("robot");
  byModelCase["model"] = {{"M", inertia["symbolic"]["M"]}, {"g", inertia["symbolic"]["g"]}};
  byModelCase["tasks"] = json::array({{{"name", "e"}, {"J", byRobot["symbolic"]["jacobians"]["e"]}, {"a", robotCase["tasks"][0]["a"]}}});
  byModelCase["redundancy"] = json::array();
  for (const auto& r : robotCase["redundancy"])
    if (r.value("task", "") == "e" && !r.contains("method")) byModelCase["redundancy"].push_back(r);
  REQUIRE(byModelCase["redundancy"].size() >= 4);  // the weight M and the three torque objectives among them
  const json byModel = testing::solvedReport(byModelCase);
  for (const auto& r : byModelCase["redundancy"]) {
    const std::string name = r["name"];
    INFO(name);
    for (int i = 0; i < 3; ++i)
      CHECK(byModel["numeric"]["redundancy"][name]["qddot"][i].get<double>() ==
            Approx(byRobot["numeric"]["redundancy"][name]["qddot"][i].get<double>()).margin(1e-9));
  }
  // tasks at the velocity level: weights "M" of the model
  json velocity = {{"problem", "tasks"}, {"model", byModelCase["model"]}, {"q", robotCase["q"]},
                   {"tasks", {{{"name", "e"}, {"J", byRobot["symbolic"]["jacobians"]["e"]}, {"v", {0.2, 0}}}}},
                   {"solve", "e"}, {"weights", "M"}};
  json velocityRobot = {{"problem", "tasks"}, {"robot", robotCase["robot"]}, {"q", robotCase["q"]},
                        {"tasks", {{{"name", "e"}, {"link", 3}, {"v", {0.2, 0}}}}}, {"solve", "e"}, {"weights", "M"}};
  const json a = testing::solvedReport(velocity), b = testing::solvedReport(velocityRobot);
  for (int i = 0; i < 3; ++i)
    CHECK(a["numeric"]["solutions"][0]["qdot"][i].get<double>() ==
          Approx(b["numeric"]["solutions"][0]["qdot"][i].get<double>()).margin(1e-12));
  // a model of the wrong size, both robot and model, a link task beside a model
  json wrong = velocity;
  wrong["model"]["M"] = json::array({json::array({"1", "0"}), json::array({"0", "1"})});
  wrong["model"].erase("g");
  CHECK_THAT(testing::solveError(wrong), Catch::Contains("q"));
  json both = velocity;
  both["robot"] = robotCase["robot"];
  CHECK(testing::solveError(both) == "model: give either \"robot\" or \"model\", not both");
  json noQ = velocity;  // M at which q? refused, as for a robot
  noQ.erase("q");
  noQ["tasks"][0]["J"] = json::array({json::array({1, 1, 1}), json::array({0, 1, 1})});
  CHECK(testing::solveError(noQ) == "weights: \"M\" is taken at a numeric configuration q: give \"q\"");
  json link = velocity;
  link["tasks"][0] = {{"name", "e"}, {"link", 3}, {"v", {0.2, 0}}};
  CHECK_THAT(testing::solveError(link), Catch::Contains("needs the case's \"robot\""));
  json potential = velocity;  // U(q) is not in a model of M and g
  potential.erase("solve");
  potential.erase("weights");
  potential["redundancy"] = json::array(
      {{{"name", "p"}, {"task", "e"}, {"null", {{"objective", {{"type", "potential"}}}, {"goal", "min"}, {"step", 0.01}}}}});
  CHECK_THAT(testing::solveError(potential), Catch::EndsWith("a given \"model\" has g, not U"));
  // g's note names where g comes from: the model, not a robot's gravity
  const auto text = testing::runRobosolve("acceleration '" + testing::tempCase("model-g", byModelCase.dump()) + "'");
  REQUIRE(text.status == 0);
  CHECK_THAT(text.out, Catch::Contains("the model's g"));
}
