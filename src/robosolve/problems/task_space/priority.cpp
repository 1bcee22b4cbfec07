#include "robosolve/problems/task_space/priority.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <numeric>
#include <set>
#include <stdexcept>

#include <fmt/format.h>

#include "robosolve/core/linalg.hpp"
#include "robosolve/core/names.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::tasks {

namespace {

using core::isIdentifier;

std::string schemeText(const std::vector<std::vector<std::string>>& levels) {
  std::vector<std::string> parts;
  parts.reserve(levels.size());
  for (const auto& level : levels) parts.push_back(core::join(level, "+"));
  return core::join(parts, ">");
}

/// Checks names and sizes; returns the number of joints n (columns of every J_i).
Eigen::Index validateTasks(const std::vector<Task>& tasks) {
  if (tasks.empty()) throw std::invalid_argument("no tasks given");
  std::set<std::string> seen;
  for (const Task& t : tasks) {
    if (t.name.empty()) throw std::invalid_argument("a task has an empty name");
    if (!seen.insert(t.name).second) throw std::invalid_argument(fmt::format("task '{}' is given twice", t.name));
    if (t.J.rows() == 0 || t.J.cols() == 0)
      throw std::invalid_argument(fmt::format("task '{}': J is empty ({}x{})", t.name, t.J.rows(), t.J.cols()));
    if (t.J.rows() != t.v.size())
      throw std::invalid_argument(
          fmt::format("task '{}': J has {} rows but v has {} entries", t.name, t.J.rows(), t.v.size()));
    if (t.J.cols() != tasks.front().J.cols())
      throw std::invalid_argument(fmt::format("task '{}': J has {} columns but task '{}' has {} (one per joint)",
                                              t.name, t.J.cols(), tasks.front().name, tasks.front().J.cols()));
    if (!t.J.allFinite() || !t.v.allFinite())
      throw std::invalid_argument(fmt::format("task '{}': J or v has non-finite entries", t.name));
  }
  return tasks.front().J.cols();
}

void checkTolerance(const std::optional<double>& tol) {
  if (tol && (!(*tol >= 0.0) || !std::isfinite(*tol)))
    throw std::invalid_argument(fmt::format("rank tolerance must be a finite non-negative number, got {}", *tol));
}

/// "J_e" for level 1, "J_t P_1" / "J_{b+c} P_2" below it.
std::string projectedLabel(const std::vector<std::string>& names, std::size_t level) {
  const std::string j = names.size() == 1 ? "J_" + names[0] : "J_{" + core::join(names, "+") + "}";
  return level == 1 ? j : fmt::format("{} P_{}", j, level - 1);
}

}  // namespace

Scheme parseScheme(const std::string& text, const std::vector<std::string>& knownTasks) {
  const auto fail = [&](const std::string& what) {
    throw std::invalid_argument(fmt::format("{} in scheme '{}'", what, core::oneLine(text)));
  };
  Scheme s;
  std::vector<std::string> level;
  std::set<std::string> used;
  bool expectName = true;  // at the start of a level or after '+'
  bool any = false;
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isspace(static_cast<unsigned char>(c))) {
      ++i;
      continue;
    }
    any = true;
    if (core::isIdentifierStart(c)) {
      std::size_t j = i + 1;
      while (j < text.size() && core::isIdentifierChar(text[j])) ++j;
      const std::string name = text.substr(i, j - i);
      if (!expectName) fail(fmt::format("missing '+' or '>' between '{}' and '{}'", level.back(), name));
      if (std::find(knownTasks.begin(), knownTasks.end(), name) == knownTasks.end())
        fail(fmt::format("unknown task '{}'", name));
      if (!used.insert(name).second) fail(fmt::format("task '{}' appears twice", name));
      level.push_back(name);
      expectName = false;
      i = j;
    } else if (c == '+') {
      if (expectName) fail(level.empty() ? "missing task name before '+'" : "missing task name after '+'");
      expectName = true;
      ++i;
    } else if (c == '>') {
      if (level.empty()) fail("empty level");
      if (expectName) fail("missing task name after '+'");
      s.levels.push_back(std::move(level));
      level.clear();
      expectName = true;
      ++i;
    } else {
      const std::size_t len = std::max<std::size_t>(1, core::utf8Length(text, i));  // the whole character
      fail(fmt::format("unexpected character '{}'", core::oneLine(text.substr(i, len))));
    }
  }
  if (!any) throw std::invalid_argument(fmt::format("empty scheme '{}'", core::oneLine(text)));
  if (level.empty()) fail("empty level");
  if (expectName) fail("missing task name after '+'");
  s.levels.push_back(std::move(level));
  s.text = schemeText(s.levels);
  return s;
}

std::vector<std::string> defaultSchemes(const std::vector<std::string>& names) {
  std::set<std::string> seen;
  for (const auto& name : names) {
    if (!isIdentifier(name)) throw std::invalid_argument(fmt::format("task name '{}' is not an identifier", name));
    if (!seen.insert(name).second) throw std::invalid_argument(fmt::format("task '{}' is given twice", name));
  }
  std::vector<std::string> out(names.begin(), names.end());
  if (names.size() < 2) return out;
  out.push_back(core::join(names, "+"));
  std::vector<std::size_t> order(names.size());
  std::iota(order.begin(), order.end(), 0);
  const auto chain = [&](const std::vector<std::size_t>& o) {
    std::vector<std::string> parts;
    for (std::size_t i : o) parts.push_back(names[i]);
    return core::join(parts, ">");
  };
  if (names.size() <= 4) {
    do out.push_back(chain(order));
    while (std::next_permutation(order.begin(), order.end()));
  } else {
    out.push_back(chain(order));
    std::reverse(order.begin(), order.end());
    out.push_back(chain(order));
  }
  return out;
}

double rankTolerance(const std::vector<Task>& tasks, const Options& options) {
  checkTolerance(options.tolerance);
  if (options.tolerance) return *options.tolerance;
  double sigmaMax = 0.0;
  for (const Task& t : tasks) sigmaMax = std::max(sigmaMax, core::largestSingularValue(t.J));
  return core::defaultRankTolerance(sigmaMax);
}

double weightedRankTolerance(const std::vector<Task>& tasks, const Options& options, const Eigen::MatrixXd& Wih) {
  checkTolerance(options.tolerance);
  if (options.tolerance) return *options.tolerance;
  double sigmaMax = 0.0;
  for (const Task& t : tasks) sigmaMax = std::max(sigmaMax, core::largestSingularValue(t.J * Wih));
  return core::defaultRankTolerance(sigmaMax);
}

namespace {

// Every level non-empty, every task known and used once.
void checkScheme(const Scheme& scheme, const std::map<std::string, const Task*>& byName) {
  if (scheme.levels.empty()) throw std::invalid_argument(fmt::format("empty scheme '{}'", scheme.text));
  std::set<std::string> used;
  for (const auto& level : scheme.levels) {
    if (level.empty()) throw std::invalid_argument(fmt::format("empty level in scheme '{}'", scheme.text));
    for (const auto& name : level) {
      if (!byName.count(name))
        throw std::invalid_argument(fmt::format("unknown task '{}' in scheme '{}'", name, scheme.text));
      if (!used.insert(name).second)
        throw std::invalid_argument(fmt::format("task '{}' appears twice in scheme '{}'", name, scheme.text));
    }
  }
}

// The inverses of the recursion: for the level update the (damped) pseudoinverse, possibly in the W^-1/2
// metric (A_W^# = W^-1/2 (A W^-1/2)^#); for the projectors always the exact (weighted) pseudoinverse.
struct LevelInverses {
  double lambda = 0.0, tol = 0.0, tolW = 0.0;
  bool damped = false, weighted = false;
  Eigen::MatrixXd Wih;  // W^-1/2

  LevelInverses(const std::vector<Task>& tasks, const Options& options, Eigen::Index n) {
    lambda = options.damping.value_or(0.0);
    if (!(lambda >= 0.0) || !std::isfinite(lambda))
      throw std::invalid_argument(fmt::format("damping must be a finite non-negative number, got {}", lambda));
    damped = lambda * lambda > 0.0;  // lambda = 0 (or underflowing lambda^2) is the pseudoinverse
    tol = tolW = rankTolerance(tasks, options);
    weighted = options.weights.has_value();
    if (!weighted) return;
    const Eigen::MatrixXd& W = *options.weights;
    if (W.rows() != n || W.cols() != n)
      throw std::invalid_argument(fmt::format("weight matrix is {}x{} but the tasks have {} joints", W.rows(), W.cols(), n));
    Wih = core::inverseSquareRoot(W);
    tolW = weightedRankTolerance(tasks, options, Wih);
  }
  core::Pinv update(const Eigen::MatrixXd& A) const {
    if (!weighted) return damped ? core::truncatedDampedPseudoInverse(A, lambda, tol) : core::pseudoInverse(A, tol);
    core::Pinv inv = damped ? core::truncatedDampedPseudoInverse(A * Wih, lambda, tolW) : core::pseudoInverse(A * Wih, tolW);
    inv.pinv = Wih * inv.pinv;
    return inv;
  }
  core::Pinv projector(const Eigen::MatrixXd& A) const {
    if (!weighted) return core::pseudoInverse(A, tol);
    core::Pinv inv = core::pseudoInverse(A * Wih, tolW);
    inv.pinv = Wih * inv.pinv;
    return inv;
  }
};

// The level's stacked J_k and v_k, in the order its tasks are listed.
void stackLevel(LevelStep& step, Eigen::VectorXd& v, const std::map<std::string, const Task*>& byName, Eigen::Index n) {
  Eigen::Index rows = 0;
  for (const auto& name : step.tasks) rows += byName.at(name)->J.rows();
  step.J.resize(rows, n);
  v.resize(rows);
  Eigen::Index r0 = 0;
  for (const auto& name : step.tasks) {
    const Task& t = *byName.at(name);
    step.J.middleRows(r0, t.J.rows()) = t.J;
    v.segment(r0, t.J.rows()) = t.v;
    r0 += t.J.rows();
  }
}

std::string levelNote(const LevelStep& step, std::size_t level) {
  const char* what = step.tasks.size() == 1 ? "task" : "tasks";
  const std::string names = core::join(step.tasks, "+");
  if (!step.feasible)
    return fmt::format("level {} ({}): {} has rank 0: {} infeasible at this priority level", level, names,
                       projectedLabel(step.tasks, level), what);
  if (!step.fullyExecutable)
    return fmt::format("level {} ({}): {} has rank {} < {}: {} only partially executable", level, names,
                       projectedLabel(step.tasks, level), step.rankProj, step.J.rows(), what);
  return "";
}

// e_i = v_i - J_i qdot for every task; norms without overflow of the squares (stableNorm scales).
void addTaskErrors(Solution& sol, const std::vector<Task>& tasks) {
  Eigen::Index totalRows = 0;
  for (const Task& t : tasks) totalRows += t.J.rows();
  Eigen::VectorXd all(totalRows);
  Eigen::Index r = 0;
  for (const Task& t : tasks) {
    Eigen::VectorXd e = t.v - t.J * sol.qdot;
    sol.errorNorms[t.name] = e.stableNorm();
    all.segment(r, e.size()) = e;
    r += e.size();
    sol.errors[t.name] = std::move(e);
  }
  sol.totalErrorNorm = all.stableNorm();
}

}  // namespace

// qdot_k = qdot_{k-1} + (J_k P_{k-1})^# (v_k - J_k qdot_{k-1}),  P_k = I - J_{1..k}^# J_{1..k}.
Solution taskPrioritySolve(const std::vector<Task>& tasks, const Scheme& scheme, const Options& options) {
  const Eigen::Index n = validateTasks(tasks);
  std::map<std::string, const Task*> byName;
  for (const Task& t : tasks) byName[t.name] = &t;
  checkScheme(scheme, byName);
  const LevelInverses inverses(tasks, options, n);

  Solution sol;
  sol.scheme = scheme;
  sol.qdot = Eigen::VectorXd::Zero(n);
  sol.levels.reserve(scheme.levels.size());
  Eigen::MatrixXd Jstack(0, n);
  for (std::size_t k = 0; k < scheme.levels.size(); ++k) {
    LevelStep step;
    step.tasks = scheme.levels[k];
    Eigen::VectorXd v;
    stackLevel(step, v, byName, n);
    if (k == 0)
      step.Jproj = step.J;  // P_0 = I
    else
      step.Jproj.noalias() = step.J * sol.levels.back().P;
    step.rankJ = core::numericalRank(step.J, inverses.tol);
    core::Pinv inv = inverses.update(step.Jproj);
    step.rankProj = inv.rank;
    step.feasible = step.rankProj > 0;
    step.fullyExecutable = step.rankProj == step.J.rows();
    step.JprojPinv = std::move(inv.pinv);  // zero when the rank is 0
    if (step.feasible) sol.qdot += step.JprojPinv * (v - step.J * sol.qdot);
    step.qdot = sol.qdot;
    Jstack.conservativeResize(Jstack.rows() + step.J.rows(), Eigen::NoChange);
    Jstack.bottomRows(step.J.rows()) = step.J;
    step.P = core::nullSpaceProjector(Jstack, inverses.projector(Jstack));
    if (std::string note = levelNote(step, k + 1); !note.empty()) sol.notes.push_back(std::move(note));
    sol.levels.push_back(std::move(step));
  }
  addTaskErrors(sol, tasks);
  return sol;
}

Analysis analyzeTasks(const std::vector<Task>& tasks, double tol) {
  const Eigen::Index n = validateTasks(tasks);
  checkTolerance(tol);
  Analysis a;
  Eigen::Index totalRows = 0;
  for (const Task& t : tasks) totalRows += t.J.rows();
  Eigen::MatrixXd stack(totalRows, n);
  Eigen::Index r0 = 0;
  bool allFullRowRank = true;
  for (const Task& t : tasks) {
    const int rank = core::numericalRank(t.J, tol);
    a.ranks[t.name] = rank;
    if (rank < t.J.rows()) {
      allFullRowRank = false;
      a.singularities.push_back(fmt::format("task '{}': rank J_{} = {} < {}: kinematic singularity", t.name,
                                            t.name, rank, core::counted(t.J.rows(), "row")));
    }
    stack.middleRows(r0, t.J.rows()) = t.J;
    r0 += t.J.rows();
  }
  a.stackedRank = core::numericalRank(stack, tol);
  if (tasks.size() > 1 && allFullRowRank && a.stackedRank < totalRows)
    a.singularities.push_back(
        fmt::format("rank of the stacked Jacobian = {} < {}: algorithmic singularity", a.stackedRank, totalRows));
  return a;
}

}  // namespace robosolve::tasks
