// The constrained kind with a DH robot: A = dh/dq of a link point held on a plane against finite differences
// of the forward kinematics (4 x 4 products of tests/support), and the closed loop of random spatial robots
// (the law from the symbolic DH model, the plant from Newton-Euler) keeping lambda = lambda_d, vdot = vdot_d.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "support/dh_case.hpp"
#include "support/random_dh_robot.hpp"
#include "support/run.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solve(const json& j) { return testing::solvedReport(j); }

std::string num(double x) { return fmt::format("{:.17g}", x); }

}  // namespace

TEST_CASE("A of a DH link point held on a plane equals finite differences of the forward kinematics",
          "[constrained][dh]") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int trial = 0; trial < 8; ++trial) {
    const int n = 2 + trial % 2;
    auto r = testing::randomDH(rng, n, 0.3);
    json j = testing::dhCase(r, "constrained");
    const int axis = trial % 3;
    const Eigen::Vector3d at(0.1, -0.2, 0.05);
    j["constraint"] = {{"link", n}, {"axis", std::string(1, "xyz"[axis])}, {"value", "1/5"},
                       {"at", {"0.1", "-0.2", "0.05"}}};
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), j["q"].push_back(num(q[i]));
    json out;
    try {
      out = solve(j);
    } catch (const InputError& e) {  // a random twist can leave the coordinate independent of q
      INFO(e.what());
      CHECK(std::string(e.what()).find("does not depend on q") != std::string::npos);
      continue;
    }
    const auto point = [&](const Eigen::VectorXd& x) -> Eigen::Vector3d {  // evaluated: the frames are a temporary
      return (testing::forwardKinematics(r.numeric, x)[n] * at.homogeneous()).head<3>();
    };
    for (int k = 0; k < n; ++k) {
      Eigen::VectorXd qp = q, qm = q;
      qp[k] += 1e-6, qm[k] -= 1e-6;
      const double fd = (point(qp)[axis] - point(qm)[axis]) / 2e-6;
      CHECK(out["numeric"]["A"][0][k].get<double>() == Approx(fd).margin(1e-7));
    }
  }
}

TEST_CASE("in the closed loop of random elbow 3R robots with the tip on a plane, lambda = lambda_d and vdot = vdot_d",
          "[constrained][dh]") {
  std::mt19937 rng(21);
  std::uniform_real_distribution<double> Q(-1.0, 1.0), Lam(-5, 5);
  int simulated = 0;
  for (int trial = 0; trial < 12 && simulated < 4; ++trial) {
    auto r = testing::randomDH(rng, 3, 0.0);
    for (int i = 0; i < 3; ++i) {  // an elbow: z of the tip depends on q2 and q3
      r.robot.rows[i].alpha = i == 0 ? GiNaC::ex(GiNaC::Pi / 2) : GiNaC::ex(0);
      r.numeric[i].alpha = i == 0 ? M_PI / 2 : 0;
    }
    json j = testing::dhCase(r, "constrained");
    Eigen::VectorXd q(3);
    for (int i = 0; i < 3; ++i) q[i] = Q(rng), j["q"].push_back(num(q[i]));
    const Eigen::Vector3d tip = testing::forwardKinematics(r.numeric, q)[3].block<3, 1>(0, 3);
    const double lambda = Lam(rng);
    j["constraint"] = {{"link", 3}, {"axis", "z"}, {"value", num(tip.z())}};
    j["lambda_d"] = num(lambda);
    j["trajectory"] = {{"type", "quintic"}, {"axis", "x"}, {"from", num(tip.x())}, {"to", num(tip.x() + 0.05)},
                       {"duration", "0.6"}};
    j["simulate"] = {{"duration", "0.8"}, {"dt", "0.01"}};
    INFO(j.dump());
    json out;
    try {
      out = solve(j);
    } catch (const Error& e) {  // a random robot may meet a singularity of [A; D] on the way: said, not integrated
      INFO(e.what());
      const std::string why = e.what();
      CHECK((why.find("singular") != std::string::npos || why.find("workspace") != std::string::npos ||
             why.find("nonsingular") != std::string::npos));
      continue;
    }
    ++simulated;
    const auto& sim = out["numeric"]["simulation"];
    CHECK(sim["max_lambda_error"].get<double>() < 1e-6);
    CHECK(sim["max_vdot_error"].get<double>() < 1e-6);
    CHECK(sim["max_tracking_error"].get<double>() < 1e-6);
    CHECK(std::fabs(sim["max_abs_lambda"].get<double>() - std::fabs(lambda)) < 1e-6);
  }
  CHECK(simulated >= 3);
}

TEST_CASE("a DH point's at is [x, y, z] and z is a DH robot's axis only", "[constrained][dh]") {
  json j = json::parse(R"({"problem": "constrained",
    "robot": {"dh": [{"alpha": "pi/2", "theta": "q1", "m": 1}, {"a": 1, "theta": "q2", "m": 1}, {"a": 1, "theta": "q3", "m": 1}]},
    "constraint": {"link": 3, "axis": "z", "value": 0.5, "at": 0.3}})");
  CHECK(testing::solveError(j) == "constraint.at: expected [x, y, z]: the point in the link's frame (a DH robot)");
  j["constraint"]["at"] = {0, 0};
  CHECK(testing::solveError(j) == "constraint.at: expected 3 entries [x, y, z], got 2");
  j["constraint"]["axis"] = "w";
  CHECK(testing::solveError(j) == "constraint.axis: expected \"x\", \"y\" or \"z\", got \"w\"");
  json p = json::parse(R"({"problem": "constrained", "robot": {"joints": [{"l": 1, "m": 1}, {"l": 1, "m": 1}]},
    "constraint": {"link": 2, "axis": "z"}})");
  CHECK(testing::solveError(p) == "constraint.axis: expected \"x\" or \"y\", got \"z\"");
}

TEST_CASE("a desired force beyond 1e9 N is refused for the simulation naming lambda_d, not integrated into NaN",
          "[constrained][dh][hardening]") {
  json j = json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/spatial/constrained-elbow-3r-plane.json"));
  j["lambda_d"] = 1e300;
  CHECK(testing::solveError(j) == "lambda_d: expected |lambda_d| <= 1e9 N for the simulation, got 1e+300");
  j["lambda_d"] = 50;
  CHECK(testing::solveError(j) == "(no error)");
}

TEST_CASE("the simulation's own values may not make a mass negative", "[constrained][dh][hardening]") {
  json j = json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/spatial/constrained-elbow-3r-plane.json"));
  j["simulate"]["values"] = {{"m2", -1}};
  CHECK(testing::solveError(j) == "simulate.values: with these values robot.dh[1].m = -1: expected a nonnegative finite mass");
  j["simulate"]["values"] = {{"m2", 5}};
  CHECK(testing::solveError(j) == "(no error)");
}

TEST_CASE("a prismatic position inside sin or cos of a constraint or a given M is refused naming the field",
          "[constrained][hardening]") {
  json j = json::parse(R"J({"problem": "constrained",
    "robot": {"dh": [{"theta": "q1", "a": 1, "m": 1}, {"type": "P", "d": "q2", "m": 1}]},
    "constraint": {"h": "sin(q2)"}, "q": [0.5, 1.0]})J");
  const std::string msg = "q2 is the position of prismatic joint 2: it may enter only polynomially (not inside sin, cos or a denominator)";
  CHECK(testing::solveError(j) == "constraint.h: " + msg);
  j["constraint"]["h"] = "q2^2 - 1";  // polynomial: fine
  CHECK(testing::solveError(j) == "(no error)");
  json m = json::parse(R"J({"problem": "inertia", "model": {"M": [["1 + cos(q2)", 0], [0, 1]], "joints": "RP"}})J");
  CHECK(testing::solveError(m) == "model.M[0][0]: " + msg);
}
