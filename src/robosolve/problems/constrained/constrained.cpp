#include "robosolve/problems/constrained/parts.hpp"

#include <set>

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/problems/constrained/plot.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::constrained {
using core::jacobian;

using core::TrigMatrix;
using core::TrigPoly;

namespace {
problems::Solution solveWithinBudget(const ConstrainedCase& c, const ConstrainedOptions& opt);

// u1..un (the input), vdot, vdot1, ... (the pseudo-acceleration) and vdot_d, vdot_d1, ... are the kind's own
// symbols in lambda, the reduced dynamics and the law: a parameter of the same name would be mixed up with them.
void refuseReservedNames(const ConstrainedCase& c, const TrigMatrix& M, const model::DynamicTerms& dyn,
                         const std::vector<TrigPoly>& h) {
  const int n = c.dof;
  std::set<std::string> reserved = {"vdot", "vdot_d"};
  for (int i = 1; i <= n; ++i)
    for (const char* stem : {"u", "vdot", "vdot_d"}) reserved.insert(stem + std::to_string(i));
  if (c.kv || c.kf) {  // the feedback law's own symbols
    for (const char* stem : {"vd", "v", "lambda_m", "vdot_c"}) {
      reserved.insert(stem);
      for (int i = 1; i <= n; ++i) reserved.insert(stem + std::to_string(i));
    }
  }
  const auto qs = core::qSymbols(n);
  const auto check = [&](const ex& e, const std::string& where) {
    for (const auto& s : core::freeSymbols(e))
      if (reserved.count(s.get_name()))
        throw InputError(where, fmt::format("the parameter name {} is robosolve's own here (u1..u{} the joint input, vdot and "
                                            "vdot_d the pseudo-accelerations{}): rename it",
                                            s.get_name(), n, c.kv || c.kf ? "; v, vd, vdot_c, lambda_m the feedback law's" : ""));
  };
  const std::string model = c.given ? "model" : "robot";
  for (const auto& p : M.data) check(p.toEx(qs), model);
  for (const auto& p : dyn.c) check(p.toEx(qs), model);
  for (const auto& p : dyn.g) check(p.toEx(qs), model);
  for (const auto& p : h) check(p.toEx(qs), "constraint");
  for (const auto& l : c.lambdaD) check(l, "lambda_d");
  for (const auto* K : {&c.kv, &c.kf})
    if (*K)
      for (const auto& e : **K) check(e, K == &c.kv ? "kv" : "kf");
  if (c.u)
    for (const auto& e : *c.u) check(e, "u");
  for (const auto& [k, v] : c.common.values.map)  // values.vdot_d gives the law's pseudo-acceleration: allowed
    if (GiNaC::is_a<GiNaC::symbol>(k) && GiNaC::ex_to<GiNaC::symbol>(k).get_name().rfind('u', 0) == 0) check(k, "values");
}
}

// The kind is symbolic in q whatever the values: an exceeded term budget is the number of joints, not missing numbers.
problems::Solution solveConstrained(const ConstrainedCase& c, const ConstrainedOptions& opt) {
  try {
    return solveWithinBudget(c, opt);
  } catch (const core::TermBudgetExceeded& e) {
    if (c.dof < 5) throw;  // a small robot: a large expression in the case (named by the registry)
    throw InputError(c.robot ? "robot.joints" : c.dh ? "robot.dh" : "model.M",
                     fmt::format("the symbolic model would exceed {} terms (expression too large): A, D, E, F and the control "
                                 "law are derived in q even when every value is a number; use fewer joints ({} given)",
                                 core::termCount(e.limit), c.dof));
  }
}

namespace {

problems::Solution solveWithinBudget(const ConstrainedCase& c, const ConstrainedOptions& opt) {
  problems::Solution out;
  const int n = c.dof;
  io::Report rep = problems::newReport("constrained", c.common);
  GiNaC::lst groupBy;
  for (int j = 0; j < n; ++j)
    if (c.prismatic[j]) groupBy.append(core::q(j));
  for (const auto& s : pseudoAccelerationSymbols(n - static_cast<int>(c.constraints.size()))) groupBy.append(s);
  problems::Presenter pr = c.robot && !c.given ? problems::Presenter(*c.robot) : problems::Presenter(n, groupBy);
  problems::Evaluator ev(c.common, n);
  if (c.robot) problems::addRobotNotes(rep, *c.robot);
  if (c.dh) problems::addJointsNote(rep, n, c.prismatic, problems::kDHJointVariables);
  if (c.given) rep.prismatic = c.prismatic;  // no joints note of its own: the model's note below
  if (c.given)
    rep.notes.push_back("the dynamic model is given as expressions" + std::string(hasGeometry(c) ? "; the robot gives the geometry" : ""));
  TrigMatrix M;
  model::DynamicTerms dyn = dynamicsOf(c, M);
  problems::addInertiaMatrix(rep, pr, ev, M);
  problems::addDynamicModel(rep, pr, ev, dyn);
  const std::vector<TrigPoly> h = constraintFunctions(c);
  refuseReservedNames(c, M, dyn, h);
  const TrigMatrix A = constraintJacobian(h, c.prismatic);
  for (int i = 0; i < A.rows; ++i) {
    bool zero = true;
    for (int j = 0; j < n; ++j) zero = zero && A(i, j).isZero();
    if (zero) throw InputError(c.constraints[i].path, "this constraint does not depend on q (A has a zero row)");
  }
  GenericPoint at(c, ev);
  Completion comp;
  if (c.D) {
    comp.D = *c.D;
    comp.meaning = meaningOf(c, comp.D);
    comp.note = "as given";
  } else {
    comp = chooseCompletion(c, A, at);
    if (comp.D.rows < n - A.rows) throw UnsolvableError("no completion keeps [A; D] nonsingular", "constraint");
  }
  ConstrainedModel m = constrainedModel(M, dyn.c, dyn.g, h, comp.D, c.prismatic);
  if (m.det.isZero()) throw InputError(c.D ? "completion.D" : "constraint", "det [A; D] = 0 identically: D does not complete A");
  Context x{c, pr, ev, core::ExamForm(pr.groupBy()), core::qSymbols(n), pr.expr(m.det)};
  if (opt.steps) addSteps(rep, x, m, dyn);
  addConstraint(rep, x, m);
  addCompletion(rep, x, m, comp);
  addReducedInertia(rep, x, m);
  addConstraintForce(rep, x, m);
  addControlLaw(rep, x, m);
  addOnConstraint(rep, h, n);
  if (c.trajectory) {
    Tracked t = trackedCoordinate(c);
    addProfile(rep, x, m, t);
    const bool wantSim = c.simulate || opt.simulate || !opt.plot.empty() || !opt.csv.empty();
    const bool forFilesOnly = !c.simulate && !opt.simulate;  // --plot or --csv alone ask for the simulation
    if (wantSim) try {
      if (c.trajectory->alongV) throw alongVSimulationError(*c.trajectory);
      Motion mo = scanTrajectory(rep, c, m, t);
      ConstrainedSimulation sim = addSimulation(rep, mo);
      if (!opt.csv.empty())
        out.files.push_back({opt.csv, simulationCsv(sim), fmt::format("simulated motion ({} samples)", sim.t.size())});
      if (!opt.plot.empty()) {
        auto picture = c.robot ? io::numericRobot(*c.robot, simulationValues(c)) : std::nullopt;
        out.files.push_back({opt.plot, motionPlotSvg(c, picture, mo.system, sim, t.name), "plot"});
      }
    } catch (const Error& e) {  // the answer holds without the files the simulation was run for
      if (!forFilesOnly) throw;
      throw FileOptionError::simulationCannotRun(opt.plot.empty() ? "--csv" : "--plot", e);
    }
  }
  out.report = std::move(rep);
  return out;
}

std::vector<problems::Flag> constrainedFlags(ConstrainedOptions& o) {
  return {{"--steps", "show the derivation in the exam's order", &o.steps, ""},
          {"--simulate", "simulate the closed loop along the trajectory (duration one period, dt 1e-3 by default)", &o.simulate, ""},
          {"--plot", "the robot with the guide and the path, p_d(t), vdot_d(t), lambda(t), tau(t) into this SVG file", &o.plot, "", ".svg"},
          {"--csv", "the simulated t, q, qdot, qdd, tau, lambda, y_d, y into this CSV file", &o.csv, "", ".csv"}};
}

}  // namespace

problems::Kind& kind() {
  static problems::KindOf<ConstrainedCase, ConstrainedOptions> k{
      "constrained", "robots under holonomic constraints: A, D, E, F, F^T M F, the control law, motion and simulation",
      "docs/constrained.md", readConstrainedCase, solveConstrained, constrainedFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::constrained
