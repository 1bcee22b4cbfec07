#pragma once
// Case-file helpers of the task grammar shared by `tasks` (velocity level) and `acceleration`: numbers with
// the case's values, weights, one task, the task list, evaluation at q. Errors are InputError naming the path.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/expr.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/task_space/task_case.hpp"

namespace robosolve::tasks {

/// "l1, m2": the free symbols of e.
std::string symbolList(const core::ex& e);
/// A number, possibly an expression of the case's values.
double numberWithValues(const io::Node& n, const core::Values& values);
/// A list of numbers (or one number: a 1-vector).
Eigen::VectorXd numberVector(const io::Node& n, const core::Values& values);
/// A finite number >= 0.
double nonNegative(const io::Node& n, const core::Values& values, const char* what);
/// n positive weights (diagonal W) or an n x n symmetric positive definite matrix.
Eigen::MatrixXd readWeights(const io::Node& w, const core::Values& values, int n);
/// The fields of a task (by level: "v", or "a" and "Jdot") and of a "redundancy" request (request_reading.cpp).
const io::Table& taskTable(Level level);
const io::Table& requestTable(Level level);
/// One task: "v" (velocity level) or "a" and an optional "Jdot" (acceleration level).
TaskSpec readTask(const io::Node& t, const TasksCase& c, Level level);
/// The non-empty "tasks" array, names unique.
/// "robot" (a planar chain or a DH table) or "model" (M and g as expressions), at most one of them.
void readTaskDynamics(const io::Node& root, TasksCase& c);
std::vector<TaskSpec> readTaskList(const io::Node& tasks, const TasksCase& c, Level level);
/// "e" -> "J_e", "ee" -> "J_{ee}" (one subscript group, readable in text and valid in LaTeX).
std::string sub(const std::string& stem, const std::string& name);
/// "tip of link 2", "x coordinate of the tip of link 3", "explicit Jacobian".
std::string describeTask(const TaskSpec& t);

/// The joints note "3 joints (RRR), coordinates q (DH joint variables)", or "... explicit task Jacobians (no
/// robot)", with the joint types (problems::addJointsNote).
void addJointsNote(io::Report& rep, const TasksCase& c);
/// Which joints are prismatic (a robot's or a DH table's); empty for explicit Jacobians.
std::vector<bool> prismaticJoints(const TasksCase& c);
/// q_i -> the case's configuration, every symbol -> its value.
GiNaC::exmap atQ(const TasksCase& c);
/// e at `at` as a double; InputError(where, "<what> is not a number at q ...") otherwise.
double evaluate(const core::ex& e, const GiNaC::exmap& at, const std::string& where, const std::string& what);

/// The "redundancy" array (request_reading.cpp): names unique, every field checked for the level.
std::vector<Request> readRequests(const io::Node& array, const TasksCase& c, Level level);

}  // namespace robosolve::tasks
