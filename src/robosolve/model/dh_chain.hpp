#pragma once
// A spatial serial chain given by a standard Denavit-Hartenberg table (Siciliano / De Luca convention),
// and its symbolic kinematics in canonical trigonometric form:
//   i-1 A i = Rot(z, theta_i) Trans(z, d_i) Trans(x, a_i) Rot(x, alpha_i)
//   theta_i = q_i + theta_i0 (R),  d_i = q_i + d_i0 (P);   0T_i = 0A1 ... i-1Ai,  0T_0 = I
// A link point (k, at) is p = 0T_k (at, 1); its geometric Jacobian (base frame), columns j <= k:
//   Jv_j = z_{j-1} x (p - p_{j-1}) (R), z_{j-1} (P);   Jw_j = z_{j-1} (R), 0 (P)
// with z_{j-1}, p_{j-1} the third column and the origin of 0T_{j-1}; columns j > k are 0.
// Revolute angles live in the polynomials' keys; prismatic positions q_i are coefficient symbols.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::model {

using core::TrigMatrix;
using core::TrigPoly;

using Vector3 = std::array<ex, 3>;
using Matrix3 = std::array<Vector3, 3>;

/// Row i of the table: joint i and link i. `theta` (R) and `d` (P) hold the constant part only.
struct DHRow {
  JointType type = JointType::Revolute;
  std::string name;
  ex a = 0, alpha = 0, d = 0, theta = 0;
  std::optional<ex> m;               // absent: an error where the problem needs masses
  Vector3 com{0, 0, 0};              // CoM of link i in frame i
  Matrix3 inertia{{{0, 0, 0}, {0, 0, 0}, {0, 0, 0}}};  // barycentric, axes parallel to frame i
};

struct DHRobot {
  std::vector<DHRow> rows;
  std::optional<Vector3> gravity;  // in the base frame
  /// cos and sin of numeric constant angles without an exact value (a twist of 1.327 rad): floating point
  /// (false, the default: products of such constants would each be a new symbol-like term) or exact
  /// cos(1327/1000) (true: for the regressor, whose reduction is exact linear algebra).
  bool exactConstants = false;
  int dof() const { return static_cast<int>(rows.size()); }
  std::vector<bool> prismatic() const;
};

using TrigVector3 = std::array<TrigPoly, 3>;

/// The symbolic kinematics of a DH chain: every A_i and 0T_i, computed once.
struct DHKinematics {
  std::vector<TrigMatrix> A;   // i-1 A i, 4 x 4
  std::vector<TrigMatrix> T0;  // 0T_i, i = 0..n (T0[0] = I)
  std::vector<bool> prismatic;
  int dof() const { return static_cast<int>(A.size()); }
};

/// The 4 x 4 transform of row i (0-based).
TrigMatrix dhTransform(const DHRobot& robot, int i);
DHKinematics dhKinematics(const DHRobot& robot);

/// The point with coordinates `at` in frame k (k = 0..n): 0T_k (at, 1).
TrigVector3 framePoint(const DHKinematics& kin, int k, const Vector3& at);
/// Geometric Jacobian of the point (k, at): linear part Jv (3 x n) and angular part Jw (3 x n) of frame k.
struct PointJacobian {
  TrigMatrix Jv, Jw;
};
PointJacobian pointJacobian(const DHKinematics& kin, int k, const Vector3& at);

/// The rotation block (3 x 3) of a 4 x 4 transform.
TrigMatrix rotationOf(const TrigMatrix& T);

/// Velocities of link i in frame i by the moving-frame recursion (w_0 = v_0 = 0, z = (0, 0, 1)):
///   w_i = R_i^T (w_{i-1} + (1 - sigma_i) dq_i z),  v_i = R_i^T (v_{i-1} + sigma_i dq_i z) + w_i x r_i,
///   r_i = R_i^T (i-1 p_i) = (a_i, d_i sin alpha_i, d_i cos alpha_i),  vc_i = v_i + w_i x com_i.
struct MovingFrame {
  TrigVector3 omega, v, vc;
};
std::vector<MovingFrame> movingFrames(const DHRobot& robot, const DHKinematics& kin);

/// T_i = 1/2 m_i vc_i^T vc_i + 1/2 w_i^T Ic_i w_i (from the moving frames). Needs every mass.
std::vector<TrigPoly> linkKineticEnergies(const DHRobot& robot, const std::vector<MovingFrame>& frames);

/// M_i = m_i Jv_ci^T Jv_ci + Jw_i^T (0R_i Ic_i 0R_i^T) Jw_i per link (Jacobians of the point (i, com_i)).
std::vector<TrigMatrix> linkInertiaMatrices(const DHRobot& robot, const DHKinematics& kin);

/// U_i = -m_i gravity^T p_ci per link, and U = sum_i U_i (no added constant). Need gravity and every mass.
std::vector<TrigPoly> linkPotentialEnergies(const DHRobot& robot, const DHKinematics& kin);
TrigPoly potentialEnergy(const DHRobot& robot, const DHKinematics& kin);

/// Every parameter of the table (a, alpha, d, theta, m, com[k], the inertia entries, gravity[k]) with its path
/// below "robot": the one walk for the places that list or check them.
std::vector<RobotParameter> robotParameters(const DHRobot& robot);

}  // namespace robosolve::model
