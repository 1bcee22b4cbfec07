#pragma once
// What the laws of `control` share (the joint-space context: the model's terms as exam-form expressions, the
// errors, the state with its time t), and one entry point per law (each in its own file).
#include <string>
#include <vector>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/control/control.hpp"
#include "robosolve/problems/kind.hpp"
#include "robosolve/problems/regressor/report.hpp"

namespace robosolve::control {

/// A joint-space law's inputs as expressions: M, S, c, g of the model, the desired motion, e = qd - q, de = dqd - dq;
/// the evaluator has q, qdot, the values and t.
struct JointContext {
  const ControlCase& c;
  const JointSpace& js;
  int n;
  problems::Presenter pr;
  problems::Evaluator ev;
  std::vector<ex> M, S;  // n x n, row-major
  std::vector<ex> cq, g;
  std::vector<ex> e, de;
  std::vector<ex> q, dq;  // the joint variables q_i, dq_i

  std::vector<ex> timesM(const std::vector<ex>& v) const;
  std::vector<ex> timesS(const std::vector<ex>& v) const;
  /// F_v v (viscous friction, 0 without it).
  std::vector<ex> friction(const std::vector<ex>& v) const;
};

JointContext jointContext(const ControlCase& c);
std::vector<ex> plus(const std::vector<ex>& a, const std::vector<ex>& b);
/// A (n x n, row-major) times v.
std::vector<ex> times(const std::vector<ex>& A, int n, const std::vector<ex>& v);

/// The model's sections (M, c, S, g), and the desired motion and errors with their values at the state.
void addModelAndErrors(io::Report& rep, const JointContext& x, bool withErrors);
/// tau and its value at the state (numbers, or tau_at_state with the parameters symbolic); not `printed`: the formula for
/// scripts only (the text gives it in the law's own terms).
void addTorque(io::Report& rep, const std::string& section, const JointContext& x, const std::vector<ex>& tau, const std::string& label,
               bool printed = true);
/// Whether a numeric gain matrix is positive definite ("yes" / "no"), as the check `key`.
void addPositiveDefinite(io::Report& rep, const std::string& section, const JointContext& x, const Gain& k, const std::string& key,
                         const std::string& label);

void solveFbl(io::Report& rep, const JointContext& x);
void solveLyapunov(io::Report& rep, const JointContext& x);
void solveSlotineLi(io::Report& rep, const JointContext& x);
void solveAdaptive(io::Report& rep, const JointContext& x);
/// The regressor kind's minimal Y_r, a of tau_r = M ddqr + S dqr + g + Fv dqr with the case's known parameters.
regressor::Derived adaptiveRegressor(const JointContext& x);
/// --simulate: the closed loop of fbl, lyapunov, slotine_li or adaptive on the robot's own dynamics.
void addSimulation(io::Report& rep, std::vector<problems::OutputFile>& files, const JointContext& x, const ControlOptions& opt);
void solveEnergy(io::Report& rep, const JointContext& x);
void solveImpedance(io::Report& rep, const JointContext& x);
void solveIterativeGravity(io::Report& rep, const JointContext& x);
void solveForce(io::Report& rep, const ControlCase& c);
void solveIbvs(io::Report& rep, const ControlCase& c);

}  // namespace robosolve::control
