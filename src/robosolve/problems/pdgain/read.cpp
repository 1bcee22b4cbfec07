// Reading a `pdgain` case (docs/pdgain.md): the robot (planar or DH), qd, q, limits, gains, the simulation's fields.
#include "robosolve/problems/pdgain/sections.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/pdgain/simulate.hpp"
#include "robosolve/problems/pdgain/structure.hpp"

namespace robosolve::pdgain {

using io::Item;
using io::Value;

// ---------------------------------------------------------------------------------------- reading
namespace {

/// The names qd<i> that "qd" gives as its entries (entry i-1 exactly the name qd<i>): those names may be
/// keys of "values". Read leniently from the raw JSON (the entries are checked later, in their order).
std::vector<std::string> desiredValueNames(const io::Node& root) {
  std::vector<std::string> names;
  if (!root.json().is_object()) return names;
  auto it = root.json().find("qd");
  if (it == root.json().end() || !it->is_array()) return names;
  static const std::regex name("^\\s*(qd[1-9][0-9]*)\\s*$");
  for (size_t i = 0; i < it->size(); ++i) {
    std::smatch m;
    const auto& e = (*it)[i];
    if (!e.is_string()) continue;
    const std::string s = e.get<std::string>();
    if (std::regex_match(s, m, name) && m[1] == fmt::format("qd{}", i + 1)) names.push_back(m[1]);
  }
  return names;
}

/// One entry per joint; with `scalarForAll` one scalar stands for every joint.
std::optional<std::vector<ex>> jointVector(const io::Node& root, const char* key, int n, bool scalarForAll) {
  auto node = root.find(key);
  if (!node) return std::nullopt;
  std::vector<ex> v;
  for (const auto& e : io::jointEntries(*node, n, {.oneForAll = scalarForAll})) v.push_back(e->scalar());
  return v;
}

/// An entry without symbols must be a finite double ("1e400" is not); symbolic entries stay symbolic.
void checkFiniteEntries(const std::optional<std::vector<ex>>& v, const io::Node& root, const char* key,
                        const core::Values& values) {
  if (!v) return;
  io::Node node = root.at(key);
  for (size_t i = 0; i < v->size(); ++i) {
    const ex e = values.subs((*v)[i]);
    if (!core::freeSymbols(e).empty()) continue;
    double x;
    if (!core::toDouble(e, x) || !std::isfinite(x)) {
      const bool scalar = !node.json().is_array();
      throw InputError(scalar ? node.path() : node.at(i).path(),
                       "expected a finite real number, got " + (scalar ? node.json() : node.json()[i]).dump());
    }
  }
}

/// Entry i of qd is the name qd<i+1> or an expression in parameters: another joint variable there (q1,
/// qd2 in entry 1, ...) would make g(qd) a function of the robot's state.
void checkDesiredEntries(const std::optional<std::vector<ex>>& qd, const io::Node& root) {
  if (!qd) return;
  for (size_t i = 0; i < qd->size(); ++i) {
    if ((*qd)[i].is_equal(core::qd(static_cast<int>(i)))) continue;
    for (const auto& s : core::freeSymbols((*qd)[i]))
      if (core::isJointVariable(s.get_name()))
        throw InputError(root.at("qd").at(i).path(),
                         fmt::format("{} is a joint variable: entry {} of qd is a number, an expression in parameters "
                                     "or the name qd{} (its number in \"values\")",
                                     s.get_name(), i, i + 1));
  }
}

/// "duration" > 0 seconds.
std::optional<double> readDuration(const io::Node& root) {
  auto d = root.find("duration");
  if (!d) return std::nullopt;
  double T = d->number();
  if (!(T > 0)) throw InputError(d->path(), "expected a positive duration in seconds, got " + io::describe(d->json()));
  return T;
}

/// The 0-based prismatic joint named by a "limits" key q<j>.
int limitJoint(const io::Node& ln, const std::string& key, const std::vector<bool>& prismatic) {
  static const std::regex name("^q([1-9][0-9]*)$");
  const int n = static_cast<int>(prismatic.size());
  std::smatch m;
  if (!std::regex_match(key, m, name)) throw InputError(ln.path(), "expected a joint variable name q1..q" + std::to_string(n));
  const std::string digits = m[1];
  const long j = digits.size() > 9 ? std::numeric_limits<long>::max() : std::stol(digits) - 1;  // no stoi overflow
  if (j >= n) throw InputError(ln.path(), fmt::format("the robot has {} joints", n));
  if (!prismatic[static_cast<size_t>(j)])
    throw InputError(ln.path(), fmt::format("joint {} is revolute: limits apply to prismatic joints (the angles "
                                            "range over the whole circle)",
                                            j + 1));
  return static_cast<int>(j);
}

/// [lo, hi] with lo < hi when both are numbers; without symbols each must be a finite double ("1e400" is not).
std::array<ex, 2> limitRange(const io::Node& ln, const core::Values& values) {
  if (!ln.json().is_array() || ln.size() != 2)
    throw InputError(ln.path(), "expected [lo, hi], got " + io::describe(ln.json()));
  ex lo = ln.at(0).scalar(), hi = ln.at(1).scalar();
  auto a = io::number(lo, values), b = io::number(hi, values);
  const auto notFinite = [&](const ex& e, const std::optional<double>& x) {
    return x ? !std::isfinite(*x) : core::freeSymbols(values.subs(e)).empty();
  };
  if (notFinite(lo, a) || notFinite(hi, b)) throw InputError(ln.path(), "expected finite limits, got " + ln.json().dump());
  if (a && b && !(*a < *b))
    throw InputError(ln.path(), fmt::format("expected lo < hi, got [{}, {}]", fmtNumber(*a), fmtNumber(*b)));
  return {lo, hi};
}

/// "limits": {"q2": [lo, hi]} for prismatic joints.
std::map<int, std::array<ex, 2>> readLimits(const io::Node& root, const std::vector<bool>& prismatic, const core::Values& values) {
  std::map<int, std::array<ex, 2>> limits;
  auto lim = root.find("limits");
  if (!lim) return limits;
  lim->requireObject();
  for (auto it = lim->json().begin(); it != lim->json().end(); ++it) {
    // A key that is not a name is quoted (JSON-escaped) in the path, so the message stays on one line.
    const std::string where = core::isIdentifier(it.key()) ? lim->childPath(it.key())
                                                               : lim->path() + "[" + nlohmann::json(it.key()).dump() + "]";
    io::Node ln(it.value(), where);
    const int j = limitJoint(ln, it.key(), prismatic);
    limits[j] = limitRange(ln, values);
  }
  return limits;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("pdgain", "PD control with gravity compensation: alpha, K_P, simulation", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("coordinates"),
      io::anyRobotField().required(), io::common("q"), io::common("qdot"),
      {"qd", io::ScalarArray, "the desired configuration (entries may be the names qd1..qdn, numbers in values)"},
      io::Field{"limits", io::Map, "ranges of prismatic joints: {\"q2\": [lo, hi]}"}.entries(io::ScalarArray).withLength(2),
      {"kp", io::Scalar | io::ScalarArray, "the proportional gains (diagonal K_P; one scalar for every joint)"},
      {"kd", io::Scalar | io::ScalarArray, "the derivative gains (diagonal K_D; one scalar for every joint)"},
      {"q0", io::ScalarArray, "the simulation's initial configuration"},
      {"qdot0", io::ScalarArray, "the simulation's initial velocity"},
      {"duration", io::Scalar, "the simulated time in seconds (> 0)"},
      {"equilibria", io::Bool, "also the equilibria: every q where g(q) = 0, within the limits (as --equilibria)"},
  });
  return t;
}

PdgainCase readPdgainCase(const io::Node& root) {
  root.allowOnly(caseTable());
  PdgainCase c;
  c.path = root.path();
  c.common = io::readCommon(root, desiredValueNames(root));
  io::Node rn = root.at("robot");
  const core::Values& values = c.common.values;
  if (io::isDHRobot(rn)) {
    c.dh = io::readCaseDHRobot(root, rn, /*needMasses=*/true, values);
    if (!c.dh->gravity)
      throw InputError(rn.childPath("gravity"), "missing field (pdgain needs gravity, e.g. [0, 0, \"-g0\"])");
  } else {
    c.robot = io::readRobot(rn, io::readCoordinates(root), /*needMasses=*/true);
    if (!c.robot.gravity)
      throw InputError(rn.childPath("gravity"),
                       "missing field: pdgain needs the acceleration of gravity in the base frame, e.g. [0, \"-g0\"]");
    io::checkMassesAndInertias(c.robot, values, rn);
  }
  const int n = c.dof();
  problems::checkJointVectors(c.common, n, root);
  c.qd = jointVector(root, "qd", n, false);
  c.kp = jointVector(root, "kp", n, true);
  c.kd = jointVector(root, "kd", n, true);
  c.kpScalar = c.kp && !root.at("kp").json().is_array();
  c.kdScalar = c.kd && !root.at("kd").json().is_array();
  c.q0 = jointVector(root, "q0", n, false);
  c.qdot0 = jointVector(root, "qdot0", n, false);
  if (auto e = root.find("equilibria")) c.equilibria = e->boolean();
  checkDesiredEntries(c.qd, root);
  checkFiniteEntries(c.qd, root, "qd", values);
  checkFiniteEntries(c.kp, root, "kp", values);
  checkFiniteEntries(c.kd, root, "kd", values);
  checkFiniteEntries(c.q0, root, "q0", values);
  checkFiniteEntries(c.qdot0, root, "qdot0", values);
  c.duration = readDuration(root);
  c.limits = readLimits(root, c.prismatic(), values);
  return c;
}

std::vector<bool> PdgainCase::prismatic() const {
  if (dh) return dh->prismatic();
  std::vector<bool> p;
  for (const auto& j : robot.joints) p.push_back(j.type == model::JointType::Prismatic);
  return p;
}

}  // namespace robosolve::pdgain
