#include "robosolve/problems/acceleration/acceleration.hpp"

#include <cmath>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/robot_picture.hpp"
#include "robosolve/problems/task_space/reading.hpp"
#include "robosolve/problems/task_space/redundancy_report.hpp"

namespace robosolve::acceleration {

using core::ex;
using io::Item;
using io::Node;
using io::Value;
using tasks::TasksCase;

namespace {

/// A joint vector of numbers (with the case's values).
Eigen::VectorXd numericJointVector(const Node& n, const std::vector<ex>& entries, const core::Values& values, int dof,
                                   const char* what) {
  Eigen::VectorXd v(dof);
  for (int i = 0; i < dof; ++i) {
    double x = 0;
    if (!core::toDouble(values.subs(entries[static_cast<std::size_t>(i)]), x)) {
      Node e = n.at(static_cast<std::size_t>(i));
      throw InputError(e.path(), fmt::format("expected a number (the {} is numeric), got {}", what, io::describe(e.json())));
    }
    v[i] = x;
  }
  return v;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("acceleration", "acceleration-level redundancy: weighted pseudoinverse, null-space damping, minimum torque, SNS", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"),
      io::common("q").required(), io::common("qdot").required(), io::common("coordinates"), io::anyRobotField(),
      [] {
        io::Field m = problems::modelField();
        m.description = "instead of a robot: M (and g) as expressions, for weights \"M\" and the torque objectives "
                        "of explicit Jacobians (docs/inertia.md)";
        return m;
      }(),
      io::Field{"tasks", io::ArrayOf, "the tasks (names unique)"}.of(tasks::taskTable(tasks::Level::Acceleration)).required(),
      {"tolerance", io::Scalar, "the rank tolerance on singular values"},
      io::Field{"redundancy", io::ArrayOf, "the requests (docs/redundancy.md)"}.of(tasks::requestTable(tasks::Level::Acceleration)).required(),
  });
  return t;
}

AccelerationCase readAccelerationCase(const Node& root) {
  root.allowOnly(caseTable());
  AccelerationCase out;
  TasksCase& c = out.base;
  c.common = io::readCommon(root);
  tasks::readTaskDynamics(root, c);
  if (!c.common.q) throw InputError(root.childPath("q"), "missing field (the acceleration level is solved at a numeric state q, qdot)");
  if (!c.common.qdot) throw InputError(root.childPath("qdot"), "missing field (the acceleration level needs qdot)");
  c.dof = c.robot ? c.robot->dof() : c.dh ? c.dh->dof() : c.given ? c.given->M.rows : static_cast<int>(c.common.q->size());
  if (c.dof == 0) throw InputError(root.childPath("q"), "expected one entry per joint, got none");
  // The task Jacobians and their drift terms are derived symbolically before the state is put in: 20 joints
  // take about 2 s, 60 joints minutes.
  constexpr int kAccelerationJoints = 20;
  if (c.dof > kAccelerationJoints)
    throw InputError(root.childPath(c.robot ? "robot.joints" : c.dh ? "robot.dh" : "q"),
                     fmt::format("{} joints: the acceleration level is solved for at most {} joints (its task "
                                 "Jacobians and drift terms J_dot qdot are derived symbolically)",
                                 c.dof, kAccelerationJoints));
  problems::checkJointVectors(c.common, c.dof, root);
  c.q = numericJointVector(root.at("q"), *c.common.q, c.common.values, c.dof, "configuration");
  out.qdot = numericJointVector(root.at("qdot"), *c.common.qdot, c.common.values, c.dof, "joint velocity");
  c.tasks = tasks::readTaskList(root.at("tasks"), c, tasks::Level::Acceleration);
  if (auto tol = root.find("tolerance")) c.options.tolerance = tasks::nonNegative(*tol, c.common.values, "rank tolerance");
  c.requests = tasks::readRequests(root.at("redundancy"), c, tasks::Level::Acceleration);
  return out;
}

std::vector<ex> driftTerm(const TasksCase& c, const tasks::TaskSpec& task, const tasks::SymbolicJacobian& J) {
  const int n = c.dof;
  std::vector<ex> h(static_cast<std::size_t>(J.rows), ex(0));
  for (int r = 0; r < J.rows; ++r) {
    ex e = 0;
    for (int j = 0; j < n; ++j) {
      ex jdot = 0;  // (J_dot)_rj
      if (!task.Jdot.empty()) {
        jdot = task.Jdot[static_cast<std::size_t>(r)][static_cast<std::size_t>(j)];
      } else {
        const ex& Jrj = J.entries[static_cast<std::size_t>(r * n + j)];
        for (int k = 0; k < n; ++k) jdot += Jrj.diff(core::q(k)) * core::dq(k);
      }
      e += jdot * core::dq(j);
    }
    h[static_cast<std::size_t>(r)] = e.expand();
  }
  return h;
}

namespace {

struct Solved {
  const AccelerationCase& ac;
  std::vector<tasks::SymbolicJacobian> symJ;
  std::vector<std::vector<ex>> h;  // symbolic drift terms
  tasks::LevelContext ctx;
};

GiNaC::exmap atState(const AccelerationCase& ac) {
  GiNaC::exmap m = tasks::atQ(ac.base);
  for (int i = 0; i < ac.base.dof; ++i) m[core::dq(i)] = ac.qdot[i];
  return m;
}

void addModel(io::Report& rep, const Solved& s) {
  const TasksCase& c = s.ac.base;
  const std::string secT = "Tasks";
  for (const auto& t : c.tasks)
    rep.add(secT, Item{"/tasks/" + t.name + "/a", "a_" + t.name, Value::numberVector(t.v), true, tasks::describeTask(t)});
  const std::string secJ = "Task Jacobians and drift terms h = Jdot qdot";
  problems::Presenter pr = c.robot ? problems::Presenter(*c.robot)
                           : c.dh ? problems::Presenter::forJoints(c.dh->prismatic())
                                  : problems::Presenter(c.dof, GiNaC::lst{});
  const auto qs = core::qSymbols(c.dof);
  auto tidy = [&](const ex& e) {
    try {
      return core::simplifyTrig(e, qs, pr.groupBy());
    } catch (const std::exception&) {
      return e;
    }
  };
  const double tol = tasks::rankTolerance(s.ctx.tasks, c.options);
  const tasks::Analysis an = tasks::analyzeTasks(s.ctx.tasks, tol);
  for (std::size_t i = 0; i < c.tasks.size(); ++i) {
    const auto& t = c.tasks[i];
    const tasks::SymbolicJacobian& J = s.symJ[i];
    std::vector<ex> cells;
    if (J.trig) {
      cells = pr.matrix(*J.trig, false).exprs;
    } else {
      for (const auto& e : J.entries) cells.push_back(tidy(e));
    }
    rep.add(secJ, Item{"/jacobians/" + t.name, "J_" + t.name + "(q)", Value::exprMatrix(J.rows, J.cols, cells), false, ""});
    rep.add(secJ, Item{"/jacobians/" + t.name, "J_" + t.name + " at q", Value::numberMatrix(s.ctx.tasks[i].J), true, ""});
    rep.add(secJ, Item{"/ranks/" + t.name, "rank J_" + t.name, Value::integer(an.ranks.at(t.name)), true, ""});
    std::vector<ex> hs;
    for (const auto& e : s.h[i]) hs.push_back(tidy(e));
    rep.add(secJ, Item{"/jdot_qdot/" + t.name, "h_" + t.name + " = Jdot_" + t.name + " qdot", Value::exprVector(hs), false,
                       ""});
    rep.add(secJ, Item{"/jdot_qdot/" + t.name, "h_" + t.name + " at (q, qdot)", Value::numberVector(s.ctx.drift[i]), true,
                       ""});
  }
  rep.add(secJ, Item{"/ranks/stacked", "rank of the stacked J", Value::integer(an.stackedRank), true, ""});
  if (s.ctx.dyn) {
    const std::string secD = "Dynamic model at (q, qdot)";
    rep.add(secD, Item{"/M", "M(q)", Value::numberMatrix(s.ctx.dyn->M, true), true, ""});
    rep.add(secD, Item{"/c", "c(q, qdot)", Value::numberVector(s.ctx.dyn->c), true, "Christoffel"});
    const bool hasGravity = c.given ? c.given->g.has_value()
                            : c.dh  ? c.dh->gravity.has_value()
                                    : c.robot && c.robot->gravity.has_value();
    const char* gNote = c.given ? (hasGravity ? "the model's g" : "the model gives no g: g = 0")
                                : (hasGravity ? "(dU/dq)^T" : "no gravity: g = 0");
    rep.add(secD, Item{"/g", "g(q)", Value::numberVector(s.ctx.dyn->g), true, gNote});
  }
}

problems::OutputFile drawPlot(const Solved& s, const std::string& path) {
  const TasksCase& c = s.ac.base;
  if (c.dh) throw FileOptionError("robot.dh", "--plot: only planar chains are drawn (a DH robot is not)");
  if (!c.robot) throw FileOptionError("", "--plot: the case has no \"robot\" to draw");
  auto nr = io::numericRobot(*c.robot, c.common.values);
  if (!nr) throw FileOptionError("robot", "--plot: every length and offset needs a value to draw the robot");
  problems::PlotInput in;
  in.robot = *nr;
  in.q = c.q;
  in.title = c.common.name.empty() ? "acceleration tasks at q" : c.common.name;
  in.velocityUnit = "m/s^2";
  in.angularUnit = "rad/s^2";
  in.accelerations = true;
  const GiNaC::exmap at = tasks::atQ(c);
  for (const auto& t : c.tasks) {
    if (t.kind != tasks::TaskKind::LinkPoint) continue;
    problems::PlotTask p;
    p.name = t.name;
    p.description = tasks::describeTask(t) + " (desired acceleration)";
    p.link = t.link;
    p.v = t.v;
    if (t.axis) {
      p.v = Eigen::Vector2d::Zero();
      p.v[*t.axis] = t.v[0];
    }
    p.at = t.at ? tasks::evaluate(*t.at, at, t.path + ".at", "the distance") : nr->joints[static_cast<std::size_t>(t.link)].l;
    in.tasks.push_back(std::move(p));
  }
  return {path, problems::robotPictureSvg(in), "plot"};
}

std::vector<problems::Flag> accelerationFlags(AccelerationOptions& o) {
  return {{"--steps", "show J, h = Jdot qdot and the SNS iterations of every request", &o.steps, ""},
          {"--plot", "draw the robot at q with the task accelerations into this SVG file", &o.plot, "", ".svg"}};
}

}  // namespace

problems::Solution solveAcceleration(const AccelerationCase& ac, const AccelerationOptions& opt) {
  const TasksCase& c = ac.base;
  Solved s{ac, {}, {}, {}};
  s.ctx.level = tasks::Level::Acceleration;
  s.ctx.c = &c;
  s.ctx.qdot = ac.qdot;
  const GiNaC::exmap at = atState(ac);
  for (const auto& t : c.tasks) {
    s.symJ.push_back(tasks::symbolicJacobian(c, t));
    s.ctx.tasks.push_back({t.name, tasks::numericJacobian(c, t, s.symJ.back()), t.v});
    s.h.push_back(driftTerm(c, t, s.symJ.back()));
    Eigen::VectorXd h(static_cast<Eigen::Index>(s.h.back().size()));
    for (std::size_t r = 0; r < s.h.back().size(); ++r)
      h[static_cast<Eigen::Index>(r)] =
          tasks::evaluate(s.h.back()[r], at, t.Jdot.empty() ? t.path : t.path + ".Jdot", "Jdot qdot");
    s.ctx.drift.push_back(h);
  }
  s.ctx.dyn = tasks::numericDynamics(c, ac.qdot);
  io::Report rep = problems::newReport("acceleration", c.common);
  tasks::addJointsNote(rep, c);
  rep.notes.push_back("state q = " + problems::formatVector(c.q) + ", qdot = " + problems::formatVector(ac.qdot));
  if (!s.ctx.dyn) rep.notes.push_back("no masses: M, c, g and tau are not computed");
  addModel(rep, s);
  tasks::addRedundancy(rep, s.ctx, opt.steps);
  problems::Solution out{std::move(rep), {}};
  if (!opt.plot.empty()) out.files.push_back(drawPlot(s, opt.plot));
  return out;
}

problems::Kind& kind() {
  static problems::KindOf<AccelerationCase, AccelerationOptions> k{
      "acceleration",
      "acceleration-level redundancy: weighted pseudoinverse, null-space damping, minimum torque, SNS",
      "docs/redundancy.md",
      readAccelerationCase,
      solveAcceleration,
      accelerationFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::acceleration
