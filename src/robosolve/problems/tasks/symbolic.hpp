#pragma once
// `tasks` with q symbolic (no "q", or entries "q2"): what an exam asks with q left open. Each task's J(q), where
// it loses rank (det J, or det(J J^T) and the common zeros of its maximal minors, solved for the joints), the
// same for the stacked Jacobian with its algorithmic singularities (every task of full rank, the stack not:
// where J_2 P_1 loses rank), and the pseudoinverses J^# = W^-1 J^T (J W^-1 J^T)^-1 with qdot = J^# v for
// tasks small enough to read (1 or 2 rows, at most 3 joints).
#include "robosolve/problems/tasks/tasks.hpp"

namespace robosolve::tasks {

problems::Solution solveSymbolicTasks(const TasksCase& c, const TasksOptions& opt);

}  // namespace robosolve::tasks
