// Reading a `control` case: the common fields, the laws' own fields and the errors of docs/control.md.
#include <algorithm>
#include <map>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/names.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/problems/control/control.hpp"
#include "robosolve/problems/control/gains.hpp"
#include "robosolve/problems/regressor/regressor.hpp"
#include "robosolve/problems/trajectory/motion.hpp"

namespace robosolve::control {

namespace {

const std::vector<std::pair<std::string, Law>>& lawNames() {
  static const std::vector<std::pair<std::string, Law>> names = {
      {"fbl", Law::Fbl},       {"lyapunov", Law::Lyapunov},   {"slotine_li", Law::SlotineLi},
      {"adaptive", Law::Adaptive}, {"energy", Law::Energy},   {"impedance", Law::Impedance},
      {"force", Law::Force},   {"ibvs", Law::Ibvs},           {"iterative_gravity", Law::IterativeGravity},
  };
  return names;
}

std::vector<std::string> lawList() {
  std::vector<std::string> out;
  for (const auto& [name, law] : lawNames()) out.push_back(name);
  return out;
}

const io::Table& frictionTable() {
  static const io::Table t{"control.friction", "joint friction tau_f = F_v qdot", {
      io::Field{"viscous", io::Scalar | io::ScalarArray, "viscous coefficients: one per joint, or one for all"}.required(),
  }};
  return t;
}

const io::Table& desiredTable() {
  static const io::Table t{"control.desired", "the desired joint motion, expressions in t", {
      {"q", io::ScalarArray, "qd_i(t), one per joint (default: the symbols qd1..qdn)"},
      {"qdot", io::ScalarArray, "dqd_i(t) (default: d/dt of q, or the symbols dqd1..dqdn)"},
      {"qddot", io::ScalarArray, "ddqd_i(t) (default: d/dt of qdot, or the symbols ddqd1..ddqdn)"},
  }};
  return t;
}

const io::Table& systemTable() {
  static const io::Table t{"control.system", "the 1-dof contact: m x'' + b x' + k (x - x0) = F, Fc = k (x - x0)", {
      io::Field{"m", io::Scalar, "the mass"}.required(),
      io::Field{"b", io::Scalar, "the damping"}.required(),
      io::Field{"k", io::Scalar, "the contact stiffness"}.required(),
      {"x0", io::Scalar, "the rest position of the environment (default 0)"},
  }};
  return t;
}

const io::Table& featureTable() {
  static const io::Table t{"control.feature", "a point feature in the image plane", {
      io::Field{"u", io::Scalar, "its horizontal image coordinate"}.required(),
      io::Field{"v", io::Scalar, "its vertical image coordinate"}.required(),
      {"Z", io::Scalar, "its depth in the camera frame (positive; required for the features)"},
  }};
  return t;
}

const io::Table& simulationTable() {
  static const io::Table t{"control.simulate", "the closed loop on the robot's own dynamics (--simulate)", {
      {"q0", io::ScalarArray, "the initial configuration (default: the case's q)"},
      {"qdot0", io::ScalarArray, "the initial velocity (default: the case's qdot, else 0)"},
      {"duration", io::Scalar, "the simulated time [s] (default 5)"},
      {"gamma", io::Scalar | io::ScalarArray, "adaptive: the adaptation gain Gamma, one for all or one per coefficient (default 1)"},
      {"a_hat0", io::ScalarArray, "adaptive: the initial estimate of a (default 0)"},
      io::Field{"plant", io::Map, "values of the simulated robot that differ from the law's (robustness)"}.entries(io::Scalar),
  }};
  return t;
}

// The fields each law takes besides the common ones (problem, name, description, values, expect, units).
const std::map<Law, std::vector<std::string>>& lawFields() {
  static const std::vector<std::string> robot = {"robot", "model", "coordinates", "q", "qdot", "t", "friction", "desired"};
  static const auto with = [](std::vector<std::string> extra) {
    std::vector<std::string> all = robot;
    all.insert(all.end(), extra.begin(), extra.end());
    return all;
  };
  static const std::map<Law, std::vector<std::string>> fields = {
      {Law::Fbl, with({"kp", "kd", "poles", "omega", "zeta", "simulate"})},
      {Law::Lyapunov, with({"kp", "kd", "simulate"})},
      {Law::Impedance, with({"kp", "kd", "poles", "omega", "zeta", "md", "force"})},
      {Law::SlotineLi, with({"kp", "kd", "lambda", "simulate"})},
      {Law::Adaptive, with({"kp", "kd", "lambda", "known", "simulate"})},
      {Law::IterativeGravity, {"robot", "model", "coordinates", "kp", "kd", "qd", "desired", "q0", "u0", "tolerance"}},
      {Law::Energy, {"robot", "model", "coordinates", "q", "qdot", "friction", "target", "gamma", "tau_max"}},
      {Law::Force, {"system", "kp", "ki", "ff", "fd"}},
      {Law::Ibvs, {"focal", "features", "combine", "twist", "desired", "gain"}},
  };
  return fields;
}

std::string lawNameOf(Law law) {
  for (const auto& [name, l] : lawNames())
    if (l == law) return name;
  return "";
}

// Fields of the table that this law does not take: "kd: not used by law energy".
void allowLawFields(const io::Node& root, Law law) {
  root.allowOnly(caseTable());
  const auto& own = lawFields().at(law);
  static const std::vector<std::string> always = {"problem", "name", "description", "values", "expect", "units", "law"};
  for (auto it = root.json().begin(); it != root.json().end(); ++it) {
    const std::string& key = it.key();
    if (std::find(always.begin(), always.end(), key) != always.end()) continue;
    if (std::find(own.begin(), own.end(), key) == own.end())
      throw InputError(root.childPath(key), fmt::format("not used by law {} (its fields: {})", lawNameOf(law), core::join(own, ", ")));
  }
}

// No symbol of a parameter (a gain, a coefficient) is a joint variable or the time t.
ex parameterOf(const io::Node& n) {
  const ex e = io::parameter(n);
  for (const auto& s : core::freeSymbols(e))
    if (s.get_name() == "t")
      throw InputError(n.path(), "t is the time of the desired motion, not a parameter");
  return e;
}

// A desired entry: an expression in t and the parameters, no joint variable.
std::vector<ex> desiredEntries(const io::Node& node, int n) {
  io::requireJointEntries(node, n);
  std::vector<ex> out;
  for (int i = 0; i < n; ++i) {
    const io::Node e = node.at(static_cast<size_t>(i));
    const ex v = e.scalar();
    for (const auto& s : core::freeSymbols(v))  // the desired motion's own symbols qd_i are allowed
      if (core::isJointVariable(s.get_name()) && core::splitIndexed(s.get_name()).stem != "qd")
        throw InputError(e.path(), s.get_name() + " is not allowed here (the desired motion is a function of t)");
    out.push_back(v);
  }
  return out;
}

Desired readDesired(const io::Node* node, int n) {
  const core::symbol& t = trajectory::timeSymbol();
  Desired d;
  std::optional<std::vector<ex>> q, dq, ddq;
  if (node) {
    node->requireObject();
    node->allowOnly(desiredTable());
    if (auto v = node->find("q")) q = desiredEntries(*v, n);
    if (auto v = node->find("qdot")) dq = desiredEntries(*v, n);
    if (auto v = node->find("qddot")) ddq = desiredEntries(*v, n);
  }
  const auto derivative = [&](const std::vector<ex>& v) {
    std::vector<ex> out;
    for (const auto& e : v) out.push_back(e.diff(t));
    return out;
  };
  const auto symbols = [&](const char* stem) {
    std::vector<ex> out;
    for (int i = 0; i < n; ++i) out.push_back(std::string(stem) == "qd" ? ex(core::qd(i)) : ex(core::sym(fmt::format("{}{}", stem, i + 1))));
    return out;
  };
  d.q = q ? *q : symbols("qd");
  d.dq = dq ? *dq : q ? derivative(*q) : symbols("dqd");
  d.ddq = ddq ? *ddq : (dq || q) ? derivative(d.dq) : symbols("ddqd");
  for (const auto* v : {&d.q, &d.dq, &d.ddq})
    for (const auto& e : *v) d.inTime = d.inTime || e.has(t);
  return d;
}

std::vector<ex> readFriction(const io::Node& node, int n, const core::Values& values) {
  node.requireObject();
  node.allowOnly(frictionTable());
  std::vector<ex> fv;
  const io::Node v = node.at("viscous");
  for (const auto& e : io::jointEntries(v, n, {.oneForAll = true})) {
    fv.push_back(parameterOf(*e));
    io::requireNonnegative(fv.back(), values, e->path(), "friction coefficient (friction dissipates)");
  }
  return fv;
}

// values: no joint variable, no t (the state is q, qdot, t); qd_i are the desired positions' own symbols.
void checkValueNames(const io::Node& root) {
  auto v = root.find("values");
  if (!v || !v->json().is_object()) return;
  for (auto it = v->json().begin(); it != v->json().end(); ++it) {
    const std::string& key = it.key();
    const bool desired = core::splitIndexed(key).stem == "qd";
    if (key == "t" || (core::isJointVariable(key) && !desired))
      throw InputError(v->childPath(key), "a joint or trajectory variable cannot be given a value (use q, qdot, t)");
  }
}

std::vector<std::string> desiredValueNames(int n) {
  std::vector<std::string> out;
  for (int i = 0; i < n; ++i) out.push_back(core::qd(i).get_name());
  return out;
}

JointSpace readJointSpace(const io::Node& root, const io::CaseCommon& common) {
  if (root.has("robot") && root.has("model"))
    throw InputError(root.childPath("robot"), "give either \"robot\" (planar chain) or \"model\" ({\"M\", \"g\"}), not both");
  problems::robotOrModel(root, /*bothAllowed=*/false);
  JointSpace js{cartesian::readSource(root, common, "control"), {}, false, {}, std::nullopt};
  const int n = js.source.dof();
  // t is the time of the desired motion: a model that depends on it would be differentiated as if constant
  const core::symbol& t = trajectory::timeSymbol();
  for (const auto& [s, v] : common.values.map)
    if (v.has(t)) throw InputError(root.at("values").childPath(GiNaC::ex_to<core::symbol>(s).get_name()), "t is the time of the desired motion, not a value");
  const problems::Presenter pr = js.source.presenter();
  bool inTime = false;
  for (const auto& e : js.source.model.M.data) inTime = inTime || pr.expr(e).has(t);
  for (const auto& e : js.source.model.terms.g) inTime = inTime || pr.expr(e).has(t);
  if (inTime) throw InputError(js.source.given ? "model" : "robot", "t is the time of the desired motion, not a parameter of the robot");
  js.fv.assign(static_cast<size_t>(n), ex(0));
  if (auto f = root.find("friction")) {
    js.fv = readFriction(*f, n, common.values);
    js.friction = true;
  }
  const auto d = root.find("desired");
  js.desired = readDesired(d ? &*d : nullptr, n);
  if (auto t = root.find("t")) {
    const ex v = parameterOf(*t);
    if (v.has(trajectory::timeSymbol())) throw InputError(t->path(), "expected the instant, got t itself");
    js.t = v;
  }
  return js;
}

std::string stringOf(const io::Node& n, const std::vector<std::string>& allowed) {
  const std::string s = n.string();
  if (std::find(allowed.begin(), allowed.end(), s) == allowed.end()) {
    std::vector<std::string> quoted;
    for (const auto& a : allowed) quoted.push_back("\"" + a + "\"");
    throw InputError(n.path(), fmt::format("expected {}, got \"{}\"",
                                           quoted.size() == 2 ? quoted[0] + " or " + quoted[1] : "one of " + core::join(quoted, ", "), s));
  }
  return s;
}

EnergyLaw readEnergy(const io::Node& root, const JointSpace& js, const core::Values& values) {
  EnergyLaw e;
  const io::Node target = root.at("target");
  e.kinetic = stringOf(target, {"kinetic", "max_decrease"}) == "kinetic";
  const int n = js.source.dof();
  if (e.kinetic) {
    if (root.has("tau_max")) throw InputError(root.childPath("tau_max"), "applies to target \"max_decrease\"");
    if (!root.has("gamma")) throw InputError(root.childPath("gamma"), "missing field (dT/dt = -gamma T)");
    e.gamma = parameterOf(root.at("gamma"));
    if (auto g = io::number(e.gamma, values); g && !(*g > 0))
      throw InputError(root.childPath("gamma"), "expected a positive decay rate (dT/dt = -gamma T)");
    return e;
  }
  if (root.has("gamma")) throw InputError(root.childPath("gamma"), "applies to target \"kinetic\" (dT/dt = -gamma T)");
  if (js.friction) throw InputError(root.childPath("friction"), "not with target \"max_decrease\" (dE/dt = dq^T tau holds without dissipation)");
  if (!root.has("tau_max")) throw InputError(root.childPath("tau_max"), "missing field (the torque bounds |tau_i| <= tau_max_i)");
  for (const auto& node : io::jointEntries(root.at("tau_max"), n, {.oneForAll = true})) {
    const ex v = parameterOf(*node);
    const auto x = io::number(v, values);
    if (x && !(*x > 0)) throw InputError(node->path(), fmt::format("expected a positive torque bound, got {}", *x));
    e.tauMax.push_back(v);
  }
  return e;
}

ImpedanceLaw readImpedance(const io::Node& root, const TrackingGains& gains, const JointSpace& js, const core::Values& values) {
  const int n = js.source.dof();
  ImpedanceLaw law;
  if (auto md = root.find("md")) {
    law.md = readGain(*md, n);
    requireInvertible(*law.md, values, md->path(), "the law uses M Md^-1");
    for (int i = 0; i < n; ++i)
      if (auto v = io::number((*law.md)(i, i), values); v && !(*v > 0))
        throw InputError(md->path(), "the desired inertia must be positive definite");
  }
  // the robot's own M for poles when it is constant and diagonal (a Cartesian PP robot)
  bool constantDiagonalM = true;
  const model::DynamicModel& dyn = js.source.model;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      constantDiagonalM = constantDiagonalM && (i == j ? cartesian::isConstantInQ(dyn.M(i, j), js.source.prismatic) : dyn.M(i, j).isZero());
  if (gains.from != "kp and kd" && !law.md && constantDiagonalM) {
    law.mdForGains = true;
  } else if (gains.from != "kp and kd" && (!law.md || !law.md->diagonal))
    throw InputError(root.childPath("md"), "the desired inertia must be constant and diagonal to place poles (give \"md\", or \"kp\" and "
                                           "\"kd\" directly)");
  for (int i = 0; i < n; ++i) law.force.push_back(core::sym(fmt::format("F{}", i + 1)));
  if (auto f = root.find("force")) {
    io::requireJointEntries(*f, n);
    for (int i = 0; i < n; ++i) law.force[static_cast<size_t>(i)] = parameterOf(f->at(static_cast<size_t>(i)));
    law.forceGiven = true;
  }
  return law;
}

// A constant vector of n numbers-to-be (parameters allowed, evaluated with the values when solved).
std::vector<ex> constantEntries(const io::Node& node, int n) {
  io::requireJointEntries(node, n);
  std::vector<ex> out;
  for (int i = 0; i < n; ++i) out.push_back(parameterOf(node.at(static_cast<size_t>(i))));
  return out;
}

IterativeGravityLaw readIterativeGravity(const io::Node& root, const JointSpace& js, const core::Values& values) {
  const int n = js.source.dof();
  const cartesian::Source& s = js.source;
  if (s.given && !s.given->g) throw InputError(root.at("model").childPath("g"), "missing field (this law needs gravity)");
  bool gravity = false;
  for (const auto& e : s.model.terms.g) gravity = gravity || !e.isZero();
  const bool gravityGiven = s.robot ? s.robot->gravity.has_value() : s.dh ? s.dh->gravity.has_value() : true;
  if (!s.given && !gravityGiven) throw InputError(root.at("robot").childPath("gravity"), "missing field (this law needs gravity)");
  if (!gravity) throw InputError(s.given ? "model.g" : "robot", "g(q) = 0 for every q (massless links?): there is no gravity to compensate");
  IterativeGravityLaw law;
  const bool qd = root.has("qd"), desired = root.has("desired");
  if (qd == desired) throw InputError(root.childPath("qd"), qd ? "give either \"qd\" or \"desired\", not both" : "missing field (the desired configuration)");
  if (qd) {
    law.qd = constantEntries(root.at("qd"), n);
  } else {
    const io::Node d = root.at("desired");
    d.requireObject();
    d.allowOnly(std::vector<std::string>{"q"});
    law.qd = constantEntries(d.at("q"), n);
    law.qdPath = "desired.q";
  }
  law.q0.assign(static_cast<size_t>(n), ex(0));
  law.u0.assign(static_cast<size_t>(n), ex(0));
  if (auto v = root.find("q0")) law.q0 = constantEntries(*v, n);
  if (auto v = root.find("u0")) law.u0 = constantEntries(*v, n);
  if (auto t = root.find("tolerance")) {
    const auto x = io::number(parameterOf(*t), values);
    if (!x || !(*x >= 1e-12)) throw InputError(t->path(), "expected a positive number, at least 1e-12");
    law.tolerance = *x;
  }
  return law;
}

SimulationFields readSimulation(const io::Node& node, int n, Law law) {
  node.requireObject();
  node.allowOnly(simulationTable());
  SimulationFields f;
  if (auto v = node.find("q0")) f.q0 = constantEntries(*v, n);
  if (auto v = node.find("qdot0")) f.qdot0 = constantEntries(*v, n);
  if (auto v = node.find("duration")) f.duration = parameterOf(*v);
  for (const char* key : {"gamma", "a_hat0"})
    if (node.has(key) && law != Law::Adaptive) throw InputError(node.childPath(key), "applies to law adaptive");
  if (auto v = node.find("gamma")) {
    if (v->json().is_array()) {
      f.gamma = std::vector<ex>{};
      for (size_t i = 0; i < v->size(); ++i) f.gamma->push_back(parameterOf(v->at(i)));
    } else {
      f.gamma = std::vector<ex>{parameterOf(*v)};
    }
  }
  if (auto v = node.find("a_hat0")) {
    v->requireArray();
    f.aHat0 = std::vector<ex>{};
    for (size_t i = 0; i < v->size(); ++i) f.aHat0->push_back(parameterOf(v->at(i)));
  }
  if (auto pl = node.find("plant")) {
    pl->requireObject();
    for (auto it = pl->json().begin(); it != pl->json().end(); ++it) {
      const std::string where = pl->childPath(it.key());
      if (std::string why = core::parameterNameProblem(it.key()); !why.empty()) throw InputError(where, why);
      if (core::isJointVariable(it.key()) || it.key() == "t") throw InputError(where, "a joint or trajectory variable is not a plant value");
      f.plant.emplace_back(core::sym(it.key()), parameterOf(io::Node(it.value(), where)));
    }
  }
  return f;
}

ForceLaw readForce(const io::Node& root, const core::Values& values) {
  ForceLaw f;
  const io::Node sys = root.at("system");
  sys.requireObject();
  sys.allowOnly(systemTable());
  f.m = parameterOf(sys.at("m"));
  f.b = parameterOf(sys.at("b"));
  f.k = parameterOf(sys.at("k"));
  if (auto x0 = sys.find("x0")) f.x0 = parameterOf(*x0);
  if (!root.has("fd")) throw InputError(root.childPath("fd"), "missing field (the desired contact force)");
  f.fd = parameterOf(root.at("fd"));
  for (auto [key, dst] : {std::pair{"kp", &f.kp}, {"ki", &f.ki}, {"ff", &f.ff}})
    if (auto v = root.find(key)) *dst = parameterOf(*v);
  if (auto m = io::number(f.m, values); m && !(*m > 0)) throw InputError(sys.childPath("m"), "the mass must be positive");
  if (auto b = io::number(f.b, values); b && !(*b >= 0)) throw InputError(sys.childPath("b"), "the damping must be nonnegative");
  if (auto k = io::number(f.k, values); k && !(*k > 0))
    throw InputError(sys.childPath("k"), "the contact stiffness must be positive (Fc = k (x - x0))");
  if (f.k.is_zero()) throw InputError(sys.childPath("k"), "the contact stiffness must be positive (Fc = k (x - x0))");
  if (auto s = io::number(1 + f.kp, values); (s && *s == 0) || (1 + f.kp).is_zero())
    throw InputError(root.childPath("kp"), "kp = -1 gives k (1 + kp) = 0: the loop has no stiffness");
  return f;
}

std::vector<Feature> readFeatures(const io::Node& node, bool needDepth, const core::Values& values) {
  node.requireArray();
  if (node.size() == 0) throw InputError(node.path(), "expected at least one feature");
  std::vector<Feature> out;
  for (size_t i = 0; i < node.size(); ++i) {
    const io::Node f = node.at(i);
    f.requireObject();
    f.allowOnly(featureTable());
    Feature p{parameterOf(f.at("u")), parameterOf(f.at("v")), 1};
    if (needDepth) {
      if (!f.has("Z")) throw InputError(f.childPath("Z"), "missing field (the depth of the feature)");
      p.Z = parameterOf(f.at("Z"));
      if (auto z = io::number(p.Z, values); z && !(*z > 0)) throw InputError(f.childPath("Z"), "the depth must be positive");
    } else if (f.has("Z")) {
      throw InputError(f.childPath("Z"), "not used by a desired feature (the depth is that of the current one)");
    }
    out.push_back(p);
  }
  return out;
}

IbvsLaw readIbvs(const io::Node& root, const core::Values& values) {
  IbvsLaw b;
  if (!root.has("focal")) throw InputError(root.childPath("focal"), "missing field (the focal length lambda)");
  b.focal = parameterOf(root.at("focal"));
  if (auto f = io::number(b.focal, values); f && !(*f > 0)) throw InputError(root.childPath("focal"), "the focal length must be positive");
  b.features = readFeatures(root.at("features"), true, values);
  if (auto c = root.find("combine")) b.average = stringOf(*c, {"stack", "average"}) == "average";
  if (auto tw = root.find("twist")) {
    tw->requireArray();
    if (tw->size() != 6) throw InputError(tw->path(), fmt::format("expected 6 entries (V, Omega in the camera frame), got {}", tw->size()));
    std::vector<ex> v;
    for (size_t i = 0; i < 6; ++i) v.push_back(parameterOf(tw->at(i)));
    b.twist = v;
  }
  if (auto d = root.find("desired")) {
    // [{u, v}, ...] or the stacked s_d = [u_1, v_1, u_2, v_2, ...]
    if (d->json().is_array() && d->size() > 0 && !d->at(0).json().is_object()) {
      if (d->size() != 2 * b.features.size())
        throw InputError(d->path(), fmt::format("expected {} entries (u_1, v_1, ... one pair per feature), got {}", 2 * b.features.size(), d->size()));
      std::vector<Feature> sd;
      for (size_t i = 0; i < b.features.size(); ++i) sd.push_back(Feature{parameterOf(d->at(2 * i)), parameterOf(d->at(2 * i + 1)), 1});
      b.desired = sd;
    } else {
      b.desired = readFeatures(*d, false, values);
    }
    if (b.desired->size() != b.features.size())
      throw InputError(d->path(), fmt::format("expected {} desired features (one per feature), got {}", b.features.size(), b.desired->size()));
  }
  if (auto g = root.find("gain")) {
    if (!b.desired) throw InputError(g->path(), "applies with \"desired\" (V = k J^# (s_d - s))");
    b.gain = parameterOf(*g);
  }
  return b;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("control", "control laws: their terms, gains, values at a state", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      io::common("qdot"), io::common("coordinates"), io::anyRobotField(), problems::modelField(),
      io::Field{"law", io::String, "the control law"}.oneOfStrings(lawList()).required(),
      {"t", io::Scalar, "the instant where numbers are reported (with q, qdot)"},
      io::Field{"friction", io::Object, "viscous joint friction"}.of(frictionTable()),
      {"desired", io::Any,
       "the desired motion {q, qdot, qddot} in t (joint-space laws), or the desired features [{u, v}, ...] (ibvs)"},
      {"kp", io::Scalar | io::ScalarArray | io::ScalarMatrix, "the proportional gain: a scalar (times I), a list (diagonal) or a matrix; force: the scalar kp"},
      {"kd", io::Scalar | io::ScalarArray | io::ScalarMatrix, "the derivative gain: a scalar, a list or a matrix"},
      {"poles", io::ScalarArray | io::ScalarMatrix, "the error poles, one pair [p1, p2] per joint (or one pair for all)"},
      {"omega", io::Scalar | io::ScalarArray, "the natural frequency: Kp = omega^2 (with zeta)"},
      {"zeta", io::Scalar | io::ScalarArray, "the damping ratio: Kd = 2 zeta omega"},
      {"lambda", io::Scalar | io::ScalarArray | io::ScalarMatrix, "slotine_li: Lambda in dqr = dqd + Lambda e"},
      io::Field{"target", io::String, "energy: the kinetic energy's decay, or the fastest decrease of E"}.oneOfStrings({"kinetic", "max_decrease"}),
      {"gamma", io::Scalar, "energy: the decay rate in dT/dt = -gamma T"},
      {"tau_max", io::Scalar | io::ScalarArray, "energy: the torque bounds |tau_i| <= tau_max_i"},
      io::Field{"system", io::Object, "force: the 1-dof contact"}.of(systemTable()),
      {"ki", io::Scalar, "force: the integral gain"},
      {"ff", io::Scalar, "force: the feedforward gain on Fd"},
      {"fd", io::Scalar, "force: the desired contact force"},
      {"focal", io::Scalar, "ibvs: the focal length lambda"},
      io::Field{"features", io::ArrayOf, "ibvs: the point features"}.of(featureTable()),
      io::Field{"combine", io::String, "ibvs: stack the J_p (2k x 6) or average them"}.oneOfStrings({"stack", "average"}),
      {"twist", io::ScalarArray, "ibvs: a camera twist (V, Omega), 6 entries"},
      {"gain", io::Scalar, "ibvs: k in V = k J^# (s_d - s)"},
      {"known", io::StringArray, "adaptive: the dynamic parameters that are known (default: lengths, offsets, gravity)"},
      {"qd", io::ScalarArray, "iterative_gravity: the desired configuration (or desired.q)"},
      {"q0", io::ScalarArray, "iterative_gravity: the configuration the first PD starts from, at rest (default 0)"},
      {"u0", io::ScalarArray, "iterative_gravity: the initial bias u_{-1} (default 0)"},
      {"tolerance", io::Scalar, "iterative_gravity: i_min is the first step whose error bound is below it (default 0.01)"},
      io::Field{"simulate", io::Object, "fbl, lyapunov, slotine_li, adaptive: the closed loop's start, length and plant"}.of(simulationTable()),
      {"md", io::Scalar | io::ScalarArray | io::ScalarMatrix, "impedance: the desired inertia Md (constant; default M(q))"},
      {"force", io::ScalarArray, "impedance: the external force F on the joints (default: the symbols F1..Fn)"},
  });
  return t;
}

ControlCase readControlCase(const io::Node& root) {
  root.allowOnly(caseTable());
  ControlCase c;
  const io::Node lawNode = root.at("law");
  const std::string name = lawNode.string();
  const auto it = std::find_if(lawNames().begin(), lawNames().end(), [&](const auto& p) { return p.first == name; });
  if (it == lawNames().end())
    throw InputError(lawNode.path(), fmt::format("expected one of {}, got \"{}\"{}", core::join(lawList(), ", "), name,
                                                 core::didYouMean(name, lawList())));
  c.law = it->second;
  c.lawName = name;
  allowLawFields(root, c.law);
  checkValueNames(root);
  const bool jointSpace = c.law != Law::Force && c.law != Law::Ibvs;
  int n = 0;
  if (jointSpace) {
    if (auto j = root.find("robot"); j && j->json().is_object() && j->json().contains("joints") && j->json()["joints"].is_array())
      n = static_cast<int>(j->json()["joints"].size());
    else if (auto m = root.find("model"); m && m->json().is_object() && m->json().contains("M") && m->json()["M"].is_array())
      n = static_cast<int>(m->json()["M"].size());
  }
  c.common = io::readCommon(root, desiredValueNames(n));
  switch (c.law) {
    case Law::Fbl:
    case Law::Lyapunov:
    case Law::SlotineLi:
      c.joint = readJointSpace(root, c.common);
      c.gains = readTrackingGains(root, c.law, c.joint->source.dof(), c.common.values);
      break;
    case Law::Adaptive:
      c.joint = readJointSpace(root, c.common);
      c.gains = readTrackingGains(root, c.law, c.joint->source.dof(), c.common.values);
      c.adaptive = AdaptiveLaw{};
      if (auto k = root.find("known")) c.adaptive->known = regressor::readKnown(*k);
      break;
    case Law::Impedance:
      c.joint = readJointSpace(root, c.common);
      c.gains = readTrackingGains(root, c.law, c.joint->source.dof(), c.common.values);
      c.impedance = readImpedance(root, *c.gains, *c.joint, c.common.values);
      break;
    case Law::IterativeGravity:
      c.joint = readJointSpace(root, c.common);
      c.gains = readTrackingGains(root, c.law, c.joint->source.dof(), c.common.values);
      c.iterative = readIterativeGravity(root, *c.joint, c.common.values);
      break;
    case Law::Energy:
      c.joint = readJointSpace(root, c.common);
      c.energy = readEnergy(root, *c.joint, c.common.values);
      break;
    case Law::Force:
      c.force = readForce(root, c.common.values);
      break;
    case Law::Ibvs:
      c.ibvs = readIbvs(root, c.common.values);
      break;
    default:
      break;
  }
  if (auto sim = root.find("simulate")) c.simulation = readSimulation(*sim, c.joint->source.dof(), c.law);
  return c;
}

}  // namespace robosolve::control
