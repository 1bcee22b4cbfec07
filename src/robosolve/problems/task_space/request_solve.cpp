// Solving one redundancy request (docs/redundancy.md, sections 2.3-2.5, 3.2, 3.3).
#include <algorithm>
#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/dh_numeric.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/task_space/reading.hpp"
#include "robosolve/problems/task_space/redundancy_report.hpp"

namespace robosolve::tasks {

namespace {

// A DH robot's M, c, g at (q, qdot) by its CAS-free Newton-Euler model.
std::optional<Dynamics> dhDynamics(const TasksCase& c, const Eigen::VectorXd& qdot) {
  for (const auto& r : c.dh->rows)
    if (!r.m) return std::nullopt;
  auto nr = io::numericDHRobot(*c.dh, c.common.values);
  if (!nr) throw InputError("robot", "the dynamic model needs a value for every parameter of the robot (give it in \"values\")");
  Dynamics d;
  d.M = model::inertiaMatrix(*nr, c.q);
  d.c = model::coriolisVector(*nr, c.q, qdot.size() == c.q.size() ? qdot : Eigen::VectorXd::Zero(c.dof));
  d.g = model::gravityVector(*nr, c.q);
  return d;
}

// A given model's M, c (Christoffel), g at (q, qdot) from its expressions.
std::optional<Dynamics> givenDynamics(const TasksCase& c, const Eigen::VectorXd& qdot) {
  const model::DynamicModel m = model::DynamicModel::fromGiven(c.given->M, c.given->prismatic, c.given->g);
  io::CaseCommon at = c.common;
  at.q = std::vector<core::ex>(c.q.data(), c.q.data() + c.q.size());
  at.qdot = qdot.size() == c.q.size() ? std::vector<core::ex>(qdot.data(), qdot.data() + qdot.size())
                                      : std::vector<core::ex>(static_cast<std::size_t>(c.dof), core::ex(0));
  const problems::Evaluator ev(at, c.dof);
  auto M = ev.matrix(m.M);
  auto cv = ev.vector(m.terms.c);
  auto g = ev.vector(m.terms.g);
  if (!M || !cv || !g) throw InputError("model", "the dynamic model needs a value for every parameter of M and g (give it in \"values\")");
  return Dynamics{*M, *cv, *g};
}

}  // namespace

std::optional<Dynamics> numericDynamics(const TasksCase& c, const Eigen::VectorXd& qdot) {
  if (c.dh) return dhDynamics(c, qdot);
  if (c.given) return givenDynamics(c, qdot);
  if (!c.robot) return std::nullopt;
  for (const auto& j : c.robot->joints)
    if (!j.m) return std::nullopt;
  auto nr = io::numericRobot(*c.robot, c.common.values);
  if (!nr) throw InputError("robot", "the dynamic model needs a value for every parameter of the robot (give it in \"values\")");
  model::NumericWorkspace ws(*nr);
  Dynamics d;
  model::inertiaMatrix(*nr, c.q, ws, d.M);
  model::coriolisVector(*nr, c.q, qdot.size() == c.q.size() ? qdot : Eigen::VectorXd::Zero(c.dof), ws, d.c);
  model::gravityVector(*nr, c.q, ws, d.g);
  return d;
}

namespace {

struct Primary {
  Eigen::MatrixXd J;
  Eigen::VectorXd t, h;
};

Primary stackOf(const Scheme& s, const LevelContext& ctx) {
  std::vector<std::size_t> idx;
  Eigen::Index rows = 0;
  for (const auto& name : s.levels[0])
    for (std::size_t i = 0; i < ctx.tasks.size(); ++i)
      if (ctx.tasks[i].name == name) idx.push_back(i), rows += ctx.tasks[i].J.rows();
  const Eigen::Index n = ctx.c->dof;
  Primary p{Eigen::MatrixXd(rows, n), Eigen::VectorXd(rows), Eigen::VectorXd::Zero(rows)};
  Eigen::Index r = 0;
  for (std::size_t i : idx) {
    const Task& t = ctx.tasks[i];
    p.J.middleRows(r, t.J.rows()) = t.J;
    p.t.segment(r, t.v.size()) = t.v;
    if (!ctx.drift.empty()) p.h.segment(r, t.v.size()) = ctx.drift[i];
    r += t.J.rows();
  }
  return p;
}

// Both uses (the weight W = M and M^-1 of a torque objective) need M(q) positive definite.
const Dynamics& needDynamics(const LevelContext& ctx, const std::string& where) {
  if (!ctx.dyn) throw InputError(where, "needs the robot's masses (every joint needs \"m\")");
  const core::Definiteness d = core::definiteness(ctx.dyn->M);
  if (!d.positive) {
    if (d.smallest > 0 && std::isfinite(d.scale))  // positive definite, but not in double precision (m = 1e20 beside 1)
      throw InputError(where, fmt::format("needs M(q) positive definite, but at q its eigenvalues span {:.4g} to {:.4g}, more than "
                                          "double precision resolves (at most 1e12 apart): rescale the masses",
                                          d.smallest, d.largest));
    throw InputError(where, fmt::format("needs M(q) positive definite, but at q it has the eigenvalue {:.4g} (a link without "
                                        "mass or inertia: give the robot's m and I)",
                                        d.smallest));
  }
  return *ctx.dyn;
}

/// The preferred command x0 = (+-alpha grad H) + vector (- Kv qdot).
Eigen::VectorXd preferred(const Request& r, const LevelContext& ctx, RequestResult& out) {
  const TasksCase& c = *ctx.c;
  Eigen::VectorXd x0 = Eigen::VectorXd::Zero(c.dof);
  if (!r.null) return x0;
  const NullSpec& ns = *r.null;
  if (ns.objective) {
    out.objective = evaluateObjective(*ns.objective, c, r.task, out.tol);
    x0 += (ns.maximize ? ns.step : -ns.step) * out.objective->gradient;
  }
  if (ns.vector) {
    GiNaC::exmap at = atQ(c);
    if (ctx.level == Level::Acceleration)
      for (int i = 0; i < c.dof; ++i) at[core::dq(i)] = ctx.qdot[i];
    for (int i = 0; i < c.dof; ++i)
      x0[i] += evaluate(c.common.values.subs((*ns.vector)[static_cast<std::size_t>(i)]), at,
                        fmt::format("{}.vector[{}]", ns.path, i), "the entry");
  }
  if (ns.Kv) x0 -= *ns.Kv * ctx.qdot;
  return x0;
}

/// tol = 1e-9 max(1, sigma_max of J W^-1/2 and of every task Jacobian), or the case's "tolerance".
double requestTolerance(const LevelContext& ctx, const Eigen::MatrixXd& J, const std::optional<Eigen::MatrixXd>& W) {
  if (ctx.c->options.tolerance) return *ctx.c->options.tolerance;
  double smax = core::largestSingularValue(W ? Eigen::MatrixXd(J * core::inverseSquareRoot(*W)) : J);
  for (const auto& t : ctx.tasks) smax = std::max(smax, core::largestSingularValue(t.J));
  return core::defaultRankTolerance(smax);
}

std::string jointList(const std::vector<int>& joints) {
  std::vector<std::string> s;
  for (int j : joints) s.push_back(std::to_string(j + 1));
  return "[" + core::join(s, ", ") + "]";
}

void solveRg(const Request& r, const Primary& p, const Eigen::VectorXd& x0, RequestResult& out) {
  const int m = static_cast<int>(p.J.rows());
  if (core::numericalRank(p.J, out.tol) < m) throw InputError(r.path + ".task", "RG needs a full-row-rank task Jacobian");
  const std::vector<int> a = r.split ? *r.split : automaticSplit(p.J);
  Eigen::MatrixXd Ja(m, m);
  for (int k = 0; k < m; ++k) Ja.col(k) = p.J.col(a[static_cast<std::size_t>(k)]);
  const Eigen::VectorXd sv = core::pseudoInverse(Ja, out.tol).singularValues;
  if (sv.size() == 0 || sv[sv.size() - 1] <= out.tol)
    throw InputError(r.path + ".split", fmt::format("J_a (joints {}) is singular", jointList(a)));
  out.rg = reducedGradient(p.J, p.t, x0, a);
  out.x = out.rg->x;
  out.xTask = out.rg->xTask;
  out.xNull = out.rg->xNull;
  if (out.objective)
    out.reducedGradient = Eigen::VectorXd(out.rg->F.transpose() * splitOrder(out.objective->gradient, out.rg->a, out.rg->b));
}

/// The acceleration problem of a torque objective: W = M^2, M or I and qddot0 = -M^-1 (c + g).
void torqueProblem(const Request& r, const LevelContext& ctx, Eigen::MatrixXd& W, Eigen::VectorXd& x0) {
  const Dynamics& d = needDynamics(ctx, r.path + ".minimize");
  const Eigen::LLT<Eigen::MatrixXd> llt(d.M);
  x0 = -llt.solve(d.c + d.g);
  const Eigen::Index n = d.M.rows();
  W = r.minimize == Minimize::Torque ? Eigen::MatrixXd(d.M * d.M)
      : r.minimize == Minimize::TorqueMinv ? d.M
                                           : Eigen::MatrixXd::Identity(n, n);
}

}  // namespace

std::optional<Bounds> effectiveBounds(const Request& r, const LevelContext& ctx) {
  if (!r.hasBounds()) return std::nullopt;
  const TasksCase& c = *ctx.c;
  const Eigen::Index n = c.dof;
  const double inf = std::numeric_limits<double>::infinity();
  Bounds b{Eigen::VectorXd::Constant(n, -inf), Eigen::VectorXd::Constant(n, inf)};
  auto meet = [&](const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    b.lo = b.lo.cwiseMax(lo);
    b.hi = b.hi.cwiseMin(hi);
  };
  auto pair = [&](const std::optional<Eigen::VectorXd>& mn, const std::optional<Eigen::VectorXd>& mx) {
    const Eigen::VectorXd hi = mx ? *mx : Eigen::VectorXd::Constant(n, inf);
    const Eigen::VectorXd lo = mn ? *mn : Eigen::VectorXd(-hi);
    return std::make_pair(lo, hi);
  };
  if (r.xMin || r.xMax) {
    auto [lo, hi] = pair(r.xMin, r.xMax);
    meet(lo, hi);
  }
  const double T = r.sampleTime.value_or(1);
  if (ctx.level == Level::Acceleration && (r.qdotMin || r.qdotMax)) {
    auto [lo, hi] = pair(r.qdotMin, r.qdotMax);
    meet((lo - ctx.qdot) / T, (hi - ctx.qdot) / T);
  }
  if (r.qMin || r.qMax) {
    const Eigen::VectorXd lo = r.qMin ? *r.qMin : Eigen::VectorXd::Constant(n, -inf);
    const Eigen::VectorXd hi = r.qMax ? *r.qMax : Eigen::VectorXd::Constant(n, inf);
    if (ctx.level == Level::Velocity)
      meet((lo - c.q) / T, (hi - c.q) / T);
    else
      meet(2 * (lo - c.q - ctx.qdot * T) / (T * T), 2 * (hi - c.q - ctx.qdot * T) / (T * T));
  }
  for (Eigen::Index i = 0; i < n; ++i)
    if (b.lo[i] > b.hi[i])
      throw InputError(r.path, fmt::format("the effective bounds of joint {} are empty ({} > {})", i + 1, b.lo[i], b.hi[i]));
  return b;
}

RequestResult solveRequest(const Request& r, const LevelContext& ctx) {
  const TasksCase& c = *ctx.c;
  const Primary p = stackOf(r.task, ctx);
  RequestResult out;
  out.J = p.J, out.t = p.t, out.h = p.h;
  std::optional<Eigen::MatrixXd> W = r.weights;
  if (r.massWeights) W = needDynamics(ctx, r.path + ".weights").M;
  Eigen::VectorXd x0;
  const bool torque = ctx.level == Level::Acceleration && r.minimize != Minimize::Qddot;
  if (torque) {
    Eigen::MatrixXd Wt;
    torqueProblem(r, ctx, Wt, x0);
    W = Wt;
  }
  out.tol = requestTolerance(ctx, p.J, W);
  if (!torque) x0 = preferred(r, ctx, out);
  out.bounds = effectiveBounds(r, ctx);

  if (r.method == Method::Pg || r.method == Method::Pinv) {
    const ProjectedGradient pg = projectedGradient(p.J, p.t - p.h, x0, W, r.damping, out.tol);
    out.x = pg.x;
    if (!torque) {
      out.xTask = pg.xTask, out.xNull = pg.xNull, out.x0 = x0, out.P = pg.P, out.rank = pg.rank;
      if (W && !W->isIdentity(0)) out.W = W;
    }
    if (out.bounds) {  // task scaling (velocity level only: bounds with pinv are refused when reading)
      const TaskScaling s = taskScaling(pg.xTask, pg.xNull, *out.bounds, boundsEpsilon(*out.bounds));
      out.scale = s.scale, out.feasible = s.feasible;
      out.x = s.scale * pg.xTask + pg.xNull;
    }
  } else if (r.method == Method::Rg) {
    out.x0 = x0;
    solveRg(r, p, x0, out);
  } else {
    out.sns = saturationInNullSpace(p.J, p.t, p.h, *out.bounds, out.tol);
    out.x = out.sns->x, out.scale = out.sns->scale, out.feasible = out.sns->feasible;
  }
  if (!out.x.allFinite()) throw InputError(r.path, "the solution is not finite (overflow)");
  if (ctx.dyn && ctx.level == Level::Acceleration) out.tau = Eigen::VectorXd(ctx.dyn->M * out.x + ctx.dyn->c + ctx.dyn->g);
  for (std::size_t i = 0; i < ctx.tasks.size(); ++i) {
    Eigen::VectorXd e = ctx.tasks[i].v - ctx.tasks[i].J * out.x;
    if (!ctx.drift.empty()) e -= ctx.drift[i];
    out.errors[ctx.tasks[i].name] = e;
  }
  (void)c;
  return out;
}

}  // namespace robosolve::tasks
