#pragma once
// Numeric (CAS-free) dynamics of a DH chain, by the recursive Newton-Euler algorithm in the base frame:
//   forward:  w_i = w_{i-1} + (R) qd_i z_{i-1},  wd_i = wd_{i-1} + (R) (qdd_i z_{i-1} + qd_i w_{i-1} x z_{i-1}),
//             a_i = a_{i-1} + wd_i x r_i + w_i x (w_i x r_i) + (P) (2 qd_i w_i x z_{i-1} + qdd_i z_{i-1}),
//             r_i = p_i - p_{i-1}, a_0 = -gravity, ac_i = a_i + wd_i x rc_i + w_i x (w_i x rc_i)
//   backward: f_i = f_{i+1} + m_i ac_i,
//             mu_i = mu_{i+1} + r_i x f_{i+1} + (pc_i - p_{i-1}) x m_i ac_i + I0_i wd_i + w_i x I0_i w_i
//             (moments about p_{i-1}, I0_i = 0R_i Ic_i 0R_i^T),  tau_i = z_{i-1} . mu_i (R), z_{i-1} . f_i (P)
// so tau = M(q) qdd + c(q, qd) + g(q); M column by column (qd = 0, no gravity, qdd = e_j), c with qdd = 0 and
// no gravity, g with qd = qdd = 0. The tests check every one against the symbolic model to 1e-10.
#include <vector>

#include <Eigen/Core>

#include "robosolve/model/robot.hpp"

namespace robosolve::model {

struct NumericDHRow {
  JointType type = JointType::Revolute;
  double a = 0, alpha = 0, d = 0, theta = 0, m = 0;  // theta (R) and d (P): the constant parts
  Eigen::Vector3d com = Eigen::Vector3d::Zero();
  Eigen::Matrix3d inertia = Eigen::Matrix3d::Zero();
};

struct NumericDHRobot {
  std::vector<NumericDHRow> rows;
  Eigen::Vector3d gravity = Eigen::Vector3d::Zero();
  int dof() const { return static_cast<int>(rows.size()); }
};

/// Buffers for one robot size: the frames at the last q (axes z_{i-1}, origins, CoM offsets, I0_i) and the
/// recursion's vectors. With a workspace nothing is allocated once the outputs have the right size.
struct DHWorkspace {
  explicit DHWorkspace(int n = 0) { resize(n); }
  void resize(int n);
  std::vector<Eigen::Vector3d> z, step, rc, w, wd, ac;
  std::vector<Eigen::Matrix3d> I0;
  Eigen::VectorXd rest, unit, column;  // qd = 0, qdd = e_j and tau for the columns of M
};

/// The frames at q (into ws), then the recursion with these rates (a0: the base acceleration, -gravity or 0).
void frames(const NumericDHRobot& robot, const Eigen::VectorXd& q, DHWorkspace& ws);
void recursion(const NumericDHRobot& robot, const DHWorkspace& frames, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
               const Eigen::Vector3d& a0, DHWorkspace& ws, Eigen::VectorXd& tau);

void inertiaMatrix(const NumericDHRobot& robot, const Eigen::VectorXd& q, DHWorkspace& ws, Eigen::MatrixXd& M);

/// tau = M(q) qdd + c(q, qd) + (withGravity ? g(q) : 0). Sizes must match the robot (std::invalid_argument).
Eigen::VectorXd inverseDynamics(const NumericDHRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& qdd, bool withGravity = true);
Eigen::MatrixXd inertiaMatrix(const NumericDHRobot& robot, const Eigen::VectorXd& q);
Eigen::VectorXd coriolisVector(const NumericDHRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd);
Eigen::VectorXd gravityVector(const NumericDHRobot& robot, const Eigen::VectorXd& q);

}  // namespace robosolve::model
