// Reading the "redundancy" array of a `tasks` or `acceleration` case (docs/redundancy.md, sections 2.1, 2.2, 3.1).
#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <stdexcept>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/problems/task_space/reading.hpp"

namespace robosolve::tasks {

using io::Node;

std::string methodName(Method m) {
  switch (m) {
    case Method::Pg: return "pg";
    case Method::Rg: return "rg";
    case Method::Sns: return "sns";
    case Method::Pinv: return "pinv";
  }
  return "";
}

std::string minimizeName(Minimize m) {
  switch (m) {
    case Minimize::Qddot: return "qddot";
    case Minimize::Torque: return "torque";
    case Minimize::TorqueMinv: return "torque_Minv";
    case Minimize::TorqueMinv2: return "torque_Minv2";
  }
  return "";
}

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

bool hasMasses(const TasksCase& c) {
  if (c.given) return true;  // M given as expressions
  if (c.dh) return std::all_of(c.dh->rows.begin(), c.dh->rows.end(), [](const auto& r) { return r.m.has_value(); });
  if (!c.robot) return false;
  for (const auto& j : c.robot->joints)
    if (!j.m) return false;
  return true;
}

// ------------------------------------------------------------------------------------ field tables

struct ObjectiveTables {
  io::Table jointRange, manipulability, obstacle, potential, expression;
};

io::Field objectiveType(const char* type) {
  return io::Field{"type", io::String, "the objective"}.oneOfStrings({type}).required();
}

const ObjectiveTables& objectiveTables() {
  static const ObjectiveTables t{
      {"objective.joint_range", "stay inside joint ranges: H = sum ((q_i - q_mid,i) / (q_max,i - q_min,i))^2 / (2n)", {
          objectiveType("joint_range"),
          io::Field{"q_min", io::OptionalScalarArray, "lower limits, one per joint (null: joint not counted)"}.required(),
          io::Field{"q_max", io::OptionalScalarArray, "upper limits, one per joint (null: joint not counted)"}.required(),
          {"q_mid", io::OptionalScalarArray, "the preferred values (default: the middle of each range)"},
      }},
      {"objective.manipulability", "H = sqrt(det(J J^T)) of a task level", {
          objectiveType("manipulability"),
          {"task", io::String, "the level whose manipulability (default: the request's task)"},
      }},
      {"objective.obstacle", "the distance of a link point from an obstacle", {
          objectiveType("obstacle"),
          io::Field{"link", io::Integer, "the link (1..n)"}.required(),
          {"at", io::Scalar, "distance of the point along the link (default: the tip)"},
          io::Field{"point", io::ScalarArray, "the obstacle's centre (x, y)"}.withLength(2).required(),
          {"radius", io::Scalar, "the obstacle's radius (default 0)"},
      }},
      {"objective.potential", "the potential energy U(q) (needs gravity and masses)", {objectiveType("potential")}},
      {"objective.expression", "H(q) written as an expression", {
          objectiveType("expression"),
          io::Field{"H", io::Scalar, "the objective in q1..qn"}.required(),
      }},
  };
  return t;
}

const io::Table& nullTable() {
  static const io::Table t{"null", "the null-space term: an objective's gradient, a vector, damping", {
      io::Field{"objective", io::Object, "the objective H(q) whose gradient moves in the null space"}.oneOf(
          {&objectiveTables().jointRange, &objectiveTables().manipulability, &objectiveTables().obstacle,
           &objectiveTables().potential, &objectiveTables().expression}),
      io::Field{"goal", io::String, "minimize or maximize the objective (required with it)"}.oneOfStrings({"min", "max"}),
      {"step", io::Scalar, "the gradient step alpha > 0"},
      {"vector", io::ScalarArray, "an explicit null-space velocity (or acceleration), one per joint"},
      {"damping", io::Scalar | io::ScalarArray | io::ScalarMatrix, "acceleration level: the null-space damping gain Kv"},
  }};
  return t;
}

}  // namespace

const io::Table& requestTable(Level level) {
  const io::Type bound = io::Null | io::Scalar | io::OptionalScalarArray;
  const io::Field name = io::Field{"name", io::String, "the request's name (letters, digits, '_'; unique)"}.required();
  const io::Field task{"task", io::String, "the primary task level, \"e\" or \"e+p\" (required with several tasks)"};
  const io::Field null = io::Field{"null", io::Object, "the null-space term"}.of(nullTable());
  const io::Field weights = io::Field{"weights", io::String | io::ScalarArray | io::ScalarMatrix,
                                      "joint weights: \"M\" (the inertia matrix), a list (diagonal) or a matrix"}
                                .oneOfStrings({"M"});
  auto b = [&](const char* key, const char* what) { return io::Field{key, bound, what}; };
  const io::Field sampleTime{"sample_time", io::Scalar, "the sample time T turning position (and velocity) bounds into rate bounds"};
  static const io::Table velocity{"tasks.request", "a velocity-level redundancy request", {
      name,
      io::Field{"method", io::String, "projected gradient (default), reduced gradient, saturation in the null space"}
          .oneOfStrings({"pg", "rg", "sns"}),
      task, null, weights,
      {"damping", io::Scalar, "damped least squares factor (method pg)"},
      io::Field{"split", io::String | io::IntegerArray, "method rg: the joints of the non-singular block, or \"auto\""}
          .oneOfStrings({"auto"}),
      b("qdot_max", "joint velocity upper bounds: one for all, one per joint, null: none"),
      b("qdot_min", "joint velocity lower bounds (default -qdot_max)"),
      b("q_min", "joint position lower bounds (with sample_time)"),
      b("q_max", "joint position upper bounds (with sample_time)"),
      sampleTime,
  }};
  static const io::Table acceleration{"acceleration.request", "an acceleration-level redundancy request", {
      name,
      io::Field{"method", io::String, "weighted pseudoinverse (default) or saturation in the null space"}.oneOfStrings({"pinv", "sns"}),
      task,
      io::Field{"minimize", io::String, "the objective: |qddot|_W (default) or a torque norm"}
          .oneOfStrings({"qddot", "torque", "torque_Minv", "torque_Minv2"}),
      weights, null,
      b("qddot_max", "joint acceleration upper bounds: one for all, one per joint, null: none"),
      b("qddot_min", "joint acceleration lower bounds (default -qddot_max)"),
      b("qdot_max", "joint velocity upper bounds (with sample_time)"),
      b("qdot_min", "joint velocity lower bounds (with sample_time)"),
      b("q_min", "joint position lower bounds (with sample_time)"),
      b("q_max", "joint position upper bounds (with sample_time)"),
      sampleTime,
  }};
  return level == Level::Acceleration ? acceleration : velocity;
}

namespace {

/// One scheme level of known tasks ("e", "p+phi"); '>' is an error.
Scheme readLevel(const Node& n, const std::vector<std::string>& names) {
  Scheme s;
  try {
    s = parseScheme(n.string(), names);
  } catch (const std::invalid_argument& e) {
    std::string msg = e.what();
    if (auto p = msg.find(" in scheme '"); p != std::string::npos) msg.replace(p, 12, " in '");
    throw InputError(n.path(), msg);
  }
  if (s.levels.size() != 1) throw InputError(n.path(), "expected one level (tasks joined by '+'), got a priority scheme");
  return s;
}

/// n numbers, or one number for every joint; null entries (or null) are `none` (no bound).
Eigen::VectorXd readBoundVector(const Node& b, const TasksCase& c, double none) {
  const auto entries = io::jointEntries(b, c.dof, {.oneForAll = true, .nulls = true});
  Eigen::VectorXd v(c.dof);
  for (int i = 0; i < c.dof; ++i) {
    const auto& bi = entries[static_cast<std::size_t>(i)];
    v[i] = bi ? numberWithValues(*bi, c.common.values) : none;
  }
  return v;
}

std::vector<std::optional<core::ex>> readOptionalScalars(const Node& n, int dof) {
  io::requireJointEntries(n, dof);
  std::vector<std::optional<core::ex>> out;
  for (std::size_t i = 0; i < n.size(); ++i) {
    Node e = n.at(i);
    if (e.json().is_null())
      out.emplace_back();
    else
      out.emplace_back(e.scalar());
  }
  return out;
}

int readLink(const Node& ln, const TasksCase& c) {
  if (c.dh) throw InputError(ln.path(), "an obstacle objective needs a planar robot (a DH robot: use an \"expression\" objective)");
  if (!c.robot) throw InputError(ln.path(), "an obstacle objective needs the case's \"robot\"");
  if (!ln.json().is_number_integer() || ln.integer() < 1 || ln.integer() > c.dof)
    throw InputError(ln.path(), fmt::format("expected a link number from 1 to {}, got {}", c.dof, ln.json().dump()));
  return static_cast<int>(ln.integer() - 1);
}

ObjectiveSpec readObjective(const Node& o, const TasksCase& c, const std::vector<std::string>& names) {
  o.requireObject();
  ObjectiveSpec spec;
  spec.path = o.path();
  const std::string type = o.at("type").string();
  const auto& values = c.common.values;
  if (type == "joint_range") {
    o.allowOnly(objectiveTables().jointRange);
    spec.type = ObjectiveType::JointRange;
    spec.qMin = readOptionalScalars(o.at("q_min"), c.dof);
    spec.qMax = readOptionalScalars(o.at("q_max"), c.dof);
    if (auto m = o.find("q_mid")) spec.qMid = readOptionalScalars(*m, c.dof);
    for (int i = 0; i < c.dof; ++i) {
      const auto k = static_cast<std::size_t>(i);
      if (spec.qMin[k].has_value() != spec.qMax[k].has_value())
        throw InputError(o.childPath("q_max") + fmt::format("[{}]", i),
                         "give both q_min and q_max of a joint, or null in both (joint not counted)");
      if (!spec.qMin[k]) continue;
      const double lo = numberWithValues(o.at("q_min").at(k), values), hi = numberWithValues(o.at("q_max").at(k), values);
      if (!(hi > lo)) throw InputError(o.childPath("q_max") + fmt::format("[{}]", i), fmt::format("expected q_max > q_min, got {} <= {}", hi, lo));
      if (!spec.qMid.empty() && spec.qMid[k]) numberWithValues(o.at("q_mid").at(k), values);
    }
  } else if (type == "manipulability") {
    o.allowOnly(objectiveTables().manipulability);
    // det(J J^T) and its gradient are derived symbolically: about n^4 terms (10 joints: 7 s, 16: minutes).
    constexpr int kManipulabilityJoints = 8;
    if (c.dof > kManipulabilityJoints)
      throw InputError(o.childPath("type"),
                       fmt::format("{} joints: the manipulability objective is derived symbolically (det(J J^T) has "
                                   "about n^4 terms) for at most {} joints; use joint_range or an expression objective",
                                   c.dof, kManipulabilityJoints));
    spec.type = ObjectiveType::Manipulability;
    if (auto t = o.find("task")) spec.task = readLevel(*t, names);
  } else if (type == "obstacle") {
    o.allowOnly(objectiveTables().obstacle);
    spec.type = ObjectiveType::Obstacle;
    spec.link = readLink(o.at("link"), c);
    if (auto at = o.find("at")) {
      numberWithValues(*at, values);
      spec.at = at->scalar();
    }
    Node p = o.at("point");
    p.requireArray();
    if (p.size() != 2) throw InputError(p.path(), fmt::format("expected 2 entries (x, y), got {}", p.size()));
    for (std::size_t i = 0; i < 2; ++i) {
      numberWithValues(p.at(i), values);
      spec.point[i] = p.at(i).scalar();
    }
    if (auto r = o.find("radius")) {
      nonNegative(*r, values, "radius");
      spec.radius = r->scalar();
    }
  } else if (type == "potential") {
    o.allowOnly(objectiveTables().potential);
    spec.type = ObjectiveType::Potential;
    if (c.given && !c.robot && !c.dh)
      throw InputError(o.path(), "the potential objective needs the robot's U(q): a given \"model\" has g, not U");
    if (c.dh ? !c.dh->gravity : (!c.robot || !c.robot->gravity))
      throw InputError(o.path(), "the potential objective needs the robot's \"gravity\"");
    if (!hasMasses(c)) throw InputError(o.path(), "the potential objective needs the robot's masses (every joint needs \"m\")");
  } else if (type == "expression") {
    o.allowOnly(objectiveTables().expression);
    spec.type = ObjectiveType::Expression;
    spec.H = o.at("H").scalar();
  } else {
    throw InputError(o.childPath("type"), "expected \"joint_range\", \"manipulability\", \"obstacle\", \"potential\" or "
                                          "\"expression\", got " + o.at("type").json().dump());
  }
  return spec;
}

Eigen::MatrixXd readDampingGain(const Node& d, const TasksCase& c) {
  const int n = c.dof;
  if (!d.json().is_array()) return nonNegative(d, c.common.values, "damping gain") * Eigen::MatrixXd::Identity(n, n);
  if (d.size() > 0 && d.json()[0].is_array()) {
    auto m = d.scalarMatrix();
    if (static_cast<int>(m.size()) != n || static_cast<int>(m.front().size()) != n)
      throw InputError(d.path(), fmt::format("expected a {} x {} matrix, got {} x {}", n, n, m.size(), m.front().size()));
    Eigen::MatrixXd K(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) K(i, j) = numberWithValues(d.at(static_cast<std::size_t>(i)).at(static_cast<std::size_t>(j)), c.common.values);
    return K;
  }
  if (static_cast<int>(d.size()) != n)
    throw InputError(d.path(), fmt::format("expected a number, {} numbers (diagonal) or a {} x {} matrix, got {} entries", n, n, n, d.size()));
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) K(i, i) = nonNegative(d.at(static_cast<std::size_t>(i)), c.common.values, "damping gain");
  return K;
}

NullSpec readNull(const Node& nn, const TasksCase& c, Level level, const std::vector<std::string>& names) {
  nn.allowOnly(nullTable());
  NullSpec spec;
  spec.path = nn.path();
  if (auto d = nn.find("damping")) {
    if (level == Level::Velocity) throw InputError(d->path(), "null-space damping -Kv qdot is an acceleration-level term");
    spec.Kv = readDampingGain(*d, c);
  }
  if (auto o = nn.find("objective")) {
    spec.objective = readObjective(*o, c, names);
    auto g = nn.find("goal");
    if (!g) throw InputError(nn.childPath("goal"), "missing field (an objective needs \"goal\": \"min\" or \"max\")");
    const std::string goal = g->json().is_string() ? g->string() : "";
    if (goal != "min" && goal != "max") throw InputError(g->path(), "expected \"min\" or \"max\"");
    spec.maximize = goal == "max";
    if (auto s = nn.find("step")) {
      spec.step = numberWithValues(*s, c.common.values);
      if (!(spec.step > 0) || !std::isfinite(spec.step))
        throw InputError(s->path(), "expected a positive step alpha, got " + io::describe(s->json()));
    }
  } else {
    for (const char* k : {"goal", "step"})
      if (nn.has(k)) throw InputError(nn.childPath(k), fmt::format("\"{}\" goes with an \"objective\"", k));
  }
  if (auto v = nn.find("vector")) {
    io::requireJointEntries(*v, c.dof);
    spec.vector = v->scalars();
  }
  return spec;
}

std::vector<int> readSplit(const Node& s, const TasksCase& c, int rows) {
  s.requireArray();
  if (static_cast<int>(s.size()) != rows)
    throw InputError(s.path(), fmt::format("expected {} joint numbers (one per task row), got {}", rows, s.size()));
  std::vector<int> a;
  for (std::size_t i = 0; i < s.size(); ++i) {
    Node j = s.at(i);
    if (!j.json().is_number_integer() || j.integer() < 1 || j.integer() > c.dof)
      throw InputError(j.path(), fmt::format("expected a joint number from 1 to {}, got {}", c.dof, j.json().dump()));
    const int k = static_cast<int>(j.integer() - 1);
    if (std::find(a.begin(), a.end(), k) != a.end()) throw InputError(j.path(), fmt::format("joint {} is listed twice", k + 1));
    a.push_back(k);
  }
  return a;
}

int taskRows(const TasksCase& c, const Scheme& s) {
  int rows = 0;
  for (const auto& name : s.levels[0])
    for (const auto& t : c.tasks)
      if (t.name == name) rows += static_cast<int>(t.v.size());
  return rows;
}

void readBounds(const Node& r, const TasksCase& c, Level level, Request& q) {
  const bool acc = level == Level::Acceleration;
  const char* xMax = acc ? "qddot_max" : "qdot_max";
  const char* xMin = acc ? "qddot_min" : "qdot_min";
  if (auto b = r.find(xMax)) q.xMax = readBoundVector(*b, c, kInf);
  if (auto b = r.find(xMin)) q.xMin = readBoundVector(*b, c, -kInf);
  if (acc) {
    if (auto b = r.find("qdot_max")) q.qdotMax = readBoundVector(*b, c, kInf);
    if (auto b = r.find("qdot_min")) q.qdotMin = readBoundVector(*b, c, -kInf);
  }
  if (auto b = r.find("q_min")) q.qMin = readBoundVector(*b, c, -kInf);
  if (auto b = r.find("q_max")) q.qMax = readBoundVector(*b, c, kInf);
  if (auto t = r.find("sample_time")) {
    q.sampleTime = numberWithValues(*t, c.common.values);
    if (!(*q.sampleTime > 0) || !std::isfinite(*q.sampleTime))
      throw InputError(t->path(), "expected a positive sample time T, got " + io::describe(t->json()));
  }
  const bool needT = q.qMin || q.qMax || q.qdotMin || q.qdotMax;
  if (needT && !q.sampleTime)
    throw InputError(r.childPath("sample_time"),
                     acc ? "missing field (velocity and position bounds become acceleration bounds over a sample time T)"
                         : "missing field (position bounds q_min, q_max become velocity bounds over a sample time T)");
  if (q.sampleTime && !needT)
    throw InputError(r.childPath("sample_time"), acc ? "used with qdot_min/qdot_max or q_min/q_max only" : "used with q_min/q_max only");
  if (acc) {
    if (q.hasBounds() && q.method != Method::Sns) throw InputError(r.path(), "acceleration bounds are used by method \"sns\" only");
    if (!q.hasBounds() && q.method == Method::Sns) throw InputError(r.childPath(xMax), "SNS needs joint acceleration bounds");
  } else {
    if (q.hasBounds() && q.method == Method::Rg)
      throw InputError(r.path(), "joint bounds are used by methods \"pg\" (task scaling) and \"sns\" only");
    if (!q.hasBounds() && q.method == Method::Sns) throw InputError(r.childPath(xMax), "SNS needs joint velocity bounds");
  }
}

Method readMethod(const Node& r, Level level) {
  auto m = r.find("method");
  if (!m) return level == Level::Velocity ? Method::Pg : Method::Pinv;
  const std::string s = m->json().is_string() ? m->string() : "";
  if (level == Level::Velocity) {
    if (s == "pg") return Method::Pg;
    if (s == "rg") return Method::Rg;
    if (s == "sns") return Method::Sns;
    throw InputError(m->path(), "expected \"pg\", \"rg\" or \"sns\", got " + m->json().dump());
  }
  if (s == "pinv") return Method::Pinv;
  if (s == "sns") return Method::Sns;
  throw InputError(m->path(), "expected \"pinv\" or \"sns\", got " + m->json().dump());
}

/// Which fields a method allows: a field of another method is an error, not silently ignored.
void checkMethodFields(const Node& r, const Request& q, Level level) {
  const std::string m = methodName(q.method);
  auto forbid = [&](const char* field, const std::string& why) {
    if (r.has(field)) throw InputError(r.childPath(field), why);
  };
  if (level == Level::Velocity) {
    if (q.method != Method::Pg) {
      forbid("weights", "used by method \"pg\" only");
      forbid("damping", "used by method \"pg\" only");
    }
    if (q.method != Method::Rg) forbid("split", "used by method \"rg\" only");
    if (q.method == Method::Sns) forbid("null", "not used by method \"sns\" (SNS has no preferred velocity)");
    return;
  }
  if (q.method == Method::Sns) {
    forbid("weights", "not used by method \"sns\"");
    forbid("null", "not used by method \"sns\" (SNS has no preferred acceleration)");
    if (q.minimize != Minimize::Qddot)
      throw InputError(r.childPath("minimize"), "not used by method \"sns\" (it saturates joints; leave it out)");
  }
  if (q.minimize != Minimize::Qddot) {
    const std::string what = "not allowed with minimize \"" + minimizeName(q.minimize) + "\" (the objective fixes W = " +
                             (q.minimize == Minimize::Torque ? "M^2" : q.minimize == Minimize::TorqueMinv ? "M" : "I") +
                             " and qddot0 = -M^-1 (c + g))";
    forbid("weights", what);
    forbid("null", what);
  }
}

Minimize readMinimize(const Node& r, const TasksCase& c) {
  auto m = r.find("minimize");
  if (!m) return Minimize::Qddot;
  const std::string s = m->json().is_string() ? m->string() : "";
  Minimize out;
  if (s == "qddot") out = Minimize::Qddot;
  else if (s == "torque") out = Minimize::Torque;
  else if (s == "torque_Minv") out = Minimize::TorqueMinv;
  else if (s == "torque_Minv2") out = Minimize::TorqueMinv2;
  else throw InputError(m->path(), "expected \"qddot\", \"torque\", \"torque_Minv\" or \"torque_Minv2\", got " + m->json().dump());
  if (out != Minimize::Qddot && !hasMasses(c)) throw InputError(m->path(), "a torque objective needs the robot's masses");
  return out;
}

Request readRequest(const Node& r, const TasksCase& c, Level level, const std::vector<std::string>& names) {
  r.requireObject();
  r.allowOnly(requestTable(level));
  Request q;
  q.path = r.path();
  Node nameNode = r.at("name");
  q.name = nameNode.string();
  if (!core::isIdentifier(q.name))
    throw InputError(nameNode.path(), "expected a name made of letters, digits and '_' (not starting with a digit), got " +
                                          nameNode.json().dump());
  q.method = readMethod(r, level);
  if (level == Level::Acceleration) q.minimize = readMinimize(r, c);
  if (auto t = r.find("task")) {
    q.task = readLevel(*t, names);
  } else if (names.size() == 1) {
    q.task = parseScheme(names[0], names);
  } else {
    throw InputError(r.childPath("task"), "missing field (the case has several tasks: name the primary task, e.g. \"" +
                                              names[0] + "+" + names[1] + "\")");
  }
  checkMethodFields(r, q, level);
  if (auto n = r.find("null")) q.null = readNull(*n, c, level, names);
  if (auto w = r.find("weights")) {
    if (w->json().is_string()) {
      if (w->string() != "M") throw InputError(w->path(), "expected \"M\" (the inertia matrix), a list of weights or a matrix");
      if (!hasMasses(c)) throw InputError(w->path(), "needs the robot's masses (every joint needs \"m\")");
      q.massWeights = true;
    } else {
      q.weights = readWeights(*w, c.common.values, c.dof);
    }
  } else if (level == Level::Velocity && q.method == Method::Pg) {
    q.weights = c.options.weights;
  }
  if (auto d = r.find("damping"))
    q.damping = nonNegative(*d, c.common.values, "damping factor");
  else if (level == Level::Velocity && q.method == Method::Pg && c.options.damping)
    q.damping = *c.options.damping;
  if (auto s = r.find("split"); s && !(s->json().is_string() && s->string() == "auto")) {
    if (s->json().is_string()) throw InputError(s->path(), "expected \"auto\" or a list of joint numbers");
    q.split = readSplit(*s, c, taskRows(c, q.task));
  }
  readBounds(r, c, level, q);
  return q;
}

}  // namespace

std::vector<Request> readRequests(const Node& array, const TasksCase& c, Level level) {
  array.requireArray();
  if (array.size() == 0) throw InputError(array.path(), "expected at least one request");
  std::vector<std::string> names;
  for (const auto& t : c.tasks) names.push_back(t.name);
  std::vector<Request> out;
  std::map<std::string, std::string> seen;
  for (std::size_t i = 0; i < array.size(); ++i) {
    Request q = readRequest(array.at(i), c, level, names);
    if (seen.count(q.name)) throw InputError(q.path + ".name", fmt::format("'{}' is given twice", q.name));
    seen[q.name] = q.path;
    out.push_back(std::move(q));
  }
  return out;
}

}  // namespace robosolve::tasks
