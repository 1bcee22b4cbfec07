#include "robosolve/problems/tasks/tasks.hpp"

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
#include "robosolve/problems/tasks/reading.hpp"
#include "robosolve/problems/tasks/redundancy_report.hpp"

namespace robosolve::tasks {

using core::ex;
using io::Item;
using io::Node;
using io::Value;

namespace {

/// "e" -> "J_e", "ee" -> "J_{ee}" (one subscript group, readable in text and valid in LaTeX).
std::string sub(const std::string& stem, const std::string& name) {
  return name.size() == 1 ? stem + "_" + name : stem + "_{" + name + "}";
}

}  // namespace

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
  static const io::Table velocity{"tasks.task", "a velocity-level task: one of link, angle or J, and its velocity v",
                                  fields("v", "the desired task velocity (one entry per task row)")};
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
    const int rows = task.axis ? 1 : 2;
    const char* what = acc ? "acceleration" : "velocity";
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
    case TaskKind::Explicit:
      return "explicit Jacobian";
  }
  return "";
}

namespace {

/// J_e for one task, J_{b+c} for a level of several.
std::string levelLabel(const std::string& stem, const std::vector<std::string>& names) {
  return names.size() == 1 ? sub(stem, names[0]) : stem + "_{" + core::join(names, "+") + "}";
}

std::string schemeDescription(const Scheme& s) {
  if (s.levels.size() == 1) {
    const auto& l = s.levels[0];
    if (l.size() == 1) return fmt::format("task {} alone, minimum-norm qdot", l[0]);
    std::vector<std::string> head(l.begin(), l.end() - 1);
    return fmt::format("tasks {} and {} stacked, least squares", core::join(head, ", "), l.back());
  }
  std::vector<std::string> levels;
  for (const auto& l : s.levels) levels.push_back(core::join(l, "+"));
  return "priority " + core::join(levels, ", then ");
}

/// qdot = pinv(J_e) v_e  /  qdot_1 = ...; qdot_2 = qdot_1 + pinv(J_t P_1) (v_t - J_t qdot_1)
std::string solutionFormula(const Scheme& s, const std::string& inv, const std::string& projInv) {
  auto vOf = [](const std::vector<std::string>& l) {
    if (l.size() == 1) return sub("v", l[0]);
    std::vector<std::string> vs;
    for (const auto& n : l) vs.push_back(sub("v", n));
    return "(" + core::join(vs, "; ") + ")";
  };
  if (s.levels.size() == 1) {
    const auto& l = s.levels[0];
    if (l.size() == 1) return fmt::format("qdot = {}({}) {}", inv, sub("J", l[0]), vOf(l));
    std::vector<std::string> js;
    for (const auto& n : l) js.push_back(sub("J", n));
    return fmt::format("qdot = {}(J) {}, J = ({})", inv, vOf(l), core::join(js, "; "));
  }
  if (s.levels.size() == 2) {  // the exam's form: qdot = J_1^# v_1 + (J_2 P_1)^# (v_2 - J_2 J_1^# v_1)
    const std::string J1 = levelLabel("J", s.levels[0]), J2 = levelLabel("J", s.levels[1]);
    const std::string v1 = vOf(s.levels[0]), v2 = vOf(s.levels[1]);
    return fmt::format("qdot = {0}({1}) {2} + {0}({3} P_1) ({4} - {3} {0}({1}) {2}), P_1 = I - {5}({1}) {1}", inv, J1, v1,
                       J2, v2, projInv);
  }
  std::vector<std::string> parts;
  for (std::size_t k = 0; k < s.levels.size(); ++k) {
    const auto& l = s.levels[k];
    std::string J = levelLabel("J", l);
    if (k == 0)
      parts.push_back(fmt::format("qdot_1 = {}({}) {}", inv, J, vOf(l)));
    else
      parts.push_back(fmt::format("qdot_{0} = qdot_{1} + {2}({3} P_{1}) ({4} - {3} qdot_{1})", k + 1, k, inv, J, vOf(l)));
  }
  parts.push_back(fmt::format("qdot = qdot_{}", s.levels.size()));
  return core::join(parts, "; ");
}

std::string solutionTag(std::size_t i, std::size_t count) {
  if (count <= 26) return std::string(1, static_cast<char>('a' + i));
  return std::to_string(i + 1);
}

}  // namespace

/// q_i -> the case's (exact) configuration, every symbol -> its value.
GiNaC::exmap atQ(const TasksCase& c) {
  GiNaC::exmap m = c.common.values.map;
  for (int i = 0; i < c.dof; ++i) m[core::q(i)] = c.common.values.subs((*c.common.q)[static_cast<std::size_t>(i)]);
  return m;
}

double evaluate(const ex& e, const GiNaC::exmap& at, const std::string& where, const std::string& what) {
  ex v;
  double x = 0;
  bool ok = false;
  try {  // GiNaC throws on 1/0, log(0), ... once q is substituted
    v = e.subs(at, GiNaC::subs_options::no_pattern);
    ok = core::toDouble(v, x);
  } catch (const std::exception& err) {
    throw InputError(where, fmt::format("{} cannot be evaluated at q: {}", what, err.what()));
  }
  if (ok && !std::isfinite(x)) throw InputError(where, fmt::format("{} is not finite at q", what));
  if (ok) return x;
  std::string missing = symbolList(v);
  throw InputError(where, what + " is not a number at q" +
                              (missing.empty() ? "" : ": no value for " + missing + " (give it in \"values\")"));
}

namespace {

Eigen::MatrixXd numericJacobianAt(const TaskSpec& task, const SymbolicJacobian& J, const GiNaC::exmap& at) {
  Eigen::MatrixXd out(J.rows, J.cols);
  for (int i = 0; i < J.rows; ++i)
    for (int j = 0; j < J.cols; ++j) {
      const bool expl = task.kind == TaskKind::Explicit;
      std::string where = expl ? fmt::format("{}.J[{}][{}]", task.path, i, j) : task.path;
      std::string what = expl ? "the entry" : "J_" + task.name;
      out(i, j) = evaluate(J.entries[static_cast<std::size_t>(i * J.cols + j)], at, where, what);
    }
  return out;
}

}  // namespace

// ------------------------------------------------------------------------------------------- reading
namespace {
TasksCase readConstantTasksCase(const Node& root, TasksCase c);
}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("tasks", "task priority, pseudoinverse, stacked tasks; redundancy resolution", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      // qdot is not used at the velocity level, but a redundancy case may state it
      io::common("qdot").needing("redundancy"), io::common("coordinates"), io::anyRobotField(),
      io::Field{"tasks", io::ArrayOf, "the tasks (names unique)"}.of(taskTable(Level::Velocity)).required(),
      {"solve", io::String | io::StringArray, "the schemes to solve: \"e+p\" (stacked), \"e>p\" (priority), or a list"},
      {"damping", io::Scalar, "damped least squares factor lambda >= 0"},
      {"weights", io::ScalarArray | io::ScalarMatrix, "joint weights (diagonal) or a symmetric positive definite W"},
      {"tolerance", io::Scalar, "the rank tolerance on singular values"},
      io::Field{"redundancy", io::ArrayOf, "null-space optimization requests (docs/redundancy.md)"}.of(requestTable(Level::Velocity)),
  });
  return t;
}

TasksCase readTasksCase(const Node& root) {
  root.allowOnly(caseTable());
  TasksCase c;
  c.common = io::readCommon(root);
  const model::Coordinates coords = io::readCoordinates(root);
  if (auto r = root.find("robot"); r && io::isDHRobot(*r)) {
    c.dh = io::readCaseDHRobot(root, *r, /*needMasses=*/false, c.common.values);
    if (c.dh->dof() > core::kSymbolicModelJoints)
      throw InputError(r->childPath("dh"), model::symbolicModelJointsMessage("tasks with a DH robot", c.dh->dof()));
  } else if (r) {
    c.robot = io::readRobot(*r, coords, /*needMasses=*/false);
    io::checkMassesAndInertias(*c.robot, c.common.values, *r);  // M as weights, minimum torque: no negative mass
  }

  if (!c.common.q && c.dh) throw InputError(root.childPath("q"), "missing field (the tasks are solved at a numeric configuration q)");
  if (!c.common.q) return readConstantTasksCase(root, std::move(c));
  Node qn = root.at("q");
  c.dof = c.robot ? c.robot->dof() : c.dh ? c.dh->dof() : static_cast<int>(c.common.q->size());
  if (c.robot || c.dh) problems::checkJointVectors(c.common, c.dof, root);
  if (c.dof == 0) throw InputError(qn.path(), "expected one entry per joint, got none");
  io::requireJointCount(static_cast<std::size_t>(c.dof), qn.path());
  c.q.resize(c.dof);
  for (int i = 0; i < c.dof; ++i) {
    Node qi = qn.at(static_cast<std::size_t>(i));
    ex e = c.common.values.subs((*c.common.q)[static_cast<std::size_t>(i)]);
    double x = 0;
    if (!core::toDouble(e, x)) {
      std::string missing = symbolList(e);
      throw InputError(qi.path(), "expected a number (the tasks are solved at a numeric configuration), got " +
                                      io::describe(qi.json()) +
                                      (missing.empty() ? "" : " (no value for " + missing + " in \"values\")"));
    }
    c.q[i] = x;
  }

  readTasksAndSchemes(root, c);
  return c;
}

namespace {

// Without q: every task must be an explicit, constant J (then q plays no role); the joints are J's columns.
TasksCase readConstantTasksCase(const Node& root, TasksCase c) {
  const std::string why = "missing field (the tasks are solved at a numeric configuration q)";
  if (c.robot) throw InputError(root.childPath("q"), why);
  Node tn = root.at("tasks");
  tn.requireArray();
  if (tn.size() > 0 && tn.at(0).has("J")) {
    Node J = tn.at(0).at("J");
    if (J.json().is_array() && !J.json().empty() && J.json()[0].is_array()) c.dof = static_cast<int>(J.json()[0].size());
  }
  if (c.dof == 0) throw InputError(root.childPath("q"), why);
  io::requireJointCount(static_cast<std::size_t>(c.dof), tn.at(0).childPath("J"));
  c.q = Eigen::VectorXd::Zero(c.dof);
  c.common.q = std::vector<ex>(static_cast<std::size_t>(c.dof), ex(0));
  c.qGiven = false;
  readTasksAndSchemes(root, c);
  const auto qs = core::qSymbols(c.dof);
  for (const auto& t : c.tasks)
    for (const auto& row : t.J)
      for (const auto& e : row)
        for (const auto& v : qs)
          if (e.has(v))
            throw InputError(root.childPath("q"), fmt::format("missing field (task '{}' depends on {})", t.name, v.get_name()));
  return c;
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
  if (auto w = root.find("weights")) c.options.weights = readWeights(*w, c.common.values, c.dof);
  if (auto r = root.find("redundancy")) c.requests = readRequests(*r, c, Level::Velocity);
}

// --------------------------------------------------------------------------------------- Jacobians
SymbolicJacobian symbolicJacobian(const TasksCase& c, const TaskSpec& task) {
  SymbolicJacobian out;
  const int n = c.dof;
  out.cols = n;
  if (task.kind == TaskKind::Explicit) {
    out.rows = static_cast<int>(task.J.size());
    for (const auto& row : task.J) out.entries.insert(out.entries.end(), row.begin(), row.end());
    return out;
  }
  if (c.dh) {
    const model::DHKinematics kin = model::dhKinematics(*c.dh);
    const model::PointJacobian P = model::pointJacobian(kin, task.link + 1, task.atPoint.value_or(model::Vector3{0, 0, 0}));
    core::TrigMatrix J = task.kind == TaskKind::Angular ? P.Jw : P.Jv;
    if (task.axis) {
      core::TrigMatrix row(1, n, n);
      for (int j = 0; j < n; ++j) row(0, j) = J(*task.axis, j);
      J = std::move(row);
    }
    out.rows = J.rows;
    const auto qs = core::qSymbols(n);
    for (const auto& p : J.data) out.entries.push_back(p.toEx(qs));
    out.trig = std::move(J);
    return out;
  }
  if (!c.robot) throw InputError(task.path, "a link task needs the case's \"robot\"");
  const model::Robot& robot = *c.robot;
  const auto angles = model::linkAngles(robot);
  core::TrigMatrix J;
  if (task.kind == TaskKind::LinkPoint) {
    model::PlanarVector p = task.at ? model::linkPoint(robot, task.link, *task.at) : model::linkTip(robot, task.link);
    J = model::pointJacobian(p, angles);
    if (task.axis) {  // one row of the point Jacobian
      core::TrigMatrix row(1, n, n);
      for (int j = 0; j < n; ++j) row(0, j) = J(*task.axis, j);
      J = std::move(row);
    }
  } else {
    J = core::TrigMatrix(1, n, n);
    for (int j = 0; j < n; ++j) J(0, j) = core::TrigPoly::constant(n, angles[static_cast<std::size_t>(task.link)].coeffs[j]);
  }
  out.rows = J.rows;
  const auto qs = core::qSymbols(n);
  for (const auto& p : J.data) out.entries.push_back(p.toEx(qs));
  out.trig = std::move(J);
  return out;
}

Eigen::MatrixXd numericJacobian(const TasksCase& c, const TaskSpec& task, const SymbolicJacobian& J) {
  return numericJacobianAt(task, J, atQ(c));
}

std::vector<Task> numericTasks(const TasksCase& c) {
  const GiNaC::exmap at = atQ(c);
  std::vector<Task> out;
  for (const auto& t : c.tasks) out.push_back({t.name, numericJacobianAt(t, symbolicJacobian(c, t), at), t.v});
  return out;
}

// ------------------------------------------------------------------------------------------- solving
std::string jointsNote(const TasksCase& c) {
  if (c.dh) return fmt::format("{} joints ({}), DH table: Jacobians in the base frame", c.dof, problems::jointTypes(c.dh->prismatic()));
  if (!c.robot) return fmt::format("{} joints, explicit task Jacobians (no robot)", c.dof);
  return fmt::format("{} joints ({}), coordinates q ({})", c.dof, problems::jointTypes(*c.robot),
                     c.robot->coordinates == model::Coordinates::Absolute ? "absolute link angles" : "DH joint variables");
}

namespace {

/// What every part of the report needs: the case, its numeric tasks and the inverses' conventions.
struct Solved {
  const TasksCase& c;
  std::vector<std::string> names;
  std::vector<SymbolicJacobian> symJ;
  std::vector<Task> tasks;  // numeric, at q
  double tol = 0;           // the rank tolerance of the original Jacobians
  double tolW = 0;          // with weights: the tolerance of J_i W^-1/2
  Eigen::MatrixXd Wih;      // with weights: W^-1/2
  std::string inv = "pinv", projInv = "pinv";  // the inverse of the updates / of the projectors
  Analysis analysis;
  std::vector<Solution> solutions;
};

/// A solution whose numbers overflowed (huge v or J) is an input error, never printed as inf / nan.
Solution checkedFinite(Solution sol) {
  bool finite = sol.qdot.allFinite() && std::isfinite(sol.totalErrorNorm);
  for (const auto& [name, e] : sol.errors) finite = finite && e.allFinite();
  if (!finite)
    throw InputError("tasks", fmt::format("scheme '{}': the solution is not finite (overflow): the task velocities "
                                          "or Jacobians are too large for floating point",
                                          sol.scheme.text));
  return sol;
}

Solution solveScheme(const Solved& s, const Scheme& scheme) {
  try {
    return taskPrioritySolve(s.tasks, scheme, s.c.options);
  } catch (const std::invalid_argument& e) {  // readTasksCase checks everything; kept a one-line error anyway
    throw InputError("", e.what());
  }
}

void addCaseNotes(io::Report& rep, const Solved& s, const problems::Evaluator& ev) {
  const TasksCase& c = s.c;
  rep.notes.push_back(jointsNote(c));
  rep.notes.push_back(c.qGiven ? "configuration " + ev.qNote() : "no q: every task Jacobian is constant");
  if (c.options.tolerance) {
    rep.notes.push_back(fmt::format("rank tolerance {:.3g} (given): singular values at or below it count as zero",
                                    *c.options.tolerance));
    // Below the round-off of the Jacobians, a projected J_k P_{k-1} that is zero in exact arithmetic
    // (~1e-16) counts as rank > 0 and is inverted into huge joint velocities.
    double sigmaMax = 0;
    Eigen::Index size = 1;
    for (const auto& t : s.tasks) {
      sigmaMax = std::max(sigmaMax, core::largestSingularValue(t.J));
      size = std::max({size, t.J.rows(), t.J.cols()});
    }
    const double roundoff = std::numeric_limits<double>::epsilon() * static_cast<double>(size) * std::max(1.0, sigmaMax);
    if (*c.options.tolerance < roundoff)
      rep.notes.push_back(fmt::format("WARNING: the given tolerance is below the round-off level {:.3g} of these "
                                      "Jacobians: singular values that are zero in exact arithmetic may be inverted "
                                      "(huge qdot)",
                                      roundoff));
  } else {
    rep.notes.push_back(
        fmt::format("rank tolerance {:.3g} = 1e-9 max(1, largest singular value of the task Jacobians)", s.tol));
  }
  if (c.options.damping)
    rep.notes.push_back(fmt::format("damped least squares in the level updates: lambda = {}", *c.options.damping));
  if (c.options.weights) {
    const Eigen::MatrixXd& W = *c.options.weights;
    rep.notes.push_back(fmt::format("weighted norm: the solutions minimize qdot^T W qdot, W = {}",
                                    W.isDiagonal() ? "diag" + problems::formatVector(W.diagonal())
                                                   : "the case's \"weights\" matrix"));
  }
}

void addTasksAndJacobians(io::Report& rep, const Solved& s) {
  const TasksCase& c = s.c;
  const std::string secT = "Tasks";
  for (const auto& t : c.tasks)
    rep.add(secT, Item{"/tasks/" + t.name + "/v", sub("v", t.name), Value::numberVector(t.v), true, describeTask(t)});
  if (c.options.weights && !c.options.weights->isDiagonal())
    rep.add(secT, Item{"/weights", "W", Value::numberMatrix(*c.options.weights, true), true, ""});

  const std::string secJ = "Task Jacobians";
  problems::Presenter pr = c.robot ? problems::Presenter(*c.robot) : problems::Presenter(c.dof, GiNaC::lst{});
  const auto qs = core::qSymbols(c.dof);
  for (std::size_t i = 0; i < c.tasks.size(); ++i) {
    const TaskSpec& t = c.tasks[i];
    const SymbolicJacobian& J = s.symJ[i];
    Value sym;
    const std::string label = sub("J", t.name);
    if (J.rows == 0 && t.kind != TaskKind::Explicit) {  // numeric only (more than kSymbolicJoints joints)
      rep.add(secJ, Item{"/jacobians/" + t.name, label + " at q", Value::numberMatrix(s.tasks[i].J), true,
                         fmt::format("numeric only: the formulas are given up to {} joints", core::kSymbolicJoints)});
      rep.add(secJ, Item{"/ranks/" + t.name, "rank " + label, Value::integer(s.analysis.ranks.at(t.name)), true, ""});
      continue;
    }
    if (J.trig) {
      sym = pr.matrix(*J.trig, false);
    } else {
      std::vector<ex> cells;
      // in the case's symbols, as every kind prints them; their values go to the numeric J
      for (const auto& e : J.entries) cells.push_back(core::simplifyTrig(e, qs, pr.groupBy()));
      sym = Value::exprMatrix(J.rows, J.cols, cells);
    }
    rep.add(secJ, Item{"/jacobians/" + t.name, label + "(q)", sym, false, ""});
    rep.add(secJ, Item{"/jacobians/" + t.name, label + " at q", Value::numberMatrix(s.tasks[i].J), true, ""});
    rep.add(secJ, Item{"/ranks/" + t.name, "rank " + label, Value::integer(s.analysis.ranks.at(t.name)), true, ""});
  }
  Eigen::Index rows = 0;
  std::vector<std::string> parts;
  for (const auto& t : s.tasks) {
    rows += t.J.rows();
    parts.push_back(sub("J", t.name));
  }
  rep.add(secJ, Item{"/ranks/stacked", (parts.size() == 1 ? "rank of " + parts[0] : "rank of (" + core::join(parts, "; ") + ")"), Value::integer(s.analysis.stackedRank),
                     true, fmt::format("{} rows, {} joints", rows, c.dof)});
  rep.add(secJ, Item{"/checks/singularities", "singularities", Value::textList(s.analysis.singularities), true, ""});
}

/// --steps: per level J_k, J_k^#, J_k P_{k-1} and the inverse used in the update, qdot_k, P_k.
void addSteps(io::Report& rep, const std::string& sec, const Solved& s, std::size_t i) {
  const TasksCase& c = s.c;
  const Solution& sol = s.solutions[i];
  const bool weighted = c.options.weights.has_value();
  std::string updateNote;
  if (c.options.damping) updateNote = fmt::format("damped, lambda = {}", *c.options.damping);
  if (weighted) updateNote += updateNote.empty() ? "W-weighted" : ", W-weighted";
  for (std::size_t k = 0; k < sol.levels.size(); ++k) {
    const LevelStep& L = sol.levels[k];
    const std::string base = fmt::format("/steps/solutions/{}/levels/{}", i, k);
    const std::string J = levelLabel("J", L.tasks), lv = std::to_string(k + 1);
    rep.add(sec, Item{base + "/J", fmt::format("level {} ({}): {}", lv, core::join(L.tasks, "+"), J), Value::numberMatrix(L.J),
                      true, fmt::format("rank {}", L.rankJ)});
    const Eigen::MatrixXd own =
        weighted ? Eigen::MatrixXd(s.Wih * core::pseudoInverse(L.J * s.Wih, s.tolW).pinv) : core::pseudoInverse(L.J, s.tol).pinv;
    rep.add(sec, Item{base + "/J_pinv", s.projInv + "(" + J + ")", Value::numberMatrix(own), true, ""});
    const std::string proj = k == 0 ? J : fmt::format("{} P_{}", J, k);
    if (k > 0)
      rep.add(sec, Item{base + "/J_proj", proj, Value::numberMatrix(L.Jproj), true, fmt::format("rank {}", L.rankProj)});
    if (k > 0 || c.options.damping)
      rep.add(sec, Item{base + "/J_proj_pinv", s.inv + "(" + proj + ")", Value::numberMatrix(L.JprojPinv), true, updateNote});
    if (sol.levels.size() > 1) rep.add(sec, Item{base + "/qdot", "qdot_" + lv, Value::numberVector(L.qdot), true, ""});
    const std::string P = k == 0 ? fmt::format("P_1 = I - {0}({1}) {1}", s.projInv, J)
                                 : fmt::format("P_{0} = I - {1}(J_{{1..{0}}}) J_{{1..{0}}}", lv, s.projInv);
    rep.add(sec, Item{base + "/P", P, Value::numberMatrix(L.P, !weighted), true, ""});
  }
}

void addSolution(io::Report& rep, const Solved& s, std::size_t i, bool steps, const std::optional<Eigen::MatrixXd>& Tinv) {
  const TasksCase& c = s.c;
  const Solution& sol = s.solutions[i];
  const std::string sec = fmt::format("{}. Scheme {}: {}", solutionTag(i, s.solutions.size()), sol.scheme.text,
                                      schemeDescription(sol.scheme));
  const std::string base = fmt::format("/solutions/{}", i);
  rep.add(sec, Item{base + "/scheme", "scheme", Value::text(sol.scheme.text), true, ""});
  if (steps) addSteps(rep, sec, s, i);
  rep.add(sec, Item{base + "/qdot", "qdot", Value::numberVector(sol.qdot), true, solutionFormula(sol.scheme, s.inv, s.projInv)});
  if (Tinv) {
    const Eigen::VectorXd thetadot = *Tinv * sol.qdot;
    if (!thetadot.allFinite())
      throw InputError("tasks", fmt::format("scheme '{}': thetadot = T^-1 qdot is not finite (overflow): the task "
                                            "velocities are too large for floating point",
                                            sol.scheme.text));
    rep.add(sec, Item{base + "/thetadot", "thetadot = T^-1 qdot", Value::numberVector(thetadot), true, "DH joint rates"});
  }
  std::vector<std::string> all;
  for (const auto& t : c.tasks) {
    rep.add(sec, Item{base + "/errors/" + t.name, fmt::format("{} = {} - {} qdot", sub("e", t.name), sub("v", t.name), sub("J", t.name)),
                      Value::numberVector(sol.errors.at(t.name)), true, ""});
    all.push_back(sub("e", t.name));
  }
  for (const auto& t : c.tasks)
    rep.add(sec, Item{base + "/error_norms/" + t.name, "||" + sub("e", t.name) + "||", Value::number(sol.errorNorms.at(t.name)),
                      true, ""});
  rep.add(sec, Item{base + "/total_error_norm", "||e||", Value::number(sol.totalErrorNorm), true,
                    all.size() > 1 ? "e = (" + core::join(all, "; ") + ")" : ""});
  {  // the rank of J_k P_{k-1} at every level (level 1: J_1 itself), whether or not it is deficient
    std::vector<std::string> labels;
    Eigen::VectorXd ranks(static_cast<Eigen::Index>(sol.levels.size()));
    for (std::size_t k = 0; k < sol.levels.size(); ++k) {
      const std::string J = levelLabel("J", sol.levels[k].tasks);
      labels.push_back(k == 0 ? J : fmt::format("{} P_{}", J, k));
      ranks[static_cast<Eigen::Index>(k)] = sol.levels[k].rankProj;
    }
    Value v = Value::numberVector(ranks);
    v.kind = Value::Kind::Integer;
    rep.add(sec, Item{base + "/projected_ranks", "rank per level (" + core::join(labels, ", ") + ")", v, true,
                      sol.levels.size() > 1 ? "level k: rank of J_k P_{k-1}, what the levels above leave of it" : ""});
  }
  for (const auto& note : sol.notes) rep.section(sec).notes.push_back(note);
}

/// --plot of a redundancy request: its obstacle, and the velocities of the link tips that qdot_null gives
/// (the primary task does not see them). Returns the request's qdot (the achieved task velocities).
Eigen::VectorXd drawRequest(const Solved& s, const TasksOptions& opt, const model::NumericRobot& nr, problems::PlotInput& in) {
  const TasksCase& c = s.c;
  const Request* r = &c.requests.front();
  if (!opt.plotRequest.empty()) {
    auto it = std::find_if(c.requests.begin(), c.requests.end(), [&](const Request& q) { return q.name == opt.plotRequest; });
    if (it == c.requests.end()) throw InputError("", "--plot-request: no redundancy request named '" + opt.plotRequest + "'");
    r = &*it;
  }
  LevelContext ctx;
  ctx.c = &c;
  ctx.tasks = s.tasks;
  if (r->massWeights) ctx.dyn = numericDynamics(c, Eigen::VectorXd());
  const RequestResult res = solveRequest(*r, ctx);
  in.scheme = "request " + r->name;
  if (res.xNull && res.xNull->norm() > 0)
    for (int k = 0; k + 1 < c.dof; ++k) {
      problems::PlotTask p;
      p.name = fmt::format("n{}", k + 1);
      p.description = fmt::format("tip of link {}: velocity from qdot_null", k + 1);
      p.link = k;
      p.at = nr.joints[static_cast<std::size_t>(k)].l;
      p.v = model::pointJacobian(nr, c.q, k, p.at) * *res.xNull;
      in.tasks.push_back(std::move(p));
    }
  if (r->null && r->null->objective && r->null->objective->type == ObjectiveType::Obstacle) {
    const ObjectiveSpec& o = *r->null->objective;
    const GiNaC::exmap at = atQ(c);
    problems::PlotObstacle ob;
    ob.centre = Eigen::Vector2d(evaluate(o.point[0], at, o.path, "the obstacle"), evaluate(o.point[1], at, o.path, "the obstacle"));
    ob.radius = evaluate(o.radius, at, o.path, "the radius");
    ob.name = "obstacle";
    in.obstacles.push_back(ob);
  }
  return res.x;
}

problems::OutputFile drawPlot(const Solved& s, const TasksOptions& opt) {
  const TasksCase& c = s.c;
  if (c.dh) throw InputError("robot.dh", "--plot: only planar chains are drawn (a DH robot is not)");
  if (!c.robot) throw InputError("", "--plot: the case has no \"robot\" to draw");
  auto nr = io::numericRobot(*c.robot, c.common.values);
  if (!nr)
    throw InputError("robot", io::missingValuesMessage("--plot: every length and offset needs a value to draw the robot",
                                                       io::missingRobotValues(*c.robot, c.common.values)));
  problems::PlotInput in;
  in.robot = *nr;
  in.q = c.q;
  in.title = c.common.name.empty() ? "tasks at q" : c.common.name;
  std::optional<Solution> drawn;
  if (!opt.plotScheme.empty()) {
    Scheme scheme;
    try {
      scheme = parseScheme(opt.plotScheme, s.names);
    } catch (const std::invalid_argument& e) {
      throw InputError("", std::string("--plot-scheme: ") + e.what());
    }
    for (const auto& sol : s.solutions)
      if (sol.scheme.text == scheme.text) drawn = sol;
    if (!drawn) drawn = checkedFinite(solveScheme(s, scheme));
    in.scheme = scheme.text;
  }
  std::optional<Eigen::VectorXd> drawnQdot;
  if (drawn) drawnQdot = drawn->qdot;
  if (!c.requests.empty() && opt.plotScheme.empty()) drawnQdot = drawRequest(s, opt, *nr, in);
  const GiNaC::exmap at = atQ(c);
  for (std::size_t i = 0; i < c.tasks.size(); ++i) {
    const TaskSpec& t = c.tasks[i];
    problems::PlotTask p;
    p.name = t.name;
    p.description = describeTask(t);
    p.kind = t.kind == TaskKind::LinkPoint   ? problems::PictureMark::Point
             : t.kind == TaskKind::LinkAngle ? problems::PictureMark::Angle
                                             : problems::PictureMark::None;
    p.link = t.link;
    p.v = t.v;
    if (t.axis) {  // a 1-D task: its velocity along x or y
      p.v = Eigen::Vector2d::Zero();
      p.v[*t.axis] = t.v[0];
    }
    if (t.kind == TaskKind::LinkPoint)
      p.at = t.at ? evaluate(*t.at, at, t.path + ".at", "the distance") : nr->joints[static_cast<std::size_t>(t.link)].l;
    if (drawnQdot) p.achieved = Eigen::VectorXd(s.tasks[i].J * *drawnQdot);
    if (drawnQdot && t.axis) {
      Eigen::VectorXd a = Eigen::Vector2d::Zero();
      a[*t.axis] = (*p.achieved)[0];
      p.achieved = a;
    }
    in.tasks.push_back(std::move(p));
  }
  return {opt.plot, problems::robotPictureSvg(in), in.scheme.empty() ? "plot" : "plot (achieved velocities of " + in.scheme + ")"};
}

std::vector<problems::Flag> tasksFlags(TasksOptions& o) {
  return {{"--steps", "show the derivation, level by level", &o.steps, ""},
          {"--plot", "draw the robot at q with the task velocities into this SVG file", &o.plot, "", ".svg"},
          {"--plot-scheme", "with --plot: also draw the velocities that this scheme yields", &o.plotScheme, "--plot"},
          {"--plot-request", "with --plot: draw this redundancy request (default: the first)", &o.plotRequest, "--plot"}};
}

}  // namespace

namespace {

/// The numeric robot when the chain is longer than core::kSymbolicJoints (nullopt: symbolic Jacobians);
/// a longer chain with a parameter without a number is an error naming robot.joints.
std::optional<model::NumericRobot> numericOnlyRobot(const TasksCase& c) {
  if (!c.robot || c.dof <= core::kSymbolicJoints) return std::nullopt;
  auto nr = io::numericRobot(*c.robot, c.common.values);
  if (!nr) throw InputError("robot.joints", model::tooManySymbolicJointsMessage(c.dof, io::missingRobotValues(*c.robot, c.common.values)));
  return nr;
}

}  // namespace

Eigen::MatrixXd numericLinkJacobian(const TasksCase& c, const model::NumericRobot& nr, const TaskSpec& t) {
  if (t.kind == TaskKind::LinkAngle) return model::linkAngleJacobian(nr, t.link);
  double along = nr.joints[static_cast<size_t>(t.link)].l;
  if (t.at) {
    auto x = io::number(*t.at, c.common.values);
    if (!x) throw InputError(t.path + ".at", "expected a number (numeric Jacobians above " + std::to_string(core::kSymbolicJoints) + " joints)");
    along = *x;
  }
  Eigen::MatrixXd J = model::pointJacobian(nr, c.q, t.link, along);
  if (t.axis) return J.row(*t.axis);
  return J;
}

problems::Solution solveTasks(const TasksCase& c, const TasksOptions& opt) {
  if (!opt.plotScheme.empty() && opt.plot.empty()) throw CommandLineError("--plot-scheme needs --plot FILE.svg");
  Solved s{c, {}, {}, {}, 0, 0, {}, "pinv", "pinv", {}, {}};
  const GiNaC::exmap at = atQ(c);
  // Above core::kSymbolicJoints joints the link tasks' Jacobians are numeric only (the Eigen path).
  const std::optional<model::NumericRobot> nr = numericOnlyRobot(c);
  for (const auto& t : c.tasks) {
    s.names.push_back(t.name);
    if (nr && t.kind != TaskKind::Explicit) {
      s.symJ.emplace_back();  // rows = 0: no formula
      s.tasks.push_back({t.name, numericLinkJacobian(c, *nr, t), t.v});
      continue;
    }
    s.symJ.push_back(symbolicJacobian(c, t));  // within the registry's term budget
    s.tasks.push_back({t.name, numericJacobianAt(t, s.symJ.back(), at), t.v});
  }
  // Entries that are finite but so large that the SVD overflows (sigma_max = inf) cannot be solved.
  for (std::size_t i = 0; i < c.tasks.size(); ++i)
    if (!std::isfinite(core::largestSingularValue(s.tasks[i].J)))
      throw InputError(c.tasks[i].kind == TaskKind::Explicit ? c.tasks[i].path + ".J" : c.tasks[i].path,
                       fmt::format("{} at q is too large for floating point (its largest singular value overflows)",
                                   sub("J", c.tasks[i].name)));
  try {
    s.tol = s.tolW = rankTolerance(s.tasks, c.options);
    s.analysis = analyzeTasks(s.tasks, s.tol);
  } catch (const std::invalid_argument& e) {
    throw InputError("", e.what());
  }
  if (c.options.damping) s.inv = "dls";
  if (c.options.weights) {
    s.inv = c.options.damping ? "dls_W" : "pinv_W";
    s.projInv = "pinv_W";
    try {
      s.Wih = core::inverseSquareRoot(*c.options.weights);
    } catch (const std::invalid_argument& e) {
      throw InputError("weights", e.what());
    }
    s.tolW = weightedRankTolerance(s.tasks, c.options, s.Wih);
  }
  for (const auto& scheme : c.schemes) s.solutions.push_back(checkedFinite(solveScheme(s, scheme)));

  io::Report rep = problems::newReport("tasks", c.common);
  addCaseNotes(rep, s, problems::Evaluator(c.common, c.dof));
  if (nr)
    rep.notes.push_back(fmt::format("{} joints: the task Jacobians are given as formulas up to {} joints; every parameter "
                                    "has a number, so they are numeric only here (docs/inertia.md, Limits)",
                                    c.dof, core::kSymbolicJoints));
  addTasksAndJacobians(rep, s);
  std::optional<Eigen::MatrixXd> Tinv;
  if (c.robot && c.robot->coordinates == model::Coordinates::Absolute)
    Tinv = model::absoluteFromDH(*c.robot).cast<double>().inverse();
  for (std::size_t i = 0; i < s.solutions.size(); ++i) addSolution(rep, s, i, opt.steps, Tinv);
  if (!c.requests.empty()) {
    LevelContext ctx;
    ctx.c = &c;
    ctx.tasks = s.tasks;
    if (std::any_of(c.requests.begin(), c.requests.end(), [](const Request& r) { return r.massWeights; }))
      ctx.dyn = numericDynamics(c, Eigen::VectorXd());
    addRedundancy(rep, ctx, opt.steps);
  }
  problems::Solution out{std::move(rep), {}};
  if (!opt.plot.empty()) out.files.push_back(drawPlot(s, opt));
  return out;
}

problems::Kind& kind() {
  static problems::KindOf<TasksCase, TasksOptions> k{
      "tasks", "joint-velocity redundancy resolution: pseudoinverse, stacking, task priority", "docs/tasks.md",
      readTasksCase, solveTasks, tasksFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::tasks
