// The task Jacobians of a case: symbolic from the robot (planar or DH) or given, and their numbers at q.
#include "robosolve/problems/task_space/reading.hpp"


#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <stdexcept>

#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/robot_picture.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/task_space/reading.hpp"
#include "robosolve/problems/task_space/redundancy_report.hpp"

namespace robosolve::tasks {

using core::ex;
using io::Item;
using io::Node;
using io::Value;

GiNaC::exmap atQ(const TasksCase& c) {
  GiNaC::exmap m = c.common.values.map;
  for (int i = 0; i < c.dof; ++i) m[core::q(i)] = c.common.values.subs((*c.common.q)[static_cast<std::size_t>(i)]);
  return m;
}

double evaluate(const ex& e, const GiNaC::exmap& at, const std::string& where, const std::string& what) {
  ex v;
  double x = 0;
  bool ok = false;
  try {  // GiNaC throws on 1/0, log(0), ... once q is substituted
    v = e.subs(at, GiNaC::subs_options::no_pattern);
    ok = core::toDouble(v, x);
  } catch (const std::exception& err) {
    throw InputError(where, fmt::format("{} cannot be evaluated at q: {}", what, err.what()));
  }
  if (ok && !std::isfinite(x)) throw InputError(where, fmt::format("{} is not finite at q", what));
  if (ok) return x;
  std::string missing = symbolList(v);
  throw InputError(where, what + " is not a number at q" +
                              (missing.empty() ? "" : ": no value for " + missing + " (give it in \"values\")"));
}

Eigen::MatrixXd numericJacobianAt(const TaskSpec& task, const SymbolicJacobian& J, const GiNaC::exmap& at) {
  Eigen::MatrixXd out(J.rows, J.cols);
  for (int i = 0; i < J.rows; ++i)
    for (int j = 0; j < J.cols; ++j) {
      const bool expl = task.kind == TaskKind::Explicit;
      std::string where = expl ? fmt::format("{}.J[{}][{}]", task.path, i, j) : task.path;
      std::string what = expl ? "the entry" : "J_" + task.name;
      out(i, j) = evaluate(J.entries[static_cast<std::size_t>(i * J.cols + j)], at, where, what);
    }
  return out;
}


// --------------------------------------------------------------------------------------- Jacobians
SymbolicJacobian symbolicJacobian(const TasksCase& c, const TaskSpec& task) {
  SymbolicJacobian out;
  const int n = c.dof;
  out.cols = n;
  if (task.kind == TaskKind::Explicit) {
    out.rows = static_cast<int>(task.J.size());
    for (const auto& row : task.J) out.entries.insert(out.entries.end(), row.begin(), row.end());
    return out;
  }
  if (c.dh) {
    const model::PointJacobian P = model::pointJacobian(*c.dhKin, task.link + 1, task.atPoint.value_or(model::Vector3{0, 0, 0}));
    core::TrigMatrix J = task.kind == TaskKind::Angular ? P.Jw : P.Jv;
    if (task.axis) {
      core::TrigMatrix row(1, n, n);
      for (int j = 0; j < n; ++j) row(0, j) = J(*task.axis, j);
      J = std::move(row);
    }
    out.rows = J.rows;
    const auto qs = core::qSymbols(n);
    for (const auto& p : J.data) out.entries.push_back(p.toEx(qs));
    out.trig = std::move(J);
    return out;
  }
  if (!c.robot) throw InputError(task.path, "a link task needs the case's \"robot\"");
  const model::Robot& robot = *c.robot;
  const auto angles = model::linkAngles(robot);
  core::TrigMatrix J;
  if (task.kind == TaskKind::Distance) {  // J_rho = (p - p_t)^T J_p / rho: a square root, not a trigonometric polynomial
    const model::PlanarVector p = task.at ? model::linkPoint(robot, task.link, *task.at) : model::linkTip(robot, task.link);
    const core::TrigMatrix Jp = model::pointJacobian(p, angles);
    const auto xy = model::components(p, angles);
    const auto qs = core::qSymbols(n);
    // numerator and rho^2 in canonical form (products turned into sums: the squares of the link terms collapse)
    const core::TrigPoly dx = xy[0] - core::TrigPoly::constant(n, task.target[0]),
                         dy = xy[1] - core::TrigPoly::constant(n, task.target[1]);
    const ex rho = GiNaC::sqrt((dx * dx + dy * dy).toEx(qs));
    out.rows = 1;
    for (int j = 0; j < n; ++j) out.entries.push_back((dx * Jp(0, j) + dy * Jp(1, j)).toEx(qs) / rho);
    return out;
  }
  if (task.kind == TaskKind::LinkPoint) {
    model::PlanarVector p = task.at ? model::linkPoint(robot, task.link, *task.at) : model::linkTip(robot, task.link);
    J = model::pointJacobian(p, angles);
    if (task.axis) {  // one row of the point Jacobian
      core::TrigMatrix row(1, n, n);
      for (int j = 0; j < n; ++j) row(0, j) = J(*task.axis, j);
      J = std::move(row);
    }
  } else {
    J = core::TrigMatrix(1, n, n);
    for (int j = 0; j < n; ++j) J(0, j) = core::TrigPoly::constant(n, angles[static_cast<std::size_t>(task.link)].coeffs[j]);
  }
  out.rows = J.rows;
  const auto qs = core::qSymbols(n);
  for (const auto& p : J.data) out.entries.push_back(p.toEx(qs));
  out.trig = std::move(J);
  return out;
}

Eigen::MatrixXd numericJacobian(const TasksCase& c, const TaskSpec& task, const SymbolicJacobian& J) {
  return numericJacobianAt(task, J, atQ(c));
}

std::vector<Task> numericTasks(const TasksCase& c) {
  const GiNaC::exmap at = atQ(c);
  std::vector<Task> out;
  for (const auto& t : c.tasks) out.push_back({t.name, numericJacobianAt(t, symbolicJacobian(c, t), at), t.v});
  return out;
}

std::optional<model::NumericRobot> numericOnlyRobot(const TasksCase& c) {
  if (!c.robot || c.dof <= core::kSymbolicJoints) return std::nullopt;
  auto nr = io::numericRobot(*c.robot, c.common.values);
  if (!nr) throw InputError("robot.joints", model::tooManySymbolicJointsMessage(c.dof, io::missingRobotValues(*c.robot, c.common.values)));
  return nr;
}


Eigen::MatrixXd numericLinkJacobian(const TasksCase& c, const model::NumericRobot& nr, const TaskSpec& t) {
  if (t.kind == TaskKind::LinkAngle) return model::linkAngleJacobian(nr, t.link);
  double along = nr.joints[static_cast<size_t>(t.link)].l;
  if (t.at) {
    auto x = io::number(*t.at, c.common.values);
    if (!x) throw InputError(t.path + ".at", "expected a number (numeric Jacobians above " + std::to_string(core::kSymbolicJoints) + " joints)");
    along = *x;
  }
  Eigen::MatrixXd J = model::pointJacobian(nr, c.q, t.link, along);
  if (t.kind == TaskKind::Distance) {
    const Eigen::Vector2d p = model::linkPoint(nr, c.q, t.link, along);
    Eigen::Vector2d target;
    for (int i = 0; i < 2; ++i) {
      auto x = io::number(t.target[static_cast<std::size_t>(i)], c.common.values);
      if (!x) throw InputError(t.path + ".distance_to", "expected numbers");
      target[i] = *x;
    }
    const double rho = (p - target).norm();
    if (!(rho > 0)) throw InputError(t.path + ".distance_to", "the point is at the target: the distance has no gradient there");
    return (p - target).transpose() * J / rho;
  }
  if (t.axis) return J.row(*t.axis);
  return J;
}

}  // namespace robosolve::tasks
