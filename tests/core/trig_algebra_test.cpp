// core/trig_algebra on random trigonometric matrices: the adjugate identity holds exactly, det and products agree
// with Eigen at random q, the Jacobian and the time derivative agree with central differences.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Dense>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig_algebra.hpp"

using namespace robosolve;
using core::TrigMatrix;
using core::TrigPoly;

namespace {

// A sum of three waves of random small integer angle combinations, with an integer coefficient and a rate
// monomial now and then (so time derivatives and rates meet coefficients in dq).
TrigPoly randomPoly(std::mt19937& rng, int n) {
  std::uniform_int_distribution<int> a(-2, 2), c(-3, 3), pick(0, 5);
  TrigPoly p(n);
  for (int t = 0; t < 3; ++t) {
    core::AngleCoeffs angle(n);
    for (int& x : angle) x = a(rng);
    p = p + TrigPoly::wave(angle, pick(rng) % 2 ? core::Wave::Sin : core::Wave::Cos, c(rng));
  }
  if (pick(rng) == 0) p = p * TrigPoly::rate(n, pick(rng) % n);
  return p;
}

TrigMatrix randomMatrix(std::mt19937& rng, int rows, int cols, int n) {
  TrigMatrix X(rows, cols, n);
  for (auto& e : X.data) e = randomPoly(rng, n);
  return X;
}

double valueAt(const TrigPoly& p, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  GiNaC::exmap at;
  const int n = static_cast<int>(q.size());
  for (int j = 0; j < n; ++j) {
    at[core::q(j)] = q[j];
    at[core::dq(j)] = qdot[j];
  }
  double x = 0;
  REQUIRE(core::toDouble(p.toEx(core::qSymbols(n)).subs(at).evalf(), x));
  return x;
}

Eigen::MatrixXd valueAt(const TrigMatrix& X, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  Eigen::MatrixXd out(X.rows, X.cols);
  for (int i = 0; i < X.rows; ++i)
    for (int j = 0; j < X.cols; ++j) out(i, j) = valueAt(X(i, j), q, qdot);
  return out;
}

}  // namespace

TEST_CASE("adj(X) X = X adj(X) = det(X) I exactly, and det and X Y agree with Eigen at random q", "[trig_algebra]") {
  std::mt19937 rng(5);
  for (int n : {1, 2, 3}) {
    INFO(n);
    for (int trial = 0; trial < 4; ++trial) {
      const TrigMatrix X = randomMatrix(rng, n, n, n), Y = randomMatrix(rng, n, 2, n);
      const TrigMatrix adj = core::adjugate(X);
      const TrigPoly det = core::determinant(X);
      TrigMatrix detI(n, n, n);
      for (int i = 0; i < n; ++i) detI(i, i) = det;
      CHECK(core::isZero(core::multiply(adj, X) - detI));
      CHECK(core::isZero(core::multiply(X, adj) - detI));
      const Eigen::VectorXd q = Eigen::VectorXd::Random(n), qdot = Eigen::VectorXd::Random(n);
      const Eigen::MatrixXd Xn = valueAt(X, q, qdot);
      CHECK(valueAt(det, q, qdot) == Approx(Xn.determinant()).margin(1e-9));
      CHECK((valueAt(core::multiply(X, Y), q, qdot) - Xn * valueAt(Y, q, qdot)).cwiseAbs().maxCoeff() < 1e-9);
      CHECK(core::isZero(core::transpose(core::transpose(Y)) - Y));
    }
  }
}

TEST_CASE("the Jacobian dh/dq and the time derivative sum_k dX/dq_k qdot_k agree with central differences", "[trig_algebra]") {
  std::mt19937 rng(8);
  const double h = 1e-6;
  for (int n : {1, 2, 3}) {
    INFO(n);
    const std::vector<bool> revolute(n, false);
    std::vector<TrigPoly> f;
    for (int i = 0; i < 2; ++i) f.push_back(randomPoly(rng, n));
    const TrigMatrix X = randomMatrix(rng, 2, 2, n);
    const TrigMatrix J = core::jacobian(f, revolute), Xdot = core::timeDerivative(X, revolute);
    const Eigen::VectorXd q = Eigen::VectorXd::Random(n), qdot = Eigen::VectorXd::Random(n);
    for (int j = 0; j < n; ++j) {
      const Eigen::VectorXd e = Eigen::VectorXd::Unit(n, j) * h;
      for (int i = 0; i < 2; ++i)
        CHECK(valueAt(J(i, j), q, qdot) ==
              Approx((valueAt(f[static_cast<std::size_t>(i)], q + e, qdot) - valueAt(f[static_cast<std::size_t>(i)], q - e, qdot)) /
                     (2 * h))
                  .margin(1e-6));
    }
    // d/dt X(q + t qdot) at t = 0, the rates held (they are the coefficients' dq, not functions of time here)
    const Eigen::MatrixXd fd = (valueAt(X, q + h * qdot, qdot) - valueAt(X, q - h * qdot, qdot)) / (2 * h);
    CHECK((valueAt(Xdot, q, qdot) - fd).cwiseAbs().maxCoeff() < 1e-6);
    // X qdot as a column (timesRates: column j times dq_j), for a 2-column X on at least 2 joints
    if (n >= 2) {
      const std::vector<TrigPoly> Xq = core::timesRates(X);
      const Eigen::VectorXd expected = valueAt(X, q, qdot) * qdot.head(2);
      for (int i = 0; i < 2; ++i) CHECK(valueAt(Xq[static_cast<std::size_t>(i)], q, qdot) == Approx(expected[i]).margin(1e-9));
    }
  }
}
