#pragma once
// The gains of the control laws: a scalar (times I), a list (diagonal) or an n x n matrix; or, for a prescribed
// transient, from the poles of each joint's error dynamics (s - p1)(s - p2) = s^2 + Kd_i s + Kp_i:
//   Kp_i = p1 p2, Kd_i = -(p1 + p2);   or from omega and zeta: Kp_i = omega_i^2, Kd_i = 2 zeta_i omega_i.
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/control/control.hpp"

namespace robosolve::control {

/// "kp": a scalar, n entries or an n x n matrix; InputError "expected a scalar, 2 entries or a 2 x 2 matrix" otherwise.
Gain readGain(const io::Node& node, int n);
/// The gains of fbl (kp + kd, poles, or omega + zeta), lyapunov (kp, kd) and slotine_li (kd with lambda or kp).
TrackingGains readTrackingGains(const io::Node& root, Law law, int n, const core::Values& values);
/// InputError naming `path` when the gain matrix is singular, symbolically or with the case's values (`why` it is inverted).
void requireInvertible(const Gain& k, const core::Values& values, const std::string& path, const char* why);
/// Kd^-1 Kp (a diagonal ratio, or the matrix inverse).
Gain inverseTimes(const Gain& kd, const Gain& kp);

}  // namespace robosolve::control
