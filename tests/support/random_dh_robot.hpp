#pragma once
// Random DH robots for property tests: exact rational parameters (so symbolic results are exact) and the
// same numbers as doubles, for the independent numeric routes of the tests (forward kinematics by 4 x 4
// products, recursive Newton-Euler).
#include <array>
#include <cmath>
#include <random>

#include <Eigen/Core>
#include <Eigen/Geometry>

#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/dh_numeric.hpp"

namespace robosolve::testing {

struct NumericDHRow {
  bool prismatic = false;
  double a = 0, alpha = 0, d = 0, theta = 0, m = 0;
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct RandomDH {
  model::DHRobot robot;
  std::vector<NumericDHRow> numeric;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
};

/// k/100 for a random integer k in [lo, hi] (lo, hi in hundredths), exact and as a double.
inline std::pair<core::ex, double> hundredths(std::mt19937& rng, int lo, int hi) {
  int k = std::uniform_int_distribution<int>(lo, hi)(rng);
  return {GiNaC::numeric(k, 100), k / 100.0};
}

/// n rows, R or P (prismatic with probability pPrismatic), twists among 0, +-pi/2, pi/3 or a random angle,
/// full symmetric positive definite inertia tensors, gravity along a random base axis.
inline RandomDH randomDH(std::mt19937& rng, int n, double pPrismatic = 0.3) {
  RandomDH out;
  std::bernoulli_distribution prism(pPrismatic);
  std::uniform_int_distribution<int> twist(0, 4);
  for (int i = 0; i < n; ++i) {
    model::DHRow r;
    NumericDHRow nr;
    nr.prismatic = prism(rng);
    r.type = nr.prismatic ? model::JointType::Prismatic : model::JointType::Revolute;
    auto [a, ad] = hundredths(rng, -80, 80);
    auto [d, dd] = hundredths(rng, -80, 80);
    auto [th, thd] = hundredths(rng, -300, 300);
    r.a = a, nr.a = ad, r.d = d, nr.d = dd, r.theta = th, nr.theta = thd;
    switch (twist(rng)) {
      case 0: r.alpha = 0, nr.alpha = 0; break;
      case 1: r.alpha = GiNaC::Pi / 2, nr.alpha = M_PI / 2; break;
      case 2: r.alpha = -GiNaC::Pi / 2, nr.alpha = -M_PI / 2; break;
      case 3: r.alpha = GiNaC::Pi / 3, nr.alpha = M_PI / 3; break;
      default: {
        auto [al, ald] = hundredths(rng, -300, 300);
        r.alpha = al, nr.alpha = ald;
      }
    }
    auto [m, md] = hundredths(rng, 50, 400);
    r.m = m, nr.m = md;
    for (int k = 0; k < 3; ++k) {
      auto [c, cd] = hundredths(rng, -50, 50);
      r.com[k] = c, nr.com[k] = cd;
    }
    // I = B B^T + diag: symmetric positive definite with exact entries
    std::array<std::array<int, 3>, 3> B{};
    for (auto& row : B)
      for (auto& e : row) e = std::uniform_int_distribution<int>(-5, 5)(rng);
    for (int p = 0; p < 3; ++p)
      for (int q = 0; q < 3; ++q) {
        int s = p == q ? 3 : 0;
        for (int k = 0; k < 3; ++k) s += B[p][k] * B[q][k];
        r.inertia[p][q] = GiNaC::numeric(s, 100);
        nr.inertia(p, q) = s / 100.0;
      }
    out.robot.rows.push_back(r);
    out.numeric.push_back(nr);
  }
  const int axis = std::uniform_int_distribution<int>(0, 2)(rng);
  model::Vector3 g{0, 0, 0};
  g[axis] = GiNaC::numeric(-981, 100);
  out.robot.gravity = g;
  out.gravity[axis] = -9.81;
  return out;
}

/// i-1 A i at joint value qi, from the row's numbers.
inline Eigen::Matrix4d dhMatrix(const NumericDHRow& r, double qi) {
  const double th = r.prismatic ? r.theta : r.theta + qi, d = r.prismatic ? r.d + qi : r.d;
  const double ct = std::cos(th), st = std::sin(th), ca = std::cos(r.alpha), sa = std::sin(r.alpha);
  Eigen::Matrix4d A;
  A << ct, -st * ca, st * sa, r.a * ct, st, ct * ca, -ct * sa, r.a * st, 0, sa, ca, d, 0, 0, 0, 1;
  return A;
}

/// 0T_0 .. 0T_n at q.
inline std::vector<Eigen::Matrix4d> forwardKinematics(const std::vector<NumericDHRow>& rows, const Eigen::VectorXd& q) {
  std::vector<Eigen::Matrix4d> T{Eigen::Matrix4d::Identity()};
  for (size_t i = 0; i < rows.size(); ++i) T.push_back(T.back() * dhMatrix(rows[i], q[static_cast<Eigen::Index>(i)]));
  return T;
}

/// tau = M(q) qdd + c(q, qd) + g(q) by the library's recursive Newton-Euler (model/dh_numeric), a route
/// independent of the symbolic Lagrangian model the tests check against it.
inline Eigen::VectorXd newtonEuler(const std::vector<NumericDHRow>& rows, const Eigen::Vector3d& gravity,
                                   const Eigen::VectorXd& q, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd) {
  model::NumericDHRobot robot;
  for (const auto& x : rows) {
    model::NumericDHRow n;
    n.type = x.prismatic ? model::JointType::Prismatic : model::JointType::Revolute;
    n.a = x.a, n.alpha = x.alpha, n.d = x.d, n.theta = x.theta, n.m = x.m, n.com = x.com, n.inertia = x.inertia;
    robot.rows.push_back(n);
  }
  robot.gravity = gravity;
  return model::inverseDynamics(robot, q, qd, qdd);
}

}  // namespace robosolve::testing
