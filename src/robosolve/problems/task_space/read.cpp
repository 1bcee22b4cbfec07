// Reading a `tasks` case: the task grammar (also the acceleration kind's), weights, schemes (docs/tasks.md).
#include "robosolve/problems/task_space/reading.hpp"


#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <regex>
#include <stdexcept>

#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/robot_picture.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/task_space/reading.hpp"
#include "robosolve/problems/task_space/redundancy_report.hpp"

namespace robosolve::tasks {

using core::ex;
using io::Item;
using io::Node;
using io::Value;

std::string symbolList(const ex& e) {
  std::vector<std::string> names;
  for (const auto& s : core::freeSymbols(e)) names.push_back(s.get_name());
  return core::join(names, ", ");
}

/// A number, possibly an expression of the case's values.
double numberWithValues(const Node& n, const core::Values& values) {
  ex e = values.subs(n.scalar());
  double x = 0;
  if (core::toDouble(e, x)) return x;
  std::string missing = symbolList(e);
  throw InputError(n.path(), "expected a number, got " + io::describe(n.json()) +
                                 (missing.empty() ? "" : " (no value for " + missing + " in \"values\")"));
}

Eigen::VectorXd numberVector(const Node& n, const core::Values& values) {
  if (n.json().is_number() || n.json().is_string()) return Eigen::VectorXd::Constant(1, numberWithValues(n, values));
  n.requireArray();
  Eigen::VectorXd v(static_cast<Eigen::Index>(n.size()));
  for (std::size_t i = 0; i < n.size(); ++i) v[static_cast<Eigen::Index>(i)] = numberWithValues(n.at(i), values);
  return v;
}

double nonNegative(const Node& n, const core::Values& values, const char* what) {
  double x = numberWithValues(n, values);
  if (!(x >= 0.0) || !std::isfinite(x))
    throw InputError(n.path(), fmt::format("expected a non-negative {}, got {}", what, io::describe(n.json())));
  return x;
}

Eigen::MatrixXd readWeights(const Node& w, const core::Values& values, int n) {
  w.requireArray();
  if (w.size() == 0) throw InputError(w.path(), "expected a list of positive weights or a matrix, got an empty array");
  Eigen::MatrixXd W;
  if (w.json()[0].is_array()) {
    auto m = w.scalarMatrix();
    if (static_cast<int>(m.size()) != n || static_cast<int>(m.front().size()) != n)
      throw InputError(w.path(), fmt::format("expected a {} x {} matrix (one row and column per joint), got {} x {}", n, n,
                                             m.size(), m.front().size()));
    W.resize(n, n);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) W(i, j) = numberWithValues(w.at(i).at(j), values);
    try {
      core::inverseSquareRoot(W);
    } catch (const std::invalid_argument& e) {
      std::string msg = e.what();
      if (msg.rfind("weight matrix ", 0) == 0) msg = msg.substr(14);
      throw InputError(w.path(), "expected a symmetric positive definite matrix: the matrix " + msg);
    }
    return W;
  }
  if (static_cast<int>(w.size()) != n)
    throw io::jointCountError(w, n);
  W = Eigen::MatrixXd::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    Node wi = w.at(static_cast<std::size_t>(i));
    double x = numberWithValues(wi, values);
    if (!(x > 0.0) || !std::isfinite(x))
      throw InputError(wi.path(), "expected a positive weight, got " + io::describe(wi.json()));
    W(i, i) = x;
  }
  return W;
}

const io::Table& taskTable(Level level) {
  auto fields = [](const char* v, const char* what) {
    return std::vector<io::Field>{
        io::Field{"name", io::String, "the task's name in schemes (letters, digits, '_')"}.required(),
        io::Field{v, io::Scalar | io::ScalarArray, what}.required(),
        {"link", io::Integer, "a point task: the point of link k (1..n) at distance \"at\" from joint k (DH: at \"at\" in frame k)"},
        {"at", io::Scalar | io::ScalarArray, "distance of the point along the link (default: the link's tip); DH robot: [x, y, z] in frame k (default its origin)"},
        {"J", io::ScalarMatrix, "an explicit task Jacobian (entries may depend on q1..qn)"},
        {"angle", io::Integer, "an angle task: the direction phi_k of link k (1..n)"},
        {"angular", io::Integer, "DH robot: the angular velocity of link k (1..n) in the base frame"},
        io::Field{"axis", io::String, "only the x or y (DH: or z) coordinate of a link point or angular velocity"}.oneOfStrings({"x", "y", "z"}),
    };
  };
  static const io::Table velocity = [&] {
    io::Table t{"tasks.task", "a velocity-level task: one of link, angle or J, and its velocity v",
                fields("v", "the desired task velocity (one entry per task row)")};
    t.fields.push_back({"distance_to", io::ScalarArray,
                        "with link (and at): a distance task, rho = ||p - p_t|| from this fixed point [x, y] (v: rho_dot)"});
    return t;
  }();
  static const io::Table acceleration = [&] {
    io::Table t{"acceleration.task", "an acceleration-level task: one of link, angle or J, and its acceleration a",
                fields("a", "the desired task acceleration (one entry per task row)")};
    t.fields.push_back({"Jdot", io::ScalarMatrix, "the time derivative of an explicit J (default: dJ/dq qdot)"});
    return t;
  }();
  return level == Level::Acceleration ? acceleration : velocity;
}

namespace {

// "J" (n columns, one row per entry of v) and its optional "Jdot" of the same shape: an explicit task.
void readExplicitJacobian(const Node& t, const TasksCase& c, const Node& vNode, TaskSpec& task) {
  task.kind = TaskKind::Explicit;
  Node jn = t.at("J");
  task.J = jn.scalarMatrix();
  const int cols = static_cast<int>(task.J.front().size());
  if (cols != c.dof) throw io::jointCountError(jn.path(), c.dof, static_cast<std::size_t>(cols), false, "columns");
  if (task.v.size() != static_cast<Eigen::Index>(task.J.size()))
    throw InputError(vNode.path(), fmt::format("expected {} entries (one per row of J), got {}", task.J.size(), task.v.size()));
  if (auto jd = t.find("Jdot")) {
    task.Jdot = jd->scalarMatrix();
    if (task.Jdot.size() != task.J.size() || task.Jdot.front().size() != task.J.front().size())
      throw InputError(jd->path(), fmt::format("expected a {} x {} matrix (the shape of J), got {} x {}", task.J.size(),
                                               task.J.front().size(), task.Jdot.size(), task.Jdot.front().size()));
  }
}

// A task of a DH robot (docs/spatial.md, section 6): "link": k with "at": [x, y, z] in frame k (Jv, 3 x n),
// "angular": k (Jw, 3 x n), "axis" one row of either, or an explicit "J".
TaskSpec readSpatialTask(const Node& t, const TasksCase& c, Level level, TaskSpec task, const std::vector<std::string>& given) {
  const bool acc = level == Level::Acceleration;
  const char* vKey = acc ? "a" : "v";
  if (t.has("angle"))
    throw InputError(t.childPath("angle"), "a DH robot has no planar link angle (use \"angular\": k for the angular velocity of link k)");
  if (given.empty()) throw InputError(t.path(), "a task needs one of \"link\", \"angular\" or \"J\"");
  if (given.size() > 1)
    throw InputError(t.childPath(given[1]), fmt::format("give only one of \"link\", \"angular\" and \"J\" (this task already has \"{}\")",
                                                        given[0]));
  if (t.has("at") && given[0] == "angular") throw InputError(t.childPath("at"), "an angular-velocity task has no point");
  if (t.has("at") && given[0] != "link") throw InputError(t.childPath("at"), "\"at\" is a point of a \"link\"");
  if (t.has("axis") && given[0] == "J") throw InputError(t.childPath("axis"), "\"axis\" selects one row of a \"link\" or \"angular\" task");
  if (t.has("Jdot") && given[0] != "J") throw InputError(t.childPath("Jdot"), "\"Jdot\" is given with an explicit \"J\"");
  if (given[0] == "J") {
    Node vNode = t.at(vKey);
    task.v = numberVector(vNode, c.common.values);
    readExplicitJacobian(t, c, vNode, task);
    return task;
  }
  if (auto ax = t.find("axis")) {
    const std::string a = ax->string();
    if (a != "x" && a != "y" && a != "z") throw InputError(ax->path(), "expected \"x\", \"y\" or \"z\", got " + ax->json().dump());
    task.axis = a[0] - 'x';
  }
  Node ln = t.at(given[0]);
  if (!ln.json().is_number_integer() || ln.integer() < 1 || ln.integer() > c.dof)
    throw InputError(ln.path(), fmt::format("expected a link number from 1 to {}, got {}", c.dof, ln.json().dump()));
  task.link = static_cast<int>(ln.integer() - 1);
  task.kind = given[0] == "link" ? TaskKind::LinkPoint : TaskKind::Angular;
  if (auto at = t.find("at")) {
    std::vector<ex> v = at->scalars();
    if (v.size() != 3) throw InputError(at->path(), fmt::format("expected 3 entries [x, y, z] in frame {}, got {}", task.link + 1, v.size()));
    model::Vector3 p;
    for (int k = 0; k < 3; ++k) {
      io::Node e = at->at(static_cast<std::size_t>(k));
      numberWithValues(e, c.common.values);
      p[k] = io::parameter(e);
    }
    task.atPoint = p;
  }
  Node vNode = t.at(vKey);
  task.v = numberVector(vNode, c.common.values);
  const int rows = task.axis ? 1 : 3;
  if (task.v.size() != rows)
    throw InputError(vNode.path(), task.axis ? fmt::format("expected 1 entry (one per row of J), got {}", task.v.size())
                                             : fmt::format("expected 3 entries (one per row of J), got {}", task.v.size()));
  return task;
}

}  // namespace

TaskSpec readTask(const Node& t, const TasksCase& c, Level level) {
  t.requireObject();
  const bool acc = level == Level::Acceleration;
  const std::string vKey = acc ? "a" : "v";
  t.allowOnly(taskTable(level));
  TaskSpec task;
  task.path = t.path();
  Node nameNode = t.at("name");
  task.name = nameNode.string();
  if (!core::isIdentifier(task.name))
    throw InputError(nameNode.path(), "expected a name made of letters, digits and '_' (not starting with a digit), got " +
                                          nameNode.json().dump());  // JSON-escaped: one line whatever the name holds

  const char* kinds[] = {"link", "angle", "J", "angular"};
  std::vector<std::string> given;
  for (const char* k : kinds)
    if (t.has(k)) given.push_back(k);
  if (c.dh) return readSpatialTask(t, c, level, task, given);
  if (t.has("angular"))
    throw InputError(t.childPath("angular"), "an angular-velocity task is for a DH robot (a planar chain has \"angle\")");
  if (given.empty()) throw InputError(t.path(), "a task needs one of \"link\", \"angle\" or \"J\"");
  if (auto at = t.find("at"); at && at->json().is_array())
    throw InputError(at->path(), "expected the distance along the link (a point [x, y, z] is for a DH robot)");
  if (given.size() > 1)
    throw InputError(t.childPath(given[1]), fmt::format("give only one of \"link\", \"angle\" and \"J\" (this task already has \"{}\")",
                                                        given[0]));
  if (t.has("at") && given[0] != "link") throw InputError(t.childPath("at"), "\"at\" is the distance along a \"link\"");
  if (t.has("axis") && given[0] != "link")
    throw InputError(t.childPath("axis"), "\"axis\" selects one coordinate of a \"link\" point");
  if (t.has("Jdot") && given[0] != "J") throw InputError(t.childPath("Jdot"), "\"Jdot\" is given with an explicit \"J\"");
  if (auto ax = t.find("axis")) {
    const std::string a = ax->string();
    if (a != "x" && a != "y") throw InputError(ax->path(), "expected \"x\" or \"y\", got " + ax->json().dump());
    task.axis = a == "x" ? 0 : 1;
  }

  Node vNode = t.at(vKey);
  task.v = numberVector(vNode, c.common.values);
  if (given[0] == "J") {
    readExplicitJacobian(t, c, vNode, task);
    return task;
  }

  const bool point = given[0] == "link";
  task.kind = point ? TaskKind::LinkPoint : TaskKind::LinkAngle;
  if (auto d = t.find("distance_to")) {  // the distance of the link point from a fixed point
    if (!point) throw InputError(d->path(), "a distance task is the distance of a \"link\" point");
    if (task.axis) throw InputError(t.childPath("axis"), "a distance task has one row already (no \"axis\")");
    d->requireArray();
    if (d->size() != 2) throw InputError(d->path(), fmt::format("expected the point [x, y], got {} entries", d->size()));
    for (std::size_t i = 0; i < 2; ++i) {
      numberWithValues(d->at(i), c.common.values);
      task.target[i] = d->at(i).scalar();
    }
    task.kind = TaskKind::Distance;
  }
  Node ln = t.at(given[0]);
  if (!c.robot) throw InputError(ln.path(), fmt::format("a \"{}\" task needs the case's \"robot\"", given[0]));
  // An integer beyond the range of long (e.g. 18446744073709551615) is out of range, not its wrapped value.
  if (ln.json().is_number_unsigned() && ln.json().get<unsigned long long>() > static_cast<unsigned long long>(c.dof))
    throw InputError(ln.path(), fmt::format("expected a link number from 1 to {}, got {}", c.dof, ln.json().dump()));
  long k = ln.integer();
  if (k < 1 || k > c.dof)
    throw InputError(ln.path(), fmt::format("expected a link number from 1 to {}, got {}", c.dof, k));
  task.link = static_cast<int>(k - 1);
  if (point) {
    if (auto at = t.find("at")) {
      numberWithValues(*at, c.common.values);  // a distance: numeric once the values are in
      task.at = at->scalar();
    }
    const int rows = task.axis || task.kind == TaskKind::Distance ? 1 : 2;
    const char* what = acc ? "acceleration" : "velocity";
    if (task.v.size() != rows && task.kind == TaskKind::Distance)
      throw InputError(vNode.path(), fmt::format("expected 1 entry (the rate of the distance), got {}", task.v.size()));
    if (task.v.size() != rows)
      throw InputError(vNode.path(), task.axis ? fmt::format("expected 1 entry (the {} {} of the point), got {}",
                                                             *task.axis == 0 ? "x" : "y", what, task.v.size())
                                               : fmt::format("expected 2 entries (the point's {} in the base frame), got {}",
                                                             what, task.v.size()));
  } else if (task.v.size() != 1) {
    throw InputError(vNode.path(), fmt::format("expected 1 entry (the angular {} of link {}), got {}",
                                               acc ? "acceleration" : "velocity", k, task.v.size()));
  }
  return task;
}

std::vector<TaskSpec> readTaskList(const Node& tn, const TasksCase& c, Level level) {
  tn.requireArray();
  if (tn.size() == 0) throw InputError(tn.path(), "expected at least one task");
  std::map<std::string, std::string> seen;  // name -> path
  std::vector<TaskSpec> out;
  for (std::size_t i = 0; i < tn.size(); ++i) {
    TaskSpec t = readTask(tn.at(i), c, level);
    if (t.name == "stacked")  // ranks.stacked, checks.full_rank.stacked, singularities.stacked are the stack's
      throw InputError(t.path + ".name", "'stacked' names the stacked Jacobian of all tasks: give the task another name");
    if (auto it = seen.find(t.name); it != seen.end())
      throw InputError(t.path + ".name", fmt::format("task '{}' is given twice (also {})", t.name, it->second));
    seen[t.name] = t.path;
    out.push_back(std::move(t));
  }
  return out;
}

std::string describeTask(const TaskSpec& t) {
  const std::string coord = t.axis ? std::string(1, static_cast<char>('x' + *t.axis)) + " coordinate of the " : "";
  switch (t.kind) {
    case TaskKind::Angular:
      return fmt::format("{}angular velocity of link {}", t.axis ? std::string(1, static_cast<char>('x' + *t.axis)) + " component of the " : "",
                         t.link + 1);
    case TaskKind::LinkPoint:
      if (t.atPoint)
        return fmt::format("{}point ({}, {}, {}) of frame {}", coord, io::formatText((*t.atPoint)[0]), io::formatText((*t.atPoint)[1]),
                           io::formatText((*t.atPoint)[2]), t.link + 1);
      if (!t.at) return fmt::format("{}tip of link {}", coord, t.link + 1);
      return fmt::format("{}point of link {} at {} from joint {}", coord, t.link + 1, io::formatText(*t.at), t.link + 1);
    case TaskKind::LinkAngle:
      return fmt::format("angle phi_{} of link {}", t.link + 1, t.link + 1);
    case TaskKind::Distance:
      return fmt::format("distance of {} from ({}, {})",
                         t.at ? fmt::format("the point at {} on link {}", io::formatText(*t.at), t.link + 1)
                              : fmt::format("the tip of link {}", t.link + 1),
                         io::formatText(t.target[0]), io::formatText(t.target[1]));
    case TaskKind::Explicit:
      return "explicit Jacobian";
  }
  return "";
}

std::string sub(const std::string& stem, const std::string& name) {
  return name.size() == 1 ? stem + "_" + name : stem + "_{" + name + "}";
}

// ------------------------------------------------------------------------------------------- reading

void readTaskDynamics(const Node& root, TasksCase& c) {
  const model::Coordinates coords = io::readCoordinates(root);
  if (root.has("model")) {
    if (root.has("robot")) throw InputError(root.childPath("model"), "give either \"robot\" or \"model\", not both");
    c.given = problems::readGivenModel(root.at("model"));
    problems::checkInertiaPositiveDefinite(*c.given, c.common, root);
  } else if (auto r = root.find("robot"); r && io::isDHRobot(*r)) {
    c.dh = io::readCaseDHRobot(root, *r, /*needMasses=*/false, c.common.values);
    c.dhKin = model::dhKinematics(*c.dh);
  } else if (r) {
    c.robot = io::readRobot(*r, coords, /*needMasses=*/false);
    io::checkMassesAndInertias(*c.robot, c.common.values, *r);  // M as weights, minimum torque: no negative mass
  }
}

namespace {
TasksCase readConstantTasksCase(const Node& root, TasksCase c);
std::vector<ex> qSymbolsAsEx(int n);
void checkSymbolicQ(const Node& root);
}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("tasks", "task priority, pseudoinverse, stacked tasks; redundancy resolution", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"),
      [] {
        io::Field q = io::common("q");
        q.description = "the joint configuration, one scalar per joint; an entry \"q2\" (or no q) keeps that joint "
                        "symbolic: J(q), singularities and J^#(q) as formulas (planar robots and explicit J)";
        return q;
      }(),
      // qdot is not used at the velocity level, but a redundancy case may state it
      io::common("qdot").needing("redundancy"), io::common("coordinates"), io::anyRobotField(),
      [] {
        io::Field m = problems::modelField();
        m.description = "instead of a robot: M (and g) as expressions, for weights \"M\" and the torque objectives "
                        "of explicit Jacobians (docs/inertia.md)";
        return m;
      }(),
      io::Field{"tasks", io::ArrayOf, "the tasks (names unique)"}.of(taskTable(Level::Velocity)).required(),
      {"solve", io::String | io::StringArray, "the schemes to solve: \"e+p\" (stacked), \"e>p\" (priority), or a list"},
      {"damping", io::Scalar, "damped least squares factor lambda >= 0"},
      {"weights", io::ScalarArray | io::ScalarMatrix | io::String,
       "joint weights (diagonal) or a symmetric positive definite W, entries possibly in q; or \"M\", the inertia matrix at q"},
      {"tolerance", io::Scalar, "the rank tolerance on singular values"},
      io::Field{"redundancy", io::ArrayOf, "null-space optimization requests (docs/redundancy.md)"}.of(requestTable(Level::Velocity)),
  });
  return t;
}

TasksCase readTasksCase(const Node& root) {
  root.allowOnly(caseTable());
  TasksCase c;
  c.common = io::readCommon(root);
  readTaskDynamics(root, c);
  if (c.dh && c.dh->dof() > core::kSymbolicModelJoints)
    throw InputError(root.at("robot").childPath("dh"), model::symbolicModelJointsMessage("tasks with a DH robot", c.dh->dof()));

  if (!c.common.q && c.dh) throw InputError(root.childPath("q"), "missing field (the tasks are solved at a numeric configuration q)");
  if (!c.common.q) return readConstantTasksCase(root, std::move(c));
  Node qn = root.at("q");
  c.dof = c.robot ? c.robot->dof() : c.dh ? c.dh->dof() : c.given ? c.given->M.rows : static_cast<int>(c.common.q->size());
  if (c.robot || c.dh || c.given) problems::checkJointVectors(c.common, c.dof, root);
  if (c.dof == 0) throw InputError(qn.path(), "expected one entry per joint, got none");
  io::requireJointCount(static_cast<std::size_t>(c.dof), qn.path());
  c.q.resize(c.dof);
  c.qFree.assign(static_cast<std::size_t>(c.dof), false);
  for (int i = 0; i < c.dof; ++i) {
    Node qi = qn.at(static_cast<std::size_t>(i));
    ex e = c.common.values.subs((*c.common.q)[static_cast<std::size_t>(i)]);
    double x = 0;
    if (!c.dh && e.is_equal(core::q(i))) {  // "q2": the joint stays symbolic
      c.qFree[static_cast<std::size_t>(i)] = true;
      c.symbolicQ = true;
      c.q[i] = 0;
      continue;
    }
    if (!core::toDouble(e, x)) {
      std::string missing = symbolList(e);
      throw InputError(qi.path(), "expected a number, or the joint's own symbol " + core::q(i).get_name() +
                                      " to keep it symbolic" + (c.dh ? " (planar robots and explicit Jacobians)" : "") +
                                      ", got " + io::describe(qi.json()) +
                                      (missing.empty() ? "" : " (no value for " + missing + " in \"values\")"));
    }
    c.q[i] = x;
  }

  if (c.symbolicQ) checkSymbolicQ(root);
  readTasksAndSchemes(root, c);
  return c;
}

namespace {

// Without q: every joint stays symbolic (a planar robot, or explicit Jacobians in q), or every task is an
// explicit, constant J (then q plays no role; the joints are J's columns).
TasksCase readConstantTasksCase(const Node& root, TasksCase c) {
  const std::string why = "missing field (the tasks are solved at a numeric configuration q)";
  if (c.robot) {
    c.dof = c.robot->dof();
    problems::checkJointVectors(c.common, c.dof, root);
    c.q = Eigen::VectorXd::Zero(c.dof);
    c.common.q = std::vector<ex>(qSymbolsAsEx(c.dof));
    c.qGiven = false;
    c.qFree.assign(static_cast<std::size_t>(c.dof), true);
    c.symbolicQ = true;
    checkSymbolicQ(root);
    readTasksAndSchemes(root, c);
    return c;
  }
  Node tn = root.at("tasks");
  tn.requireArray();
  if (tn.size() > 0 && tn.at(0).has("J")) {
    Node J = tn.at(0).at("J");
    if (J.json().is_array() && !J.json().empty() && J.json()[0].is_array()) c.dof = static_cast<int>(J.json()[0].size());
  }
  if (c.dof == 0) throw InputError(root.childPath("q"), why);
  io::requireJointCount(static_cast<std::size_t>(c.dof), tn.at(0).childPath("J"));
  if (c.given && c.given->M.rows != c.dof)
    throw InputError(root.at("model").childPath("M"), fmt::format("expected {} rows (the columns of J), got {}", c.dof, c.given->M.rows));
  c.q = Eigen::VectorXd::Zero(c.dof);
  c.common.q = std::vector<ex>(static_cast<std::size_t>(c.dof), ex(0));
  c.qGiven = false;
  readTasksAndSchemes(root, c);
  const auto qs = core::qSymbols(c.dof);
  for (const auto& t : c.tasks)
    for (const auto& row : t.J)
      for (const auto& e : row)
        for (const auto& v : qs)
          if (e.has(v)) {  // Jacobians in q: symbolic results
            c.common.q = std::vector<ex>(qSymbolsAsEx(c.dof));
            c.qFree.assign(static_cast<std::size_t>(c.dof), true);
            c.symbolicQ = true;
            checkSymbolicQ(root);
            return c;
          }
  return c;
}

std::vector<ex> qSymbolsAsEx(int n) {
  std::vector<ex> out;
  for (int i = 0; i < n; ++i) out.push_back(core::q(i));
  return out;
}

// With q symbolic the results are formulas: the numeric requests need numbers.
void checkSymbolicQ(const Node& root) {
  if (root.has("redundancy"))
    throw InputError(root.childPath("redundancy"), "needs a numeric configuration q (the null-space terms are numbers at q)");
}

}  // namespace

void readTasksAndSchemes(const Node& root, TasksCase& c) {
  c.tasks = readTaskList(root.at("tasks"), c, Level::Velocity);
  std::vector<std::string> names;
  for (const auto& t : c.tasks) names.push_back(t.name);

  auto parse = [&](const Node& s) {
    try {
      return parseScheme(s.string(), names);
    } catch (const std::invalid_argument& e) {
      throw InputError(s.path(), e.what());
    }
  };
  if (auto s = root.find("solve")) {
    std::map<std::string, std::string> listed;
    auto add = [&](const Node& sn) {
      Scheme sch = parse(sn);
      if (auto it = listed.find(sch.text); it != listed.end())
        throw InputError(sn.path(), fmt::format("scheme '{}' is listed twice (also {})", sch.text, it->second));
      listed[sch.text] = sn.path();
      c.schemes.push_back(std::move(sch));
    };
    if (s->json().is_string()) {
      add(*s);
    } else {
      s->requireArray();
      if (s->size() == 0) throw InputError(s->path(), "expected at least one scheme");
      for (std::size_t i = 0; i < s->size(); ++i) add(s->at(i));
    }
  } else if (!root.has("redundancy")) {
    for (const auto& text : defaultSchemes(names)) c.schemes.push_back(parseScheme(text, names));
  }

  if (auto d = root.find("damping")) {
    double lambda = nonNegative(*d, c.common.values, "damping factor");
    if (lambda > 0) c.options.damping = lambda;
  }
  if (auto tol = root.find("tolerance")) c.options.tolerance = nonNegative(*tol, c.common.values, "rank tolerance");
  if (auto w = root.find("weights")) {
    if (w->json().is_string()) {  // W = M(q): the kinetic-energy metric
      if (w->string() != "M") throw InputError(w->path(), "expected \"M\" (the inertia matrix), a list of weights or a matrix");
      if (c.symbolicQ || !c.qGiven) throw InputError(w->path(), "\"M\" is taken at a numeric configuration q: give \"q\"");
      if (!c.robot && !c.dh && !c.given)
        throw InputError(w->path(), "\"M\" needs the case's \"robot\" with its masses, or its \"model\"");
      if (c.robot)
        for (std::size_t i = 0; i < c.robot->joints.size(); ++i)
          if (!c.robot->joints[i].m)
            throw InputError(root.childPath("robot") + fmt::format(".joints[{}].m", i), "missing field (weights \"M\" need every mass)");
      c.massWeights = true;
    } else {
      // entries may depend on q: evaluated at the case's configuration
      core::Values atQ = c.common.values;
      if (c.qGiven && !c.symbolicQ)
        for (int i = 0; i < c.dof; ++i) atQ.map[core::q(i)] = core::exactNumber(c.q[i]);
      c.options.weights = readWeights(*w, atQ, c.dof);
    }
  }
  if (auto r = root.find("redundancy")) c.requests = readRequests(*r, c, Level::Velocity);
}

}  // namespace robosolve::tasks
