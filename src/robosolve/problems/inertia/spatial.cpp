#include "robosolve/problems/inertia/spatial.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"

#include "robosolve/core/budget.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/dh_numeric.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::inertia {

using core::ex;
using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

std::vector<TrigPoly> asVector(const model::TrigVector3& v) { return {v[0], v[1], v[2]}; }

// w_i, v_i, vc_i in frame i, symbolic and at (q, qdot).
void addMovingFrames(io::Report& rep, const std::vector<model::MovingFrame>& frames, const problems::Presenter& pr,
                     const problems::Evaluator& ev) {
  const std::string sec = "Moving frames (vectors of link i in frame i)";
  for (size_t i = 0; i < frames.size(); ++i) {
    const std::string base = fmt::format("/moving_frames/{}", i), idx = std::to_string(i + 1);
    const std::tuple<const char*, const char*, const model::TrigVector3*> parts[] = {
        {"omega", "omega", &frames[i].omega}, {"v", "v", &frames[i].v}, {"v_c", "vc", &frames[i].vc}};
    for (const auto& [key, label, v] : parts)
      rep.add(sec, Item{base + "/" + key, fmt::format("{}_{}", label, idx), pr.vector(asVector(*v)), false,
                        std::string(key) == "v" ? "velocity of the origin of frame " + idx : ""});
    if (ev.hasQ() && ev.hasQdot())
      for (const auto& [key, label, v] : parts)
        if (auto num = ev.vector(asVector(*v)))
          rep.add(sec, Item{base + "/" + key, fmt::format("{}_{} at (q, qdot)", label, idx), Value::numberVector(*num), true, ""});
  }
}

}  // namespace

// tau = M qddot + c + g at the case's state (entries may keep free symbols, e.g. t along a trajectory).
void addTorque(io::Report& rep, const InertiaCase& c, const TrigMatrix& M, const model::DynamicTerms& d,
               const problems::Evaluator& ev) {
  const int n = M.rows;
  const auto qs = core::qSymbols(n);
  GiNaC::exmap ddq, state;  // the state only: parameters stay symbols in the symbolic tau
  for (int j = 0; j < n; ++j) {
    ddq[core::ddq(j)] = (*c.qddot)[j];
    state[core::q(j)] = (*c.common.q)[j];
    state[core::dq(j)] = (*c.common.qdot)[j];
  }
  std::vector<ex> tau;
  std::vector<std::optional<double>> num;
  for (int i = 0; i < n; ++i) {
    TrigPoly::Builder b(n);
    for (int j = 0; j < n; ++j) b.add(M(i, j), core::ddq(j));
    b.add(d.c[i]);
    b.add(d.g[i]);
    const ex e = b.build().toEx(qs).subs(ddq);
    tau.push_back(e.subs(state, GiNaC::subs_options::no_pattern).expand());
    num.push_back(ev.value(e));
  }
  const std::string sec = "Joint torques at the state";
  const bool numeric = std::all_of(num.begin(), num.end(), [](const auto& x) { return x.has_value(); });
  rep.add(sec, Item{"/tau", "tau = M qddot + c + g", Value::exprVector(tau), false,
                    "at q, qdot, qddot of the case" + std::string(numeric ? "" : ", parameters as symbols")});
  if (!numeric) return;
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = *num[i];
  rep.add(sec, Item{"/tau", "tau at (q, qdot, qddot)", Value::numberVector(v), true, ""});
}

namespace {

io::Report solveDHTable(const InertiaCase& c, const model::DHRobot& robot, const InertiaOptions& opt);

// Even with numbers in the formulas M(q) has too many harmonics (a 6R with general twists): M, T, c, g and tau at
// the case's state by the CAS-free Newton-Euler model (model/dh_numeric), under the same numeric keys.
io::Report solveNumericOnlyDH(const InertiaCase& c, const model::NumericDHRobot& nr) {
  const int n = nr.dof();
  io::Report rep = problems::newReport("inertia", c.common);
  rep.notes.push_back(fmt::format("{} joints, DH table: the model symbolic in q would exceed {} terms even with the case's "
                                  "numbers; numeric results at the case's state (Newton-Euler, no CAS)",
                                  n, core::termCount(core::kTermBudget)));
  auto vec = [&](const std::optional<std::vector<ex>>& v, const char* key, const char* why) {
    if (!v) throw InputError(key, fmt::format("missing field: {} (numeric results only for this robot)", why));
    auto x = io::numbers(*v, c.common.values);
    if (!x) throw InputError(key, fmt::format("expected numbers: {} (numeric results only for this robot)", why));
    return *x;
  };
  const Eigen::VectorXd q = vec(c.common.q, "q", "M is evaluated at q");
  const Eigen::MatrixXd M = model::inertiaMatrix(nr, q);
  rep.add("Inertia matrix", Item{"/M", "M(q) at q", Value::numberMatrix(M, true), true, ""});
  const Eigen::VectorXd g = model::gravityVector(nr, q);
  rep.add("Dynamic model", Item{"/g", "g at q", Value::numberVector(g), true, ""});
  if (c.common.qdot) {
    const Eigen::VectorXd qd = vec(c.common.qdot, "qdot", "T and c are evaluated at qdot");
    rep.add("Kinetic energy", Item{"/kinetic_energy/total", "T at (q, qdot)", Value::number(0.5 * qd.dot(M * qd)), true,
                                   "T = 1/2 qdot^T M(q) qdot"});
    const Eigen::VectorXd cv = model::coriolisVector(nr, q, qd);
    rep.add("Dynamic model", Item{"/c", "c at (q, qdot)", Value::numberVector(cv), true, ""});
    if (c.qddot) {
      const Eigen::VectorXd qdd = vec(c.qddot, "qddot", "tau is evaluated at qddot");
      rep.add("Joint torques at the state", Item{"/tau", "tau at (q, qdot, qddot)", Value::numberVector(M * qdd + cv + g),
                                                 true, "tau = M qddot + c + g"});
    }
  }
  return rep;
}

// Every parameter replaced by its value (the formulas then carry numbers and stay symbolic in q only).
model::DHRobot withValues(const model::DHRobot& robot, const core::Values& values) {
  model::DHRobot out = robot;
  for (auto& r : out.rows) {
    for (ex* e : {&r.a, &r.alpha, &r.d, &r.theta}) *e = values.subs(*e);
    if (r.m) r.m = values.subs(*r.m);
    for (auto& x : r.com) x = values.subs(x);
    for (auto& line : r.inertia)
      for (auto& x : line) x = values.subs(x);
  }
  if (out.gravity)
    for (auto& x : *out.gravity) x = values.subs(x);
  return out;
}

}  // namespace

io::Report solveDHRobot(const InertiaCase& c, const InertiaOptions& opt) {
  const model::DHRobot& robot = *c.dh;
  if (io::missingDHValues(robot, c.common.values).empty()) {
    // every parameter has a number: the symbolic model first; past the term budget, the same with the numbers in
    try {
      core::TermBudget inner;
      return solveDHTable(c, robot, opt);
    } catch (const core::TermBudgetExceeded&) {
    }
    try {
      core::TermBudget inner;
      io::Report rep = solveDHTable(c, withValues(robot, c.common.values), opt);
      rep.notes.push_back("the formulas carry the case's numbers: with the parameters as symbols the model would exceed " +
                          core::termCount(core::kTermBudget) + " terms");
      return rep;
    } catch (const core::TermBudgetExceeded&) {
      if (auto nr = io::numericDHRobot(robot, c.common.values)) return solveNumericOnlyDH(c, *nr);
      throw;
    }
  }
  return solveDHTable(c, robot, opt);
}

namespace {

io::Report solveDHTable(const InertiaCase& c, const model::DHRobot& robot, const InertiaOptions& opt) {
  const int n = robot.dof();
  const auto prismatic = robot.prismatic();
  io::Report rep = problems::newReport("inertia", c.common);
  const problems::Presenter pr = problems::Presenter::forJoints(prismatic);
  problems::Evaluator ev(c.common, n);
  problems::addJointsNote(rep, n, prismatic, problems::kDHJointVariables);
  const model::DHKinematics kin = model::dhKinematics(robot);
  const std::vector<model::MovingFrame> frames = model::movingFrames(robot, kin);
  addMovingFrames(rep, frames, pr, ev);
  const std::vector<TrigMatrix> Mi = model::linkInertiaMatrices(robot, kin);
  const TrigMatrix M = model::sumMatrices(Mi);
  const Value Mshown = problems::addInertiaMatrix(rep, pr, ev, M);
  std::vector<Value> Tshown;
  for (int k = 0; k < n; ++k) Tshown.push_back(pr.quadratic(Mi[k]));
  addLinkEnergies(rep, ev, Mi, Tshown, "");
  problems::addTotalKineticEnergy(rep, pr, ev, M, Mshown);
  if (wantsDynamics(c, opt)) {
    const model::DynamicTerms d = model::DynamicModel::fromDH(robot, kin, Mi).terms;
    problems::addDynamicModel(rep, pr, ev, d);
    if (c.qddot) addTorque(rep, c, M, d, ev);
    if (wantsFactorizations(c, opt)) problems::addFactorizations(rep, pr, ev, M, prismatic);
    if (wantsEquilibria(c, opt)) problems::addEquilibria(rep, pr, c.common.values, d.g, {}, opt.steps);
  }
  return rep;
}

}  // namespace

}  // namespace robosolve::inertia
