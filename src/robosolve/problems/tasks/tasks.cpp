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
#include "robosolve/problems/tasks/symbolic.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/task_space/reading.hpp"
#include "robosolve/problems/task_space/redundancy_report.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::tasks {

using core::ex;
using io::Item;
using io::Node;
using io::Value;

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

// ------------------------------------------------------------------------------------------- solving
std::vector<bool> prismaticJoints(const TasksCase& c) {
  if (c.dh) return c.dh->prismatic();
  return c.robot ? problems::prismaticJoints(*c.robot) : std::vector<bool>{};
}

void addJointsNote(io::Report& rep, const TasksCase& c) {
  const std::string description = c.dh      ? "DH table: Jacobians in the base frame"
                                  : !c.robot ? "explicit task Jacobians (no robot)"
                                  : c.robot->coordinates == model::Coordinates::Absolute
                                      ? "coordinates q (absolute link angles)"
                                      : "coordinates q (DH joint variables)";
  problems::addJointsNote(rep, c.dof, prismaticJoints(c), description);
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
  addJointsNote(rep, c);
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
                                    c.massWeights     ? "M(q), the inertia matrix at q (the kinetic energy)"
                                    : W.isDiagonal() ? "diag" + problems::formatVector(W.diagonal())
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
  Item stacked{"/ranks/stacked", (parts.size() == 1 ? "rank of " + parts[0] : "rank of (" + core::join(parts, "; ") + ")"),
               Value::integer(s.analysis.stackedRank), true, core::counted(rows, "row") + ", " + core::counted(c.dof, "joint")};
  stacked.jsonOnly = parts.size() == 1;  // one task: its own rank above, said again
  rep.add(secJ, stacked);
  // verdicts for scripts ("holds": full row rank at q), the sentences for people
  for (std::size_t i = 0; i < c.tasks.size(); ++i) {
    const Eigen::Index r = s.tasks[i].J.rows();
    const int rank = s.analysis.ranks.at(c.tasks[i].name);
    Item full{"/checks/full_rank/" + c.tasks[i].name, sub("J", c.tasks[i].name) + " has full row rank",
              Value::text(rank == r ? "holds" : "fails"), true, ""};
    full.jsonOnly = true;
    rep.add(secJ, full);
  }
  if (c.tasks.size() > 1) {
    Item full{"/checks/full_rank/stacked", "(" + core::join(parts, "; ") + ") has full row rank",
              Value::text(s.analysis.stackedRank == rows ? "holds" : "fails"), true, ""};
    full.jsonOnly = true;
    rep.add(secJ, full);
  }
  rep.add(secJ, Item{"/singularities", "singularities", Value::textList(s.analysis.singularities), true, "", false, /*prose=*/true});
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
  if (c.dh) throw FileOptionError("robot.dh", "--plot: only planar chains are drawn (a DH robot is not)");
  if (!c.robot) throw FileOptionError("", "--plot: the case has no \"robot\" to draw");
  auto nr = io::numericRobot(*c.robot, c.common.values);
  if (!nr)
    throw FileOptionError("robot", io::missingValuesMessage("--plot: every length and offset needs a value to draw the robot",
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

problems::Solution solveTasks(const TasksCase& given, const TasksOptions& opt) {
  if (!opt.plotScheme.empty() && opt.plot.empty()) throw CommandLineError("--plot-scheme needs --plot FILE.svg");
  if (given.symbolicQ) return solveSymbolicTasks(given, opt);
  TasksCase withM;  // "weights": "M": W = M(q) at q, then solved as any weighted case
  if (given.massWeights) {
    withM = given;
    const auto d = numericDynamics(given, Eigen::VectorXd());
    if (!d) throw InputError("weights", "\"M\" needs a mass for every joint");
    withM.options.weights = d->M;
  }
  const TasksCase& c = given.massWeights ? withM : given;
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
