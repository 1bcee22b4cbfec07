#pragma once
// The SVG of a simulated constrained motion: the robot at the start with the constraint line and the
// traced path, and the time plots y_d(t), vdot_d(t) plus lambda(t) and tau(t).
#include <string>

#include "robosolve/problems/constrained/constrained.hpp"
#include "robosolve/problems/constrained/simulate.hpp"

namespace robosolve::constrained {

/// `robot`: the numeric robot for the picture (absent: the time plots only).
std::string motionPlotSvg(const ConstrainedCase& c, const std::optional<model::NumericRobot>& robot, const NumericSystem& s,
                          const ConstrainedSimulation& sim, const std::string& coordinate);

}  // namespace robosolve::constrained
