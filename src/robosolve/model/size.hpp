#pragma once
// The messages of the size limits: an exceeded term budget (core/budget.hpp), too many symbolic joints.
#include <string>

#include "robosolve/core/budget.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::model {

/// The InputError message of an exceeded budget: "the symbolic model would exceed 200000 terms (expression
/// too large); give numbers in values, or fewer joints".
std::string budgetMessage(const core::TermBudgetExceeded& e);

/// More than core::kSymbolicJoints joints and some parameter without a number: the error message
/// (the missing names listed), for robot.joints.
std::string tooManySymbolicJointsMessage(int n, const std::vector<std::string>& missing);

/// More joints than core::kSymbolicModelJoints in a kind whose model is symbolic in q: "20 joints: trajectory is
/// solved for chains of at most 16 joints (its model is symbolic in q, whatever the values)".
std::string symbolicModelJointsMessage(const std::string& kind, int n);

}  // namespace robosolve::model
