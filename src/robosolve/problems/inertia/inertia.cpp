#include "robosolve/problems/inertia/inertia.hpp"

#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/given_model.hpp"
#include "robosolve/problems/inertia/numeric.hpp"
#include "robosolve/problems/inertia/spatial.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/robot_picture.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::inertia {

using core::ex;
using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("inertia", "inertia matrix M(q), kinetic energy, DH coordinates, c, S, g", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      io::common("qdot"), {"qddot", io::ScalarArray, "joint accelerations: tau = M qddot + c + g at (q, qdot, qddot)"},
      io::common("coordinates"), io::anyRobotField(), problems::modelField(),
      {"dynamics", io::Bool, "also the dynamic model c, S, U, g (as --dynamics)"},
      {"factorizations", io::Bool, "also the other factorizations of c = S qdot, each with Mdot - 2S (as --factorizations)"},
      {"equilibria", io::Bool, "also the equilibria: every q where g(q) = 0, solved for the joints (as --equilibria)"},
  });
  return t;
}

InertiaCase readInertiaCase(const io::Node& root) {
  root.allowOnly(caseTable());
  InertiaCase c;
  c.common = io::readCommon(root);
  problems::RobotOrModel source = problems::readRobotOrModel(root, c.common, /*needMasses=*/true);
  const int dof = source.dof();
  if (source.dh && dof > core::kSymbolicModelJoints)
    throw InputError(root.at("robot").childPath("dh"), model::symbolicModelJointsMessage("inertia with a DH robot", dof));
  if (source.robot) c.robot = std::move(*source.robot);
  c.dh = std::move(source.dh);
  c.given = std::move(source.given);
  if (auto d = root.find("dynamics")) c.dynamics = d->boolean();
  if (auto f = root.find("factorizations")) c.factorizations = f->boolean();
  if (auto e = root.find("equilibria")) c.equilibria = e->boolean();
  if (auto qdd = root.find("qddot")) {
    io::requireJointEntries(*qdd, dof);
    c.qddot = io::stateEntries(*qdd, core::ddq);
    if (!c.common.q) throw InputError(root.childPath("q"), "missing field (tau = M qddot + c + g is evaluated at q, qdot, qddot)");
    if (!c.common.qdot) throw InputError(root.childPath("qdot"), "missing field (tau = M qddot + c + g is evaluated at q, qdot, qddot)");
  }
  problems::checkJointVectors(c.common, dof, root);
  return c;
}

bool wantsDynamics(const InertiaCase& c, const InertiaOptions& opt) {
  return opt.dynamics || c.dynamics || c.qddot || wantsFactorizations(c, opt) || wantsEquilibria(c, opt);
}

bool wantsFactorizations(const InertiaCase& c, const InertiaOptions& opt) { return opt.factorizations || c.factorizations; }
bool wantsEquilibria(const InertiaCase& c, const InertiaOptions& opt) { return opt.equilibria || c.equilibria; }

namespace {

// M(q) given as expressions: T = 1/2 qdot^T M qdot, and with dynamics c, S from the Christoffel symbols.
io::Report solveGivenModel(const InertiaCase& c, const InertiaOptions& opt) {
  const GivenModel& gm = *c.given;
  const int n = gm.M.rows;
  io::Report rep = problems::newReport("inertia", c.common);
  const problems::Presenter pr = problems::Presenter::forJoints(gm.prismatic);
  problems::Evaluator ev(c.common, n);
  problems::addJointsNote(rep, n, gm.prismatic, "inertia matrix given as expressions");
  const Value Mshown = problems::addInertiaMatrix(rep, pr, ev, gm.M);
  problems::addTotalKineticEnergy(rep, pr, ev, gm.M, Mshown);
  if (wantsDynamics(c, opt)) {
    const model::DynamicTerms d = model::DynamicModel::fromGiven(gm.M, gm.prismatic, gm.g).terms;
    problems::addDynamicModel(rep, pr, ev, d);
    if (c.qddot) addTorque(rep, c, gm.M, d, ev);
    if (wantsFactorizations(c, opt)) problems::addFactorizations(rep, pr, ev, gm.M, gm.prismatic);
    if (wantsEquilibria(c, opt)) problems::addEquilibria(rep, pr, c.common.values, d.g, {}, opt.steps);
  }
  return rep;
}

problems::OutputFile drawRobot(const InertiaCase& c, const std::string& path) {
  if (c.given) throw FileOptionError("model", "--plot: a given model has no robot to draw");
  if (c.dh) throw FileOptionError("robot.dh", "--plot: only planar chains are drawn (a DH robot is not)");
  const problems::Evaluator ev(c.common, c.robot.dof());
  auto nr = io::numericRobot(c.robot, c.common.values);
  if (!nr)
    throw FileOptionError("robot", io::missingValuesMessage("--plot: every length, offset and mass needs a value to draw the robot",
                                                       io::missingRobotValues(c.robot, c.common.values)));
  auto qn = ev.qNumbers();
  if (!qn) throw FileOptionError("q", "--plot: the robot is drawn at q, which needs numeric entries");
  problems::PlotInput in;
  in.robot = *nr;
  in.q = Eigen::Map<const Eigen::VectorXd>(qn->data(), static_cast<Eigen::Index>(qn->size()));
  in.title = c.common.name.empty() ? "the robot at q" : c.common.name;
  in.centresOfMass = true;
  return {path, problems::robotPictureSvg(in), "plot"};
}

// --steps: p_ci, v_ci, omega_i and T_i, link by link.
void addDerivation(io::Report& rep, const model::Robot& robot, const problems::Presenter& pr,
                   const std::vector<Value>& Tshown) {
  const int n = robot.dof();
  const std::string sec = "Derivation, link by link";
  const auto angles = model::linkAngles(robot);
  for (int k = 0; k < n; ++k) {
    std::string base = fmt::format("/steps/links/{}", k), idx = std::to_string(k + 1);
    auto p = model::comPosition(robot, k);
    auto pxy = model::components(p, angles);
    rep.add(sec, Item{base + "/p_c", "p_c" + idx, pr.vector({pxy[0], pxy[1]}), false, ""});
    TrigPoly::Builder vx(n), vy(n);
    for (int j = 0; j < n; ++j) {
      auto col = model::components(model::partial(p, angles, j), angles);
      vx.add(col[0].timesRate(j));
      vy.add(col[1].timesRate(j));
    }
    rep.add(sec, Item{base + "/v_c", "v_c" + idx, pr.vector({vx.build(), vy.build()}), false, ""});
    TrigPoly::Builder w(n);
    for (int j = 0; j < n; ++j)
      if (angles[k].coeffs[j]) w.add(TrigPoly::rate(n, j), angles[k].coeffs[j]);
    rep.add(sec, Item{base + "/omega", "omega" + idx, pr.scalar(w.build()), false, ""});
    rep.add(sec, Item{base + "/T", "T" + idx, Tshown[k], false, k == n - 1 && robot.payload ? "(payload included)" : ""});
  }
}

}  // namespace

void addLinkEnergies(io::Report& rep, const problems::Evaluator& ev, const std::vector<TrigMatrix>& Mi,
                     const std::vector<Value>& Tshown, const std::string& lastNote) {
  const int n = static_cast<int>(Mi.size());
  const std::string sec = "Kinetic energy";
  for (int k = 0; k < n; ++k)
    rep.add(sec, Item{fmt::format("/kinetic_energy/links/{}", k), fmt::format("T{}", k + 1), Tshown[k], false,
                      k == n - 1 ? lastNote : ""});
  if (!ev.hasQ() || !ev.hasQdot()) return;
  std::vector<double> Tk;
  for (int k = 0; k < n; ++k)
    if (auto v = ev.scalar(model::quadraticForm(Mi[k]))) Tk.push_back(*v);
  if (static_cast<int>(Tk.size()) != n) return;
  for (int k = 0; k < n; ++k)
    rep.add(sec, Item{fmt::format("/kinetic_energy/links/{}", k), fmt::format("T{} at (q, qdot)", k + 1),
                      Value::number(Tk[k]), true, ""});
}

namespace {

// Absolute coordinates: q = T theta, theta = T^-1 q, M_dh(theta) = T^T M(T theta) T.
void addDhCoordinates(io::Report& rep, const InertiaCase& c, const problems::Presenter& pr,
                      const problems::Evaluator& ev, const TrigMatrix& M) {
  const model::Robot& robot = c.robot;
  const int n = robot.dof();
  const std::string sec = "DH coordinates";
  Eigen::MatrixXi T = model::absoluteFromDH(robot);
  Eigen::MatrixXd Td = T.cast<double>(), Tinv = Td.inverse();
  rep.add(sec, Item{"/T", "T (q = T theta)", problems::integerMatrix(T), false, ""});
  rep.add(sec, Item{"/T_inv", "T^-1 (theta = T^-1 q)", problems::integerMatrix(Tinv.array().round().cast<int>().matrix()),
                    false, ""});
  TrigMatrix Mdh = model::congruence(M, T, robot);
  rep.add(sec, Item{"/M_dh", "M_dh(theta) = T^T M(T theta) T", pr.matrix(Mdh, true, /*dh=*/true), false, ""});
  auto qn = ev.qNumbers();
  if (!qn) return;
  Eigen::VectorXd theta = Tinv * Eigen::Map<const Eigen::VectorXd>(qn->data(), n);
  problems::Evaluator evTh(c.common, n, theta);
  if (auto num = evTh.matrix(Mdh)) {  // the numeric part only when M_dh has numbers
    rep.add(sec, Item{"/T", "T", Value::numberMatrix(Td), true, ""});
    rep.add(sec, Item{"/M_dh", "M_dh at theta = T^-1 q", Value::numberMatrix(*num, true), true,
                      "theta = " + problems::formatVector(theta)});
    rep.add(sec, Item{"/theta", "theta = T^-1 q", Value::numberVector(theta), true, ""});
  }
}

io::Report solveRobot(const InertiaCase& c, const InertiaOptions& opt) {
  const model::Robot& robot = c.robot;
  const int n = robot.dof();
  io::Report rep = problems::newReport("inertia", c.common);
  problems::Presenter pr(robot);
  problems::Evaluator ev(c.common, n);
  std::vector<TrigMatrix> Mi = model::linkInertiaMatrices(robot);
  TrigMatrix M = model::sumMatrices(Mi);
  problems::addRobotNotes(rep, robot);
  std::vector<Value> Tshown;
  for (int k = 0; k < n; ++k) Tshown.push_back(pr.quadratic(Mi[k]));
  if (opt.steps) addDerivation(rep, robot, pr, Tshown);
  const Value Mshown = problems::addInertiaMatrix(rep, pr, ev, M);
  addLinkEnergies(rep, ev, Mi, Tshown, robot.payload ? "(payload included)" : "");
  problems::addTotalKineticEnergy(rep, pr, ev, M, Mshown);
  if (robot.coordinates == model::Coordinates::Absolute) addDhCoordinates(rep, c, pr, ev, M);
  if (wantsDynamics(c, opt)) {
    const model::DynamicTerms d = model::DynamicModel::fromRobot(robot, Mi).terms;
    problems::addDynamicModel(rep, pr, ev, d);
    if (c.qddot) addTorque(rep, c, M, d, ev);
    if (wantsFactorizations(c, opt)) problems::addFactorizations(rep, pr, ev, M, model::coefficientVariables(robot));
    if (wantsEquilibria(c, opt)) problems::addEquilibria(rep, pr, c.common.values, d.g, {}, opt.steps);
  }
  return rep;
}

/// The limits (core/budget.hpp): above kSymbolicJoints joints numeric results only (every parameter a number)
/// or an error; otherwise the symbolic model within the term budget, its excess an error naming the field.
io::Report solveWithinLimits(const InertiaCase& c, const InertiaOptions& opt) {
  const int n = c.robot.dof();
  if (n > core::kSymbolicJoints) {
    auto nr = io::numericRobot(c.robot, c.common.values);
    if (!nr)
      throw InputError("robot.joints", model::tooManySymbolicJointsMessage(n, io::missingRobotValues(c.robot, c.common.values)));
    io::Report rep = solveNumericOnly(c, *nr, wantsDynamics(c, opt));
    if (opt.steps) rep.notes.push_back("--steps: the derivation is symbolic, given up to " +
                                       std::to_string(core::kSymbolicJoints) + " joints");
    if (wantsFactorizations(c, opt))
      rep.notes.push_back("factorizations of c: symbolic, given up to " + std::to_string(core::kSymbolicJoints) + " joints");
    if (wantsEquilibria(c, opt))
      rep.notes.push_back("equilibria: symbolic, given up to " + std::to_string(core::kSymbolicJoints) + " joints");
    return rep;
  }
  return solveRobot(c, opt);  // within the registry's term budget
}

std::vector<problems::Flag> inertiaFlags(InertiaOptions& o) {
  return {{"--steps", "show the derivation, link by link", &o.steps, ""},
          {"--dynamics", "also c(q, qdot), S(q, qdot) and g(q)", &o.dynamics, ""},
          {"--factorizations", "also other factorizations of c = S qdot, each with Mdot - 2S", &o.factorizations, ""},
          {"--equilibria", "also the equilibria: every q where g(q) = 0", &o.equilibria, ""},
          {"--plot", "draw the robot at q into this SVG file", &o.plot, "", ".svg"}};
}

}  // namespace

problems::Solution solveInertia(const InertiaCase& c, const InertiaOptions& opt) {
  problems::Solution out;
  if (!opt.plot.empty()) out.files.push_back(drawRobot(c, opt.plot));
  out.report = c.dh ? solveDHRobot(c, opt) : c.given ? solveGivenModel(c, opt) : solveWithinLimits(c, opt);
  return out;
}

problems::Kind& kind() {
  static problems::KindOf<InertiaCase, InertiaOptions> k{
      "inertia", "inertia matrix M(q), kinetic energy, DH coordinates, c, S, g", "docs/inertia.md",
      readInertiaCase, solveInertia, inertiaFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::inertia
