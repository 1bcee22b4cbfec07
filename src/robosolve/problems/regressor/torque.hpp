#pragma once
// The joint torques whose linear parametrization is sought, from the symbolic model (M, S, c, g):
//   tau   = M(q) ddq + c(q, dq) + g(q) + F_v dq + F_c sign(dq)
//   tau_r = M(q) ddqr + S(q, dq) dqr + g(q) + F_v dqr + F_c sign(dq)     (Slotine-Li, reference: true)
//   terms "inertia": M(q) ddq alone; terms "gravity": g(q) alone
// with accelerations ddq_i, reference rates dqr_i and reference accelerations ddqr_i as symbols (the
// joint rates dq_i live in the keys of the trigonometric polynomials).
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/regressor/regressor.hpp"

namespace robosolve::regressor {

std::vector<core::TrigPoly> jointTorques(const core::TrigMatrix& M, const model::DynamicTerms& d,
                                         const Friction& friction, bool reference, Terms terms = Terms::All);

}  // namespace robosolve::regressor
