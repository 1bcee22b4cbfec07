// --simulate for the joint-space laws: the numbers of the closed loop (simulate.hpp) and its files.
#include <cmath>
#include <set>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/problems/control/laws.hpp"
#include "robosolve/problems/control/simulate.hpp"
#include "robosolve/problems/trajectory/motion.hpp"
#include "robosolve/problems/units.hpp"

namespace robosolve::control {

namespace {

using cartesian::simulationNumber;
using cartesian::simulationVector;

Eigen::MatrixXd matrixOf(const Gain& k, const problems::Evaluator& ev, const std::string& path) {
  Eigen::MatrixXd m(k.n, k.n);
  for (int i = 0; i < k.n; ++i)
    for (int j = 0; j < k.n; ++j) m(i, j) = simulationNumber(k(i, j), ev, path);
  return m;
}

}  // namespace

void addSimulation(io::Report& rep, std::vector<problems::OutputFile>& files, const JointContext& x, const ControlOptions& opt) {
  const std::string sec = "Closed-loop simulation";
  const ControlCase& c = x.c;
  const SimulationFields& f = c.simulation;
  const int n = x.n;
  if (c.law != Law::Fbl && c.law != Law::Lyapunov && c.law != Law::SlotineLi && c.law != Law::Adaptive)
    throw InputError("law", "--simulate runs the joint-space laws fbl, lyapunov, slotine_li and adaptive");
  const core::Values& values = c.common.values;
  LawSimulationSpec spec;
  if (f.q0) spec.q0 = simulationVector(*f.q0, x.ev, "simulate.q0");
  else if (c.common.q) spec.q0 = simulationVector(*c.common.q, x.ev, "q");
  else throw InputError("simulate.q0", "missing field (the initial configuration; default the case's q)");
  spec.qdot0 = f.qdot0 ? simulationVector(*f.qdot0, x.ev, "simulate.qdot0") : c.common.qdot ? simulationVector(*c.common.qdot, x.ev, "qdot")
                                                                                    : Eigen::VectorXd::Zero(n);
  if (f.duration) spec.duration = simulationNumber(*f.duration, x.ev, "simulate.duration");
  if (!(spec.duration >= 1e-3 && spec.duration <= 1e4)) throw InputError("simulate.duration", "expected a duration in [0.001, 10000] s");
  const TrackingGains& k = *c.gains;
  spec.Kp = matrixOf(k.kp, x.ev, "kp");
  spec.Kd = matrixOf(k.kd, x.ev, "kd");
  if (k.lambda) spec.Lambda = matrixOf(*k.lambda, x.ev, k.lambdaFromKp ? "kp" : "lambda");
  spec.fv = simulationVector(x.js.fv, x.ev, "friction.viscous");
  // the plant: the case's values, with simulate.plant's in their place (each a symbol of the robot's model)
  std::set<std::string> modelSymbols;
  for (const auto* v : {&x.M, &x.g, &x.js.fv})
    for (const auto& e : *v)
      for (const auto& s : core::freeSymbols(e)) modelSymbols.insert(s.get_name());
  for (const auto& [s, v] : f.plant)
    if (!modelSymbols.count(s.get_name()))
      throw InputError("simulate.plant." + s.get_name(),
                       "not a parameter of the robot's model (a plant value replaces a symbol of M, g or the friction; a number "
                       "written in the robot cannot change)");
  core::Values plantValues = values;
  for (const auto& [s, v] : f.plant) plantValues.map[s] = values.subs(v);
  const std::unique_ptr<model::NumericModel> plant = cartesian::numericPlant(x.js.source, plantValues);
  if (!plant) throw InputError("values", "--simulate needs a value for every parameter of the robot");
  spec.plantFv = Eigen::VectorXd(n);
  for (int i = 0; i < n; ++i) {
    const auto v = io::number(x.js.fv[static_cast<size_t>(i)], plantValues);
    if (!v) throw InputError("friction.viscous", "--simulate needs a number for every friction coefficient");
    spec.plantFv[i] = *v;
  }
  // the controller: its own model with the case's values
  LawController ctl;
  ctl.law = c.law;
  const model::DynamicModel& d = x.js.source.model;
  auto M = core::compile(d.M, values), S = core::compile(d.terms.S, values);
  auto cc = core::compileColumn(d.terms.c, values), g = core::compileColumn(d.terms.g, values);
  if (!M || !S || !cc || !g) throw InputError("values", "--simulate needs a value for every parameter of the law's model");
  ctl.M = *M;
  ctl.S = *S;
  ctl.c = *cc;
  ctl.g = *g;
  ctl.qd = x.js.desired.q;
  ctl.dqd = x.js.desired.dq;
  ctl.ddqd = x.js.desired.ddq;
  for (const auto& [s, v] : values.map) {
    double num = 0;
    if (core::toDouble(v.evalf(), num)) ctl.point[s] = num;
  }
  std::optional<regressor::Derived> reg;
  if (c.law == Law::Adaptive) {
    reg = adaptiveRegressor(x);
    ctl.Y = reg->p.Y;
    ctl.known = reg->p.known;
    const int p = reg->p.rank();
    spec.Gamma = Eigen::MatrixXd::Identity(p, p);
    if (f.gamma) {
      if (f.gamma->size() != 1 && static_cast<int>(f.gamma->size()) != p)
        throw InputError("simulate.gamma", fmt::format("expected one entry or {} (one per coefficient of a)", p));
      for (int b = 0; b < p; ++b) spec.Gamma(b, b) = simulationNumber((*f.gamma)[f.gamma->size() == 1 ? 0 : static_cast<size_t>(b)], x.ev, "simulate.gamma");
      if (!(spec.Gamma.diagonal().minCoeff() > 0)) throw InputError("simulate.gamma", "the adaptation gain must be positive");
    }
    spec.aHat0 = Eigen::VectorXd::Zero(p);
    if (f.aHat0) {
      if (static_cast<int>(f.aHat0->size()) != p) throw InputError("simulate.a_hat0", fmt::format("expected {} entries (one per coefficient of a)", p));
      spec.aHat0 = simulationVector(*f.aHat0, x.ev, "simulate.a_hat0");
    }
  }
  LawSimulation sim;
  try {
    sim = simulateLaw(*plant, ctl, spec);
  } catch (const std::length_error& e) {
    throw InputError("simulate.duration", std::string(e.what()) + ": shorten the duration or lower the gains");
  } catch (const std::domain_error& e) {
    const std::string why = e.what();
    if (why.find("positive definite") != std::string::npos)
      throw InputError(x.js.source.given ? "model.M" : "robot", "--simulate: M(q) is not positive definite on the way: " + why);
    if (why.find("no value") != std::string::npos || why.find("value") != std::string::npos)
      throw InputError("desired", "--simulate needs qd(t) as numbers or expressions in t: " + why);
    throw InputError("simulate.duration", "--simulate: " + why + " (the motion diverges: shorten the duration)");
  }
  const auto& eT = sim.e.back();
  const double e0 = sim.e.front().norm();
  double tail = 0;  // the largest error on the last tenth of the run
  for (size_t k = sim.t.size() * 9 / 10; k < sim.t.size(); ++k) tail = std::max(tail, sim.e[k].norm());
  std::vector<std::string> changed;
  for (const auto& [s, v] : f.plant) changed.push_back(s.get_name());
  rep.section(sec).notes.push_back(f.plant.empty() ? "the plant has the law's own values"
                                                   : "the plant's values differ from the law's for " + core::join(changed, ", "));
  rep.add(sec, io::Item{"/simulation/duration", "duration [s]", io::Value::number(spec.duration), true, ""});
  rep.add(sec, io::Item{"/simulation/q0", "q(0)", io::Value::numberVector(spec.q0), true, ""});
  rep.add(sec, io::Item{"/simulation/error_norm_initial", "||e(0)||", io::Value::number(e0), true, ""});
  rep.add(sec, io::Item{"/simulation/final_error", "e(T)", io::Value::numberVector(eT), true, ""});
  rep.add(sec, io::Item{"/simulation/max_error_last_tenth", "max ||e|| on the last tenth of the run", io::Value::number(tail), true,
                        tail < 1e-3 * std::max(1.0, e0) ? "converged" : "not yet small"});
  if (c.law == Law::Fbl) {
    double dev = 0;
    for (size_t k = 0; k < sim.t.size(); ++k) dev = std::max(dev, (sim.e[k] - sim.eModel[k]).cwiseAbs().maxCoeff());
    rep.add(sec, io::Item{"/simulation/max_model_deviation", "max |e(t) - e_prescribed(t)|", io::Value::number(dev), true,
                          f.plant.empty() ? "the robot follows dde + Kd de + Kp e = 0 (up to the integration tolerance)"
                                          : "the model mismatch's effect on the prescribed error dynamics"});
  }
  if (c.law == Law::Adaptive) {
    double biggest = 0;
    for (const auto& a : sim.aHat) biggest = std::max(biggest, a.norm());
    rep.add(sec, io::Item{"/simulation/a_hat_final", "a_hat(T)", io::Value::numberVector(sim.aHat.back()), true, ""});
    rep.add(sec, io::Item{"/simulation/a_hat_max_norm", "max ||a_hat(t)||", io::Value::number(biggest), true, "bounded"});
    Eigen::VectorXd aPlant(reg->p.rank());
    bool all = true;
    for (int b = 0; b < reg->p.rank(); ++b) {
      const auto v = io::number(reg->p.a[static_cast<size_t>(b)], plantValues);
      all = all && v.has_value();
      if (v) aPlant[b] = *v;
    }
    if (all) rep.add(sec, io::Item{"/simulation/a_plant", "a of the plant", io::Value::numberVector(aPlant), true,
                                   "a_hat need not reach it: s -> 0 does not require it"});
  }
  rep.add(sec, io::Item{"/simulation/rhs_evaluations", "dynamics evaluations", io::Value::integer(sim.rhsEvaluations), true, ""});
  const std::string units = problems::axisUnit("q", x.js.source.prismatic);
  if (!opt.csv.empty())
    files.push_back({opt.csv, lawCsv(sim, c.law == Law::Adaptive, c.law == Law::Fbl), fmt::format("the closed loop ({} samples)", sim.t.size())});
  if (!opt.plot.empty())
    files.push_back({opt.plot, lawPlotSvg(sim, c.law == Law::Fbl, units, c.common.name.empty() ? "tracking error (" + c.lawName + ")" : c.common.name),
                     "plot of the tracking error e(t)"});
}

}  // namespace robosolve::control
