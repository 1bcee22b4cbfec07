#pragma once
// Numeric constrained system and its closed loop (no CAS in the loop: compiled polynomials and the Eigen
// dynamics of a robot).
//   plant      M qdd + c + g = tau + A^T lambda,   A qdd + Adot qdot = -(2 zeta w A qdot + w^2 h)   (Baumgarte)
//              solved for (qdd, lambda) each evaluation: [M  -A^T; A  0] [qdd; lambda] = [tau - c - g; rhs]
//   law        vdot_d = (J_y F)^# (y_d'' - J_y_dot qdot + J_y (E Adot + F Ddot) qdot)
//              tau = M (F vdot_d - (E Adot + F Ddot) qdot) + c + g - A^T lambda_d,  [E F] = [A; D]^-1 numerically
// With the law, M (qdd - qdd_d) = A^T (lambda - lambda_d) and A (qdd - qdd_d) = -(Baumgarte terms), so
// lambda = lambda_d and y'' = y_d'' up to the (tiny) drift correction.
#include <memory>
#include <optional>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/model/numeric_model.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/problems/constrained/profile.hpp"

namespace robosolve::constrained {

using core::CompiledMatrix;
using core::compile;
using core::compileColumn;

struct NumericSystem {
  int n = 0, k = 0;
  CompiledMatrix h, A, Adot, D, Ddot;   // h: k x 1
  CompiledMatrix y, Jy, Jydot;          // the tracked coordinate: 1 x 1, 1 x n, 1 x n ...
  int trackedJoint = -1;                // ... or y = q_j (then y, Jy, Jydot are not used)
  double trackedY(const Eigen::VectorXd& q) const;
  std::shared_ptr<model::NumericModel> robot;  // the dynamics from the robot (CAS-free, planar or DH) ...
  CompiledMatrix M, c, g;                      // ... or from a given model (compiled)
  Eigen::VectorXd lambdaD;                   // k
};

/// M, c, g at (q, qdot).
void dynamicTerms(const NumericSystem& s, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::MatrixXd& M,
                  Eigen::VectorXd& c, Eigen::VectorXd& g);

/// Newton on [h(q); y(q)] = [0; yd] from `guess` (minimum-norm steps when n > k + 1); nullopt when it does
/// not converge (no configuration reaches yd on the constraint) or [A; J_y] loses rank.
std::optional<Eigen::VectorXd> solveConfiguration(const NumericSystem& s, double yd, const Eigen::VectorXd& guess);

/// Where Newton fails: a q with h(q) = 0 (to 1e-9) at which A = dh/dq vanishes (a squared constraint, h = p^2,
/// has A = 2 p dp/dq = 0 on all of h = 0), found by Levenberg-Marquardt on |h|^2 from the guess; none otherwise.
std::optional<Eigen::VectorXd> degenerateConstraintPoint(const NumericSystem& s, const Eigen::VectorXd& guess);

/// The motion y = y_d(t) on the constraint, followed by Newton continuation: min |det [A; D]| and where.
struct MotionScan {
  double minAbsDet = 0, tMin = 0;  // 0 when det changes sign between two samples (tMin: the later one)
  double lastDet = 0;
  Eigen::VectorXd qMin;
  bool leaves = false;       // no configuration at tFail
  double tFail = 0;
  Eigen::VectorXd qFail;     // the last configuration found
  int samples = 0;
};
MotionScan scanMotion(const NumericSystem& s, const QuinticProfile& p, double duration, const Eigen::VectorXd& q0,
                      int samples);

struct SimulationSpec {
  double duration = 1, dt = 1e-3;
  double absTol = 1e-10, relTol = 1e-10;
  double omega = 20, zeta = 1;   // Baumgarte: hdd + 2 zeta omega hd + omega^2 h = 0
  long maxEvaluations = 4000000;
};

/// Raised when [A; D] is singular along the simulated motion or the evaluation budget is spent.
class SimulationError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct ConstrainedSimulation {
  std::vector<double> t, yd, y, hmax;
  std::vector<Eigen::VectorXd> q, qdot, qdd, tau, lambda, vdotD;
  double maxAbsLambda = 0, maxLambdaError = 0, maxTrackingError = 0, maxConstraintViolation = 0;
  double maxVdotError = 0;       // |D qdd + Ddot qdot - vdot_d|
  double maxQddJump = 0;         // |qdd(t_s+) - qdd(t_s-)| over the switching instants
  std::vector<double> switching;
  long evaluations = 0;
};

/// The closed loop from rest at q0 (on the constraint, y(q0) = y_d(0)), restarted at the switching instants.
ConstrainedSimulation simulate(const NumericSystem& s, const QuinticProfile& p, const Eigen::VectorXd& q0,
                               const SimulationSpec& spec);

/// t, q, qdot, qdd, tau, lambda, y_d, y (17 significant digits).
std::string simulationCsv(const ConstrainedSimulation& sim);

}  // namespace robosolve::constrained
