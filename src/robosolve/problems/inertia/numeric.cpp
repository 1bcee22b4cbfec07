#include "robosolve/problems/inertia/numeric.hpp"

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::inertia {

using io::Item;
using io::Value;

std::string numericOnlyNote(int n) {
  return fmt::format("{} joints: symbolic results are given up to {} joints; every parameter has a number, so "
                     "the results are numeric only (M, T, c, g at q by the numeric path). For formulas, solve a "
                     "chain of at most {} joints (docs/inertia.md, Limits)",
                     n, core::kSymbolicJoints, core::kSymbolicJoints);
}

namespace {

Eigen::VectorXd jointNumbers(const InertiaCase& c, const std::optional<std::vector<core::ex>>& v, const char* key,
                             const char* why) {
  if (!v) throw InputError(key, fmt::format("missing field: {} (numeric results only above {} joints)", why, core::kSymbolicJoints));
  auto x = io::numbers(*v, c.common.values);
  if (!x) throw InputError(key, fmt::format("expected numbers: {} (numeric results only above {} joints)", why, core::kSymbolicJoints));
  return *x;
}

}  // namespace

io::Report solveNumericOnly(const InertiaCase& c, const model::NumericRobot& nr, bool dynamics) {
  const int n = nr.dof();
  io::Report rep = problems::newReport("inertia", c.common);
  problems::addRobotNotes(rep, c.robot);
  rep.notes.push_back(numericOnlyNote(n));
  const Eigen::VectorXd q = jointNumbers(c, c.common.q, "q", "M is evaluated at q");
  model::NumericWorkspace ws(nr);
  Eigen::MatrixXd M;
  model::inertiaMatrix(nr, q, ws, M);
  rep.add("Inertia matrix", Item{"/M", "M(q) at q", Value::numberMatrix(M, true), true, ""});
  const bool hasQdot = c.common.qdot.has_value();
  if (hasQdot) {
    const Eigen::VectorXd qdot = jointNumbers(c, c.common.qdot, "qdot", "T and c are evaluated at qdot");
    rep.add("Kinetic energy", Item{"/kinetic_energy/total", "T at (q, qdot)", Value::number(0.5 * qdot.dot(M * qdot)),
                                   true, "T = 1/2 qdot^T M(q) qdot"});
    if (dynamics) {
      Eigen::VectorXd cv;
      model::coriolisVector(nr, q, qdot, ws, cv);
      rep.add("Dynamic model", Item{"/c", "c at (q, qdot)", Value::numberVector(cv), true, ""});
    }
  }
  if (dynamics) {
    Eigen::VectorXd g;
    model::gravityVector(nr, q, ws, g);
    rep.add("Dynamic model", Item{"/g", "g at q", Value::numberVector(g), true,
                                  c.robot.gravity ? "g = (dU/dq)^T" : "no gravity: g = 0"});
    if (!hasQdot) rep.section("Dynamic model").notes.push_back("c needs qdot (not given)");
    if (c.qddot) {  // the reader asks for qdot with qddot
      const Eigen::VectorXd qdot = jointNumbers(c, c.common.qdot, "qdot", "tau is evaluated at qdot");
      const Eigen::VectorXd qdd = jointNumbers(c, c.qddot, "qddot", "tau is evaluated at qddot");
      Eigen::VectorXd cv;
      model::coriolisVector(nr, q, qdot, ws, cv);
      rep.add("Joint torques at the state", Item{"/tau", "tau at (q, qdot, qddot)", Value::numberVector(M * qdd + cv + g),
                                                 true, "tau = M qddot + c + g"});
    }
  }
  return rep;
}

}  // namespace robosolve::inertia
