#pragma once
// The picture of a `tasks` case: the robot drawn at q (links as thick lines, joints as circles, the base
// hatched), each task's point with its desired velocity as a solid arrow (an arc arrow around the link's
// joint for an angle task) and, for one scheme, the velocity J_i qdot it achieves as a dashed arrow.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/model/robot.hpp"
#include "robosolve/problems/tasks/tasks.hpp"

namespace robosolve::tasks {

struct PlotTask {
  std::string name, description;
  TaskKind kind = TaskKind::LinkPoint;  // explicit-J tasks have no point: listed in the legend only
  int link = 0;                         // 0-based
  double at = 0;                        // LinkPoint: distance from the link's joint
  Eigen::VectorXd v;                    // desired velocity
  std::optional<Eigen::VectorXd> achieved;  // J_i qdot of the drawn scheme
};

struct PlotInput {
  model::NumericRobot robot;
  Eigen::VectorXd q;
  std::vector<PlotTask> tasks;
  std::string title;
  std::string scheme;  // the scheme of the achieved velocities ("" = none)
};

/// The SVG document. Desired arrows are groups <g class="task-arrow desired" data-task="NAME">, achieved
/// ones <g class="task-arrow achieved" data-task="NAME">.
std::string tasksPlotSvg(const PlotInput& in);

/// Writes tasksPlotSvg to a file; throws std::runtime_error when it cannot be written.
void writeTasksPlot(const std::string& path, const PlotInput& in);

}  // namespace robosolve::tasks
