#include <catch2/catch.hpp>

#include <random>

#include "robosolve/core/reader.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/dynamics.hpp"
#include "support/random_dh_robot.hpp"

using namespace robosolve;
using core::ex;
using core::TrigMatrix;
using core::TrigPoly;

namespace {

struct State {
  Eigen::VectorXd q, qd, qdd;
};

State randomState(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> u(-1.5, 1.5);
  State s{Eigen::VectorXd(n), Eigen::VectorXd(n), Eigen::VectorXd(n)};
  for (int i = 0; i < n; ++i) s.q[i] = u(rng), s.qd[i] = u(rng), s.qdd[i] = u(rng);
  return s;
}

double at(const TrigPoly& p, const State& s) {
  const int n = static_cast<int>(s.q.size());
  GiNaC::exmap m;
  for (int i = 0; i < n; ++i) m[core::q(i)] = s.q[i], m[core::dq(i)] = s.qd[i], m[core::ddq(i)] = s.qdd[i];
  double v = 0;
  REQUIRE(core::toDouble(p.toEx(core::qSymbols(n)).subs(m), v));
  return v;
}

Eigen::MatrixXd at(const TrigMatrix& A, const State& s) {
  Eigen::MatrixXd out(A.rows, A.cols);
  for (int i = 0; i < A.rows; ++i)
    for (int j = 0; j < A.cols; ++j) out(i, j) = at(A(i, j), s);
  return out;
}

// Zero up to rounding: numeric twists without an exact cosine (7/10) are floating point in the DH model, so
// two routes agree to rounding there and exactly elsewhere.
bool negligible(const TrigPoly& p) {
  const int n = p.angles();
  GiNaC::exmap m;
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int k = 0; k < 3; ++k) {
    for (int i = 0; i < n; ++i) m[core::q(i)] = u(rng), m[core::dq(i)] = u(rng);
    double x = 0;
    if (!core::toDouble(p.toEx(core::qSymbols(n)).subs(m), x) || std::fabs(x) > 1e-10) return false;
  }
  return true;
}

Eigen::Vector3d pointAt(const testing::RandomDH& r, const Eigen::VectorXd& q, int k, const Eigen::Vector3d& p) {
  return (testing::forwardKinematics(r.numeric, q)[k] * p.homogeneous()).head<3>();
}

}  // namespace

TEST_CASE("0T_i of random DH tables equals the product of the rows' 4 x 4 matrices in floating point", "[dh]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 5;
    auto r = testing::randomDH(rng, n);
    auto kin = model::dhKinematics(r.robot);
    State s = randomState(rng, n);
    auto T = testing::forwardKinematics(r.numeric, s.q);
    for (int i = 0; i <= n; ++i) CHECK((at(kin.T0[i], s) - Eigen::MatrixXd(T[i])).norm() < 1e-12);
  }
}

TEST_CASE("the geometric Jacobian of a link point equals finite differences of its position and orientation", "[dh]") {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 1 + trial % 4;
    auto r = testing::randomDH(rng, n, 0.4);
    auto kin = model::dhKinematics(r.robot);
    const int k = std::uniform_int_distribution<int>(0, n)(rng);
    model::Vector3 atEx;
    Eigen::Vector3d atD;
    for (int c = 0; c < 3; ++c) {
      auto [e, d] = testing::hundredths(rng, -60, 60);
      atEx[c] = e, atD[c] = d;
    }
    auto J = model::pointJacobian(kin, k, atEx);
    State s = randomState(rng, n);
    const Eigen::MatrixXd Jv = at(J.Jv, s), Jw = at(J.Jw, s);
    const double h = 1e-6;
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = s.q, qm = s.q;
      qp[j] += h, qm[j] -= h;
      const Eigen::Vector3d dp = (pointAt(r, qp, k, atD) - pointAt(r, qm, k, atD)) / (2 * h);
      CHECK((Jv.col(j) - dp).norm() < 1e-7);
      // dR/dq_j R^T = [Jw_j]x
      const Eigen::Matrix3d Rp = testing::forwardKinematics(r.numeric, qp)[k].block<3, 3>(0, 0),
                            Rm = testing::forwardKinematics(r.numeric, qm)[k].block<3, 3>(0, 0),
                            R = testing::forwardKinematics(r.numeric, s.q)[k].block<3, 3>(0, 0);
      const Eigen::Matrix3d W = (Rp - Rm) / (2 * h) * R.transpose();
      CHECK((Jw.col(j) - Eigen::Vector3d(W(2, 1), W(0, 2), W(1, 0))).norm() < 1e-7);
    }
  }
}

TEST_CASE("M from link Jacobians equals the kinetic energy of the moving-frame velocities, link by link", "[dh]") {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 1 + trial % 3 + (trial == 23);
    auto r = testing::randomDH(rng, n, 0.4);
    auto kin = model::dhKinematics(r.robot);
    auto Mi = model::linkInertiaMatrices(r.robot, kin);
    auto Ti = model::linkKineticEnergies(r.robot, model::movingFrames(r.robot, kin));
    for (int i = 0; i < n; ++i) CHECK(negligible(model::quadraticForm(Mi[i]) - Ti[i]));
  }
}

TEST_CASE("M qdd + c + g of random DH robots equals recursive Newton-Euler at random states", "[dh]") {
  std::mt19937 rng(14);
  for (int trial = 0; trial < 25; ++trial) {
    const int n = 1 + trial % 4;
    auto r = testing::randomDH(rng, n, 0.4);
    auto kin = model::dhKinematics(r.robot);
    const TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(r.robot, kin));
    const auto prismatic = r.robot.prismatic();
    const auto cs = model::coriolisTerms(M, prismatic);
    const auto g = model::gradient(model::potentialEnergy(r.robot, kin), prismatic);
    for (int k = 0; k < 3; ++k) {
      State s = randomState(rng, n);
      const Eigen::MatrixXd Mn = at(M, s);
      Eigen::VectorXd c(n), gn(n);
      for (int i = 0; i < n; ++i) c[i] = at(cs.c[i], s), gn[i] = at(g[i], s);
      const Eigen::VectorXd tau = Mn * s.qdd + c + gn;
      const Eigen::VectorXd rnea = testing::newtonEuler(r.numeric, r.gravity, s.q, s.qd, s.qdd);
      INFO("trial " << trial << ": " << tau.transpose() << " vs " << rnea.transpose());
      CHECK((tau - rnea).norm() < 1e-9 * (1 + rnea.norm()));
      // and with qd = qdd = 0, g alone
      const Eigen::VectorXd zero = Eigen::VectorXd::Zero(n);
      CHECK((gn - testing::newtonEuler(r.numeric, r.gravity, s.q, zero, zero)).norm() < 1e-9 * (1 + gn.norm()));
    }
  }
}

TEST_CASE("Mdot - 2S of a DH robot is skew-symmetric", "[dh]") {
  std::mt19937 rng(15);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 2 + trial % 2;
    auto r = testing::randomDH(rng, n, 0.4);
    auto kin = model::dhKinematics(r.robot);
    const TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(r.robot, kin));
    const auto prismatic = r.robot.prismatic();
    const auto cs = model::coriolisTerms(M, prismatic);
    const TrigMatrix N = core::timeDerivative(M, prismatic) - core::scaled(cs.S, 2);
    for (const auto& e : (N + core::transpose(N)).data) CHECK(negligible(e));
  }
}

TEST_CASE("U of a DH robot is -sum m g^T p_c, and g(q) its gradient by finite differences", "[dh]") {
  std::mt19937 rng(16);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 1 + trial % 4;
    auto r = testing::randomDH(rng, n, 0.4);
    auto kin = model::dhKinematics(r.robot);
    const TrigPoly U = model::potentialEnergy(r.robot, kin);
    const auto g = model::gradient(U, r.robot.prismatic());
    auto Unum = [&](const Eigen::VectorXd& q) {
      double u = 0;
      for (int i = 0; i < n; ++i) u -= r.numeric[i].m * r.gravity.dot(pointAt(r, q, i + 1, r.numeric[i].com));
      return u;
    };
    State s = randomState(rng, n);
    CHECK(at(U, s) == Approx(Unum(s.q)).margin(1e-12));
    for (int j = 0; j < n; ++j) {
      Eigen::VectorXd qp = s.q, qm = s.q;
      qp[j] += 1e-6, qm[j] -= 1e-6;
      CHECK(at(g[j], s) == Approx((Unum(qp) - Unum(qm)) / 2e-6).margin(1e-6));
    }
  }
}

TEST_CASE("a planar R chain written as a DH table (alpha = 0) has the planar chain's M(q), term for term", "[dh]") {
  for (int n = 1; n <= 4; ++n) {
    model::Robot planar = model::genericRevoluteChain(n, model::Coordinates::DH, "I");
    model::DHRobot dh;
    for (int i = 0; i < n; ++i) {
      const auto& j = planar.joints[i];
      model::DHRow row;
      row.a = j.l;
      row.m = j.m;
      row.com = {j.dc - j.l, 0, 0};  // frame i sits at the link's tip
      row.inertia[0][0] = core::sym("Ix" + std::to_string(i + 1));  // about axes that never turn in the plane
      row.inertia[1][1] = core::sym("Iy" + std::to_string(i + 1));
      row.inertia[2][2] = j.I;
      dh.rows.push_back(row);
    }
    const TrigMatrix Mp = model::sumMatrices(model::linkInertiaMatrices(planar));
    const TrigMatrix Md = model::sumMatrices(model::linkInertiaMatrices(dh, model::dhKinematics(dh)));
    CHECK(core::isZero(Mp - Md));
  }
}

TEST_CASE("the elbow 3R of the spec has the official b12 and 2v_c2", "[dh][seed]") {
  auto S = [](const char* s) { return ex(core::sym(s)); };
  model::DHRobot r;
  auto row = [&](ex alpha, ex d, ex a, const char* m, model::Vector3 com) {
    model::DHRow x;
    x.alpha = alpha, x.d = d, x.a = a, x.m = S(m), x.com = com;
    r.rows.push_back(x);
  };
  row(GiNaC::Pi / 2, S("L1"), 0, "m1", {S("rA"), -S("rF"), 0});
  row(0, 0, S("L2"), "m2", {-S("rC"), 0, 0});
  row(0, 0, S("L3"), "m3", {-S("rD"), 0, S("rE")});
  for (int i = 0; i < 3; ++i)
    for (int k = 0; k < 3; ++k) r.rows[i].inertia[k][k] = S((std::string("I") + "xyz"[k] + std::to_string(i + 1)).c_str());
  auto kin = model::dhKinematics(r);
  const TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(r, kin));
  const auto vars = core::qSymbols(3);
  const ex b12 = core::parseExpression("-m3*rE*(L2*sin(q2) + (L3 - rD)*sin(q2 + q3))", "test");
  CHECK((M(0, 1) - TrigPoly::fromEx(b12, vars)).isZero());
  const auto frames = model::movingFrames(r, kin);
  const char* vc2[3] = {"0", "(L2 - rC)*dq2", "-(L2 - rC)*cos(q2)*dq1"};
  for (int k = 0; k < 3; ++k)  // rates live in the keys of a TrigPoly: compare as expressions
    CHECK(TrigPoly::fromEx((frames[1].vc[k].toEx(vars) - core::parseExpression(vc2[k], "t")).expand(), vars).isZero());
}
