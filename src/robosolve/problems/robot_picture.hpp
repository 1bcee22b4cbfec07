#pragma once
// The robot drawn at q (links as thick lines, joints as circles, the base hatched) and, for `tasks`, each
// task's point with its desired velocity as a solid arrow (an arc arrow around the link's joint for an
// angle task) and, for one scheme, the velocity J_i qdot it achieves as a dashed arrow. For `inertia`,
// each link's centre of mass and the payload. Axes in metres, the legend in a panel on the right.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/model/robot.hpp"

namespace robosolve::problems {

/// What a task marks on the robot: a point with a velocity, a link angle with a rate, or nothing
/// (an explicit Jacobian, listed in the legend only).
enum class PictureMark { Point, Angle, None };

struct PlotTask {
  std::string name, description;
  PictureMark kind = PictureMark::Point;
  int link = 0;                         // 0-based
  double at = 0;                        // LinkPoint: distance from the link's joint
  Eigen::VectorXd v;                    // desired velocity
  std::optional<Eigen::VectorXd> achieved;  // J_i qdot of the drawn scheme
};

/// An obstacle (redundancy requests): a disc of `radius` (a point when 0) around `centre`.
struct PlotObstacle {
  Eigen::Vector2d centre = Eigen::Vector2d::Zero();
  double radius = 0;
  std::string name;
};

struct PlotInput {
  model::NumericRobot robot;
  Eigen::VectorXd q;
  std::vector<PlotTask> tasks;
  std::string title;
  std::string scheme;  // the scheme of the achieved velocities ("" = none)
  std::vector<PlotObstacle> obstacles;  // drawn as <g class="obstacle">
  bool centresOfMass = false;  // mark each link's CoM (at dc_i, dcy_i) and the payload (when it has a mass)
  std::string velocityUnit = "m/s", angularUnit = "rad/s";  // of the task vectors (m/s^2 for accelerations)
  bool accelerations = false;  // the task vectors are accelerations: "desired a", "J qddot + Jdot qdot"
};

/// The SVG document. Desired arrows are groups <g class="task-arrow desired" data-task="NAME">, achieved
/// ones <g class="task-arrow achieved" data-task="NAME">; CoMs <g class="com" data-link="i"> (1-based), the
/// payload <g class="payload">; the title <text class="title">, legend rows <text class="legend-entry">.
std::string robotPictureSvg(const PlotInput& in);

}  // namespace robosolve::problems
