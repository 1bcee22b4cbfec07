#pragma once
// Objectives H(q) of null-space optimization and their gradients grad H = (dH/dq)^T, built symbolically
// (strings in q1..qn and the case's parameters) and evaluated at the case's q:
//   joint_range     H = 1/(2n) sum_i ((q_i - qbar_i)/(q_max,i - q_min,i))^2   (De Luca's H_range)
//   manipulability  H = sqrt(det(J J^T)),  dH/dq_i = (d det(J J^T)/dq_i) / (2 H)
//   obstacle        H = |p(q) - c| - r,    grad H = J_p^T (p - c)/|p - c|
//   potential       H = U(q) = -sum_i m_i g0^T p_ci,  grad H = g(q)
//   expression      the given H, differentiated symbolically
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/expr.hpp"
#include "robosolve/problems/task_space/task_case.hpp"

namespace robosolve::tasks {

struct ObjectiveValue {
  core::ex H;                  // symbolic, parameters not substituted
  std::vector<core::ex> grad;
  double value = 0;            // H(q)
  Eigen::VectorXd gradient;    // grad H(q)
};

/// H and grad H of the objective; `requestTask` is the default stack of a manipulability objective, `tol` the
/// rank tolerance (det(J J^T) <= tol^2 is singular: InputError at the objective's path).
ObjectiveValue evaluateObjective(const ObjectiveSpec& spec, const TasksCase& c, const Scheme& requestTask, double tol);

}  // namespace robosolve::tasks
