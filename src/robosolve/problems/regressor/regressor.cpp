#include "robosolve/problems/regressor/regressor.hpp"


#include <algorithm>
#include <cctype>
#include <cmath>
#include <regex>
#include <set>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/regressor/parametrization.hpp"
#include "robosolve/problems/regressor/report.hpp"
#include "robosolve/problems/regressor/torque.hpp"

namespace robosolve::regressor {

using core::TrigMatrix;
using core::TrigPoly;

namespace {

// A case-file parameter: any scalar but a joint variable.

std::vector<ex> perJoint(const io::Node& node, int n) {
  io::requireJointEntries(node, n);
  std::vector<ex> out;
  for (int i = 0; i < n; ++i) out.push_back(io::parameter(node.at(i)));
  return out;
}

const io::Table& frictionTable() {
  static const io::Table t{"regressor.friction", "joint friction tau_f = F_v qdot + F_c sign(qdot)", {
      {"viscous", io::ScalarArray, "viscous coefficients, one per joint"},
      {"coulomb", io::ScalarArray, "Coulomb coefficients, one per joint"},
  }};
  return t;
}

const io::Table& motionTable() {
  static const io::Table t{"regressor.motion", "a motion q(t) along which tau(t) = Y a is evaluated", {
      io::Field{"q", io::ScalarArray, "q_i(t), one expression in t per joint"}.required(),
      io::Field{"times", io::ScalarArray, "the instants (at most 1000, |t| <= 1e6)"}.required(),
  }};
  return t;
}

Friction readFriction(const io::Node& node, int n, const core::Values& values) {
  node.allowOnly(frictionTable());
  Friction f;
  if (auto v = node.find("viscous")) f.viscous = perJoint(*v, n);
  if (auto v = node.find("coulomb")) f.coulomb = perJoint(*v, n);
  for (const auto& [key, coefficients] : {std::pair{"viscous", &f.viscous}, {"coulomb", &f.coulomb}})
    for (std::size_t i = 0; i < coefficients->size(); ++i)
      io::requireNonnegative((*coefficients)[i], values, fmt::format("{}[{}]", node.childPath(key), i),
                             "friction coefficient (friction dissipates)");
  return f;
}

}  // namespace

std::vector<core::symbol> readKnown(const io::Node& node) {
  node.requireArray();
  std::vector<core::symbol> out;
  for (size_t i = 0; i < node.size(); ++i) {
    io::Node k = node.at(i);
    std::string name = k.string();
    if (std::string why = core::parameterNameProblem(name); !why.empty())
      throw InputError(k.path(), why == "not a symbol name" ? "\"" + name + "\" is not a symbol name" : why);
    if (core::isJointVariable(name)) throw InputError(k.path(), name + " is a joint variable, not a parameter");
    out.push_back(core::sym(name));
  }
  return out;
}

namespace {

Motion readMotion(const io::Node& node, int n) {
  node.allowOnly(motionTable());
  Motion m;
  io::Node qn = node.at("q");
  io::requireJointEntries(qn, n);
  for (int i = 0; i < n; ++i) m.q.push_back(io::parameter(qn.at(i)));
  io::Node tn = node.at("times");
  io::requireInstantList(tn);
  if (tn.size() == 0) throw InputError(tn.path(), "expected at least one time");
  for (size_t i = 0; i < tn.size(); ++i) {
    double t = tn.at(i).number();
    if (!std::isfinite(t) || std::fabs(t) > 1e6) throw InputError(tn.at(i).path(), "expected a finite time (|t| <= 1e6)");
    m.times.push_back(t);
  }
  return m;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("regressor", "tau = Y(q, qdot, qdd) a with a minimal set of dynamic coefficients", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      io::common("qdot"), {"qddot", io::ScalarArray, "joint accelerations, one per joint"}, io::common("coordinates"),
      io::anyRobotField(), problems::modelField(),
      io::Field{"terms", io::String, "the part of the model parametrized: all (M qdd + c + g + friction, the default), "
                                     "inertia (M qdd) or gravity (g)"}.oneOfStrings({"all", "inertia", "gravity"}),
      io::Field{"friction", io::Object, "joint friction"}.of(frictionTable()),
      {"known", io::StringArray, "symbols that are known (not dynamic coefficients)"},
      {"reference", io::Bool, "the Slotine-Li form Y(q, qdot, qdot_r, qddot_r)"},
      io::Field{"motion", io::Object, "tau along a motion q(t)"}.of(motionTable()),
  });
  return t;
}

RegressorCase readRegressorCase(const io::Node& root) {
  root.allowOnly(caseTable());
  RegressorCase c;
  c.common = io::readCommon(root);
  problems::RobotOrModel source = problems::readRobotOrModel(root, c.common, /*needMasses=*/true);
  if (source.robot) c.robot = std::move(*source.robot);
  c.dh = std::move(source.dh);
  if (c.dh) c.dh->exactConstants = true;  // the base-parameter reduction is exact
  c.given = std::move(source.given);
  const int n = c.dof();
  if (n > core::kSymbolicModelJoints)
    throw InputError(c.given ? "model.M" : c.dh ? "robot.dh" : "robot.joints", model::symbolicModelJointsMessage("regressor", n));
  if (auto t = root.find("terms")) {
    const std::string s = t->string();
    if (s == "all")
      c.terms = Terms::All;
    else if (s == "inertia")
      c.terms = Terms::Inertia;
    else if (s == "gravity")
      c.terms = Terms::Gravity;
    else
      throw InputError(t->path(), "expected \"all\", \"inertia\" or \"gravity\", got \"" + s + "\"");
  }
  if (c.terms != Terms::All) {
    const char* name = c.terms == Terms::Inertia ? "inertia" : "gravity";
    if (root.has("reference") && root.at("reference").boolean())
      throw InputError(root.childPath("reference"), "the Slotine-Li regressor needs terms \"all\"");
    if (root.has("friction"))
      throw InputError(root.childPath("friction"), fmt::format("friction is part of terms \"all\" only (got terms \"{}\")", name));
    const bool hasGravity = c.given ? c.given->g.has_value() : c.dh ? c.dh->gravity.has_value() : c.robot.gravity.has_value();
    if (c.terms == Terms::Gravity && !hasGravity)
      throw InputError(c.given ? "model.g" : "robot.gravity", "missing field (terms \"gravity\" parametrizes g(q))");
  }
  if (auto f = root.find("friction")) c.friction = readFriction(*f, n, c.common.values);
  if (auto k = root.find("known")) c.known = readKnown(*k);
  if (auto r = root.find("reference")) c.reference = r->boolean();
  if (auto q = root.find("qddot")) {
    io::requireJointEntries(*q, n);
    c.qddot = q->scalars();
  }
  if (auto m = root.find("motion")) c.motion = readMotion(*m, n);
  if (c.motion && c.reference) throw InputError(root.childPath("motion"), "a motion gives tau, not the Slotine-Li form (drop \"reference\")");
  problems::checkJointVectors(c.common, n, root);
  return c;
}

namespace {


std::set<ex, GiNaC::ex_is_less> symbolsOf(const std::vector<ex>& es) {
  std::set<ex, GiNaC::ex_is_less> out;
  for (const auto& e : es)
    for (const auto& s : core::freeSymbols(e)) out.insert(s);
  return out;
}

std::set<ex, GiNaC::ex_is_less> tauSymbols(const std::vector<TrigPoly>& tau) {
  std::set<ex, GiNaC::ex_is_less> out;
  for (const auto& t : tau)
    for (const auto& [k, c] : t.terms())
      for (const auto& s : core::freeSymbols(c))
        if (!core::isJointVariable(s.get_name())) out.insert(s);
  return out;
}

// The default known symbols: the kinematic parameters (lengths, offsets, DH table, gravity; none for a given model).
std::vector<core::symbol> defaultKnown(const RegressorCase& c) {
  std::vector<ex> es;
  for (const auto& link : linkParameters(c)) es.insert(es.end(), link.kinematic.begin(), link.kinematic.end());
  std::vector<core::symbol> out;
  for (const auto& s : symbolsOf(es)) out.push_back(GiNaC::ex_to<core::symbol>(s));
  // by name: GiNaC's own order of symbols depends on addresses, so it changes from build to build
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return core::naturalLess(a.get_name(), b.get_name()); });
  return out;
}

// The unknowns of tau, ordered link by link (dynamic, inertias, then kinematic), then payload, friction, gravity.
std::vector<Unknown> unknownsOf(const RegressorCase& c, const std::set<ex, GiNaC::ex_is_less>& inTau,
                                const std::set<ex, GiNaC::ex_is_less>& known) {
  std::vector<Unknown> out;
  std::set<ex, GiNaC::ex_is_less> seen;
  auto add = [&](const ex& e, int group, bool inertia) {
    std::vector<core::symbol> syms = core::freeSymbols(e);
    std::sort(syms.begin(), syms.end(), [](const auto& a, const auto& b) { return core::naturalLess(a.get_name(), b.get_name()); });
    for (const auto& s : syms) {
      if (known.count(s) || !inTau.count(s) || seen.count(s)) continue;
      seen.insert(s);
      out.push_back(Unknown{s, group, static_cast<int>(out.size()), inertia});
    }
  };
  const int n = c.dof();
  const auto links = linkParameters(c);
  for (size_t k = 0; k + 1 < links.size(); ++k) {  // the last entry is gravity
    const int group = static_cast<int>(k) < n ? static_cast<int>(k) : n;  // the payload: group n
    for (const auto& e : links[k].dynamic) add(e, group, false);
    for (const auto& e : links[k].inertia) add(e, group, true);
    for (const auto& e : links[k].kinematic) add(e, group, false);
  }
  for (int i = 0; i < n; ++i) {
    if (!c.friction.viscous.empty()) add(c.friction.viscous[i], n + 1, false);
    if (!c.friction.coulomb.empty()) add(c.friction.coulomb[i], n + 1, false);
  }
  if (!links.empty())
    for (const auto& e : links.back().kinematic) add(e, n + 2, false);
  std::vector<ex> rest(inTau.begin(), inTau.end());  // a given model's coefficients, by name
  std::sort(rest.begin(), rest.end(), [](const ex& a, const ex& b) {
    return core::naturalLess(GiNaC::ex_to<core::symbol>(a).get_name(), GiNaC::ex_to<core::symbol>(b).get_name());
  });
  for (const auto& s : rest) add(s, n + 3, false);
  return out;
}

}  // namespace

std::vector<LinkParameters> linkParameters(const RegressorCase& c) {
  std::vector<LinkParameters> out;
  if (c.given) return out;
  if (c.dh) {
    for (const auto& r : c.dh->rows) {
      LinkParameters l;
      l.dynamic = {r.m.value_or(0), r.com[0], r.com[1], r.com[2]};
      for (int i = 0; i < 3; ++i)
        for (int j = i; j < 3; ++j) l.inertia.push_back(r.inertia[i][j]);
      l.kinematic = {r.a, r.alpha, r.d, r.theta};
      out.push_back(l);
    }
    LinkParameters g;
    if (c.dh->gravity) g.kinematic.assign(c.dh->gravity->begin(), c.dh->gravity->end());
    out.push_back(g);
    return out;
  }
  for (const auto& j : c.robot.joints) out.push_back({{j.m.value_or(0), j.dc, j.dcy}, {j.I}, {j.l, j.offset}});
  if (c.robot.payload) out.push_back({{c.robot.payload->m}, {c.robot.payload->I}, {}});
  LinkParameters g;
  if (c.robot.gravity) g.kinematic = {(*c.robot.gravity)[0], (*c.robot.gravity)[1]};
  out.push_back(g);
  return out;
}

Derived deriveRegressor(const RegressorCase& c) {
  Derived d;
  model::DynamicModel m = c.dh      ? model::DynamicModel::fromDH(*c.dh, model::dhKinematics(*c.dh))
                         : c.given ? model::DynamicModel::fromGiven(c.given->M, c.given->prismatic, c.given->g)
                                   : model::DynamicModel::fromRobot(c.robot);
  d.M = std::move(m.M);
  d.prismatic = std::move(m.prismatic);
  d.terms = std::move(m.terms);
  d.tau = jointTorques(d.M, d.terms, c.friction, c.reference, c.terms);
  std::vector<core::symbol> known = c.known ? *c.known : defaultKnown(c);
  std::set<ex, GiNaC::ex_is_less> knownSet(known.begin(), known.end());
  const auto inTau = tauSymbols(d.tau);
  if (c.known) {
    auto defs = symbolsOf([&] {
      std::vector<ex> v;
      for (const auto& [s, val] : c.common.values.map) v.push_back(val);
      return v;
    }());
    for (size_t i = 0; i < known.size(); ++i)
      if (!inTau.count(known[i]) && !defs.count(known[i]))
        throw InputError(fmt::format("known[{}]", i), known[i].get_name() + " does not appear in the model");
  }
  for (const auto& s : known)
    if (inTau.count(s)) d.known.push_back(s);
  d.unknowns = unknownsOf(c, inTau, knownSet);
  try {
    d.p = parametrize(d.tau, d.unknowns);
  } catch (const std::domain_error& e) {
    throw InputError(c.known ? "known" : (c.given ? "model" : "robot"),
                     std::string(e.what()) + ": list it in \"known\" or give it a number");
  }
  return d;
}

problems::Solution solveRegressor(const RegressorCase& c, const RegressorOptions& opt) {
  Derived d = deriveRegressor(c);
  problems::Solution out;
  out.report = regressorReport(c, d, opt);
  return out;
}

namespace {
std::vector<problems::Flag> regressorFlags(RegressorOptions& o) {
  return {{"--steps", "show tau, the candidate monomials, the grouping, then Y and a", &o.steps, ""}};
}
}  // namespace

problems::Kind& kind() {
  static problems::KindOf<RegressorCase, RegressorOptions> k{
      "regressor", "linear parametrization tau = Y a with a minimal set of dynamic coefficients", "docs/regressor.md",
      readRegressorCase, solveRegressor, regressorFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::regressor
