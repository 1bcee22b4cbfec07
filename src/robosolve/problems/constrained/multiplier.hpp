#pragma once
// The constraint force as a function of state and input, and the reduced dynamics with the input, for
// M qdd + c + g = u + A^T lambda under A qdd + A_dot qdot = 0 (h(q) = 0 kept):
//   lambda(q, qdot, u) = -(A M^-1 A^T)^-1 (A M^-1 (u - c - g) + A_dot qdot)
//     = -adj(W) r / det W,  W = A adj(M) A^T,  r = A adj(M) (u - c - g) + det(M) A_dot qdot   (M^-1 = adj M / det M)
//   F^T M F vdot = F^T (u - c - g - M F_dot v) = F^T (u - c - g) + F^T M (E A_dot + F D_dot) qdot
//     (on the constraint qdot = F v, and F_dot v = -(E A_dot + F D_dot) qdot), i.e. with F = adj_F / det:
//   det^2 F^T M F vdot = det adj_F^T (u - c - g) + adj_F^T M drift,  drift = det (E A_dot + F D_dot) qdot.
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/problems/constrained/reduced_model.hpp"

namespace robosolve::constrained {

/// The input's symbols u1..un (the symbolic formulas are written in them).
std::vector<core::symbol> inputSymbols(int n);

/// lambda = numerator / denominator (k entries over one polynomial).
struct Multiplier {
  std::vector<TrigPoly> numerator;
  TrigPoly denominator;  // det W
};
Multiplier constraintMultiplier(const ConstrainedModel& m, const std::vector<core::ex>& u);

/// Right-hand side of the reduced dynamics times det^2 (n - k entries); its left side is reducedNumerator vdot.
std::vector<TrigPoly> reducedDynamicsRhs(const ConstrainedModel& m, const std::vector<core::ex>& u);

}  // namespace robosolve::constrained
