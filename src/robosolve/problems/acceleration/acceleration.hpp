#pragma once
// `acceleration`: redundancy resolution at the acceleration level for tasks J_i(q) qddot + J_dot_i qdot = a_i
// at a state (q, qdot): weighted pseudoinverse with a preferred acceleration (null-space damping -Kv qdot,
// gradients), the torque objectives min |tau|^2, tau^T M^-1 tau, tau^T M^-2 tau (tau = M qddot + c + g) and
// SNS under acceleration, velocity and position bounds. The task grammar is that of `tasks` ("a" instead of
// "v", optional "Jdot" with an explicit J); the requests are those of problems/task_space/requests.hpp.
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/kind.hpp"
#include "robosolve/problems/task_space/task_case.hpp"

namespace robosolve::acceleration {

struct AccelerationCase {
  tasks::TasksCase base;  // robot, q, the tasks (v holds "a"), tolerance, the requests
  Eigen::VectorXd qdot;
};

struct AccelerationOptions {
  bool steps = false;  // per request: J, h = J_dot qdot, SNS iterations
  std::string plot;    // SVG file: the robot at q with the task points and accelerations
};

/// The fields of a case (the reader checks them; the JSON Schema is generated from them).
const io::Table& caseTable();
AccelerationCase readAccelerationCase(const io::Node& root);

/// h = J_dot(q, qdot) qdot of a task as expressions in q1..qn, dq1..dqn: J_dot = sum_k dJ/dq_k dq_k from the
/// task's Jacobian (a link point: the time derivative of its Jacobian along qdot; an angle: 0), or the given
/// "Jdot" times qdot.
std::vector<core::ex> driftTerm(const tasks::TasksCase& c, const tasks::TaskSpec& task, const tasks::SymbolicJacobian& J);

problems::Solution solveAcceleration(const AccelerationCase& c, const AccelerationOptions& opt);

/// The `acceleration` kind (registry entry).
problems::Kind& kind();

}  // namespace robosolve::acceleration
