// pdgain with a DH robot (docs/spatial.md, section 7): alpha numeric only, certified by the branch and bound.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "support/random_dh_robot.hpp"
#include "support/dh_case.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solve(const json& j) { return testing::solvedReport(j); }

// A random DH robot as a pdgain case (every parameter a number).
json caseOf(const testing::RandomDH& r) { return testing::dhCase(r, "pdgain"); }

// ||dg/dq|| at q, dg/dq by central differences of Newton-Euler's gravity torque (an independent route).
double hessianNorm(const testing::RandomDH& r, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  const Eigen::VectorXd z = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd H(n, n);
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd qp = q, qm = q;
    qp[j] += 1e-5, qm[j] -= 1e-5;
    H.col(j) = (testing::newtonEuler(r.numeric, r.gravity, qp, z, z) - testing::newtonEuler(r.numeric, r.gravity, qm, z, z)) / 2e-5;
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(H);
  return svd.singularValues()[0];
}

}  // namespace

TEST_CASE("the DH alpha is certified: no point of a fine grid exceeds its upper bound, and it is attained", "[pdgain][dh]") {
  std::mt19937 rng(51);
  for (int trial = 0; trial < 4; ++trial) {
    auto r = testing::randomDH(rng, 3, 0.0);
    json out = solve(caseOf(r));
    const double alpha = out["numeric"]["alpha"].get<double>(), upper = out["numeric"]["alpha_upper"].get<double>();
    double grid = 0;
    const int N = 28;
    Eigen::VectorXd q(3);
    for (int a = 0; a < N; ++a)
      for (int b = 0; b < N; ++b)
        for (int c = 0; c < N; ++c) {
          q << -M_PI + 2 * M_PI * a / N, -M_PI + 2 * M_PI * b / N, -M_PI + 2 * M_PI * c / N;
          grid = std::max(grid, hessianNorm(r, q));
        }
    INFO("trial " << trial << ": alpha " << alpha << ", upper " << upper << ", grid " << grid);
    CHECK(grid <= upper * (1 + 1e-6) + 1e-6);
    CHECK(alpha >= grid * (1 - 1e-6) - 1e-6);
    CHECK(alpha <= grid * 1.05 + 1e-6);  // the grid is fine enough to come within 5% of the maximum
    // and ||dg/dq|| at the reported maximiser is alpha
    Eigen::VectorXd at(3);
    for (int i = 0; i < 3; ++i) at[i] = out["numeric"]["alpha_at"][i].get<double>();
    CHECK(hessianNorm(r, at) == Approx(alpha).epsilon(1e-6));
    CHECK(out["symbolic"]["alpha_kind"] == "numeric");
    CHECK(!out["symbolic"].contains("alpha"));
  }
}

TEST_CASE("pdgain with a DH robot needs gravity and limits for prismatic positions in dg/dq", "[pdgain][dh][errors]") {
  json j = json::parse(R"({"problem": "pdgain", "robot": {"dh": [{"theta": "q1", "m": 1}]}})");
  CHECK(testing::solveError(j).rfind("robot.gravity: missing field (pdgain needs gravity", 0) == 0);
  json rp = json::parse(R"({"problem": "pdgain", "values": {"g0": 9.81},
    "robot": {"dh": [{"alpha": "-pi/2", "theta": "q1", "m": 1}, {"type": "P", "d": "q2", "m": 2}], "gravity": ["-g0", 0, 0]}})");
  json out = solve(rp);
  CHECK(out["symbolic"]["alpha_kind"] == "unbounded");
  rp["limits"] = {{"q2", {0.2, 1.0}}};
  out = solve(rp);
  CHECK(out["numeric"]["alpha"].get<double>() > 0);
  CHECK(out["numeric"]["alpha"].get<double>() <= out["numeric"]["alpha_upper"].get<double>() * (1 + 1e-9));
  rp["limits"] = {{"q1", {0.2, 1.0}}};
  CHECK(testing::solveError(rp).rfind("limits.q1: joint 1 is revolute", 0) == 0);
}

TEST_CASE("PD + gravity compensation of a DH robot, simulated on its CAS-free model, converges to qd", "[pdgain][dh]") {
  json j = json::parse(R"({"problem": "pdgain",
    "robot": {"dh": [{"alpha": "pi/2", "d": 0.5, "theta": "q1", "m": 5},
                     {"a": 0.6, "theta": "q2", "m": 4, "com": [-0.3, 0, 0], "inertia": [0.01, 0.1, 0.1]},
                     {"a": 0.4, "theta": "q3", "m": 2, "com": [-0.2, 0, 0], "inertia": {"rod": "x", "length": 0.4}}],
              "gravity": [0, 0, -9.81]},
    "qd": ["pi/4", "pi/3", "-pi/6"], "q0": [0, 0, 0], "kp": 60, "kd": 10, "duration": 6})");
  io::Node root(j, "");
  pdgain::PdgainOptions opt;
  opt.simulate = true;
  json out = io::toJson(pdgain::solvePdgain(pdgain::readPdgainCase(root), opt).report);
  CHECK(out["numeric"]["simulation"]["final_error"].get<double>() < 1e-6);
}

TEST_CASE("a search stopped at its budget gives kp_min as its certified upper bound, never the value attained", "[pdgain][dh]") {
  json j = json::parse(R"({"problem": "pdgain",
    "robot": {"dh": [{"alpha": "pi/2", "d": 0.5, "theta": "q1", "m": 5}, {"a": 0.6, "theta": "q2", "m": 4, "com": [-0.3, 0.1, 0]},
                     {"alpha": 0.7, "a": 0.4, "theta": "q3", "m": 2, "com": [-0.2, 0, 0.1]}], "gravity": [0, 0, -9.81]}})");
  io::Node root(j, "");
  pdgain::PdgainOptions opt;
  opt.alpha.maxEvaluations = 40;
  json out = io::toJson(pdgain::solvePdgain(pdgain::readPdgainCase(root), opt).report);
  const double alpha = out["numeric"]["alpha"].get<double>(), upper = out["numeric"]["alpha_upper"].get<double>();
  REQUIRE(upper > alpha * (1 + 1e-6));
  CHECK(out["numeric"]["kp_min"].get<double>() == upper);
}

TEST_CASE("pdgain --steps with a DH robot lists every link's U_i and no exact alpha", "[pdgain][dh]") {
  json j = json::parse(R"({"problem": "pdgain",
    "robot": {"dh": [{"alpha": "pi/2", "d": 0.5, "theta": "q1", "m": 5}, {"a": 0.6, "theta": "q2", "m": 4, "com": [-0.3, 0, 0]},
                     {"a": 0.4, "theta": "q3", "m": 2, "com": [-0.2, 0, 0]}], "gravity": [0, 0, -9.81]}})");
  io::Node root(j, "");
  pdgain::PdgainOptions opt;
  opt.steps = true;
  json out = io::toJson(pdgain::solvePdgain(pdgain::readPdgainCase(root), opt).report);
  CHECK(out["steps"]["U_links"].size() == 3);
  CHECK(!out["steps"]["alpha"].contains("exact"));
  CHECK(out["steps"]["conditions"].size() == 5);  // K_P,min > alpha, one per joint, K_D > 0
}
