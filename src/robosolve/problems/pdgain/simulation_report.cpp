// pdgain's closed-loop simulation section (--simulate, --plot, --csv).
#include "robosolve/problems/pdgain/sections.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/pdgain/simulate.hpp"

namespace robosolve::pdgain {

using io::Item;
using io::Value;

namespace {

/// The simulation needs kp, kd, qd and q0: a missing one is an error naming it.
void requireSimulationFields(const PdgainCase& c) {
  const auto need = [&](bool ok, const char* key, const std::string& what) {
    if (!ok) throw InputError(childPath(c.path, key), "missing field: --simulate needs " + what);
  };
  need(c.kp.has_value(), "kp", "the gains kp and kd");
  need(c.kd.has_value(), "kd", "the gains kp and kd");
  need(c.qd.has_value(), "qd", "the desired configuration qd");
  need(c.q0.has_value(), "q0", "the initial configuration q0");
}

/// A joint vector of the case in numbers (the simulation needs every entry).
Eigen::VectorXd simulationVector(const PdgainCase& c, const std::optional<std::vector<ex>>& v, const char* key) {
  auto x = io::numbers(*v, c.common.values);
  if (!x) throw InputError(childPath(c.path, key), "--simulate needs numbers");
  return *x;
}

/// --simulate needs K_P > 0 and K_D > 0: otherwise qd is not an asymptotically stable equilibrium and the
/// simulation would only diverge.
void requirePositiveGains(const PdgainCase& c, const Eigen::VectorXd& k, const char* key, const char* name) {
  for (int i = 0; i < k.size(); ++i)
    if (!(k[i] > 0)) {
      const bool scalar = std::string(key) == "kp" ? c.kpScalar : c.kdScalar;  // one number for every joint
      throw InputError(childPath(c.path, scalar ? std::string(key) : fmt::format("{}[{}]", key, i)),
                       fmt::format("{} must be positive: {},{} = {} makes {} not positive definite, so the closed loop "
                                   "is unstable (qd is not an asymptotically stable equilibrium)",
                                   key, name, i + 1, fmtNumber(k[i]), name));
    }
}

/// The closed loop M qddot + c + g = K_P (qd - q) - K_D qdot + g(qd) on the numeric dynamics (simulate.hpp);
/// the solver's errors become input errors naming the field, or unsolvable for a singular M.
Simulation runSimulation(model::NumericModel& nr, const SimulationSpec& spec, const std::string& casePath) {
  try {
    return simulatePdGravity(nr, spec);
  } catch (const SimulationBudgetError& e) {
    throw InputError(childPath(casePath, "duration"), e.what());
  } catch (const std::domain_error& e) {
    throw UnsolvableError(std::string("simulation: ") + e.what());
  } catch (const std::invalid_argument& e) {  // non-finite numbers in qd, kp, kd, q0 (sizes are checked above)
    throw InputError(casePath, std::string("simulation: ") + e.what());
  }
}

}  // namespace

/// With --simulate (or --plot, --csv): the final error ||q(T) - qd|| ("converged" below 1e-6 ||qd||), the
/// final speed, the largest error; the CSV and the plot as output files.
void addSimulationSection(io::Report& rep, std::vector<problems::OutputFile>& files, const PdgainCase& c,
                          const PdgainOptions& opt) {
  const model::Robot& robot = c.robot;
  const core::Values& values = c.common.values;
  requireSimulationFields(c);
  std::unique_ptr<model::NumericModel> nr;  // the CAS-free model of either robot form
  if (c.dh) {
    if (auto r = io::numericDHRobot(*c.dh, values)) nr = std::make_unique<model::DHNumericModel>(*r);
  } else if (auto r = io::numericRobot(robot, values)) {
    nr = std::make_unique<model::PlanarNumericModel>(*r);
  }
  if (!nr)
    throw InputError(childPath(c.path, "values"), "--simulate needs a value for every parameter (missing: " +
                                                      core::join(c.dh ? io::missingDHValues(*c.dh, values)
                                                                      : io::missingRobotValues(robot, values), ", ") + ")");
  SimulationSpec spec;
  spec.qd = simulationVector(c, c.qd, "qd");
  spec.kp = simulationVector(c, c.kp, "kp");
  spec.kd = simulationVector(c, c.kd, "kd");
  spec.q0 = simulationVector(c, c.q0, "q0");
  requirePositiveGains(c, spec.kp, "kp", "K_P");
  requirePositiveGains(c, spec.kd, "kd", "K_D");
  if (c.qdot0) spec.qdot0 = simulationVector(c, c.qdot0, "qdot0");
  if (c.duration) spec.duration = *c.duration;
  const Simulation sim = runSimulation(*nr, spec, c.path);
  const double scale = std::max(1.0, spec.qd.norm());
  const bool settled = sim.finalError <= 1e-6 * scale && sim.finalSpeed <= 1e-6 * scale;
  rep.add(kSecS, Item{"/simulation/duration", "duration [s]", Value::number(spec.duration), true,
                      fmt::format("{} samples, dopri5 (abs/rel tolerance {:g})", sim.t.size(), spec.absTol)});
  rep.add(kSecS, Item{"/simulation/final_q", "q(T)", Value::numberVector(sim.q.back()), true, ""});
  rep.add(kSecS, Item{"/simulation/final_error", "||q(T) - qd||", Value::number(sim.finalError), true,
                      settled ? "converged to qd" : "not settled at qd within 1e-6 at the final time"});
  rep.add(kSecS, Item{"/simulation/final_speed", "||qdot(T)||", Value::number(sim.finalSpeed), true, ""});
  rep.add(kSecS, Item{"/simulation/max_error", "max_t ||q(t) - qd||", Value::number(sim.maxError), true, ""});
  rep.add(kSecS, Item{"/simulation/rhs_evaluations", "forward-dynamics evaluations", Value::integer(sim.rhsEvaluations), true, ""});
  if (!opt.csv.empty()) files.push_back({opt.csv, trajectoryCsv(sim), fmt::format("q(t) ({} samples)", sim.t.size())});
  if (!opt.plot.empty()) {
    std::vector<std::string> units;
    for (bool p : c.prismatic()) units.push_back(p ? "m" : "rad");
    files.push_back({opt.plot,
                     trajectoryPlotSvg(sim, spec.qd, units, c.common.name.empty() ? "PD + gravity compensation" : c.common.name),
                     "plot of q(t) against qd"});
  }
}

}  // namespace robosolve::pdgain
