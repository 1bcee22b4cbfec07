#pragma once
// The task-space machinery shared by the kinds `tasks` (velocity level) and `acceleration`: the case of a
// set of tasks, its reading, the task Jacobians. `tasks`: joint-velocity redundancy resolution for several tasks J_i(q) qdot = v_i at a configuration q.
// A case names its tasks (a point on a link, the angle of a link, or an explicit Jacobian), the desired
// velocities and the schemes to compare (pseudoinverse of one task, stacking, task priority: see
// priority.hpp for the scheme grammar and the recursive formula).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/given_model.hpp"
#include "robosolve/problems/task_space/priority.hpp"
#include "robosolve/problems/task_space/requests.hpp"

namespace robosolve::tasks {

enum class TaskKind {
  LinkPoint,  // the point at distance `at` along link `link` (default: its tip): J = d p / d q (2 x n)
  LinkAngle,  // the direction angle phi_link of link `link`: J = d phi / d q (1 x n)
  Explicit,   // J given entry by entry, expressions in q1..qn and the case's symbols
  Angular,    // DH robot: the angular velocity of frame `link` in the base frame, J = Jw (3 x n)
  Distance,   // the distance rho = ||p - p_t|| of a link point p from a fixed point p_t: J = (p - p_t)^T J_p / rho (1 x n)
};

struct TaskSpec {
  std::string name;
  TaskKind kind = TaskKind::Explicit;
  int link = 0;                     // 0-based (the case file counts from 1)
  std::optional<core::ex> at;       // LinkPoint: distance from the link's joint (absent: l_link)
  std::vector<std::vector<core::ex>> J;  // Explicit: rows of expressions
  Eigen::VectorXd v;                // desired task velocity (acceleration level: the desired acceleration "a")
  std::string path;                 // "tasks[2]": for messages about this task
  std::optional<int> axis;          // LinkPoint (or Angular) with "axis": 0 = x, 1 = y, 2 = z (a 1-row task)
  std::vector<std::vector<core::ex>> Jdot;  // Explicit, acceleration level: J_dot in q, dq (empty: dJ/dt of J)
  std::optional<model::Vector3> atPoint;  // LinkPoint of a DH robot: coordinates in frame `link` + 1 (absent: its origin)
  std::array<core::ex, 2> target{};        // Distance: the fixed point p_t ("distance_to": [x, y])
};

struct TasksCase {
  io::CaseCommon common;
  std::optional<model::Robot> robot;  // needed by link and angle tasks and by the plot
  std::optional<model::DHRobot> dh;   // a DH robot instead (link and angular tasks; docs/spatial.md)
  std::optional<model::DHKinematics> dhKin;  // its A_i and 0T_i, computed once when it is read
  std::optional<problems::GivenModel> given;  // or "model": M (and g) as expressions, for weights "M" and torque
                                              // objectives beside explicit Jacobians
  int dof = 0;                        // joints: the robot's, or the length of q without a robot
  Eigen::VectorXd q;                  // the configuration (numeric)
  bool qGiven = true;                 // false: no "q" (every task an explicit constant J, or q symbolic)
  std::vector<bool> qFree;            // joints whose q stays a symbol: "q" left out, or the entry "q2" (tasks only)
  bool symbolicQ = false;             // some q_i free: symbolic results (J(q), singularities, J^#(q)), no schemes
  std::vector<TaskSpec> tasks;
  std::vector<Scheme> schemes;        // "solve" (default: defaultSchemes of the task names, none with "redundancy")
  Options options;                    // damping, weights, tolerance
  bool massWeights = false;           // "weights": "M": W = M(q) at the case's q (set into options when solved)
  std::vector<Request> requests;      // "redundancy" (requests.hpp)
};



/// Reads and checks a case: every field's type, sizes (J vs v vs q), link numbers, task names, schemes,
/// weights; q must be numeric. Errors are InputError naming the JSON path.
/// The fields of a case (the reader checks them; the JSON Schema is generated from them).
const io::Table& caseTable();
TasksCase readTasksCase(const io::Node& root);
/// The tasks, "solve" and the options of a case whose robot, q and dof are read.
void readTasksAndSchemes(const io::Node& root, TasksCase& c);

/// The symbolic Jacobian of a task, row-major expressions in q1..qn (and the robot's parameters),
/// in canonical form (link points and angles: from model::pointJacobian / model::linkAngles).
struct SymbolicJacobian {
  int rows = 0, cols = 0;
  std::vector<core::ex> entries;          // row-major
  std::optional<core::TrigMatrix> trig;   // link points and angles: the canonical trigonometric form
};
SymbolicJacobian symbolicJacobian(const TasksCase& c, const TaskSpec& task);

/// The Jacobian at the case's q (and values); InputError naming the task when a symbol has no value.
Eigen::MatrixXd numericJacobian(const TasksCase& c, const TaskSpec& task, const SymbolicJacobian& J);

/// The numeric tasks at q, in the case's order (the input of taskPrioritySolve).
std::vector<Task> numericTasks(const TasksCase& c);

/// J of a link point (2 x n, or its row "axis") or link angle (1 x n) task at the case's q by the numeric
/// path (model/numeric_dynamics), no CAS: used above core::kSymbolicJoints joints.
/// The Jacobian's numbers at `at` (q and the values); InputError naming the task where an entry is no number.
Eigen::MatrixXd numericJacobianAt(const TaskSpec& task, const SymbolicJacobian& J, const GiNaC::exmap& at);
/// The numeric robot when the chain is longer than core::kSymbolicJoints (nullopt: symbolic Jacobians);
/// a longer chain with a parameter without a number is an error naming robot.joints.
std::optional<model::NumericRobot> numericOnlyRobot(const TasksCase& c);
Eigen::MatrixXd numericLinkJacobian(const TasksCase& c, const model::NumericRobot& nr, const TaskSpec& t);

}  // namespace robosolve::tasks
