#include "robosolve/problems/control/control.hpp"

#include "robosolve/core/error.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/problems/control/laws.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::control {

problems::Solution solveControl(const ControlCase& c, const ControlOptions& opt) {
  io::Report rep = problems::newReport("control", c.common);
  rep.notes.push_back("law " + c.lawName);
  if (c.law == Law::Force) {
    solveForce(rep, c);
  } else if (c.law == Law::Ibvs) {
    solveIbvs(rep, c);
  } else {
    const JointContext x = jointContext(c);
    cartesian::addSourceNotes(rep, c.joint->source);
    if (c.common.q) rep.notes.push_back("state " + x.ev.qNote() + (c.joint->t ? ", t = " + io::formatText(*c.joint->t) : ""));
    addModelAndErrors(rep, x, /*withErrors=*/c.law != Law::Energy && c.law != Law::IterativeGravity);
    switch (c.law) {
      case Law::Fbl: solveFbl(rep, x); break;
      case Law::Lyapunov: solveLyapunov(rep, x); break;
      case Law::SlotineLi: solveSlotineLi(rep, x); break;
      case Law::Adaptive: solveAdaptive(rep, x); break;
      case Law::Energy: solveEnergy(rep, x); break;
      case Law::Impedance: solveImpedance(rep, x); break;
      case Law::IterativeGravity: solveIterativeGravity(rep, x); break;
      default: break;
    }
  }
  problems::Solution out{std::move(rep), {}};
  const bool files = !opt.plot.empty() || !opt.csv.empty();
  if ((opt.simulate || files) && !c.joint)
    throw InputError("law", "--simulate runs the joint-space laws fbl, lyapunov, slotine_li and adaptive");
  problems::runSimulation(opt.simulate, opt.plot, opt.csv, [&] { addSimulation(out.report, out.files, jointContext(c), opt); });
  cartesian::requireFiniteNumbers(out.report);
  return out;
}

namespace {
std::vector<problems::Flag> controlFlags(ControlOptions& o) {
  return {{"--simulate", "simulate the closed loop of a joint-space law on the robot's own dynamics", &o.simulate, ""},
          {"--plot", "plot the tracking error e(t) into this SVG file (implies --simulate)", &o.plot, "", ".svg"},
          {"--csv", "write t, q, qd, e (and a_hat) into this CSV file (implies --simulate)", &o.csv, "", ".csv"}};
}
}  // namespace

problems::Kind& kind() {
  static problems::KindOf<ControlCase, ControlOptions> k{
      "control", "control laws: their terms, gains and values at a state", "docs/control.md", readControlCase, solveControl,
      controlFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::control
