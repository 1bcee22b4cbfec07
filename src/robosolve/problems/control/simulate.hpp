#pragma once
// The closed loop of a joint-space law on the robot's CAS-free dynamics (--simulate), with Boost.Odeint:
//   plant:       M qdd + c + g + Fv_plant dq = tau   (the plant's values may differ from the law's: robustness)
//   controller:  tau of the law from its own model (M, S, c, g compiled with the case's values) and qd(t);
//   adaptive:    a_hat' = Gamma Y_r^T s integrated with the state;
//   fbl:         the prescribed error model dde + Kd de + Kp e = 0 integrated beside, from the same e(0), de(0).
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/model/numeric_model.hpp"
#include "robosolve/problems/control/control.hpp"
#include "robosolve/problems/regressor/parametrization.hpp"

namespace robosolve::control {

struct LawSimulationSpec {
  Eigen::VectorXd q0, qdot0;
  double duration = 5;
  int samples = 1001;
  Eigen::MatrixXd Kp, Kd, Lambda, Gamma;
  Eigen::VectorXd fv, plantFv, aHat0;
  double absTol = 1e-9, relTol = 1e-9;
  long maxEvaluations = 200'000;  // about 3 s for a 3-joint chain: a stiff or diverging loop stops there
};

/// What the law computes with.
struct LawController {
  Law law = Law::Fbl;
  core::CompiledMatrix M, S, c, g;
  std::vector<ex> qd, dqd, ddqd;               // in t
  regressor::NumericPoint point;               // the parameters' numbers (for qd(t) and Y_r)
  std::vector<std::vector<core::TrigPoly>> Y;  // adaptive: Y_r column by column (in q, dq, dqr, ddqr)
  std::vector<core::TrigPoly> known;           // adaptive: Y_K a_K
};

struct LawSimulation {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qd, e, eModel, aHat;
  long rhsEvaluations = 0;
};

/// std::domain_error for a non-finite state or an M that is not positive definite; std::length_error past
/// maxEvaluations.
LawSimulation simulateLaw(model::NumericModel& plant, LawController& ctl, const LawSimulationSpec& spec);

std::string lawCsv(const LawSimulation& sim, bool adaptive, bool model);
/// e_i(t) solid (and the prescribed e_i(t) dashed for fbl); `units` of the y axis.
std::string lawPlotSvg(const LawSimulation& sim, bool model, const std::string& units, const std::string& title);

}  // namespace robosolve::control
