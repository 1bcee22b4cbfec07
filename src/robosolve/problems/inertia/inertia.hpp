#pragma once
// `inertia`: M(q) of a planar chain, kinetic energy per link, the DH <-> absolute change of
// coordinates, and (with dynamics) c(q, qdot), S(q, qdot) and g(q).
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::inertia {

struct InertiaCase {
  io::CaseCommon common;
  model::Robot robot;
  bool dynamics = false;
};

struct InertiaOptions {
  bool dynamics = false;  // also c, S, g (or the case's "dynamics": true)
  bool steps = false;     // the derivation: p_ci, v_ci, omega_i, T_i per link
};

InertiaCase readInertiaCase(const io::Node& root);
io::Report solveInertia(const InertiaCase& c, const InertiaOptions& opt);

}  // namespace robosolve::inertia
