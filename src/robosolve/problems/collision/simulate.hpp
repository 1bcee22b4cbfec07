#pragma once
// The momentum residual observed on a simulated robot hit by a contact force (--simulate):
//   plant:     M qdd + c + g = tau + J_k^T F  (F from t_c on),  tau = g(q) + K_P (q(0) - q) - K_D qdot;
//   residual:  r = K (M qdot - p(0) - int_0^t (tau - beta + r) ds),  beta = g - S^T qdot (the observer's model),
// so r_dot = K (tau_ext - r): r follows tau_ext = J_k^T F with time constant 1/k_i.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/model/numeric_model.hpp"

namespace robosolve::collision {

struct ResidualSimulationSpec {
  Eigen::VectorXd q0, qdot0;
  Eigen::VectorXd K, kp, kd;  // residual gains, the joint PD holding q(0)
  Eigen::VectorXd F;  // base frame: 2 entries (3 for a DH robot), the rows of J_k
  double tc = 0, duration = 1;
  int samples = 1001;
  double absTol = 1e-10, relTol = 1e-10;
  long maxEvaluations = 2'000'000;
};

/// What the observer computes with: M(q) for p = M qdot, beta(q, qdot), and the contact's J_k(q) (2 x n or 3 x n).
struct ResidualObserver {
  core::CompiledMatrix M, beta, Jk;
};

struct ResidualSimulation {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, r, tauExt;
  long rhsEvaluations = 0;
};

/// std::domain_error for a non-finite state; std::length_error past maxEvaluations.
ResidualSimulation simulateResidual(model::NumericModel& plant, const ResidualObserver& observer,
                                    const ResidualSimulationSpec& spec);

std::string residualCsv(const ResidualSimulation& sim);
/// r_i(t) solid and tau_ext,i(t) dashed, the contact time marked; `jacobian` names J_k in the legend ("J_2").
/// `units`: of the y axis ("N m", "N", "N m, N").
std::string residualPlotSvg(const ResidualSimulation& sim, double tc, const std::string& jacobian, const std::string& units,
                            const std::string& title);

}  // namespace robosolve::collision
