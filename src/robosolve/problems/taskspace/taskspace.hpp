#pragma once
// `taskspace`: Cartesian dynamics of a point of a planar chain (docs/taskspace.md):
//   M_p = (J M^-1 J^T)^-1 (= J^-T M J^-1 for a square J), its eigen-directions;
//   qdd = M^-1 (tau + J^T F - c - g),  p_dd = J qdd + J_dot qdot;
//   the Cartesian feedback linearization a = pddot_d + K_D (pdot_d - J qdot) + K_P (p_d - p),
//   tau = M J^-1 (a - J_dot qdot) + c + g, giving e_dd + K_D e_d + K_P e = 0 (e = p_d - p).
#include <optional>
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/cartesian/point.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::taskspace {

using core::ex;

struct Acceleration {
  std::vector<ex> tau;    // n entries (0 when not given)
  std::vector<ex> force;  // m entries, at the point (0 when not given)
  bool hasTau = false, hasForce = false, atRest = false;
};

struct Control {
  std::vector<ex> kp, kd;              // m diagonal gains
  std::vector<ex> pd, pdotd, pddotd;   // desired motion (pd: the symbols pd1..pdm by default)
};

struct TaskspaceCase {
  io::CaseCommon common;
  cartesian::Source source;
  cartesian::PointSpec point;
  std::optional<Acceleration> acceleration;
  std::optional<Control> control;
};

struct TaskspaceOptions {
  bool steps = false;
};

const io::Table& caseTable();
TaskspaceCase readTaskspaceCase(const io::Node& root);
problems::Solution solveTaskspace(const TaskspaceCase& c, const TaskspaceOptions& opt);

problems::Kind& kind();

}  // namespace robosolve::taskspace
