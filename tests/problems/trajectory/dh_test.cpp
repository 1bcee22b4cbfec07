// The trajectory kind with a DH robot: tau at instants of a cubic motion against recursive Newton-Euler
// (tests/support), q(t) against the cubic's formula, and the DH table's parameter errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/trajectory/trajectory.hpp"
#include "support/dh_case.hpp"
#include "support/random_dh_robot.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solve(const json& j) { return testing::solvedReport(j); }

}  // namespace

TEST_CASE("trajectory's tau along a cubic motion of a random DH robot equals recursive Newton-Euler",
          "[trajectory][dh]") {
  std::mt19937 rng(47);
  std::uniform_real_distribution<double> u(-1.2, 1.2);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 1 + trial % 3;
    auto r = testing::randomDH(rng, n, 0.4);
    json j = testing::dhCase(r, "trajectory");
    const double T = 1.3;
    std::vector<double> qi(n), qf(n);
    for (int i = 0; i < n; ++i) {
      qi[i] = u(rng), qf[i] = u(rng);
      j["trajectory"]["joints"].push_back({{"profile", "cubic"}, {"q_i", fmt::format("{:.17g}", qi[i])},
                                           {"q_f", fmt::format("{:.17g}", qf[i])}});
    }
    j["trajectory"]["T"] = "13/10";
    j["at"] = {"0.26", "0.65", "1.1"};
    const json out = solve(j);
    const auto& at = out["numeric"]["tau_at"];
    REQUIRE(at.size() == 3);
    for (const auto& sample : at) {
      const double s = sample["t"].get<double>() / T;
      Eigen::VectorXd q(n), qd(n), qdd(n);
      for (int i = 0; i < n; ++i) {  // q = qi + (qf - qi)(3 s^2 - 2 s^3)
        const double D = qf[i] - qi[i];
        q[i] = qi[i] + D * (3 * s * s - 2 * s * s * s);
        qd[i] = D * (6 * s - 6 * s * s) / T;
        qdd[i] = D * (6 - 12 * s) / (T * T);
        CHECK(sample["q"][i].get<double>() == Approx(q[i]).margin(1e-12));
      }
      const Eigen::VectorXd tau = testing::newtonEuler(r.numeric, r.gravity, q, qd, qdd);
      for (int i = 0; i < n; ++i) CHECK(sample["tau"][i].get<double>() == Approx(tau[i]).epsilon(1e-9).margin(1e-9));
    }
  }
}

TEST_CASE("a DH robot's parameter in t or a missing mass is an error naming its field", "[trajectory][dh]") {
  json j = json::parse(R"({"problem": "trajectory",
    "robot": {"dh": [{"a": "L1", "theta": "q1", "m": 1}, {"a": "t", "theta": "q2", "m": 1}]},
    "trajectory": {"T": 1, "joints": [{"profile": "cubic", "q_i": 0, "q_f": 1}, {"profile": "cubic", "q_i": 0, "q_f": 1}]}})");
  CHECK(testing::solveError(j) == "robot.dh[1].a: t: reserved name (time t or a joint variable), not a parameter");
  j["robot"]["dh"][1]["a"] = "L2";
  j["robot"]["dh"][0].erase("m");
  CHECK(testing::solveError(j).rfind("robot.dh[0].m: ", 0) == 0);
  j["robot"]["dh"][0]["m"] = 1;
  j["coordinates"] = "absolute";
  CHECK(testing::solveError(j).rfind("coordinates: a DH robot has DH coordinates only", 0) == 0);
}
