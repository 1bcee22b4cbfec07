#pragma once
// `inertia` beyond core::kSymbolicJoints joints, every parameter a number: M(q), T, c(q, qdot), g(q) at the
// case's (q, qdot) by the Eigen path (model/numeric_dynamics), no CAS, in milliseconds at 50 joints.
// The JSON keys are those of the symbolic path under "numeric" (/M, /kinetic_energy/total, /c, /g).
#include "robosolve/io/report.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/inertia/inertia.hpp"

namespace robosolve::inertia {

/// The numeric-only report. Needs q (and qdot for T and c): a missing one is an InputError naming it.
io::Report solveNumericOnly(const InertiaCase& c, const model::NumericRobot& nr, bool dynamics);

/// "symbolic results are given up to 10 joints: ..." (the note of the numeric-only report).
std::string numericOnlyNote(int n);

}  // namespace robosolve::inertia
