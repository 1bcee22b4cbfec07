#pragma once
// Joint-velocity redundancy resolution with several tasks J_i qdot = v_i: stacking and task priority.
//
// A scheme orders the tasks in priority levels, highest first ("a>b+c>d": a, then b and c stacked, then d).
// Recursive task-priority solution (Siciliano-Slotine), with J_{1..k} the stack of the levels 1..k:
//   qdot_0 = 0,  P_0 = I
//   qdot_k = qdot_{k-1} + (J_k P_{k-1})^# (v_k - J_k qdot_{k-1})
//   P_k    = I - J_{1..k}^# J_{1..k}
// One scheme with a single level is the minimum-norm least-squares solution of the stacked tasks.
//
// Rank tolerance: one absolute tolerance per case, relative to the ORIGINAL task Jacobians
// (defaultRankTolerance of the largest sigma_max(J_i)), used for every rank and every pseudoinverse. A
// projected Jacobian J_k P_{k-1} that is zero in exact arithmetic (~1e-16 in floating point) therefore
// has rank 0: the level is infeasible and adds no velocity.
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

namespace robosolve::tasks {

/// A priority scheme; `text` is the canonical spelling (no spaces), `levels` the task names per level.
struct Scheme {
  std::string text;
  std::vector<std::vector<std::string>> levels;
};

/// Reads "e", "e+t", "e > t", "a>b+c>d": '>' separates levels (highest first), '+' stacks tasks in a
/// level, names are identifiers [A-Za-z_][A-Za-z0-9_]*. Throws std::invalid_argument with a one-line
/// message on an unknown or repeated task, an empty level, a missing name or a stray character.
Scheme parseScheme(const std::string& text, const std::vector<std::string>& knownTasks);

/// The schemes worth comparing: every task alone, all tasks stacked (more than one task), and every
/// priority order with one task per level (all permutations, lexicographic in the given order, up to 4
/// tasks; beyond 4 tasks only the given order and its reverse). For {e, t}: "e", "t", "e+t", "e>t", "t>e".
std::vector<std::string> defaultSchemes(const std::vector<std::string>& names);

/// One task J qdot = v (J: m x n, v: m).
struct Task {
  std::string name;
  Eigen::MatrixXd J;
  Eigen::VectorXd v;
};

struct Options {
  std::optional<double> damping;            // lambda > 0: damped inverse in the level updates
  std::optional<Eigen::MatrixXd> weights;   // n x n SPD W: minimize qdot^T W qdot, W-weighted projectors
  std::optional<double> tolerance;          // absolute rank tolerance (default: see rankTolerance)
};

/// One priority level of a solution.
struct LevelStep {
  std::vector<std::string> tasks;
  Eigen::MatrixXd J;          // stacked J_k of the tasks of this level
  Eigen::MatrixXd Jproj;      // J_k P_{k-1}
  Eigen::MatrixXd JprojPinv;  // the inverse used in the update (damped / weighted); zero if infeasible
  Eigen::MatrixXd P;          // P_k = I - J_{1..k}^# J_{1..k}, after this level
  Eigen::VectorXd qdot;       // qdot_k, the solution after this level
  int rankJ = 0, rankProj = 0;
  bool feasible = false;          // rankProj > 0
  bool fullyExecutable = false;   // rankProj == rows of J_k
};

struct Solution {
  Scheme scheme;
  Eigen::VectorXd qdot;
  std::vector<LevelStep> levels;
  std::map<std::string, Eigen::VectorXd> errors;  // e_i = v_i - J_i qdot, every task of the case
  std::map<std::string, double> errorNorms;
  double totalErrorNorm = 0;                      // || (e_1; ...; e_N) ||
  std::vector<std::string> notes;                 // infeasible / partially executable levels
};

/// The case's absolute rank tolerance: options.tolerance, else defaultRankTolerance(max_i sigma_max(J_i)).
double rankTolerance(const std::vector<Task>& tasks, const Options& options);
/// The tolerance of the W^-1/2-scaled matrices: options.tolerance, else defaultRankTolerance(max_i sigma_max(J_i W^-1/2)).
double weightedRankTolerance(const std::vector<Task>& tasks, const Options& options, const Eigen::MatrixXd& Wih);

/// Task-priority solution of the scheme (recursive formula above). With damping lambda the level updates
/// use the damped inverse of the rank-truncated J_k P_{k-1} (projectors stay exact); with weights W they use
/// (J_k P_{k-1})_W^# = W^-1/2 (J_k P_{k-1} W^-1/2)^# and P_k = I - J_{1..k,W}^# J_{1..k}; ranks and
/// inverses of the W^-1/2-scaled matrices use the tolerance of the scaled original Jacobians J_i W^-1/2
/// (or options.tolerance). Throws std::invalid_argument on mismatched sizes, unknown tasks, bad options.
Solution taskPrioritySolve(const std::vector<Task>& tasks, const Scheme& scheme, const Options& options = {});

/// Ranks of each J_i and of the stacked J (in the given order), and the singularities they reveal:
/// "task 'e': rank J_e = 1 < 2 rows: kinematic singularity", and, when every task has full row rank but
/// the stack has not, "rank of the stacked Jacobian = 3 < 4: algorithmic singularity".
struct Analysis {
  std::map<std::string, int> ranks;
  int stackedRank = 0;
  std::vector<std::string> singularities;
};

Analysis analyzeTasks(const std::vector<Task>& tasks, double tol);

}  // namespace robosolve::tasks
