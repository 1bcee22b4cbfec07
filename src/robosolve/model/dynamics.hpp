#pragma once
// Symbolic dynamic model of a planar chain, assembled directly in canonical trigonometric form.
//   T_i = 1/2 m_i |v_ci|^2 + 1/2 I_i w_i^2 = 1/2 qdot^T M_i(q) qdot,   M = sum_i M_i
//   M_i = m_i Jc_i^T Jc_i + I_i Jw_i^T Jw_i   (Jw_i = d phi_i / dq, constant in the plane)
//   Christoffel: c_i = sum_jk Gamma_ijk qdot_j qdot_k, Gamma_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)
//   S_ij = sum_k Gamma_ijk qdot_k  (so that Mdot - 2S is skew-symmetric), c = S qdot
//   U = -sum_i m_i g0^T p_ci,  g(q) = (dU/dq)^T
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/model/kinematics.hpp"

namespace robosolve::model {

using core::TrigMatrix;

/// M_i(q) of every link (payload included in the last one). Needs every mass.
std::vector<TrigMatrix> linkInertiaMatrices(const Robot& robot);
/// M(q) = sum_i M_i(q).
TrigMatrix sumMatrices(const std::vector<TrigMatrix>& parts);

/// 1/2 qdot^T A qdot as a trigonometric polynomial with coefficients in dq1..dqn.
TrigPoly quadraticForm(const TrigMatrix& A);

/// Which joint variables may appear in coefficients (prismatic positions); revolute angles never do.
std::vector<bool> coefficientVariables(const Robot& robot);

struct CoriolisTerms {
  TrigMatrix S;                // Christoffel factorization, c = S qdot
  std::vector<TrigPoly> c;     // c(q, qdot)
};
/// Christoffel symbols of any inertia matrix in canonical form (angles and coefficients both
/// differentiated w.r.t. q_j, so prismatic variables in the coefficients are handled too).
CoriolisTerms coriolisTerms(const TrigMatrix& M, const std::vector<bool>& inCoefficients);

/// U(q) = -sum_i m_i g0^T p_ci (payload included). Needs gravity and every mass.
TrigPoly potentialEnergy(const Robot& robot);
/// (dU/dq)^T.
std::vector<TrigPoly> gradient(const TrigPoly& U, const std::vector<bool>& inCoefficients);

/// q = T theta: T has ones for revolute pairs j <= i and identity rows for prismatic joints.
Eigen::MatrixXi absoluteFromDH(const Robot& robot);
/// M_dh(theta) = T^T M(T theta) T, with prismatic positions renamed th_j.
TrigMatrix congruence(const TrigMatrix& M, const Eigen::MatrixXi& T, const Robot& robot);

}  // namespace robosolve::model
