// tasks with a DH robot (docs/spatial.md, section 6): link-point and angular-velocity tasks, axis rows.
#include <catch2/catch.hpp>

#include <random>

#include <nlohmann/json.hpp>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/acceleration/acceleration.hpp"
#include "robosolve/problems/tasks/tasks.hpp"
#include "support/random_dh_robot.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solve(const json& j) { return testing::solvedReport(j); }

json anthropomorphic() {
  return json::parse(R"({"problem": "tasks",
    "robot": {"dh": [{"alpha": "pi/2", "d": "L1", "theta": "q1"}, {"a": "L2", "theta": "q2"}, {"a": "L3", "theta": "q3"}]},
    "values": {"L1": 0.4, "L2": 0.5, "L3": 0.4}, "q": [0.2, 0.7, -0.9],
    "tasks": [{"name": "e", "link": 3, "v": [0.1, 0, -0.05]}, {"name": "w", "angular": 3, "axis": "z", "v": 0.2},
              {"name": "m", "link": 3, "at": ["-L3/2", 0, 0], "axis": "z", "v": [0]}]})");
}

std::vector<testing::NumericDHRow> anthropomorphicRows() {
  std::vector<testing::NumericDHRow> rows(3);
  rows[0].alpha = M_PI / 2, rows[0].d = 0.4;
  rows[1].a = 0.5;
  rows[2].a = 0.4;
  return rows;
}

}  // namespace

TEST_CASE("DH task Jacobians at q equal finite differences of the forward kinematics", "[tasks][dh]") {
  json out = solve(anthropomorphic());
  const auto rows = anthropomorphicRows();
  Eigen::VectorXd q(3);
  q << 0.2, 0.7, -0.9;
  auto point = [&](const Eigen::VectorXd& x, const Eigen::Vector3d& at) {
    return (testing::forwardKinematics(rows, x)[3] * at.homogeneous()).head<3>().eval();
  };
  for (int j = 0; j < 3; ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += 1e-6, qm[j] -= 1e-6;
    const Eigen::Vector3d de = (point(qp, Eigen::Vector3d::Zero()) - point(qm, Eigen::Vector3d::Zero())) / 2e-6;
    const Eigen::Vector3d dm = (point(qp, Eigen::Vector3d(-0.2, 0, 0)) - point(qm, Eigen::Vector3d(-0.2, 0, 0))) / 2e-6;
    for (int r = 0; r < 3; ++r) CHECK(out["numeric"]["jacobians"]["e"][r][j].get<double>() == Approx(de[r]).margin(1e-7));
    CHECK(out["numeric"]["jacobians"]["m"][0][j].get<double>() == Approx(dm[2]).margin(1e-7));
  }
  // the angular velocity of frame 3 about z0 is qdot1 alone (joints 2, 3 turn about horizontal axes)
  CHECK(out["numeric"]["jacobians"]["w"] == json::parse("[[1.0, 0.0, 0.0]]"));
  CHECK(out["numeric"]["ranks"]["e"] == 3);
}

TEST_CASE("the priority solution of DH tasks satisfies the first task exactly", "[tasks][dh]") {
  json j = anthropomorphic();
  j["solve"] = "w>e";
  json out = solve(j);
  const auto& s = out["numeric"]["solutions"][0];
  CHECK(s["errors"]["w"][0].get<double>() == Approx(0).margin(1e-12));
  CHECK(s["qdot"][0].get<double>() == Approx(0.2));
}

TEST_CASE("tasks with a DH robot refuse planar task forms and wrong sizes naming the field", "[tasks][dh][errors]") {
  auto err = [](const char* task) {
    json j = anthropomorphic();
    j["tasks"] = json::array({json::parse(task)});
    return testing::solveError(j);
  };
  CHECK(err(R"({"name": "a", "angle": 1, "v": 0})") ==
        "tasks[0].angle: a DH robot has no planar link angle (use \"angular\": k for the angular velocity of link k)");
  CHECK(err(R"({"name": "a", "link": 4, "v": [0, 0, 0]})") == "tasks[0].link: expected a link number from 1 to 3, got 4");
  CHECK(err(R"({"name": "a", "link": 2, "v": [0, 0]})") == "tasks[0].v: expected 3 entries (one per row of J), got 2");
  CHECK(err(R"({"name": "a", "angular": 2, "at": [0, 0, 0], "v": [0, 0, 0]})") == "tasks[0].at: an angular-velocity task has no point");
  CHECK(err(R"({"name": "a", "link": 2, "at": [0, 0], "v": [0, 0, 0]})") ==
        "tasks[0].at: expected 3 entries [x, y, z] in frame 2, got 2");
  json j = anthropomorphic();
  j.erase("q");
  CHECK(testing::solveError(j) == "q: missing field (the tasks are solved at a numeric configuration q)");
  json planar = json::parse(R"({"problem": "tasks", "robot": {"joints": [{"l": 1}, {"l": 1}]}, "q": [0, 1],
                                "tasks": [{"name": "w", "angular": 2, "v": 0}]})");
  CHECK(testing::solveError(planar) ==
        "tasks[0].angular: an angular-velocity task is for a DH robot (a planar chain has \"angle\")");
}

TEST_CASE("the drift term of a DH task equals finite differences of J along qdot, and minimum torque meets the task",
          "[acceleration][dh]") {
  json j = json::parse(R"({"problem": "acceleration",
    "robot": {"dh": [{"alpha": "pi/2", "d": 0.4, "theta": "q1", "m": 5, "inertia": [0, 0, 0.05]},
                     {"a": 0.5, "theta": "q2", "m": 3, "com": [-0.25, 0, 0]}, {"a": 0.4, "theta": "q3", "m": 2, "com": [-0.2, 0, 0]}],
              "gravity": [0, 0, -9.81]},
    "q": [0.2, 0.7, -0.9], "qdot": [0.3, -0.2, 0.5],
    "tasks": [{"name": "e", "link": 3, "a": [0.1, 0, 0.5]}],
    "redundancy": [{"name": "mt", "task": "e", "minimize": "torque"}]})");
  io::Node root(j, "");
  json out = io::toJson(acceleration::solveAcceleration(acceleration::readAccelerationCase(root), {}).report);
  const auto rows = anthropomorphicRows();
  Eigen::VectorXd q(3), qd(3);
  q << 0.2, 0.7, -0.9;
  qd << 0.3, -0.2, 0.5;
  // h = Jdot qdot = d^2 p / dt^2 at qddot = 0 along q(t) = q + t qdot
  auto tip = [&](double t) { return testing::forwardKinematics(rows, q + t * qd)[3].block<3, 1>(0, 3).eval(); };
  const double dt = 1e-4;
  const Eigen::Vector3d h = (tip(dt) - 2 * tip(0) + tip(-dt)) / (dt * dt);
  for (int r = 0; r < 3; ++r) CHECK(out["numeric"]["jdot_qdot"]["e"][r].get<double>() == Approx(h[r]).margin(1e-5));
  CHECK(out["numeric"]["redundancy"]["mt"]["errors"]["e"][0].get<double>() == Approx(0).margin(1e-9));
}

TEST_CASE("an explicit Jdot of the wrong shape is refused with a DH robot too", "[acceleration][dh][errors]") {
  json j = json::parse(R"J({"problem": "acceleration", "robot": {"dh": [{"theta": "q1", "a": 1, "m": 1}, {"theta": "q2", "a": 1, "m": 1}]},
    "q": [0.1, 0.2], "qdot": [0.3, 0.4], "tasks": [{"name": "e", "J": [["cos(q1)", "0"]], "Jdot": [["1"]], "a": [1]}],
    "redundancy": [{"name": "pinv", "task": "e", "minimize": "qddot"}]})J");
  CHECK(testing::solveError(j) == "tasks[0].Jdot: expected a 1 x 2 matrix (the shape of J), got 1 x 1");
}
