#pragma once
// Numeric (CAS-free) kinematics and dynamics of a planar serial chain: M(q), c(q, qdot), g(q) and the
// forward dynamics, for the conventions of robot.hpp.
//
// The chain is a set of bodies: the link CoMs (link i, at dc_i, across dcy_i, m_i, I_i) and the payload
// (link n, at l_n, across 0, payloadM, payloadI). Angles are linear in q: an R joint j turns the links
// j .. e_j - 1, where e_j = n in DH coordinates and the next R joint in absolute coordinates, so the
// Jacobian column of a body point x on link k >= j is
//   R joint j:  perp(y - p_j),  y = x if k < e_j else p_{e_j}       (perp(v) = (-v_y, v_x))
//   P joint j:  u(phi_j)
// and the angular Jacobian of link k is d phi_k / d q_j = 1 for an R joint j <= k < e_j, else 0.
//
// Functions taking a NumericWorkspace allocate nothing once their outputs have the right size.
// Size mismatches (q, qdot, tau, workspace vs robot, link index) throw std::invalid_argument.
#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "robosolve/model/robot.hpp"

namespace robosolve::model {

/// Preallocated buffers for one robot size (n joints, n + 1 bodies: the CoMs and the payload).
struct NumericWorkspace {
  explicit NumericWorkspace(const NumericRobot& robot);

  int dof = 0;
  Eigen::VectorXi angleEnd;      ///< e_j: an R joint j turns links j .. e_j - 1
  Eigen::VectorXd phi;           ///< link angles phi_i
  Eigen::Matrix2Xd direction;    ///< u(phi_i), one column per link
  Eigen::Matrix2Xd joint;        ///< p_1 .. p_{n+1} (column n is the tip)
  Eigen::Matrix2Xd body;         ///< body points: CoM of link i in column i, payload in column n
  Eigen::VectorXd omega;         ///< d phi_i / dt (set by coriolisVector)
  Eigen::Matrix2Xd force;        ///< per-body force whose generalised force J^T f is wanted
  Eigen::Matrix2Xd forceBeyond;  ///< F_k = sum of the forces on links >= k (column n = 0)
  Eigen::VectorXd momentBeyond;  ///< N_k = sum of x_b x f_b over bodies on links >= k
  Eigen::Matrix3Xd jacobian;     ///< one body's Jacobian: rows d x / dq, d y / dq, d phi / dq
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g, rhs;
  Eigen::LLT<Eigen::MatrixXd> llt;
};

/// phi_i for every link: DH phi_i = phi_{i-1} + offset_i (+ q_i if R); absolute phi_i = q_i + offset_i
/// if R, phi_{i-1} + offset_i if P (phi_0 = 0).
Eigen::VectorXd linkAngles(const NumericRobot& robot, const Eigen::VectorXd& q);

/// d phi_link / dq (1 x n, constant since the angles are linear in q): 1 for each R joint j <= link that
/// turns it (every one in DH coordinates, the last one in absolute coordinates).
Eigen::RowVectorXd linkAngleJacobian(const NumericRobot& robot, int link);

/// The point p_link + ((q_link if P) + at) u(phi_link) + across n(phi_link) on link `link` (0-based).
Eigen::Vector2d linkPoint(const NumericRobot& robot, const Eigen::VectorXd& q, int link, double at,
                          double across = 0.0);

/// d linkPoint / dq (2 x n), columns as in the header comment (zero for joints j > link).
Eigen::Matrix2Xd pointJacobian(const NumericRobot& robot, const Eigen::VectorXd& q, int link, double at,
                               double across = 0.0);

/// M(q) = sum_b m_b Jc_b^T Jc_b + I_b Jw_b^T Jw_b over the CoMs and the payload.
void inertiaMatrix(const NumericRobot& robot, const Eigen::VectorXd& q, NumericWorkspace& ws,
                   Eigen::MatrixXd& M);

/// c(q, qdot) = sum_b m_b Jc_b^T (Jcdot_b qdot), Jcdot_b qdot being the CoM acceleration at qddot = 0
/// (the angular Jacobians are constant, so the rotational part adds nothing).
void coriolisVector(const NumericRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                    NumericWorkspace& ws, Eigen::VectorXd& c);

/// g(q) = (dU/dq)^T = -sum_b m_b Jc_b^T gravity, with U = -sum_b m_b gravity^T p_cb.
void gravityVector(const NumericRobot& robot, const Eigen::VectorXd& q, NumericWorkspace& ws,
                   Eigen::VectorXd& g);

/// qddot = M^-1 (tau - c - g), M factored by LLT. Throws std::domain_error when M is not positive
/// definite (a chain with massless links).
void forwardDynamics(const NumericRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     const Eigen::VectorXd& tau, NumericWorkspace& ws, Eigen::VectorXd& qddot);

}  // namespace robosolve::model
