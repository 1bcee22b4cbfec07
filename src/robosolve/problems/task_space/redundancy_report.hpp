#pragma once
// Solving the redundancy requests of a case and their report sections (numeric.redundancy.<name>.*), for
// both levels: velocity (x = qdot, t = v, h = 0) and acceleration (x = qddot, t = a, h = J_dot qdot).
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/task_space/objectives.hpp"
#include "robosolve/problems/task_space/redundancy.hpp"
#include "robosolve/problems/task_space/task_case.hpp"

namespace robosolve::tasks {

/// M(q), c(q, qdot), g(q) of the numeric robot (the inertia kind's model).
struct Dynamics {
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
};

/// What every request of a case needs: the numeric tasks at q and, at the acceleration level, qdot and the
/// drift terms h_i = J_dot_i qdot.
struct LevelContext {
  Level level = Level::Velocity;
  const TasksCase* c = nullptr;
  std::vector<Task> tasks;             // J_i(q) and v_i (acceleration level: a_i)
  std::vector<Eigen::VectorXd> drift;  // acceleration level: h_i; empty at the velocity level
  Eigen::VectorXd qdot;                // acceleration level
  std::optional<Dynamics> dyn;         // when every joint has a mass (and every parameter a value)
};

/// M, c, g at (q, qdot) when every joint has "m"; nullopt without masses. InputError("robot", ...) when a
/// parameter has no value.
std::optional<Dynamics> numericDynamics(const TasksCase& c, const Eigen::VectorXd& qdot);

struct RequestResult {
  Eigen::MatrixXd J;                  // the stacked primary task
  Eigen::VectorXd t, h;               // its desired value and drift
  Eigen::VectorXd x;                  // the command qdot / qddot
  std::optional<Eigen::VectorXd> xTask, xNull, x0;
  std::optional<Eigen::MatrixXd> P, W;
  std::optional<int> rank;
  std::optional<ObjectiveValue> objective;
  std::optional<ReducedGradient> rg;
  std::optional<Eigen::VectorXd> reducedGradient;
  std::optional<Bounds> bounds;
  double scale = 1;
  bool feasible = true;
  std::optional<SnsResult> sns;
  std::optional<Eigen::VectorXd> tau;
  std::map<std::string, Eigen::VectorXd> errors;  // t_i - J_i x - h_i, every task of the case
  double tol = 0;
};

/// The effective bounds lo <= x <= hi of a request (2.1, 3.1): the componentwise intersection of the given
/// ones; nullopt without bounds. InputError when some joint's interval is empty.
std::optional<Bounds> effectiveBounds(const Request& r, const LevelContext& ctx);

RequestResult solveRequest(const Request& r, const LevelContext& ctx);

/// One section per request (results under /redundancy/<name>/...).
void addRedundancy(io::Report& rep, const LevelContext& ctx, bool steps);

}  // namespace robosolve::tasks
