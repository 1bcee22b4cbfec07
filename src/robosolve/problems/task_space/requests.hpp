#pragma once
// Redundancy requests of a case (the "redundancy" array): what the case file says, as plain data. Shared by
// the velocity level (`tasks`, methods pg, rg, sns) and the acceleration level (`acceleration`, methods
// pinv, sns). Reading: request_reading.cpp; solving and reporting: request_solve.cpp. See docs/redundancy.md.
#include <array>
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/expr.hpp"
#include "robosolve/problems/task_space/priority.hpp"

namespace robosolve::tasks {

enum class Level { Velocity, Acceleration };
enum class Method { Pg, Rg, Sns, Pinv };
enum class Minimize { Qddot, Torque, TorqueMinv, TorqueMinv2 };
enum class ObjectiveType { JointRange, Manipulability, Obstacle, Potential, Expression };

/// An objective H(q) of the preferred velocity (or acceleration) +-alpha grad H.
struct ObjectiveSpec {
  ObjectiveType type = ObjectiveType::Expression;
  std::string path;                                     // "redundancy[0].null.objective"
  std::vector<std::optional<core::ex>> qMin, qMax, qMid;  // joint_range (nullopt: joint not counted / midpoint)
  std::optional<Scheme> task;                           // manipulability (default: the request's task)
  int link = 0;                                         // obstacle: robot point (0-based link) ...
  std::optional<core::ex> at;                           // ... at this distance (default: the link's tip)
  std::array<core::ex, 2> point{0, 0};                  // obstacle centre
  core::ex radius = 0;
  core::ex H = 0;                                       // expression
};

/// The preferred command x0 = (+-alpha grad H) + vector (- Kv qdot at the acceleration level).
struct NullSpec {
  std::string path;
  std::optional<ObjectiveSpec> objective;
  bool maximize = false;
  double step = 1;
  std::optional<std::vector<core::ex>> vector;
  std::optional<Eigen::MatrixXd> Kv;  // acceleration level: null-space damping
};

struct Request {
  std::string name, path;  // path: "redundancy[2]"
  Method method = Method::Pg;
  Scheme task;
  std::optional<NullSpec> null;
  bool massWeights = false;                 // "weights": "M"
  std::optional<Eigen::MatrixXd> weights;   // a given W
  double damping = 0;                       // pg: damped task term
  std::optional<std::vector<int>> split;    // rg: the joints q_a (0-based); nullopt = "auto"
  Minimize minimize = Minimize::Qddot;
  // Bounds as given (+-inf: no bound). Velocity level: xMin/xMax = qdot bounds; acceleration level:
  // xMin/xMax = qddot bounds and qdotMin/qdotMax velocity bounds turned into acceleration bounds.
  std::optional<Eigen::VectorXd> xMin, xMax, qdotMin, qdotMax, qMin, qMax;
  std::optional<double> sampleTime;
  bool hasBounds() const { return xMax || xMin || qdotMax || qdotMin || qMin || qMax; }
};

/// "pg", "rg", "sns", "pinv".
std::string methodName(Method m);
/// "qddot", "torque", "torque_Minv", "torque_Minv2".
std::string minimizeName(Minimize m);

}  // namespace robosolve::tasks
