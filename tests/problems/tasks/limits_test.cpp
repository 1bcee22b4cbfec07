// tasks beyond core::kSymbolicJoints joints: numeric link Jacobians (Eigen) equal the symbolic ones at q on
// small robots, a 300-joint chain is solved without formulas, a long symbolic chain is an error.
#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/problems/tasks/tasks.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json longChain(int n, bool numeric) {
  json j = {{"problem", "tasks"}, {"robot", {{"joints", json::array()}}}, {"q", json::array()},
            {"tasks", {{{"name", "e"}, {"link", n}, {"v", {0.1, 0.2}}}, {{"name", "a"}, {"angle", n / 2}, {"v", {0.05}}}}},
            {"solve", {"e>a"}}};
  for (int i = 1; i <= n; ++i) {
    j["robot"]["joints"].push_back({{"l", numeric ? json(0.5 + 0.001 * i) : json("l" + std::to_string(i))}});
    j["q"].push_back(0.01 * i);
  }
  return j;
}

const io::Item* find(const io::Report& r, const std::string& pointer, bool numeric) {
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (it.pointer == pointer && it.numeric == numeric) return &it;
  return nullptr;
}

}  // namespace

TEST_CASE("numeric link Jacobians equal the symbolic ones at q (points, at, axis, angles, P joints)", "[limits][tasks]") {
  const json j = json::parse(R"({"problem": "tasks", "coordinates": "dh", "values": {"l3": 0.4},
      "robot": {"joints": [{"type": "R", "l": 0.5, "offset": 0.3}, {"type": "P", "l": 0.2}, {"type": "R", "l": "l3"}]},
      "q": ["pi/6", 0.8, "-pi/4"],
      "tasks": [{"name": "e", "link": 3, "v": [0.1, 0.3]}, {"name": "m", "link": 3, "at": "l3/2", "v": [0, 0.2]},
                {"name": "y", "link": 2, "axis": "y", "v": [0.1]}, {"name": "p", "angle": 3, "v": [0.2]}]})");
  const tasks::TasksCase c = tasks::readTasksCase(io::Node(j, ""));
  const auto nr = io::numericRobot(*c.robot, c.common.values);
  REQUIRE(nr);
  for (const auto& t : c.tasks) {
    INFO(t.name);
    const Eigen::MatrixXd a = tasks::numericJacobian(c, t, tasks::symbolicJacobian(c, t));
    const Eigen::MatrixXd b = tasks::numericLinkJacobian(c, *nr, t);
    REQUIRE(a.rows() == b.rows());
    CHECK((a - b).norm() <= 1e-12 * (1 + a.norm()));
  }
}

TEST_CASE("a numeric 300-joint chain is solved with numeric Jacobians only, and says so", "[limits][tasks]") {
  const json j = longChain(300, true);
  const io::Report r = tasks::solveTasks(tasks::readTasksCase(io::Node(j, "")), {}).report;
  REQUIRE(find(r, "/jacobians/e", true) != nullptr);
  CHECK(find(r, "/jacobians/e", true)->value.numbers.cols() == 300);
  CHECK(find(r, "/jacobians/e", false) == nullptr);
  bool said = false;
  for (const auto& n : r.notes) said = said || n.find("300 joints: the task Jacobians are given as formulas up to 10") == 0;
  CHECK(said);
}

TEST_CASE("a symbolic chain above 10 joints in tasks is an error naming robot.joints", "[limits][tasks]") {
  const json j = longChain(30, false);
  try {
    tasks::solveTasks(tasks::readTasksCase(io::Node(j, "")), {});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == "robot.joints");
    CHECK_THAT(e.message(), Catch::StartsWith("30 joints: symbolic results are given up to 10 joints"));
  }
}

TEST_CASE("a manipulability objective above 8 joints is refused at once, naming its type field", "[limits][tasks]") {
  json j = longChain(9, true);
  j.erase("solve");
  j["redundancy"] = {{{"name", "pg"}, {"task", "e"}, {"null", {{"objective", {{"type", "manipulability"}}}, {"goal", "max"}}}}};
  try {
    tasks::readTasksCase(io::Node(j, ""));
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == "redundancy[0].null.objective.type");
    CHECK_THAT(e.message(), Catch::StartsWith("9 joints: the manipulability objective is derived symbolically"));
  }
  json small = longChain(3, true);
  small.erase("solve");
  small["redundancy"] = j["redundancy"];
  CHECK_NOTHROW(tasks::readTasksCase(io::Node(small, "")));
}

TEST_CASE("an acceleration case above 20 joints is refused at once, naming robot.joints", "[limits][acceleration]") {
  json j = longChain(21, true);
  j["problem"] = "acceleration";
  j.erase("solve");
  j["qdot"] = j["q"];
  j["tasks"] = {{{"name", "e"}, {"link", 21}, {"a", {0.1, 0.2}}}};
  j["redundancy"] = {{{"name", "d"}, {"task", "e"}}};
  try {
    problems::validateCase(io::Node(j, ""), "");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == "robot.joints");
    CHECK_THAT(e.message(), Catch::StartsWith("21 joints: the acceleration level is solved for at most 20 joints"));
  }
}

TEST_CASE("a chain of 1000 joints is solved numerically and 1001 are refused at once, from the robot, q or a J",
          "[limits][tasks][hardening]") {
  // 3,500 numeric joints with a null-space objective took 7 s and 1 GB, 10,000 ran past 60 s and 7 GB
  json ok = longChain(1000, true);
  CHECK_NOTHROW(problems::solveCase(io::Node(ok, ""), "tasks", {}));
  json many = longChain(1001, true);
  CHECK_THROWS_WITH(problems::solveCase(io::Node(many, ""), "tasks", {}), "robot.joints: at most 1000 joints, got 1001");
  json explicitJ = {{"problem", "tasks"}, {"tasks", {{{"name", "e"}, {"J", {std::vector<int>(1001, 1)}}, {"v", {1}}}}}};
  CHECK_THROWS_WITH(problems::solveCase(io::Node(explicitJ, ""), "tasks", {}), "tasks[0].J: at most 1000 joints, got 1001");
  explicitJ["q"] = std::vector<int>(1001, 0);
  CHECK_THROWS_WITH(problems::solveCase(io::Node(explicitJ, ""), "tasks", {}), "q: at most 1000 joints, got 1001");
  json model = {{"problem", "inertia"}, {"model", {{"M", json::array()}}}};
  for (int i = 0; i < 1001; ++i) model["model"]["M"].push_back(std::vector<int>(1, 1));
  CHECK_THROWS_WITH(problems::solveCase(io::Node(model, ""), "inertia", {}), "model.M: at most 1000 joints, got 1001");
}
