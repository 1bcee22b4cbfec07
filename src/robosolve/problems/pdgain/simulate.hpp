#pragma once
// Closed-loop simulation of PD + gravity compensation on the robot's own numeric dynamics:
//   M(q) qddot + c(q, qdot) + g(q) = tau,   tau = K_P (qd - q) - K_D qdot + g(qd)
// integrated by Boost.Odeint's runge_kutta_dopri5 (dense output, error-controlled), with q(t) sampled at
// equally spaced times; plus the CSV and the SVG plot of q(t) against qd.
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/model/numeric_model.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::pdgain {

struct SimulationSpec {
  Eigen::VectorXd qd, kp, kd, q0, qdot0;  // kp, kd: the diagonals of K_P, K_D
  double duration = 10.0;                 // seconds
  int samples = 1001;                     // sample times 0, T/(samples-1), ..., T
  double absTol = 1e-10, relTol = 1e-10;  // dopri5 error control
  long maxEvaluations = 4000000;          // forward-dynamics budget (about a second): then SimulationBudgetError
};

/// The integration needs more forward-dynamics evaluations than SimulationSpec::maxEvaluations (a very long
/// duration, or gains so high that the steps become tiny); the message says where it stopped.
class SimulationBudgetError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct Simulation {
  std::vector<double> t;
  std::vector<Eigen::VectorXd> q, qdot;
  Eigen::VectorXd gqd;       // the feedforward g(qd)
  double finalError = 0.0;   // ||q(T) - qd||
  double finalSpeed = 0.0;   // ||qdot(T)||
  double maxError = 0.0;     // max_t ||q(t) - qd||
  long rhsEvaluations = 0;   // forward-dynamics calls
};

/// Integrates the closed loop. Throws std::invalid_argument for sizes that do not match the robot, non-finite
/// entries, a non-positive duration / fewer than 2 samples; std::domain_error when M(q) is not positive
/// definite or a sampled state is not finite (overflow: huge gains, qd, q0 or duration); SimulationBudgetError beyond
/// spec.maxEvaluations forward-dynamics evaluations (so that no case can run for hours).
Simulation simulatePdGravity(model::NumericModel& robot, const SimulationSpec& spec);
/// The same on a planar chain.
Simulation simulatePdGravity(const model::NumericRobot& robot, const SimulationSpec& spec);

/// "t,q1,...,qn,dq1,...,dqn" and one line per sample (17 significant digits).
std::string trajectoryCsv(const Simulation& sim);

/// q_i(t) (solid, one colour per joint) against qd_i (dashed, same colour), time on the x axis.
/// `units[i]` ("rad" or "m") labels each joint in the legend. The SVG document.
std::string trajectoryPlotSvg(const Simulation& sim, const Eigen::VectorXd& qd, const std::vector<std::string>& units,
                              const std::string& title);

}  // namespace robosolve::pdgain
