#include <catch2/catch.hpp>

#include <random>

#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/dh_numeric.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/numeric_model.hpp"
#include "support/random_dh_robot.hpp"

using namespace robosolve;

namespace {

model::NumericDHRobot numericOf(const testing::RandomDH& r) {
  model::NumericDHRobot out;
  for (const auto& x : r.numeric) {
    model::NumericDHRow n;
    n.type = x.prismatic ? model::JointType::Prismatic : model::JointType::Revolute;
    n.a = x.a, n.alpha = x.alpha, n.d = x.d, n.theta = x.theta, n.m = x.m, n.com = x.com, n.inertia = x.inertia;
    out.rows.push_back(n);
  }
  out.gravity = r.gravity;
  return out;
}

double at(const core::TrigPoly& p, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const int n = static_cast<int>(q.size());
  GiNaC::exmap m;
  for (int i = 0; i < n; ++i) m[core::q(i)] = q[i], m[core::dq(i)] = qd[i];
  double v = 0;
  REQUIRE(core::toDouble(p.toEx(core::qSymbols(n)).subs(m), v));
  return v;
}

}  // namespace

TEST_CASE("the CAS-free DH model's M, c and g equal the symbolic model's to 1e-10 on random robots", "[dh][numeric]") {
  std::mt19937 rng(61);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 4;
    auto r = testing::randomDH(rng, n, 0.4);
    const auto nr = numericOf(r);
    auto kin = model::dhKinematics(r.robot);
    const core::TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(r.robot, kin));
    const auto prismatic = r.robot.prismatic();
    const auto cs = model::coriolisTerms(M, prismatic);
    const auto g = model::gradient(model::potentialEnergy(r.robot, kin), prismatic);
    model::DHWorkspace ws(n);
    Eigen::MatrixXd Mn;
    for (int k = 0; k < 2; ++k) {
      Eigen::VectorXd q(n), qd(n);
      for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng);
      model::inertiaMatrix(nr, q, ws, Mn);
      const Eigen::VectorXd cn = model::coriolisVector(nr, q, qd), gn = model::gravityVector(nr, q);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) CHECK(Mn(i, j) == Approx(at(M(i, j), q, qd)).margin(1e-10));
        CHECK(cn[i] == Approx(at(cs.c[i], q, qd)).margin(1e-10));
        CHECK(gn[i] == Approx(at(g[i], q, qd)).margin(1e-10));
      }
    }
  }
}

TEST_CASE("the CAS-free DH model refuses vectors of the wrong size", "[dh][numeric]") {
  std::mt19937 rng(62);
  const auto nr = numericOf(testing::randomDH(rng, 2));
  CHECK_THROWS_AS(model::gravityVector(nr, Eigen::VectorXd::Zero(3)), std::invalid_argument);
  CHECK_THROWS_AS(model::coriolisVector(nr, Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(1)), std::invalid_argument);
}

TEST_CASE("the DH numeric model's forward dynamics inverts Newton-Euler", "[dh][numeric]") {
  std::mt19937 rng(63);
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 5;
    const auto nr = numericOf(testing::randomDH(rng, n, 0.4));
    model::DHNumericModel m(nr);
    Eigen::VectorXd q(n), qd(n), qdd(n), back;
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
    m.forwardDynamics(q, qd, model::inverseDynamics(nr, q, qd, qdd), back);
    CHECK((back - qdd).norm() < 1e-9 * (1 + qdd.norm()));
  }
}
