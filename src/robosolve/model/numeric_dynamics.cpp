#include "robosolve/model/numeric_dynamics.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

namespace robosolve::model {

namespace {

using Eigen::Vector2d;

bool isRevolute(const NumericJoint& joint) { return joint.type == JointType::Revolute; }

/// n(phi) from u(phi): a quarter turn.
Vector2d perp(const Vector2d& v) { return {-v.y(), v.x()}; }

/// The z component of a x b.
double cross(const Vector2d& a, const Vector2d& b) { return a.x() * b.y() - a.y() * b.x(); }

bool hasPayload(const NumericRobot& robot) {
  return robot.dof() > 0 && (robot.payloadM != 0.0 || robot.payloadI != 0.0);
}

/// Body b: the CoM of link b for b < n, the payload (on link n, at its tip) for b = n.
struct Body {
  int link;
  double at, across, m, I;
};

Body bodyOf(const NumericRobot& robot, int b) {
  const int n = robot.dof();
  if (b < n) {
    const NumericJoint& joint = robot.joints[b];
    return {b, joint.dc, joint.dcy, joint.m, joint.I};
  }
  return {n - 1, robot.joints[n - 1].l, 0.0, robot.payloadM, robot.payloadI};
}

void requireSize(const Eigen::VectorXd& v, int n, const char* name) {
  if (v.size() != n)
    throw std::invalid_argument(std::string(name) + " has " + std::to_string(v.size()) +
                                " entries, the robot has " + std::to_string(n) + " joints");
}

void requireWorkspace(const NumericRobot& robot, const NumericWorkspace& ws) {
  if (ws.dof != robot.dof())
    throw std::invalid_argument("the workspace was made for " + std::to_string(ws.dof) +
                                " joints, the robot has " + std::to_string(robot.dof()));
}

void requireLink(const NumericRobot& robot, int link) {
  if (link < 0 || link >= robot.dof())
    throw std::invalid_argument("link " + std::to_string(link) + " is not one of the " +
                                std::to_string(robot.dof()) + " links");
}

/// Fills angleEnd, phi, direction, joint and body: one pass down the chain,
///   p_{i+1} = p_i + (s_i + l_i) u_i,   x_i = p_i + (s_i + dc_i) u_i + dcy_i n_i,   s_i = q_i if P else 0.
void placeBodies(const NumericRobot& robot, const Eigen::VectorXd& q, NumericWorkspace& ws) {
  const int n = robot.dof();
  const bool absolute = robot.coordinates == Coordinates::Absolute;
  int nextRevolute = n;  // e_j: in absolute coordinates an R joint turns links up to the next R joint
  for (int j = n - 1; j >= 0; --j) {
    ws.angleEnd[j] = absolute ? nextRevolute : n;
    if (isRevolute(robot.joints[j])) nextRevolute = j;
  }
  double phi = 0.0;
  Vector2d p = Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const NumericJoint& joint = robot.joints[i];
    const bool revolute = isRevolute(joint);
    phi = (absolute && revolute ? 0.0 : phi) + joint.offset + (revolute ? q[i] : 0.0);
    const Vector2d u(std::cos(phi), std::sin(phi));
    const double s = revolute ? 0.0 : q[i];
    ws.phi[i] = phi;
    ws.direction.col(i) = u;
    ws.joint.col(i) = p;
    ws.body.col(i) = p + (s + joint.dc) * u + joint.dcy * perp(u);
    p += (s + joint.l) * u;
  }
  ws.joint.col(n) = p;
  ws.body.col(n) = p;  // the payload sits at the tip
}

/// p_link + (s_link + at) u_link + across n_link, given placeBodies.
Vector2d pointOnLink(const NumericRobot& robot, const Eigen::VectorXd& q, const NumericWorkspace& ws,
                     int link, double at, double across) {
  const Vector2d u = ws.direction.col(link);
  const double s = isRevolute(robot.joints[link]) ? 0.0 : q[link];
  return ws.joint.col(link) + (s + at) * u + across * perp(u);
}

/// Jacobian of the point x on link k into ws.jacobian columns 0..k (rows: x, y, phi_k), given placeBodies.
void fillJacobian(const NumericRobot& robot, NumericWorkspace& ws, int k, const Vector2d& x) {
  for (int j = 0; j <= k; ++j) {
    if (isRevolute(robot.joints[j])) {
      const int end = ws.angleEnd[j];
      const bool turnsLink = k < end;
      const Vector2d arm = (turnsLink ? x : Vector2d(ws.joint.col(end))) - ws.joint.col(j);
      ws.jacobian.col(j) << -arm.y(), arm.x(), turnsLink ? 1.0 : 0.0;
    } else {
      ws.jacobian.col(j) << ws.direction.col(j), 0.0;
    }
  }
}

/// tau = sum_b J_b^T f_b for the body forces ws.force, in O(n) with the suffix sums
///   F_k = sum_{link(b) >= k} f_b,  N_k = sum_{link(b) >= k} x_b x f_b:
///   R joint j: tau_j = N_j - N_e - p_j x F_j + p_e x F_e  (e = e_j),   P joint j: tau_j = u_j . F_j.
void generalizedForce(const NumericRobot& robot, NumericWorkspace& ws, Eigen::VectorXd& tau) {
  const int n = robot.dof();
  Vector2d F = Vector2d::Zero();
  double N = 0.0;
  ws.forceBeyond.col(n).setZero();
  ws.momentBeyond[n] = 0.0;
  if (hasPayload(robot)) {
    F += ws.force.col(n);
    N += cross(ws.body.col(n), ws.force.col(n));
  }
  for (int k = n - 1; k >= 0; --k) {
    F += ws.force.col(k);
    N += cross(ws.body.col(k), ws.force.col(k));
    ws.forceBeyond.col(k) = F;
    ws.momentBeyond[k] = N;
  }
  tau.resize(n);
  for (int j = 0; j < n; ++j) {
    if (isRevolute(robot.joints[j])) {
      const int e = ws.angleEnd[j];
      tau[j] = ws.momentBeyond[j] - ws.momentBeyond[e] - cross(ws.joint.col(j), ws.forceBeyond.col(j)) +
               cross(ws.joint.col(e), ws.forceBeyond.col(e));
    } else {
      tau[j] = ws.direction.col(j).dot(ws.forceBeyond.col(j));
    }
  }
}

/// M from placed bodies: lower triangle of sum_b m_b Jc_b^T Jc_b + I_b Jw_b^T Jw_b, then mirrored.
/// Columns j > link(b) of J_b are zero, so body b only touches the leading (link+1) block.
void inertiaFromPlaced(const NumericRobot& robot, NumericWorkspace& ws, Eigen::MatrixXd& M) {
  const int n = robot.dof();
  M.setZero(n, n);
  const int bodies = hasPayload(robot) ? n + 1 : n;
  for (int b = 0; b < bodies; ++b) {
    const Body body = bodyOf(robot, b);
    const int k = body.link;
    fillJacobian(robot, ws, k, ws.body.col(b));
    for (int j = 0; j <= k; ++j) {
      const auto Jj = ws.jacobian.col(j);
      const double mx = body.m * Jj[0], my = body.m * Jj[1], Iw = body.I * Jj[2];
      double* Mj = &M(0, j);
      for (int i = j; i <= k; ++i) {
        const auto Ji = ws.jacobian.col(i);
        Mj[i] += mx * Ji[0] + my * Ji[1] + Iw * Ji[2];
      }
    }
  }
  for (int j = 1; j < n; ++j)
    for (int i = 0; i < j; ++i) M(i, j) = M(j, i);
}

/// c from placed bodies: f_b = m_b a_b with a_b the body acceleration at qddot = 0. With
/// w_i = d phi_i / dt and sdot_i = qdot_i for P joints (0 for R), the joint accelerations are
///   A_1 = 0,  A_{i+1} = A_i + 2 sdot_i w_i n_i - (s_i + l_i) w_i^2 u_i,
/// and a CoM: a_i = A_i + 2 sdot_i w_i n_i - (s_i + dc_i) w_i^2 u_i - dcy_i w_i^2 n_i (payload: A_{n+1}).
void coriolisFromPlaced(const NumericRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                        NumericWorkspace& ws, Eigen::VectorXd& c) {
  const int n = robot.dof();
  const bool absolute = robot.coordinates == Coordinates::Absolute;
  double w = 0.0;
  Vector2d A = Vector2d::Zero();
  for (int i = 0; i < n; ++i) {
    const NumericJoint& joint = robot.joints[i];
    const bool revolute = isRevolute(joint);
    w = (absolute && revolute ? 0.0 : w) + (revolute ? qdot[i] : 0.0);
    const double s = revolute ? 0.0 : q[i], sdot = revolute ? 0.0 : qdot[i];
    const Vector2d u = ws.direction.col(i), nu = perp(u);
    const Vector2d slide = 2.0 * sdot * w * nu;  // Coriolis term of a sliding joint
    const double w2 = w * w;
    ws.omega[i] = w;
    ws.force.col(i) = joint.m * (A + slide - (s + joint.dc) * w2 * u - joint.dcy * w2 * nu);
    A += slide - (s + joint.l) * w2 * u;
  }
  ws.force.col(n) = robot.payloadM * A;
  generalizedForce(robot, ws, c);
}

/// g from placed bodies: f_b = -m_b gravity.
void gravityFromPlaced(const NumericRobot& robot, NumericWorkspace& ws, Eigen::VectorXd& g) {
  const int n = robot.dof();
  const Vector2d gravity(robot.gravity[0], robot.gravity[1]);
  for (int i = 0; i < n; ++i) ws.force.col(i) = -robot.joints[i].m * gravity;
  ws.force.col(n) = -robot.payloadM * gravity;
  generalizedForce(robot, ws, g);
}

}  // namespace

NumericWorkspace::NumericWorkspace(const NumericRobot& robot)
    : dof(robot.dof()),
      angleEnd(dof),
      phi(dof),
      direction(2, dof),
      joint(2, dof + 1),
      body(2, dof + 1),
      omega(dof),
      force(2, dof + 1),
      forceBeyond(2, dof + 1),
      momentBeyond(dof + 1),
      jacobian(3, dof),
      M(dof, dof),
      c(dof),
      g(dof),
      rhs(dof),
      llt(dof) {}

Eigen::VectorXd linkAngles(const NumericRobot& robot, const Eigen::VectorXd& q) {
  requireSize(q, robot.dof(), "q");
  NumericWorkspace ws(robot);
  placeBodies(robot, q, ws);
  return ws.phi;
}

Eigen::RowVectorXd linkAngleJacobian(const NumericRobot& robot, int link) {
  requireLink(robot, link);
  const bool absolute = robot.coordinates == Coordinates::Absolute;
  Eigen::RowVectorXd J = Eigen::RowVectorXd::Zero(robot.dof());
  for (int j = link; j >= 0; --j) {
    if (!isRevolute(robot.joints[j])) continue;
    J[j] = 1.0;
    if (absolute) break;  // phi_link = q_r + offsets, r the last R joint <= link
  }
  return J;
}

Eigen::Vector2d linkPoint(const NumericRobot& robot, const Eigen::VectorXd& q, int link, double at,
                          double across) {
  requireSize(q, robot.dof(), "q");
  requireLink(robot, link);
  NumericWorkspace ws(robot);
  placeBodies(robot, q, ws);
  return pointOnLink(robot, q, ws, link, at, across);
}

Eigen::Matrix2Xd pointJacobian(const NumericRobot& robot, const Eigen::VectorXd& q, int link, double at,
                               double across) {
  requireSize(q, robot.dof(), "q");
  requireLink(robot, link);
  NumericWorkspace ws(robot);
  placeBodies(robot, q, ws);
  ws.jacobian.setZero();
  fillJacobian(robot, ws, link, pointOnLink(robot, q, ws, link, at, across));
  return ws.jacobian.topRows<2>();
}

void inertiaMatrix(const NumericRobot& robot, const Eigen::VectorXd& q, NumericWorkspace& ws,
                   Eigen::MatrixXd& M) {
  requireWorkspace(robot, ws);
  requireSize(q, robot.dof(), "q");
  placeBodies(robot, q, ws);
  inertiaFromPlaced(robot, ws, M);
}

void coriolisVector(const NumericRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                    NumericWorkspace& ws, Eigen::VectorXd& c) {
  requireWorkspace(robot, ws);
  requireSize(q, robot.dof(), "q");
  requireSize(qdot, robot.dof(), "qdot");
  placeBodies(robot, q, ws);
  coriolisFromPlaced(robot, q, qdot, ws, c);
}

void gravityVector(const NumericRobot& robot, const Eigen::VectorXd& q, NumericWorkspace& ws,
                   Eigen::VectorXd& g) {
  requireWorkspace(robot, ws);
  requireSize(q, robot.dof(), "q");
  placeBodies(robot, q, ws);
  gravityFromPlaced(robot, ws, g);
}

void forwardDynamics(const NumericRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot,
                     const Eigen::VectorXd& tau, NumericWorkspace& ws, Eigen::VectorXd& qddot) {
  requireWorkspace(robot, ws);
  requireSize(q, robot.dof(), "q");
  requireSize(qdot, robot.dof(), "qdot");
  requireSize(tau, robot.dof(), "tau");
  placeBodies(robot, q, ws);  // once for M, c and g
  inertiaFromPlaced(robot, ws, ws.M);
  coriolisFromPlaced(robot, q, qdot, ws, ws.c);
  gravityFromPlaced(robot, ws, ws.g);
  ws.rhs = tau - ws.c - ws.g;
  ws.llt.compute(ws.M);
  if (ws.llt.info() != Eigen::Success)
    throw std::domain_error("the inertia matrix is not positive definite (massless links?)");
  qddot = ws.rhs;
  ws.llt.solveInPlace(qddot);
}

}  // namespace robosolve::model
