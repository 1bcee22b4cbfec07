#pragma once
// Which robot field makes a symbolic model large: the budget error (core/budget.hpp) names it.
#include <string>

#include "robosolve/core/budget.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::model {

/// The JSON path (relative to the case) of the robot field whose expanded size is the largest when it is
/// at least 10 terms (an expression that multiplies out), else "robot.joints" (the chain is too long).
std::string largestField(const Robot& robot);

/// The InputError message of an exceeded budget: "the symbolic model would exceed 200000 terms (expression
/// too large); give numbers in values, or fewer joints".
std::string budgetMessage(const core::TermBudgetExceeded& e);

/// More than core::kSymbolicJoints joints and some parameter without a number: the error message
/// (the missing names listed), for robot.joints.
std::string tooManySymbolicJointsMessage(int n, const std::vector<std::string>& missing);

}  // namespace robosolve::model
