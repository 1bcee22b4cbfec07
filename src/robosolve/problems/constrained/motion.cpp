// The motion with numbers: the start on the constraint, the scan of det [A; D] along the trajectory, and the
// closed-loop simulation section.
#include "robosolve/problems/constrained/parts.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"

namespace robosolve::constrained {

using core::columnMatrix;

using core::TrigMatrix;
using io::Item;
using io::Value;

namespace {

// The names a numeric evaluation still misses.
std::string missingSymbols(const std::vector<const TrigMatrix*>& ms, const core::Values& values) {
  std::vector<std::string> names;
  for (const TrigMatrix* m : ms)
    for (const auto& p : m->data)
      for (const auto& [k, coeff] : p.terms())
        for (const auto& s : core::freeSymbols(values.subs(coeff)))
          if (!core::isJointVariable(s.get_name())) names.push_back(s.get_name());
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return core::join(names, ", ");
}

NumericSystem numericSystem(const ConstrainedCase& c, const ConstrainedModel& m, const Tracked& t, const core::Values& values,
                            const std::string& where) {
  NumericSystem s;
  s.n = m.n;
  s.k = m.k;
  const TrigMatrix H = columnMatrix(m.h);
  TrigMatrix y = t.y ? columnMatrix({*t.y}) : TrigMatrix(1, 1, m.n);
  std::vector<const TrigMatrix*> all = {&H, &m.A, &m.Adot, &m.D, &m.Ddot, &y, &t.Jy, &t.Jydot};
  const TrigMatrix cm = columnMatrix(m.c), gm = columnMatrix(m.g);
  if (c.given) all.insert(all.end(), {&m.M, &cm, &gm});
  auto need = [&](std::optional<CompiledMatrix> x) {
    if (!x) throw InputError(where, "the motion needs a value for every parameter (missing: " + missingSymbols(all, values) + ")");
    return *x;
  };
  s.h = need(compile(H, values));
  s.A = need(compile(m.A, values));
  s.Adot = need(compile(m.Adot, values));
  s.D = need(compile(m.D, values));
  s.Ddot = need(compile(m.Ddot, values));
  s.y = need(compile(y, values));
  s.Jy = need(compile(t.Jy, values));
  s.Jydot = need(compile(t.Jydot, values));
  s.trackedJoint = t.joint;
  if (c.given) {
    s.M = need(compile(m.M, values));
    s.c = need(compile(cm, values));
    s.g = need(compile(gm, values));
  } else {
    if (c.dh) {
      if (auto r = io::numericDHRobot(*c.dh, values)) s.robot = std::make_shared<model::DHNumericModel>(std::move(*r));
    } else if (auto r = io::numericRobot(*c.robot, values)) {
      s.robot = std::make_shared<model::PlanarNumericModel>(std::move(*r));
    }
    if (!s.robot) throw InputError(where, "the simulation needs a value for every robot parameter");
  }
  auto l = io::numbers(c.lambdaD, values);
  if (!l) throw InputError("lambda_d", "the simulation needs numbers for lambda_d");
  for (int i = 0; i < l->size(); ++i)  // a force beyond 1e9 N swamps the dynamics in double precision
    if (!(std::fabs((*l)[i]) <= 1e9))
      throw InputError(l->size() == 1 ? std::string("lambda_d") : fmt::format("lambda_d[{}]", i),
                       fmt::format("expected |lambda_d| <= 1e9 N for the simulation, got {:.3g}", (*l)[i]));
  s.lambdaD = *l;
  return s;
}

double numberOf(const ex& e, const core::Values& values, const std::string& path, const std::string& what) {
  auto x = io::number(e, values);
  if (!x || !std::isfinite(*x)) throw InputError(path, what + " needs a number (give the values)");
  return *x;
}

QuinticProfile numericProfile(const TrajectorySpec& t, const core::Values& values) {
  QuinticProfile p;
  p.cycle = t.cycle;
  p.from = numberOf(t.from, values, t.path + ".from", "the trajectory");
  p.to = numberOf(t.to, values, t.path + ".to", "the trajectory");
  const double T = numberOf(t.time, values, t.path + (t.cycle ? ".period" : ".duration"), "the trajectory");
  if (!(T > 0)) throw InputError(t.path + (t.cycle ? ".period" : ".duration"), "must be positive");
  io::requireDurationRange(T, t.path + (t.cycle ? ".period" : ".duration"), " (with the simulation's values)");
  for (const auto& [x, key] : {std::pair{p.from, ".from"}, {p.to, ".to"}})
    if (!(std::fabs(x) <= 1e6)) throw InputError(t.path + key, fmt::format("expected |x| <= 1e6, got {:g}", x));
  p.segment = t.cycle ? T / 2 : T;
  return p;
}

Eigen::VectorXd startGuess(const ConstrainedCase& c, const core::Values& values) {
  const std::optional<std::vector<ex>>& g = c.simulate && c.simulate->q0 ? c.simulate->q0 : c.common.q;
  const std::string path = c.simulate && c.simulate->q0 ? c.simulate->path + ".q0" : "q";
  if (!g) throw InputError("simulate.q0", "missing field: the motion starts from Newton's method on h(q) = 0, y(q) = from, "
                                           "which needs a guess (\"simulate.q0\" or \"q\")");
  auto x = io::numbers(*g, values);
  if (!x) throw InputError(path, "the starting guess needs numbers");
  return *x;
}

std::string qText(const Eigen::VectorXd& q) { return "q = " + problems::formatVector(q); }

}  // namespace

core::Values simulationValues(const ConstrainedCase& c) {
  if (!c.simulate || c.simulate->values.empty()) return c.common.values;
  std::vector<std::pair<std::string, ex>> raw = c.simulate->values;
  for (const auto& [s, v] : c.common.values.map) {
    const std::string name = GiNaC::ex_to<core::symbol>(s).get_name();
    bool overridden = false;
    for (const auto& [n, e] : c.simulate->values) overridden = overridden || n == name;
    if (!overridden) raw.emplace_back(name, v);
  }
  core::Values values = core::resolveValues(raw, c.simulate->path + ".values");
  // the simulation's own values must keep the robot physical, as the case's values must
  for (const auto& p : c.dh ? model::robotParameters(*c.dh) : c.robot ? model::robotParameters(*c.robot)
                                                                      : std::vector<model::RobotParameter>{}) {
    const bool mass = p.path.size() > 2 && p.path.compare(p.path.size() - 2, 2, ".m") == 0;
    const bool inertia = p.path.size() > 2 && p.path.compare(p.path.size() - 2, 2, ".I") == 0;
    double x;
    if ((mass || inertia) && core::toDouble(values.subs(p.value), x) && !(x >= 0 && std::isfinite(x)))
      throw InputError(c.simulate->path + ".values",
                       fmt::format("with these values robot.{} = {:.6g}: expected a nonnegative finite {}", p.path, x,
                                   mass ? "mass" : "inertia"));
  }
  return values;
}

// The numbers of the motion, its start on the constraint and its scan (min |det [A; D]|, workspace).
Motion scanTrajectory(io::Report& rep, const ConstrainedCase& c, const ConstrainedModel& m, const Tracked& t) {
  const std::string sec = "Motion along the trajectory";
  const core::Values values = simulationValues(c);
  const std::string where = "values";
  Motion mo{numericSystem(c, m, t, values, where), numericProfile(*c.trajectory, values), {}, {}};
  const std::string spath = c.simulate ? c.simulate->path : "simulate";
  mo.spec.duration = c.simulate && c.simulate->duration ? numberOf(*c.simulate->duration, values, spath + ".duration", "the duration")
                                                        : (mo.profile.cycle ? 2 * mo.profile.segment : mo.profile.segment);
  if (c.simulate && c.simulate->dt) mo.spec.dt = numberOf(*c.simulate->dt, values, spath + ".dt", "dt");
  if (!(mo.spec.duration > 0) || mo.spec.duration > 1e4) throw InputError(spath + ".duration", "expected 0 < duration <= 1e4 s");
  if (!(mo.spec.dt > 0) || mo.spec.duration / mo.spec.dt > 1e6)
    throw InputError(spath + ".dt", "expected dt > 0 with at most 1e6 samples");
  const Eigen::VectorXd guess = startGuess(c, values);
  auto q0 = solveConfiguration(mo.system, mo.profile.from, guess);
  if (!q0) {
    if (auto bad = degenerateConstraintPoint(mo.system, guess))
      throw UnsolvableError(fmt::format("A = dh/dq is 0 where h(q) = 0 is reached from the guess (at {}): no regular point of "
                                        "the constraint there, as for a squared h = p^2 (A = 2 p dp/dq: write it as p = 0) or a "
                                        "curve the robot meets only at a singular configuration (stretched out)",
                                        qText(*bad)),
                            "constraint");
    throw UnsolvableError(fmt::format("no configuration near the guess {} satisfies h(q) = 0 with {} = {} (the start "
                                      "of the trajectory is outside the workspace)",
                                      problems::formatVector(guess), t.name, mo.profile.from),
                          c.trajectory->path + ".from");
  }
  mo.q0 = *q0;
  rep.add(sec, Item{"/motion/q0", fmt::format("start q0 (h = 0, {} = {:g})", t.name, mo.profile.from), Value::numberVector(mo.q0), true,
                    "Newton from " + problems::formatVector(guess)});
  const int samples = std::max(201, static_cast<int>(std::min(2001.0, 200 * mo.spec.duration / mo.profile.segment)));
  MotionScan scan = scanMotion(mo.system, mo.profile, mo.spec.duration, mo.q0, samples);
  if (scan.leaves)
    throw UnsolvableError(fmt::format("the motion leaves the workspace at t = {:.6g} s: no q satisfies h(q) = 0 and {} = {:.6g} "
                                      "near the last configuration {}",
                                      scan.tFail, t.name, mo.profile.at(scan.tFail).y, qText(scan.qFail)),
                          c.trajectory->path);
  rep.add(sec, Item{"/min_abs_det", "min |det [A; D]| over the motion", Value::number(scan.minAbsDet), true,
                    fmt::format("at t = {:.6g} s, {} ({} samples of t in [0, {:g}])", scan.tMin, qText(scan.qMin), scan.samples,
                                mo.spec.duration)});
  rep.add(sec, Item{"/motion/min_abs_det_q", "configuration of min |det|", Value::numberVector(scan.qMin), true, ""});
  if (scan.minAbsDet < 1e-6)
    throw UnsolvableError(fmt::format("the completion is singular along the motion: |det [A; D]| = {:.3g} at t = {:.6g} s, {}",
                                      scan.minAbsDet, scan.tMin, qText(scan.qMin)),
                          c.D ? "completion.D" : "constraint");
  return mo;
}

ConstrainedSimulation addSimulation(io::Report& rep, const Motion& mo) {
  const std::string sec = "Closed-loop simulation";
  ConstrainedSimulation sim;
  try {
    sim = simulate(mo.system, mo.profile, mo.q0, mo.spec);
  } catch (const SimulationError& e) {
    throw UnsolvableError(e.what(), "simulate");
  }
  auto num = [&](const std::string& key, const std::string& label, double v, const std::string& note = "") {
    rep.add(sec, Item{"/simulation/" + key, label, Value::number(v), true, note});
  };
  num("duration", "duration [s]", mo.spec.duration,
      fmt::format("dopri5 (abs/rel tolerance {:g}), restarted at the switching instants; Baumgarte omega = {:g} rad/s", mo.spec.absTol,
                  mo.spec.omega));
  rep.add(sec, Item{"/simulation/samples", "samples", Value::integer(static_cast<long>(sim.t.size())), true,
                    fmt::format("dt = {:g} s", mo.spec.dt)});
  num("max_abs_lambda", "max |lambda|", sim.maxAbsLambda);
  num("max_lambda_error", "max |lambda - lambda_d|", sim.maxLambdaError);
  num("max_tracking_error", "max |y - y_d|", sim.maxTrackingError);
  num("max_constraint_violation", "max |h(q)|", sim.maxConstraintViolation);
  num("max_vdot_error", "max |vdot - vdot_d|", sim.maxVdotError);
  num("max_qddot_jump", "max |qdd(t+) - qdd(t-)| at the switches", sim.maxQddJump,
      fmt::format("{} switching instants", sim.switching.size()));
  rep.add(sec, Item{"/simulation/qddot_continuous", "qdd continuous", Value::text(sim.maxQddJump < 1e-6 ? "yes" : "no"), true, ""});
  rep.add(sec, Item{"/simulation/evaluations", "closed-loop evaluations", Value::integer(sim.evaluations), true, ""});
  const double lscale = std::max(1.0, mo.system.lambdaD.cwiseAbs().maxCoeff());
  rep.add(sec, Item{"/checks/lambda_equals_lambda_d", "lambda = lambda_d (1e-6)",
                    Value::text(sim.maxLambdaError < 1e-6 * lscale ? "holds" : "fails"), false, ""});
  rep.add(sec, Item{"/checks/tracking", "|y - y_d| < 1e-6", Value::text(sim.maxTrackingError < 1e-6 ? "holds" : "fails"), false, ""});
  return sim;
}

}  // namespace robosolve::constrained
