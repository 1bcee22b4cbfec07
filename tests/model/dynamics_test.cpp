#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>

#include "robosolve/core/trig.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "support/evaluate_trig.hpp"
#include "support/random_robot.hpp"

using namespace robosolve;
using core::ex;
using core::TrigMatrix;
using core::TrigPoly;
using testing::evaluate;

namespace {

ex P(const std::string& s) { return core::parseExpression(s, "test"); }

model::Robot seedRobot(int n, model::Coordinates coords) { return model::genericRevoluteChain(n, coords, "Ic"); }

// True when a - b is identically zero as a trigonometric polynomial in q (and th).
bool identical(const ex& a, const ex& b, int n) {
  auto vars = core::qSymbols(n);
  auto th = core::thSymbols(n);
  vars.insert(vars.end(), th.begin(), th.end());
  return TrigPoly::fromEx((a - b).expand(), vars).isZero();
}

}  // namespace

TEST_CASE("the 4R inertia matrix in absolute coordinates is the exam's, term for term", "[dynamics][seed]") {
  TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(seedRobot(4, model::Coordinates::Absolute)));
  const char* printed[4][4] = {
      {"Ic1 + m1*dc1^2 + (m2+m3+m4)*l1^2", "", "", ""},
      {"(m2*dc2 + (m3+m4)*l2)*l1*cos(q2-q1)", "Ic2 + m2*dc2^2 + (m3+m4)*l2^2", "", ""},
      {"(m3*dc3 + m4*l3)*l1*cos(q3-q1)", "(m3*dc3 + m4*l3)*l2*cos(q3-q2)", "Ic3 + m3*dc3^2 + m4*l3^2", ""},
      {"m4*dc4*l1*cos(q4-q1)", "m4*dc4*l2*cos(q4-q2)", "m4*dc4*l3*cos(q4-q3)", "Ic4 + m4*dc4^2"}};
  auto q = core::qSymbols(4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j <= i; ++j) {
      INFO("M(" << i + 1 << "," << j + 1 << ")");
      CHECK((M(i, j) - TrigPoly::fromEx(P(printed[i][j]), q)).isZero());
      CHECK((M(j, i) - M(i, j)).isZero());
    }
}

TEST_CASE("the 4R inertia matrix in DH angles is the exam's T^T M(T theta) T", "[dynamics][seed]") {
  model::Robot robot = seedRobot(4, model::Coordinates::Absolute);
  TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(robot));
  Eigen::MatrixXi T = model::absoluteFromDH(robot);
  Eigen::MatrixXi expectedT(4, 4);
  expectedT << 1, 0, 0, 0, 1, 1, 0, 0, 1, 1, 1, 0, 1, 1, 1, 1;
  REQUIRE(T == expectedT);
  TrigMatrix Mdh = model::congruence(M, T, robot);
  // The exam's m_ij with c_{2-1} = cos th2, c_{3-1} = cos(th2 + th3), ... (q = T theta).
  auto th = core::thSymbols(4);
  GiNaC::exmap qOfTheta;
  for (int i = 0; i < 4; ++i) {
    ex s = 0;
    for (int j = 0; j <= i; ++j) s += th[j];
    qOfTheta[core::q(i)] = s;
  }
  auto m = [&](int i, int j) { return M(std::max(i, j) - 1, std::min(i, j) - 1).toEx(core::qSymbols(4)).subs(qOfTheta); };
  ex expected[4][4];
  expected[0][0] = m(1, 1) + 2 * m(1, 2) + 2 * m(1, 3) + 2 * m(1, 4) + m(2, 2) + 2 * m(2, 3) + 2 * m(2, 4) + m(3, 3) +
                   2 * m(3, 4) + m(4, 4);
  expected[1][0] = m(1, 2) + m(1, 3) + m(1, 4) + m(2, 2) + 2 * m(2, 3) + 2 * m(2, 4) + m(3, 3) + 2 * m(3, 4) + m(4, 4);
  expected[1][1] = m(2, 2) + 2 * m(2, 3) + 2 * m(2, 4) + m(3, 3) + 2 * m(3, 4) + m(4, 4);
  expected[2][0] = m(1, 3) + m(1, 4) + m(2, 3) + m(2, 4) + m(3, 3) + 2 * m(3, 4) + m(4, 4);
  expected[2][1] = m(2, 3) + m(2, 4) + m(3, 3) + 2 * m(3, 4) + m(4, 4);
  expected[2][2] = m(3, 3) + 2 * m(3, 4) + m(4, 4);
  expected[3][0] = m(1, 4) + m(2, 4) + m(3, 4) + m(4, 4);
  expected[3][1] = m(2, 4) + m(3, 4) + m(4, 4);
  expected[3][2] = m(3, 4) + m(4, 4);
  expected[3][3] = m(4, 4);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j <= i; ++j) {
      INFO("M_dh(" << i + 1 << "," << j + 1 << ")");
      CHECK((Mdh(i, j) - TrigPoly::fromEx(expected[i][j].expand(), th)).isZero());
    }
  // and it is the DH robot's own inertia matrix
  TrigMatrix Mdirect = model::sumMatrices(model::linkInertiaMatrices(seedRobot(4, model::Coordinates::DH)));
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j)
      CHECK(identical(Mdh(i, j).toEx(th), Mdirect(i, j).toEx(core::qSymbols(4)).subs([&] {
        GiNaC::exmap r;
        for (int k = 0; k < 4; ++k) r[core::q(k)] = th[k];
        return r;
      }()), 4));
}

TEST_CASE("the exam's n-link kinetic energy formula holds for n = 1..8", "[dynamics][seed]") {
  for (int n = 1; n <= 8; ++n) {
    auto Mi = model::linkInertiaMatrices(seedRobot(n, model::Coordinates::Absolute));
    auto q = core::qSymbols(n);
    auto l = [](int k) { return ex(core::sym("l" + std::to_string(k))); };
    auto dq = [](int k) { return ex(core::dq(k - 1)); };
    auto c = [&](int a, int b) { return GiNaC::cos(q[a - 1] - q[b - 1]); };
    for (int i = 1; i <= n; ++i) {
      ex dci = core::sym("dc" + std::to_string(i)), mi = core::sym("m" + std::to_string(i)),
         Ici = core::sym("Ic" + std::to_string(i));
      ex v2 = dci * dci * dq(i) * dq(i);
      for (int j = 1; j < i; ++j) {
        v2 += l(j) * l(j) * dq(j) * dq(j);
        ex inner = 0;
        for (int k = j + 1; k < i; ++k) inner += l(k) * c(k, j) * dq(k);
        v2 += 2 * inner * l(j) * dq(j);
      }
      ex last = 0;
      for (int j = 1; j < i; ++j) last += l(j) * c(i, j) * dq(j);
      v2 += 2 * last * dci * dq(i);
      ex Ti = GiNaC::numeric(1, 2) * Ici * dq(i) * dq(i) + GiNaC::numeric(1, 2) * mi * v2;
      INFO("n = " << n << ", link " << i);
      CHECK(identical(model::quadraticForm(Mi[i - 1]).toEx(q), Ti, n));
    }
  }
}

TEST_CASE("the symbolic model evaluated at random q agrees with the numeric path on random R/P chains", "[dynamics]") {
  std::mt19937 rng(2024);
  std::uniform_real_distribution<double> u(-2.5, 2.5);
  for (int trial = 0; trial < 12; ++trial) {
    int n = 1 + trial % 5;
    bool absolute = trial % 2 == 1;
    auto rc = testing::randomChain(rng, n, /*allowPrismatic=*/true, absolute);
    TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
    auto inCoef = model::coefficientVariables(rc.robot);
    auto cs = model::coriolisTerms(M, inCoef);
    auto g = model::gradient(model::potentialEnergy(rc.robot), inCoef);
    model::NumericWorkspace ws(rc.numeric);
    for (int k = 0; k < 3; ++k) {
      Eigen::VectorXd q(n), qd(n);
      for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng);
      Eigen::MatrixXd Mn;
      Eigen::VectorXd cn, gn;
      model::inertiaMatrix(rc.numeric, q, ws, Mn);
      model::coriolisVector(rc.numeric, q, qd, ws, cn);
      model::gravityVector(rc.numeric, q, ws, gn);
      INFO("trial " << trial << " joints " << n << (absolute ? " absolute" : " dh"));
      CHECK((evaluate(M, rc.values, q) - Mn).norm() < 1e-9 * (1 + Mn.norm()));
      Eigen::VectorXd cs_(n), gs(n);
      for (int i = 0; i < n; ++i) cs_[i] = evaluate(cs.c[i], rc.values, q, &qd), gs[i] = evaluate(g[i], rc.values, q, nullptr);
      CHECK((cs_ - cn).norm() < 1e-9 * (1 + cn.norm()));
      CHECK((gs - gn).norm() < 1e-9 * (1 + gn.norm()));
      // S qdot = c
      CHECK((evaluate(cs.S, rc.values, q, &qd) * qd - cs_).norm() < 1e-9 * (1 + cn.norm()));
    }
  }
}

TEST_CASE("c(q, qdot) matches the Christoffel symbols of finite differences of M", "[dynamics]") {
  std::mt19937 rng(99);
  std::uniform_real_distribution<double> u(-2, 2);
  auto rc = testing::randomChain(rng, 4, true, false);
  TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
  auto cs = model::coriolisTerms(M, model::coefficientVariables(rc.robot));
  Eigen::VectorXd q(4), qd(4);
  for (int i = 0; i < 4; ++i) q[i] = u(rng), qd[i] = u(rng);
  const double h = 1e-5;
  std::vector<Eigen::MatrixXd> dM(4);
  for (int k = 0; k < 4; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h, qm[k] -= h;
    dM[k] = (evaluate(M, rc.values, qp) - evaluate(M, rc.values, qm)) / (2 * h);
  }
  for (int i = 0; i < 4; ++i) {
    double ci = 0;
    for (int j = 0; j < 4; ++j)
      for (int k = 0; k < 4; ++k) ci += 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)) * qd[j] * qd[k];
    CHECK(evaluate(cs.c[i], rc.values, q, &qd) == Approx(ci).epsilon(1e-6).margin(1e-6));
  }
}

TEST_CASE("Mdot - 2S is skew-symmetric identically", "[dynamics]") {
  std::mt19937 rng(5);
  for (bool absolute : {false, true}) {
    auto rc = testing::randomChain(rng, 3, true, absolute);
    TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
    auto inCoef = model::coefficientVariables(rc.robot);
    auto cs = model::coriolisTerms(M, inCoef);
    TrigMatrix Md = core::timeDerivative(M, inCoef);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) {
        TrigPoly Nij = Md(i, j) - cs.S(i, j).scaled(2), Nji = Md(j, i) - cs.S(j, i).scaled(2);
        CHECK((Nij + Nji).isZero());
      }
  }
}

TEST_CASE("M(q) is positive definite at random configurations", "[dynamics]") {
  std::mt19937 rng(11);
  std::uniform_real_distribution<double> u(-3, 3);
  auto rc = testing::randomChain(rng, 5, true, true);
  TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
  for (int k = 0; k < 10; ++k) {
    Eigen::VectorXd q(5);
    for (int i = 0; i < 5; ++i) q[i] = u(rng);
    Eigen::MatrixXd Mn = evaluate(M, rc.values, q);
    Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Mn);
    CHECK(es.eigenvalues().minCoeff() > 0);
  }
}

TEST_CASE("the potential of a vertical 2R arm gives the textbook gravity vector", "[dynamics]") {
  model::Robot r = seedRobot(2, model::Coordinates::DH);
  r.gravity = std::array<ex, 2>{ex(0), -core::sym("g0")};
  auto g = model::gradient(model::potentialEnergy(r), model::coefficientVariables(r));
  auto q = core::qSymbols(2);
  CHECK((g[0] - TrigPoly::fromEx(P("g0*((m1*dc1 + m2*l1)*cos(q1) + m2*dc2*cos(q1+q2))"), q)).isZero());
  CHECK((g[1] - TrigPoly::fromEx(P("g0*m2*dc2*cos(q1+q2)"), q)).isZero());
}

TEST_CASE("symbolic joint offsets give the same model as their numbers", "[dynamics]") {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-2, 2);
  for (bool absolute : {false, true}) {
    auto rc = testing::randomChain(rng, 3, true, absolute, true, /*symbolicOffsets=*/true);
    TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
    auto inCoef = model::coefficientVariables(rc.robot);
    auto cs = model::coriolisTerms(M, inCoef);
    Eigen::VectorXd q(3), qd(3);
    for (int i = 0; i < 3; ++i) q[i] = u(rng), qd[i] = u(rng);
    model::NumericWorkspace ws(rc.numeric);
    Eigen::MatrixXd Mn;
    Eigen::VectorXd cn;
    model::inertiaMatrix(rc.numeric, q, ws, Mn);
    model::coriolisVector(rc.numeric, q, qd, ws, cn);
    CHECK((evaluate(M, rc.values, q) - Mn).norm() < 1e-9 * (1 + Mn.norm()));
    for (int i = 0; i < 3; ++i) CHECK(evaluate(cs.c[i], rc.values, q, &qd) == Approx(cn[i]).margin(1e-9));
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) CHECK((M(i, j) - M(j, i)).isZero());
  }
}
