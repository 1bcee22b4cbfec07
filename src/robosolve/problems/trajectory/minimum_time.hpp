#pragma once
// Rest-to-rest minimum time of one moving joint (or dynamically decoupled ones), the others held
// (section 6). Along the motion tau_i = m_ik a + kappa_ik v^2 + g_i (m_ik = M_ik, kappa_ik = Gamma_ikk),
// with constant coefficients each torque bound is an acceleration interval or a velocity bound, and
//   v_p = sqrt(2 D a1 a2/(a1 + a2));  v_p <= V: T = sqrt(2 D (a1 + a2)/(a1 a2)), t_switch = v_p/a1
//   else T = D/V + V/(2 a1) + V/(2 a2), t_switch = V/a1, t_dec_start = T - V/a2.
#include <optional>
#include <string>
#include <vector>

#include "robosolve/problems/trajectory/evaluate.hpp"
#include "robosolve/problems/trajectory/scaling.hpp"

namespace robosolve::trajectory {

/// The bounds as written (tauMin already -tauMax where defaulted).
struct SymbolicBounds {
  std::vector<std::optional<ex>> tauMax, tauMin, qdotMax, qddotMax;
};

struct MinimumTimeSpec {
  std::vector<ex> qi, qf;
  std::optional<std::vector<int>> limiting;  // 0-based
};

struct JointOptimum {
  int joint = 0;  // 0-based
  double T = 0, tSwitch = 0, tDecStart = 0, tCoast = 0, aAcc = 0, aDec = 0, vPeak = 0, aLo = 0, aHi = 0;
  std::optional<double> vBound;
  std::string accBy, decBy, vBy;  // vBy empty without coast
  bool coast = false;
  ex Ts, tSwitchS, tDecStartS, aAccS, aDecS, vPeakS;  // in the case's symbols
};

struct MinimumTimeResult {
  double T = 0;
  ex Ts;
  std::vector<JointOptimum> joints;
  std::vector<int> held, limiting;  // 0-based
  Motion motion;                     // the optimal motion (numbers), for its inverse dynamics
};

/// Throws InputError("minimum_time"...) for the cases section 6 does not solve.
MinimumTimeResult minimumTime(const MinimumTimeSpec& spec, const SymbolicModel& model, const NumericModel& nm,
                              const SymbolicBounds& sb, const Bounds& bounds, const core::Values& values);

}  // namespace robosolve::trajectory
