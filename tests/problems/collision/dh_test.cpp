// taskspace and collision with a DH robot: points of frame k in 3D, against forward kinematics by 4 x 4
// products and the recursive Newton-Euler dynamics.
#include <cmath>
#include <fstream>
#include <random>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "support/dh_case.hpp"
#include "support/planar_case.hpp"
#include "support/random_dh_robot.hpp"

using namespace robosolve;
using testing::matrixOf;

namespace {

using testing::randomVector;
using testing::relativeError;

/// The point `at` of frame k (1-based) at q, by 4 x 4 products.
Eigen::Vector3d framePoint(const testing::RandomDH& r, const Eigen::VectorXd& q, int k, const Eigen::Vector3d& at) {
  return (testing::forwardKinematics(r.numeric, q)[static_cast<size_t>(k)] * at.homogeneous()).head<3>();
}

/// Its Jacobian by central differences.
Eigen::MatrixXd pointJacobianFD(const testing::RandomDH& r, const Eigen::VectorXd& q, int k, const Eigen::Vector3d& at) {
  const int n = static_cast<int>(q.size());
  Eigen::MatrixXd J(3, n);
  const double h = 1e-6;
  for (int j = 0; j < n; ++j) {
    Eigen::VectorXd e = Eigen::VectorXd::Zero(n);
    e[j] = h;
    J.col(j) = (framePoint(r, q + e, k, at) - framePoint(r, q - e, k, at)) / (2 * h);
  }
  return J;
}

}  // namespace

TEST_CASE("a DH point's accelerations and M_p agree with Newton-Euler and forward kinematics", "[taskspace][dh]") {
  std::mt19937 rng(17);
  int checked = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const testing::RandomDH r = testing::randomDH(rng, 3, 0.2);
    const Eigen::VectorXd q = randomVector(rng, 3, -2, 2), qdot = randomVector(rng, 3, -1, 1);
    const Eigen::VectorXd tau = randomVector(rng, 3, -3, 3), F = randomVector(rng, 3, -3, 3);
    const Eigen::Vector3d at = randomVector(rng, 3, -0.5, 0.5);
    nlohmann::json c = testing::dhCase(r, "taskspace");
    c["q"] = testing::vectorJson(q);
    c["qdot"] = testing::vectorJson(qdot);
    c["point"] = {{"link", 3}, {"at", testing::vectorJson(at)}};
    c["acceleration"] = {{"tau", testing::vectorJson(tau)}, {"force", testing::vectorJson(F)}};
    INFO(c.dump());
    const Eigen::MatrixXd Jfd = pointJacobianFD(r, q, 3, at);
    if (Jfd.jacobiSvd().singularValues().minCoeff() < 1e-2) continue;
    const nlohmann::json out = testing::solvedJson(c);
    const nlohmann::json& n = out["numeric"];
    CHECK(relativeError(matrixOf(n["p"]), framePoint(r, q, 3, at)) < 1e-9);
    CHECK(relativeError(matrixOf(n["J"]), Jfd) < 1e-6);
    // M qdd + c + g = tau + J^T F by Newton-Euler
    const Eigen::VectorXd qdd = matrixOf(n["qddot"]);
    CHECK(relativeError(testing::newtonEuler(r.numeric, r.gravity, q, qdot, qdd), tau + Jfd.transpose() * F) < 1e-6);
    // p_dd: the second derivative of p(q(t)) along q + qdot t + qdd t^2 / 2
    const double h = 1e-4;
    const auto p = [&](double t) { return framePoint(r, q + qdot * t + 0.5 * qdd * t * t, 3, at); };
    CHECK(relativeError(matrixOf(n["p_ddot"]), (p(h) - 2 * p(0) + p(-h)) / (h * h)) < 1e-5);
    // M_p: the kinetic energy of the point's motion, M by Newton-Euler columns
    Eigen::MatrixXd M(3, 3);
    for (int j = 0; j < 3; ++j)
      M.col(j) = testing::newtonEuler(r.numeric, Eigen::Vector3d::Zero(), q, Eigen::VectorXd::Zero(3), Eigen::VectorXd::Unit(3, j));
    const Eigen::VectorXd pdot = Jfd * qdot;
    CHECK(std::fabs(pdot.dot(matrixOf(n["M_p"]) * pdot) - qdot.dot(M * qdot)) < 1e-5 * std::max(1.0, qdot.dot(M * qdot)));
    ++checked;
  }
  CHECK(checked >= 4);
}

TEST_CASE("a DH contact: tau_ext = J_k^T F with zero rows past joint k, and F recovered from r", "[collision][dh]") {
  std::mt19937 rng(29);
  int complete = 0;
  for (int trial = 0; trial < 8; ++trial) {
    const testing::RandomDH r = testing::randomDH(rng, 3, 0.2);
    const Eigen::VectorXd q = randomVector(rng, 3, -2, 2), F = randomVector(rng, 3, -5, 5);
    const Eigen::Vector3d at = randomVector(rng, 3, -0.5, 0.5);
    const int k = 2 + trial % 2;  // frames 2 and 3
    const Eigen::MatrixXd J = pointJacobianFD(r, q, k, at);
    nlohmann::json c = testing::dhCase(r, "collision");
    c["q"] = testing::vectorJson(q);
    c["qdot"] = {0, 0, 0};
    c["gains"] = 30;
    c["contacts"] = {{{"name", "hit"}, {"link", k}, {"at", testing::vectorJson(at)}, {"F", testing::vectorJson(F)}}};
    c["r"] = testing::vectorJson(J.transpose() * F);
    c["estimate"] = {{"link", k}, {"at", testing::vectorJson(at)}};
    INFO(c.dump());
    const nlohmann::json out = testing::solvedJson(c);
    const nlohmann::json& n = out["numeric"];
    const Eigen::VectorXd tauExt = matrixOf(n["contacts"]["hit"]["r_steady"]);
    CHECK(relativeError(tauExt, J.transpose() * F) < 1e-6);
    for (int j = k; j < 3; ++j) CHECK(tauExt[j] == 0);
    const nlohmann::json& e = n["estimate"];
    CHECK(e["fit_error"].get<double>() < 1e-6);
    if (e["identified"] == "complete") {
      CHECK(relativeError(matrixOf(e["F"]), F) < 1e-5);
      const Eigen::Matrix3d R = testing::forwardKinematics(r.numeric, q)[static_cast<size_t>(k)].topLeftCorner<3, 3>();
      CHECK(relativeError(matrixOf(e["F_link"]), R.transpose() * F) < 1e-5);
      ++complete;
    } else {  // rank J^T < 3 (frame 2 of a 3-joint arm): the force that explains r is the minimum-norm one
      CHECK(e["identified"] == "partial");
      CHECK(relativeError(J.transpose() * matrixOf(e["F"]), J.transpose() * F) < 1e-5);
    }
  }
  CHECK(complete >= 2);
}
