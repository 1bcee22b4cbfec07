#pragma once
// `collision`: the momentum-based residual of collision detection for a planar chain (docs/collision.md):
//   r = K (M qdot - p(0) - int_0^t (tau + S^T qdot - g + r) ds),  r_dot = K (tau_ext - r),
//   S^T qdot = Mdot qdot - c,  beta = g - S^T qdot;  the energy residual sigma_dot = k0 (qdot^T tau_ext - sigma);
//   a contact force F on link k: tau_ext = J_k^T F (r_dot = K tau_ext at the impact, r = tau_ext in steady state);
//   isolation (the last joint that sees it), the force estimated from r, an actuator fault.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/io/case.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/problems/cartesian/point.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::collision {

using core::ex;

struct Contact {
  std::string name, path;
  cartesian::PointSpec point;
  std::vector<ex> F;  // base frame
};

/// tau = J^T (K_P (p_d - p) - K_D J qdot) + g(q) at a static equilibrium.
struct CartesianPD {
  cartesian::PointSpec point;
  std::vector<ex> pd, kp, kd;
};

struct Estimate {
  std::optional<int> link;  // 0-based; absent: the isolated link
  std::optional<ex> at;     // absent: the tip
  std::optional<model::Vector3> inFrame;  // DH: the point in the link's frame (absent: its origin)
  bool unknownAt = false;   // "at": "unknown"
  std::string path;
};

struct Fault {
  int joint = 0;  // 0-based
  ex uf;
};

/// "simulate": the robot hit by one contact's force from t_c on, its residual observed (simulate.hpp).
struct SimulationFields {
  std::optional<std::string> contact;  // absent: the first contact
  std::optional<ex> tc, duration;
  std::optional<std::vector<ex>> kp, kd;  // the joint PD holding q(0) (default 0: gravity compensation only)
};

struct CollisionCase {
  io::CaseCommon common;
  cartesian::Source source;
  std::vector<ex> gains;  // K = diag(k_1..k_n)
  std::vector<Contact> contacts;
  std::optional<std::vector<ex>> r;    // a measured residual
  std::optional<std::vector<ex>> tau;  // the torque at a static equilibrium
  std::optional<CartesianPD> cartesianPD;
  std::optional<Estimate> estimate;
  std::optional<Fault> fault;
  SimulationFields simulation;
};

struct CollisionOptions {
  bool steps = false;
  bool simulate = false;  // also implied by plot or csv
  std::string plot;       // SVG of r(t) and tau_ext(t)
  std::string csv;        // t, q(t), r(t), tau_ext(t)
};

/// The contact force on link k from a residual r: F = (J_k^T)^# r, or, with the distance unknown, F and s solving
/// J_k(s)^T F = r (see estimate.cpp).
struct ForceEstimate {
  int link = 0;  // 0-based
  double at = 0;
  Eigen::MatrixXd J;  // 2 x n (3 x n for a DH robot) at the point
  long rank = 0;
  Eigen::VectorXd F, Flink;
  double fitError = 0;
  bool onLink = true;  // 0 <= at <= l_k
};
/// At a known point with Jacobian J: F = (J^T)^# r, F_link = R^T F with R the link frame's orientation at q.
ForceEstimate estimateAtPoint(const Eigen::MatrixXd& J, const Eigen::MatrixXd& R, const Eigen::VectorXd& r);
/// A planar link: J_k(s) = A + s B exactly (the point moves along the link's axis u(phi_k)), phi the link's angle.
ForceEstimate estimateAtDistance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double s, double phi,
                                 const Eigen::VectorXd& r);
/// Every (F, s) with J_k(s)^T F = r (in the least-squares sense), s unknown: with z = s (n(phi) . F) the system is
/// linear, [A^T | B^T F / (n . F)] (F, z) = r, since B^T F = a (n(phi) . F) for the angle coefficients a of phi_k.
/// One solution where that n x 3 system has rank 3 and n . F != 0; none otherwise.
std::vector<ForceEstimate> estimateWithUnknownDistance(const Eigen::MatrixXd& A, const Eigen::MatrixXd& B, double phi,
                                                       double length, const Eigen::VectorXd& r);

const io::Table& caseTable();
CollisionCase readCollisionCase(const io::Node& root);
problems::Solution solveCollision(const CollisionCase& c, const CollisionOptions& opt);

problems::Kind& kind();

}  // namespace robosolve::collision
