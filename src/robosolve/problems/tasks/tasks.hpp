#pragma once
// The `tasks` kind: joint-velocity redundancy resolution for several tasks J_i(q) qdot = v_i at a configuration
// q (the case, its reading and the Jacobians: task_space/task_case.hpp; the schemes: task_space/priority.hpp).
#include <string>

#include "robosolve/problems/kind.hpp"
#include "robosolve/problems/task_space/task_case.hpp"

namespace robosolve::tasks {

struct TasksOptions {
  bool steps = false;      // J_i^#, P_i, J_k P_{k-1} and its inverse, level by level
  std::string plot;        // SVG file: the robot at q with the task points and velocities
  std::string plotScheme;  // with plot: also the velocities J_i qdot this scheme gives
  std::string plotRequest; // with plot: the redundancy request drawn (default: the first, unless plotScheme)
};

problems::Solution solveTasks(const TasksCase& c, const TasksOptions& opt);

/// The `tasks` kind (registry entry).
problems::Kind& kind();

}  // namespace robosolve::tasks
