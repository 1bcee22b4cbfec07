#include <catch2/catch.hpp>

#include <random>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/core/reader.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/inertia/inertia.hpp"
#include "support/random_dh_robot.hpp"
#include "support/dh_case.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solve(const json& j, bool dynamics = false) {
  io::Node root(j, "");
  inertia::InertiaOptions opt;
  opt.dynamics = dynamics;
  return io::toJson(inertia::solveInertia(inertia::readInertiaCase(root), opt).report);
}

std::string num(double x) { return fmt::format("{:.17g}", x); }

json caseOf(const testing::RandomDH& r) { return testing::dhCase(r, "inertia"); }

}  // namespace

TEST_CASE("inertia's tau at a state of a random DH robot equals recursive Newton-Euler", "[inertia][dh]") {
  std::mt19937 rng(31);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 1 + trial % 3;
    auto r = testing::randomDH(rng, n, 0.4);
    json j = caseOf(r);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
    for (int i = 0; i < n; ++i) j["q"].push_back(num(q[i])), j["qdot"].push_back(num(qd[i])), j["qddot"].push_back(num(qdd[i]));
    json out = solve(j);
    const Eigen::VectorXd rnea = testing::newtonEuler(r.numeric, r.gravity, q, qd, qdd);
    REQUIRE(out["numeric"]["tau"].size() == static_cast<size_t>(n));
    for (int i = 0; i < n; ++i) CHECK(out["numeric"]["tau"][i].get<double>() == Approx(rnea[i]).margin(1e-9));
    // the kinetic energy of the moving frames at (q, qdot) is 1/2 qdot^T M qdot
    double T = 0;
    for (const auto& Ti : out["numeric"]["kinetic_energy"]["links"]) T += Ti.get<double>();
    CHECK(T == Approx(out["numeric"]["kinetic_energy"]["total"].get<double>()));
  }
}

TEST_CASE("tau along a motion keeps t: q = (2t, pi/4) gives tau as a function of t", "[inertia][dh]") {
  json j = json::parse(R"({"problem": "inertia",
    "robot": {"dh": [{"alpha": "pi/2", "theta": "q1", "m": "m1", "inertia": [0, 0, "I1"]},
                     {"a": "L", "theta": "q2", "m": "m2", "com": ["-L/2", 0, 0]}], "gravity": [0, 0, "-g0"]},
    "q": ["2*t", "pi/4"], "qdot": [2, 0], "qddot": [0, 0]})");
  json out = solve(j);
  CHECK(!out["numeric"].contains("tau"));
  // joint 1 turns at a constant rate: no torque on it; joint 2 holds gravity and the centrifugal pull
  const auto tau2 = core::parseExpression(out["symbolic"]["tau"][1].get<std::string>(), "t");
  const auto expected = core::parseExpression("m2*g0*L/2*cos(pi/4) + m2*(L/2)^2*4*sin(pi/4)*cos(pi/4)", "t");
  CHECK((tau2 - expected).expand().is_zero());
  CHECK(core::parseExpression(out["symbolic"]["tau"][0].get<std::string>(), "t").is_zero());
}

TEST_CASE("qddot gives tau = M qddot + c + g for a planar robot, equal to the CAS-free dynamics", "[inertia]") {
  json j = json::parse(R"({"problem": "inertia", "values": {"l1": 1, "l2": 0.8, "m1": 2, "m2": 1.5, "g0": 9.81},
    "q": ["pi/4", "-pi/6"], "qdot": [0.5, -1], "qddot": [0.3, 2],
    "robot": {"joints": [{"l": "l1", "dc": "l1/2", "m": "m1", "I": "m1*l1^2/12"},
                         {"l": "l2", "dc": "l2/2", "m": "m2", "I": "m2*l2^2/12"}], "gravity": [0, "-g0"]}})");
  json out = solve(j);
  model::NumericRobot r;
  r.joints = {{model::JointType::Revolute, 1.0, 0, 2.0, 0.5, 0, 2.0 / 12},
              {model::JointType::Revolute, 0.8, 0, 1.5, 0.4, 0, 1.5 * 0.64 / 12}};
  r.gravity = {0, -9.81};
  Eigen::VectorXd q(2), qd(2), qdd(2);
  q << M_PI / 4, -M_PI / 6;
  qd << 0.5, -1;
  qdd << 0.3, 2;
  model::NumericWorkspace ws(r);
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
  model::inertiaMatrix(r, q, ws, M);
  model::coriolisVector(r, q, qd, ws, c);
  model::gravityVector(r, q, ws, g);
  const Eigen::VectorXd tau = M * qdd + c + g;
  for (int i = 0; i < 2; ++i) CHECK(out["numeric"]["tau"][i].get<double>() == Approx(tau[i]).margin(1e-12));
  CHECK(out["symbolic"].contains("c"));  // qddot implies the dynamic model
}

TEST_CASE("a symbolic twist beta leaves no cos(beta)^2 + sin(beta)^2 in M", "[inertia][dh]") {
  json j = json::parse(R"({"problem": "inertia",
    "robot": {"dh": [{"alpha": "beta", "a": "L1", "theta": "q1", "m": "m1"},
                     {"a": "L2", "theta": "q2", "m": "m2"}]}})");
  json out = solve(j);
  for (const auto& row : out["symbolic"]["M"])
    for (const auto& e : row) CHECK(e.get<std::string>().find("sin(beta)**2") == std::string::npos);
  // m2's tip at radius L2 about z1, tilted by beta from z0: M22 = m2 L2^2 exactly
  CHECK(core::parseExpression(out["symbolic"]["M"][1][1].get<std::string>(), "t").is_equal(
      core::parseExpression("m2*L2^2", "t")));
}

TEST_CASE("a fully valued 6R whose symbolic model passes the term budget is still solved, to Newton-Euler's numbers",
          "[inertia][dh]") {
  std::mt19937 rng(32);
  auto r = testing::randomDH(rng, 6, 0.0);
  json j = caseOf(r);
  // the same robot with every parameter a symbol and its number in values
  int k = 0;
  for (auto& row : j["robot"]["dh"])
    for (const char* key : {"m"}) {
      const std::string name = "p" + std::to_string(k++);
      j["values"][name] = row[key];
      row[key] = name;
    }
  for (auto& row : j["robot"]["dh"])
    for (auto& x : row["com"]) {
      const std::string name = "p" + std::to_string(k++);
      j["values"][name] = x;
      x = name;
    }
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  Eigen::VectorXd q(6), qd(6), qdd(6);
  for (int i = 0; i < 6; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
  for (int i = 0; i < 6; ++i) j["q"].push_back(num(q[i])), j["qdot"].push_back(num(qd[i])), j["qddot"].push_back(num(qdd[i]));
  json out = solve(j);
  const Eigen::VectorXd rnea = testing::newtonEuler(r.numeric, r.gravity, q, qd, qdd);
  for (int i = 0; i < 6; ++i) CHECK(out["numeric"]["tau"][i].get<double>() == Approx(rnea[i]).margin(1e-8));
  bool noted = false;
  for (const auto& n : out["notes"])  // numbers in the formulas, or numeric results only (general twists)
    noted = noted || n.get<std::string>().find("the formulas carry the case's numbers") == 0 ||
            n.get<std::string>().find("numeric results at the case's state") != std::string::npos;
  CHECK(noted);
}

TEST_CASE("a DH table given entirely in numbers (no values) takes the same cheaper routes past the term budget",
          "[inertia][dh]") {
  std::mt19937 rng(33);
  auto r = testing::randomDH(rng, 6, 0.0);
  json j = caseOf(r);
  Eigen::VectorXd q = Eigen::VectorXd::LinSpaced(6, 0.1, 0.6);
  for (int i = 0; i < 6; ++i) j["q"].push_back(num(q[i]));
  json out = solve(j);
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(6);
  REQUIRE(out["numeric"].contains("M"));
  const Eigen::VectorXd g = testing::newtonEuler(r.numeric, r.gravity, q, zero, zero);
  for (int i = 0; i < 6; ++i) CHECK(out["numeric"]["g"][i].get<double>() == Approx(g[i]).margin(1e-8));
}
