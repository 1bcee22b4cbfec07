#include "robosolve/problems/task_space/objectives.hpp"

#include <cmath>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/task_space/reading.hpp"

namespace robosolve::tasks {

using core::ex;

namespace {

GiNaC::lst groupBy(const TasksCase& c) {
  return c.robot ? problems::Presenter(*c.robot).groupBy() : GiNaC::lst{};
}

/// The exam form of an expression in q (trigonometric polynomials canonical), else as it is.
ex tidy(const ex& e, const TasksCase& c) {
  try {
    return core::simplifyTrig(e, core::qSymbols(c.dof), groupBy(c));
  } catch (const std::exception&) {
    return e;
  }
}

std::vector<ex> gradientOf(const ex& H, int n) {
  std::vector<ex> g;
  for (int i = 0; i < n; ++i) g.push_back(H.diff(core::q(i)));
  return g;
}

ObjectiveValue jointRange(const ObjectiveSpec& s, const TasksCase& c) {
  const int n = c.dof;
  ex H = 0;
  for (int i = 0; i < n; ++i) {
    const auto k = static_cast<std::size_t>(i);
    if (!s.qMin[k]) continue;
    const ex mid = (!s.qMid.empty() && s.qMid[k]) ? *s.qMid[k] : (*s.qMin[k] + *s.qMax[k]) / 2;
    H += GiNaC::pow((core::q(i) - mid) / (*s.qMax[k] - *s.qMin[k]), 2);
  }
  ObjectiveValue v;
  v.H = H / (2 * n);
  v.grad = gradientOf(v.H, n);
  return v;
}

/// sqrt(det(J J^T)) of the stack; the gradient as (d det/dq_i) / (2 H).
ObjectiveValue manipulability(const ObjectiveSpec& s, const TasksCase& c, const Scheme& requestTask, double tol) {
  const Scheme& stack = s.task ? *s.task : requestTask;
  std::vector<std::vector<ex>> rows;
  for (const auto& name : stack.levels[0])
    for (const auto& t : c.tasks)
      if (t.name == name) {
        const SymbolicJacobian J = symbolicJacobian(c, t);
        for (int r = 0; r < J.rows; ++r)
          rows.emplace_back(J.entries.begin() + r * J.cols, J.entries.begin() + (r + 1) * J.cols);
      }
  const auto m = static_cast<unsigned>(rows.size());
  GiNaC::matrix JJt(m, m);
  for (unsigned i = 0; i < m; ++i)
    for (unsigned j = 0; j < m; ++j) {
      ex e = 0;
      for (int k = 0; k < c.dof; ++k) e += rows[i][static_cast<std::size_t>(k)] * rows[j][static_cast<std::size_t>(k)];
      JJt(i, j) = e;
    }
  const ex det = tidy(JJt.determinant().expand(), c);
  const double detq = evaluate(det, atQ(c), s.path, "det(J J^T)");
  if (detq <= tol * tol)
    throw InputError(s.path, fmt::format("the manipulability gradient is undefined at a singular configuration "
                                         "(det(J J^T) = {:.3g})", std::max(0.0, detq)));
  ObjectiveValue v;
  v.H = GiNaC::sqrt(det);
  for (int i = 0; i < c.dof; ++i) v.grad.push_back(tidy(det.diff(core::q(i)), c) / (2 * v.H));
  return v;
}

ObjectiveValue obstacle(const ObjectiveSpec& s, const TasksCase& c) {
  const model::Robot& robot = *c.robot;
  const model::PlanarVector p = s.at ? model::linkPoint(robot, s.link, *s.at) : model::linkTip(robot, s.link);
  const auto xy = model::components(p, model::linkAngles(robot));
  const auto qs = core::qSymbols(c.dof);
  const ex dx = xy[0].toEx(qs) - s.point[0], dy = xy[1].toEx(qs) - s.point[1];
  const GiNaC::exmap at = atQ(c);
  const double ex_ = evaluate(dx, at, s.path, "the point"), ey = evaluate(dy, at, s.path, "the point");
  const double scale = std::max({1.0, std::fabs(evaluate(s.point[0], at, s.path, "the obstacle")),
                                 std::fabs(evaluate(s.point[1], at, s.path, "the obstacle"))});
  if (std::hypot(ex_, ey) <= 1e-12 * scale)
    throw InputError(s.path, "the robot point coincides with the obstacle point (gradient undefined)");
  ObjectiveValue v;
  const ex d = GiNaC::sqrt(GiNaC::pow(dx, 2) + GiNaC::pow(dy, 2));
  v.H = d - s.radius;
  for (int i = 0; i < c.dof; ++i)  // grad_i = (p - c) . dp/dq_i / |p - c|
    v.grad.push_back(tidy((dx * dx.diff(core::q(i)) + dy * dy.diff(core::q(i))).expand(), c) / d);
  return v;
}

ObjectiveValue potential(const TasksCase& c) {
  // U = -sum m_i gravity^T p_ci, its gradient g(q)
  const model::GravityTerms t = c.dh ? model::GravityTerms::fromDH(*c.dh, *c.dhKin) : model::GravityTerms::fromRobot(*c.robot);
  const problems::Presenter pr = c.dh ? problems::Presenter(c.dof, GiNaC::lst{}) : problems::Presenter(*c.robot);
  ObjectiveValue v;
  v.H = pr.expr(t.U);
  for (const auto& gi : t.g) v.grad.push_back(pr.expr(gi));
  return v;
}

}  // namespace

ObjectiveValue evaluateObjective(const ObjectiveSpec& spec, const TasksCase& c, const Scheme& requestTask, double tol) {
  ObjectiveValue v;
  switch (spec.type) {
    case ObjectiveType::JointRange: v = jointRange(spec, c); break;
    case ObjectiveType::Manipulability: v = manipulability(spec, c, requestTask, tol); break;
    case ObjectiveType::Obstacle: v = obstacle(spec, c); break;
    case ObjectiveType::Potential: v = potential(c); break;
    case ObjectiveType::Expression:
      v.H = spec.H;
      v.grad = gradientOf(spec.H, c.dof);
      break;
  }
  const GiNaC::exmap at = atQ(c);
  const std::string where = spec.type == ObjectiveType::Expression ? spec.path + ".H" : spec.path;
  v.value = evaluate(v.H, at, where, "H");
  v.gradient.resize(c.dof);
  for (int i = 0; i < c.dof; ++i)
    v.gradient[i] = evaluate(v.grad[static_cast<std::size_t>(i)], at, where, fmt::format("dH/dq{}", i + 1));
  return v;
}

}  // namespace robosolve::tasks
