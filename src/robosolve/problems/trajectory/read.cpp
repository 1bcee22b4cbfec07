// Reading a `trajectory` case: every field and error of docs/trajectory.md (spec section 8).
#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/given_model.hpp"
#include "robosolve/problems/trajectory/trajectory.hpp"

namespace robosolve::trajectory {

namespace {

std::string shortNumber(double x) { return fmt::format("{}", x); }

// t, e and joint variables may not be parameters (before readCommon, whose message is more general).
void checkValueNames(const io::Node& root) {
  auto v = root.find("values");
  if (!v || !v->json().is_object()) return;
  for (auto it = v->json().begin(); it != v->json().end(); ++it) {
    if (it.key() == "t" || core::isJointVariable(it.key()))
      throw InputError(v->childPath(it.key()), "reserved name (time t or a joint variable)");
    if (it.key() == "e") throw InputError(v->childPath(it.key()), "reserved name (SymPy reads e as Euler's number)");
  }
}

// Every symbol of a parameter must not be t or a joint variable.
void checkParameter(const ex& e, const std::string& where) {
  for (const auto& s : core::freeSymbols(e))
    if (s.get_name() == "t" || core::isJointVariable(s.get_name()))
      throw InputError(where, s.get_name() + ": reserved name (time t or a joint variable), not a parameter");
}

model::Robot readRobotBlock(const io::Node& root, const core::Values& values) {
  io::Node rn = root.at("robot");
  if (auto jn = rn.find("joints"); jn && jn->json().is_array())
    for (size_t i = 0; i < jn->size(); ++i)
      if (jn->at(i).json().is_object() && !jn->at(i).has("m"))
        throw InputError(jn->at(i).childPath("m"), "missing mass (the inverse dynamics needs every link's mass)");
  model::Robot robot = io::readRobot(rn, io::readCoordinates(root), /*needMasses=*/true);
  // t is the time of the motion: a robot parameter in t would be differentiated as if it moved
  for (const auto& p : model::robotParameters(robot)) checkParameter(p.value, rn.path() + "." + p.path);
  io::checkMassesAndInertias(robot, values, rn);
  return robot;
}

// A DH table: no parameter in t or a joint variable either (the reader keeps q_i in its own field).
model::DHRobot readDHRobotBlock(const io::Node& root, const core::Values& values) {
  io::Node rn = root.at("robot");
  model::DHRobot robot = io::readCaseDHRobot(root, rn, /*needMasses=*/true, values);
  for (const auto& p : model::robotParameters(robot)) checkParameter(p.value, rn.path() + "." + p.path);
  return robot;
}

// Replaces every sin(...) / cos(...) by a placeholder, so that what remains shows polynomial use.
struct HideTrig : GiNaC::map_function {
  ex operator()(const ex& e) override {
    if (GiNaC::is_a<GiNaC::function>(e)) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
      if (name == "sin" || name == "cos") return core::sym("(trig)");
    }
    return e.map(*this);
  }
};

std::string inferJointTypes(const io::Node& mn) {
  std::vector<ex> entries;
  io::Node Mn = mn.at("M");
  for (const auto& row : Mn.scalarMatrix())
    for (const auto& e : row) entries.push_back(e);
  if (auto g = mn.find("g"); g && g->json().is_array())
    for (const auto& e : g->scalars()) entries.push_back(e);
  const size_t n = Mn.size();
  std::string types(n, 'R');
  HideTrig hide;
  for (const auto& e : entries) {
    ex rest = hide(e);
    for (size_t j = 0; j < n; ++j)
      if (rest.has(core::q(static_cast<int>(j)))) types[j] = 'P';
  }
  return types;
}

problems::GivenModel readModelBlock(const io::Node& root) {
  io::Node mn = root.at("model");
  if (auto Mn = mn.find("M"); Mn && Mn->json().is_array()) {
    auto rows = Mn->scalarMatrix();
    const size_t n = rows.size();
    bool symmetric = n > 0 && rows[0].size() == n;
    for (size_t i = 0; symmetric && i < n; ++i)
      for (size_t k = i + 1; k < n; ++k) symmetric = symmetric && (rows[i][k] - rows[k][i]).expand().is_zero();
    if (!symmetric) throw InputError(Mn->path(), "expected a symmetric matrix");
  }
  if (mn.json().is_object() && !mn.has("joints") && mn.has("M")) {
    // "joints" is optional here: a variable that appears outside cos/sin is a prismatic position
    nlohmann::json copy = mn.json();
    copy["joints"] = inferJointTypes(mn);
    return problems::readGivenModel(io::Node(copy, mn.path()));
  }
  return problems::readGivenModel(mn);
}

// n scalars (or one for all joints); `nulls`: null entries allowed (no bound).
std::vector<std::optional<ex>> perJoint(const io::Node& node, int n, bool nulls) {
  std::vector<std::optional<ex>> out;
  for (const auto& e : io::jointEntries(node, n, {.oneForAll = true, .nulls = nulls})) {
    if (!e) {
      out.emplace_back(std::nullopt);
      continue;
    }
    ex v = e->scalar();
    checkParameter(v, e->path());
    out.push_back(v);
  }
  return out;
}

std::string entryPath(const io::Node& node, int i) {
  return node.json().is_array() ? fmt::format("{}[{}]", node.path(), i) : node.path();
}

// A bound, a sampled torque or a joint position of a robot motion: beyond these magnitudes the scaling's squares
// and quotients leave double precision (a sampled torque of 1e308 passed as feasible; qdot_max = 1e-300 divided
// by zero inside GiNaC).
void requireMagnitude(const ex& e, const core::Values& values, const std::string& where, double smallest, double largest) {
  const auto x = io::number(e, values);
  if (!x || *x == 0) return;
  if (!(std::fabs(*x) >= smallest && std::fabs(*x) <= largest))
    throw InputError(where, smallest > 0 ? fmt::format("expected a magnitude in [{:g}, {:g}], got {}", smallest, largest, shortNumber(*x))
                                         : fmt::format("expected |x| <= {:g}, got {}", largest, shortNumber(*x)));
}

const io::Table& frictionTable() {
  static const io::Table t{"trajectory.friction", "joint friction tau_f = F_v qdot + F_c sign(qdot)", {
      {"viscous", io::Scalar | io::ScalarArray, "viscous coefficients: one per joint, or one for all"},
      {"coulomb", io::Scalar | io::ScalarArray, "Coulomb coefficients: one per joint, or one for all"},
  }};
  return t;
}

const io::Type kPerJointBound = io::Null | io::Scalar | io::OptionalScalarArray;

const io::Table& boundsTable() {
  static const io::Table t{"trajectory.bounds", "joint bounds: one per joint or one for all (null: none)", {
      {"tau_max", kPerJointBound, "torque upper bounds"},
      {"tau_min", kPerJointBound, "torque lower bounds (default -tau_max)"},
      {"qdot_max", kPerJointBound, "joint speed bounds"},
      {"qddot_max", kPerJointBound, "joint acceleration bounds"},
  }};
  return t;
}

const io::Table& pointTable() {
  static const io::Table t{"trajectory.point", "a sample of the motion", {
      io::Field{"q", io::ScalarArray, "the configuration, one per joint"}.required(),
      io::Field{"tau", kPerJointBound, "the torque there (null: not sampled)"}.required(),
      {"t", io::Scalar, "the instant"},
  }};
  return t;
}

const io::Table& samplesTable() {
  static const io::Table t{"trajectory.samples", "torque samples along a motion of duration T: the uniform time scaling", {
      {"T", io::Scalar, "the duration of the sampled motion"},
      io::Field{"points", io::ArrayOf, "the samples"}.of(pointTable()).required(),
  }};
  return t;
}

const io::Table& minimumTimeTable() {
  static const io::Table t{"trajectory.minimum_time", "the minimum-time rest-to-rest motion under the torque bounds", {
      io::Field{"q_i", io::ScalarArray, "the initial configuration"}.required(),
      io::Field{"q_f", io::ScalarArray, "the final configuration"}.required(),
      {"limiting", io::IntegerArray, "the joints whose torque bounds limit the motion (1..n)"},
  }};
  return t;
}

Friction readFriction(const io::Node& node, int n, const core::Values& values) {
  node.allowOnly(frictionTable());
  Friction f{std::vector<ex>(n, 0), std::vector<ex>(n, 0)};
  auto fill = [&](const char* key, std::vector<ex>& dst) {
    if (auto v = node.find(key)) {
      auto e = perJoint(*v, n, false);
      for (int i = 0; i < n; ++i) {
        dst[i] = *e[i];
        io::requireNonnegative(dst[i], values, entryPath(*v, i), "friction coefficient (friction dissipates)");
      }
    }
  };
  fill("viscous", f.viscous);
  fill("coulomb", f.coulomb);
  return f;
}

SymbolicBounds readBounds(const io::Node& node, int n, const core::Values& values) {
  node.allowOnly(boundsTable());
  SymbolicBounds b;
  auto read = [&](const char* key) {
    if (auto v = node.find(key)) return perJoint(*v, n, true);
    return std::vector<std::optional<ex>>(n);
  };
  b.tauMax = read("tau_max");
  b.tauMin = read("tau_min");
  b.qdotMax = read("qdot_max");
  b.qddotMax = read("qddot_max");
  if (node.has("tau_min") && !node.has("tau_max"))
    throw InputError(node.childPath("tau_min"), "given without tau_max");
  const bool minGiven = node.has("tau_min");
  for (const char* key : {"tau_max", "tau_min", "qdot_max", "qddot_max"}) {
    if (!node.has(key)) continue;
    const auto& v = std::string(key) == "tau_max" ? b.tauMax : std::string(key) == "tau_min" ? b.tauMin
                    : std::string(key) == "qdot_max" ? b.qdotMax : b.qddotMax;
    for (int i = 0; i < n; ++i)
      if (v[i]) requireMagnitude(*v[i], values, entryPath(node.at(key), i), 1e-9, 1e12);
  }
  for (int i = 0; i < n; ++i) {
    if (!b.tauMax[i]) continue;
    auto hi = io::number(*b.tauMax[i], values);
    const std::string where = entryPath(node.at("tau_max"), i);
    if (!minGiven) {
      if (hi && *hi <= 0) throw InputError(where, "expected a positive bound (tau_min defaults to -tau_max)");
      b.tauMin[i] = -*b.tauMax[i];
    } else if (b.tauMin[i]) {
      auto lo = io::number(*b.tauMin[i], values);
      if (hi && lo && !(*lo < *hi)) throw InputError(where, "expected tau_min < tau_max");
    }
  }
  for (const char* key : {"qdot_max", "qddot_max"}) {
    if (!node.has(key)) continue;
    const auto& v = std::string(key) == "qdot_max" ? b.qdotMax : b.qddotMax;
    for (int i = 0; i < n; ++i)
      if (v[i])
        if (auto x = io::number(*v[i], values); x && *x <= 0)
          throw InputError(entryPath(node.at(key), i), fmt::format("expected a positive bound, got {}", shortNumber(*x)));
  }
  return b;
}

SamplesSpec readSamples(const io::Node& node, int n, const core::Values& values) {
  node.allowOnly(samplesTable());
  SamplesSpec s;
  if (auto T = node.find("T")) {
    s.T = T->scalar();
    checkParameter(*s.T, T->path());
  }
  io::Node pts = node.at("points");
  pts.requireArray();
  if (pts.size() == 0) throw InputError(pts.path(), "expected at least one point");
  for (size_t k = 0; k < pts.size(); ++k) {
    io::Node p = pts.at(k);
    p.allowOnly(pointTable());
    SamplesSpec::Point pt;
    io::requireJointEntries(p.at("q"), n);
    for (const auto& e : perJoint(p.at("q"), n, false)) pt.q.push_back(*e);
    pt.tau = perJoint(p.at("tau"), n, true);
    for (int i = 0; i < n; ++i) {
      requireMagnitude(pt.q[static_cast<std::size_t>(i)], values, entryPath(p.at("q"), i), 0, 1e6);
      if (pt.tau[static_cast<std::size_t>(i)])
        requireMagnitude(*pt.tau[static_cast<std::size_t>(i)], values, entryPath(p.at("tau"), i), 0, 1e12);
    }
    if (auto t = p.find("t")) {
      pt.t = t->scalar();
      checkParameter(*pt.t, t->path());
    }
    s.points.push_back(pt);
  }
  return s;
}

MinimumTimeSpec readMinimumTime(const io::Node& node, int n, const core::Values& values, const SymbolicBounds& b) {
  node.allowOnly(minimumTimeTable());
  MinimumTimeSpec m;
  for (const char* key : {"q_i", "q_f"}) {
    io::Node v = node.at(key);
    io::requireJointEntries(v, n);
    for (auto& e : perJoint(v, n, false)) (std::string(key) == "q_i" ? m.qi : m.qf).push_back(*e);
    for (int i = 0; i < n; ++i)
      requireMagnitude((std::string(key) == "q_i" ? m.qi : m.qf)[static_cast<std::size_t>(i)], values, entryPath(v, i), 0, 1e6);
  }
  bool moves = false;
  for (int i = 0; i < n; ++i) {
    auto a = io::number(m.qi[i], values), c = io::number(m.qf[i], values);
    if (!a || !c) throw InputError(node.childPath("q_f"), "minimum_time needs numeric q_i and q_f (\"values\")");
    moves = moves || *a != *c;
  }
  if (!moves) throw InputError(node.childPath("q_f"), "equal to q_i (no motion)");
  if (auto l = node.find("limiting")) {
    l->requireArray();
    std::vector<int> joints;
    std::set<long> seen;
    for (size_t k = 0; k < l->size(); ++k) {
      const auto& j = l->at(k).json();
      if (!j.is_number_integer() || j.get<long>() < 1 || j.get<long>() > n || !seen.insert(j.get<long>()).second)
        throw InputError(l->path(), fmt::format("expected distinct joint numbers from 1 to {}", n));
      joints.push_back(static_cast<int>(j.get<long>()) - 1);
    }
    for (int j : joints)
      if (!b.tauMax[j] && !b.tauMin[j]) throw InputError(l->path(), fmt::format("joint {} has no torque bound", j + 1));
    m.limiting = joints;
  }
  return m;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("trajectory", "torque along a motion, uniform time scaling under bounds, minimum time", {
      io::common("problem"), io::common("name"), io::common("description"),
      {"source", io::String, "where the problem comes from"}, io::anyRobotField(), problems::modelField(),
      io::common("coordinates"), io::common("values"),
      io::Field{"friction", io::Object, "joint friction"}.of(frictionTable()),
      io::Field{"trajectory", io::Object, "the motion q(t)"}.of(motionTable()),
      {"at", io::ScalarArray, "instants in [0, T] where q, qdot, qddot and tau are given (at most 1000)"},
      io::Field{"bounds", io::Object, "joint bounds (required with samples and minimum_time)"}.of(boundsTable()),
      io::Field{"samples", io::Object, "torque samples (instead of a trajectory)"}.of(samplesTable()),
      io::Field{"minimum_time", io::Object, "the minimum-time problem"}.of(minimumTimeTable()),
  });
  return t;
}

TrajectoryCase readTrajectoryCase(const io::Node& root) {
  root.allowOnly(caseTable());
  checkValueNames(root);
  TrajectoryCase c;
  c.common = io::readCommon(root);
  if (auto s = root.find("source")) c.source = s->string();
  if (problems::robotOrModel(root) == problems::DynamicsFrom::Robot) {
    if (io::isDHRobot(root.at("robot"))) c.dh = readDHRobotBlock(root, c.common.values);
    else c.robot = readRobotBlock(root, c.common.values);
  } else {
    c.given = readModelBlock(root);
    problems::checkInertiaPositiveDefinite(*c.given, c.common, root);
  }
  const int n = c.dof();
  if (n > core::kSymbolicModelJoints)
    throw InputError(c.given ? "model.M" : c.dh ? "robot.dh" : "robot.joints", model::symbolicModelJointsMessage("trajectory", n));
  const core::Values& values = c.common.values;
  if (auto f = root.find("friction")) c.friction = readFriction(*f, n, values);
  if (!root.has("trajectory") && !root.has("samples") && !root.has("minimum_time"))
    throw InputError(root.childPath("trajectory"), "missing (give \"trajectory\", \"samples\" or \"minimum_time\")");
  if (root.has("samples") && root.has("trajectory"))
    throw InputError(root.childPath("samples"), "not together with \"trajectory\"");
  if (auto t = root.find("trajectory")) c.trajectory = readMotion(*t, n, values);
  if (auto at = root.find("at")) {
    if (!c.trajectory) throw InputError(at->path(), "needs a \"trajectory\"");
    io::requireInstantList(*at);
    auto T = io::number(c.trajectory->T, values);
    for (size_t k = 0; k < at->size(); ++k) {
      ex e = at->at(k).scalar();
      checkParameter(e, at->at(k).path());
      auto x = io::number(e, values);
      if (x && T && (*x < -1e-12 * *T || *x > *T * (1 + 1e-12)))
        throw InputError(at->at(k).path(), fmt::format("instant {} outside [0, T]", shortNumber(*x)));
      c.at.push_back(e);
    }
  }
  if (auto b = root.find("bounds")) c.bounds = readBounds(*b, n, values);
  else if (root.has("samples") || root.has("minimum_time"))
    throw InputError(root.childPath("bounds"), "missing field");
  if (auto s = root.find("samples")) {
    if (c.friction) throw InputError(root.childPath("friction"), "not allowed with samples (the sampled torque must be M q'' + c + g)");
    io::Node bn = root.at("bounds");
    for (const char* key : {"qdot_max", "qddot_max"})
      if (bn.has(key)) throw InputError(bn.childPath(key), "not used with samples (only torque bounds)");
    c.samples = readSamples(*s, n, values);
  }
  if (auto m = root.find("minimum_time")) {
    if (c.friction) throw InputError(root.childPath("friction"), "not supported by minimum_time");
    c.minimumTime = readMinimumTime(*m, n, values, *c.bounds);
  }
  return c;
}

}  // namespace robosolve::trajectory
