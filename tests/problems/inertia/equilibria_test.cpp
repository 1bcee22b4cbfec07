// Equilibria (inertia --equilibria): on random planar R/P chains every equilibrium given in numbers has
// g(q) = 0 by the numeric route (model/numeric_dynamics), and Newton's method from many random starts finds
// no equilibrium that the closed forms missed.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>

#include "robosolve/io/report.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "support/random_robot.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;

namespace {

Eigen::VectorXd gravityAt(const model::NumericRobot& r, const Eigen::VectorXd& q) {
  model::NumericWorkspace ws(r);
  Eigen::VectorXd g;
  model::gravityVector(r, q, ws, g);
  return g;
}

double wrap(double x) {
  while (x > M_PI) x -= 2 * M_PI;
  while (x <= -M_PI) x += 2 * M_PI;
  return x;
}

}  // namespace

TEST_CASE("every equilibrium found has g = 0 and Newton finds no other", "[inertia][equilibria]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> start(-M_PI, M_PI);
  int found = 0, newtonRoots = 0;
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 1 + trial % 3;
    const testing::RandomChain rc = testing::randomChain(rng, n, /*allowPrismatic=*/true, /*absolute=*/false);
    const auto Mi = model::linkInertiaMatrices(rc.robot);
    const auto d = model::DynamicModel::fromRobot(rc.robot, Mi).terms;
    io::Report rep;
    problems::addEquilibria(rep, problems::Presenter(rc.robot), rc.values, d.g);
    const io::Section& sec = rep.section("Equilibria");
    std::vector<Eigen::VectorXd> points;
    for (const auto& item : sec.items)
      if (item.numeric) points.push_back(item.value.numbers.reshaped());
    bool complete = sec.notes.empty();
    for (const auto& q : points) {
      INFO("q = " << q.transpose());
      CHECK(gravityAt(rc.numeric, q).norm() < 1e-8);
      ++found;
    }
    if (!complete) continue;
    // Newton on g from random starts, finite-difference Jacobian: every root it reaches is a point above
    for (int s = 0; s < 60; ++s) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q[i] = start(rng);
      for (int it = 0; it < 60; ++it) {
        const Eigen::VectorXd g = gravityAt(rc.numeric, q);
        Eigen::MatrixXd J(n, n);
        for (int j = 0; j < n; ++j) {
          Eigen::VectorXd h = q;
          h[j] += 1e-7;
          J.col(j) = (gravityAt(rc.numeric, h) - g) / 1e-7;
        }
        q -= J.completeOrthogonalDecomposition().solve(g);
      }
      if (gravityAt(rc.numeric, q).norm() > 1e-10) continue;
      for (int i = 0; i < n; ++i)
        if (rc.robot.joints[static_cast<std::size_t>(i)].type == model::JointType::Revolute) q[i] = wrap(q[i]);
      bool near = false;
      for (const auto& p : points) {
        Eigen::VectorXd diff = p - q;
        for (int i = 0; i < n; ++i)
          if (rc.robot.joints[static_cast<std::size_t>(i)].type == model::JointType::Revolute) diff[i] = wrap(diff[i]);
        near = near || diff.norm() < 1e-6;
      }
      INFO("Newton root " << q.transpose());
      CHECK(near);
      ++newtonRoots;
    }
  }
  CHECK(found > 20);
  CHECK(newtonRoots > 200);
}

TEST_CASE("a counterbalanced first link makes the equilibria curves, said with the values and not given as points", "[inertia][equilibria]") {
  // m1 dc1 + m2 l1 = 0: g = 0 wherever cos(q1 + q2) = 0, q1 free
  nlohmann::json j = nlohmann::json::parse(R"J({"problem": "inertia", "equilibria": true,
    "robot": {"joints": [{"l": "l1", "dc": "dc1", "m": "m1", "I": "I1"}, {"l": "l2", "dc": "dc2", "m": "m2", "I": "I2"}], "gravity": [0, "-g0"]},
    "values": {"l1": 0.5, "dc1": -0.5, "dc2": 0.2, "m1": 2, "m2": 2, "I1": 0.1, "I2": 0.05, "g0": 9.81}})J");
  const auto out = testing::solvedReport(j);
  CHECK_FALSE(out["numeric"].contains("equilibria"));
  CHECK(out["symbolic"]["equilibria"].contains("with_values"));
  CHECK(out.dump().find("curves of equilibria") != std::string::npos);
}

TEST_CASE("a closed form out of its domain with the values gives no equilibrium, not an error", "[inertia][equilibria]") {
  nlohmann::json j = nlohmann::json::parse(R"J({"problem": "inertia", "equilibria": true,
    "model": {"M": [["1", "0"], ["0", "1"]], "g": ["a + b*cos(q1)", "sin(q2)"]}, "values": {"a": 3, "b": 1}})J");
  const auto out = testing::solvedReport(j);
  CHECK(out.dump().find("with the case's values: no equilibrium") != std::string::npos);
}
