#pragma once
// The reduced dynamic model of a robot under k holonomic constraints h(q) = 0, symbolic and exact:
//   M(q) qdd + c(q, qdot) + g(q) = tau + A^T(q) lambda,   A = dh/dq (k x n)
//   [A; D] square and nonsingular (D the completion, (n-k) x n),  [A; D]^-1 = [E F] = adj[A; D] / det[A; D]
//   v = D qdot (qdot = F v on the constraint),  qdd = F vdot - (E Adot + F Ddot) qdot
//   reduced inertia F^T M F = adjF^T M adjF / det^2
//   control law  tau = M (F vdot_d - (E Adot + F Ddot) qdot) + c + g - A^T lambda_d
// Divisions are kept out of the canonical polynomials: E, F are stored as det E, det F (the adjugate's
// columns) and the drift (E Adot + F Ddot) qdot as det times it.
#include <vector>

#include "robosolve/core/trig.hpp"

namespace robosolve::constrained {

using core::TrigMatrix;
using core::TrigPoly;

struct ConstrainedModel {
  int n = 0, k = 0;
  std::vector<bool> inCoefficients;  // q_j may appear in coefficients (prismatic)
  TrigMatrix M;
  std::vector<TrigPoly> c, g, h;
  TrigMatrix A, D, Adot, Ddot;
  TrigPoly det;                    // det [A; D]
  TrigMatrix adj;                  // adj [A; D] = det [E F]
  TrigMatrix adjE, adjF;           // det E (n x k), det F (n x (n-k))
  std::vector<TrigPoly> v;         // D qdot
  std::vector<TrigPoly> drift;     // det (E Adot + F Ddot) qdot = adjE Adot qdot + adjF Ddot qdot
  TrigMatrix reducedNumerator;     // adjF^T M adjF = det^2 F^T M F
};

/// A = dh/dq; q_j is differentiated in the coefficients where it is a prismatic position (inCoefficients) or
/// where a constraint is linear in the angle q_j (q1 + q2 + q3 - beta).
TrigMatrix constraintJacobian(const std::vector<TrigPoly>& h, const std::vector<bool>& inCoefficients);

/// A, Adot, Ddot, det, adj, v, drift and the reduced inertia's numerator from M, c, g, h and D.
ConstrainedModel constrainedModel(const TrigMatrix& M, const std::vector<TrigPoly>& c, const std::vector<TrigPoly>& g,
                                  const std::vector<TrigPoly>& h, const TrigMatrix& D,
                                  const std::vector<bool>& inCoefficients);

/// The symbols of the pseudo-acceleration: vdot_d (one) or vdot_d1, vdot_d2, ...
std::vector<core::symbol> pseudoAccelerationSymbols(int count);

/// det times the desired acceleration: adjF vdot_d - drift, with vdot_d the given entries (symbols or numbers).
std::vector<TrigPoly> scaledDesiredAcceleration(const ConstrainedModel& m, const std::vector<core::ex>& vdot);
/// The same for a commanded pseudo-acceleration a(q, qdot).
std::vector<TrigPoly> scaledDesiredAcceleration(const ConstrainedModel& m, const std::vector<TrigPoly>& a);

/// stem (one) or stem1, stem2, ... (count of them): vd, lambda, v, vdot for the feedback law.
std::vector<core::symbol> indexedSymbols(const std::string& stem, int count);

/// tau = (1/det) M (det qdd_d) + c + g - A^T lambda_d, as the pair (M (det qdd_d), c + g - A^T lambda_d).
struct ControlLaw {
  std::vector<TrigPoly> inertial;  // M (adjF vdot_d - drift): divided by det in tau
  std::vector<TrigPoly> rest;      // c + g - A^T lambda_d
};
ControlLaw controlLaw(const ConstrainedModel& m, const std::vector<core::ex>& vdot, const std::vector<core::ex>& lambda);
/// The same with a commanded pseudo-acceleration that depends on the state (a = vdot_d + K_v (v_d - v)).
ControlLaw controlLaw(const ConstrainedModel& m, const std::vector<TrigPoly>& a, const std::vector<core::ex>& lambda);

}  // namespace robosolve::constrained
