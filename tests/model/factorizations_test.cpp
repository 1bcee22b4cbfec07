#include <catch2/catch.hpp>

#include <random>

#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/factorizations.hpp"
#include "support/evaluate_trig.hpp"
#include "support/random_robot.hpp"

using namespace robosolve;
using core::TrigMatrix;
using testing::evaluate;

namespace {

// dM/dq_k at q by central differences of the symbolic M evaluated at numbers.
std::vector<Eigen::MatrixXd> differencedDerivatives(const TrigMatrix& M, const core::Values& values, const Eigen::VectorXd& q) {
  const int n = static_cast<int>(q.size());
  const double h = 1e-5;
  std::vector<Eigen::MatrixXd> dM(n);
  for (int k = 0; k < n; ++k) {
    Eigen::VectorXd qp = q, qm = q;
    qp[k] += h, qm[k] -= h;
    dM[k] = (evaluate(M, values, qp) - evaluate(M, values, qm)) / (2 * h);
  }
  return dM;
}

}  // namespace

TEST_CASE("every factorization of c gives S qdot = c on random R/P chains", "[factorizations]") {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 24; ++trial) {
    const int n = 1 + trial % 3;
    auto rc = testing::randomChain(rng, n, /*allowPrismatic=*/true, /*absolute=*/trial % 2 == 1);
    const TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
    const auto inCoef = model::coefficientVariables(rc.robot);
    const auto c = model::coriolisTerms(M, inCoef).c;
    const auto all = model::coriolisFactorizations(M, inCoef);
    REQUIRE(all.size() == 3);
    for (const auto& f : all) {
      INFO("trial " << trial << ", " << f.name);
      const auto Sq = core::timesRates(f.S);
      for (int i = 0; i < n; ++i) CHECK((Sq[i] - c[i]).isZero());
    }
  }
}

TEST_CASE("the factorizations are the formulas' matrices, built from finite differences of M", "[factorizations]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 2 + trial % 2;
    auto rc = testing::randomChain(rng, n, true, trial % 2 == 0);
    const TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
    const auto all = model::coriolisFactorizations(M, model::coefficientVariables(rc.robot));
    Eigen::VectorXd q(n), qd(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng);
    const auto dM = differencedDerivatives(M, rc.values, q);
    auto gamma = [&](int i, int j, int k) { return 0.5 * (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)); };
    Eigen::MatrixXd Mdot = Eigen::MatrixXd::Zero(n, n), christoffel = Mdot, gradient = Mdot, pairs = Mdot;
    for (int k = 0; k < n; ++k) Mdot += dM[k] * qd[k];
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        double dMqdot = 0;  // d(M qdot)_j / dq_i
        for (int k = 0; k < n; ++k) {
          christoffel(i, j) += gamma(i, j, k) * qd[k];
          dMqdot += dM[i](j, k) * qd[k];
          if (k >= j) pairs(i, j) += (k == j ? 1 : 2) * gamma(i, j, k) * qd[k];
        }
        gradient(i, j) = Mdot(i, j) - 0.5 * dMqdot;
      }
    INFO("trial " << trial);
    CHECK(evaluate(all[0].S, rc.values, q, &qd).isApprox(christoffel, 1e-6));
    CHECK(evaluate(all[1].S, rc.values, q, &qd).isApprox(gradient, 1e-6));
    CHECK(evaluate(all[2].S, rc.values, q, &qd).isApprox(pairs, 1e-6));
    for (const auto& f : all) {
      const Eigen::MatrixXd N = evaluate(f.N, rc.values, q, &qd);
      CHECK(N.isApprox(Mdot - 2 * evaluate(f.S, rc.values, q, &qd), 1e-6));
      CHECK(f.skew == ((N + N.transpose()).norm() < 1e-6 * (1 + N.norm())));  // the flag, both ways
    }
  }
}

TEST_CASE("Christoffel's factorization is skew and the other two are not, for a 2R arm", "[factorizations]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  auto rc = testing::randomChain(rng, 2, /*allowPrismatic=*/false, /*absolute=*/false);
  const TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(rc.robot));
  const auto all = model::coriolisFactorizations(M, model::coefficientVariables(rc.robot));
  CHECK(all[0].skew);
  Eigen::VectorXd q(2), qd(2);
  for (int i = 0; i < 2; ++i) q[i] = u(rng), qd[i] = u(rng);
  for (int f = 1; f < 3; ++f) {
    INFO(all[f].name);
    CHECK_FALSE(all[f].skew);
    const Eigen::MatrixXd N = evaluate(all[f].N, rc.values, q, &qd);
    CHECK((N + N.transpose()).norm() > 1e-3);  // the flag's "not skew" seen at a number
  }
}
