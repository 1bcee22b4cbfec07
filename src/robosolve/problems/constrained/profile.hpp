#pragma once
// Rest-to-rest quintic profiles of one coordinate y (the seed's cyclic motion from A to B and back):
//   segment p of length Ts (Ts = T/2 for a cycle of period T, the duration for one way), sigma = (t - p Ts)/Ts,
//   y_d = y0 + (y1 - y0)(10 sigma^3 - 15 sigma^4 + 6 sigma^5),
//   y_d' = 30 (y1 - y0)/Ts (sigma^2 - 2 sigma^3 + sigma^4),  y_d'' = 60 (y1 - y0)/Ts^2 (sigma - 3 sigma^2 + 2 sigma^3),
// with (y0, y1) = (from, to) on even segments and (to, from) on odd ones; one way ("quintic") rests at `to`
// after its duration. Velocity and acceleration vanish at every switching instant t = p Ts.
#include <string>
#include <vector>

#include "robosolve/core/expr.hpp"

namespace robosolve::constrained {

struct QuinticProfile {
  bool cycle = true;       // quintic-cycle (period) or one way (duration)
  double from = 0, to = 0;
  double segment = 1;      // Ts: T/2, or the duration
  struct Sample {
    double y = 0, yd = 0, ydd = 0;
  };
  /// The segment containing t (t = p Ts belongs to segment p).
  int segmentAt(double t) const;
  /// y_d and its derivatives at t, evaluated with segment p's polynomial (so both sides of a switch exist).
  Sample at(double t, int p) const;
  Sample at(double t) const { return at(t, segmentAt(t)); }
  /// The switching instants p Ts in (0, duration).
  std::vector<double> switchingTimes(double duration) const;
};

/// The seed's piecewise formulas of y_d(t) and vdot_d(t) = y_d''(t), one line per segment, in the case's own
/// expressions (`from`, `to`, `time` = the period T or the duration); `name` is the coordinate ("p_y,d"), `accelerationName` its
/// second derivative's ("vdot_d" when vdot_d = y_d'').
struct ProfileFormulas {
  std::vector<std::string> position, acceleration;
};
ProfileFormulas profileFormulas(bool cycle, const core::ex& from, const core::ex& to, const core::ex& time,
                                const std::string& name, const std::string& accelerationName);

}  // namespace robosolve::constrained
