#include "robosolve/problems/units.hpp"

#include <algorithm>
#include <set>

namespace robosolve::problems {
namespace {

// The joint's own unit of a quantity: position, velocity, acceleration, generalized force, stiffness, damping.
std::string jointUnit(bool prismatic, const std::string& quantity) {
  if (quantity == "q") return prismatic ? "m" : "rad";
  if (quantity == "qdot") return prismatic ? "m/s" : "rad/s";
  if (quantity == "qddot") return prismatic ? "m/s^2" : "rad/s^2";
  if (quantity == "force") return prismatic ? "N" : "N m";
  if (quantity == "stiffness") return prismatic ? "N/m" : "N m/rad";
  return prismatic ? "N s/m" : "N m s/rad";  // damping
}

// M_ij: kg times one m for each revolute joint of the pair (T = 1/2 qdot^T M qdot is in J).
std::string inertiaUnit(bool pi, bool pj) {
  const int metres = (pi ? 0 : 1) + (pj ? 0 : 1);
  return metres == 0 ? "kg" : metres == 1 ? "kg m" : "kg m^2";
}

}  // namespace

std::string axisUnit(const std::string& quantity, const std::vector<bool>& prismatic) {
  const bool anyP = std::count(prismatic.begin(), prismatic.end(), true) > 0;
  const bool anyR = std::count(prismatic.begin(), prismatic.end(), false) > 0;
  if (anyP && anyR) return jointUnit(false, quantity) + ", " + jointUnit(true, quantity);
  return jointUnit(anyP, quantity);
}

std::vector<std::string> unitsOf(const std::string& key, const io::Value& v, const std::vector<bool>& prismatic,
                                 const std::string& problem) {
  if (v.kind != io::Value::Kind::Number) return {};
  const int n = static_cast<int>(prismatic.size());
  const bool scalar = v.shape == io::Value::Shape::Scalar, vector = v.shape == io::Value::Shape::Vector;
  static const std::set<std::string> forces = {"c", "g", "tau", "tau_known", "static_torque", "tau_d", "u"};
  static const std::set<std::string> velocities = {"qdot", "qdot_task", "qdot_null", "qdot0", "thetadot"};
  static const std::set<std::string> accelerations = {"qddot", "qddot_task", "qddot_null", "qddot0", "qdd_d"};
  static const std::set<std::string> positions = {"q", "q0", "qd", "theta"};
  static const std::set<std::string> times = {"T", "t_switch", "t_dec_start", "t_coast", "duration"};
  static const std::set<std::string> energies = {"total", "U", "kinetic_energy", "potential_energy"};
  std::string perJoint;
  if (forces.count(key)) perJoint = "force";
  if (velocities.count(key)) perJoint = "qdot";
  if (accelerations.count(key)) perJoint = "qddot";
  if (positions.count(key)) perJoint = "q";
  if (key == "kp") perJoint = "stiffness";
  if (key == "kd") perJoint = "damping";
  if (!perJoint.empty() && vector && n > 0 && v.rows == n) {
    std::vector<std::string> u;
    for (int i = 0; i < n; ++i) u.push_back(jointUnit(prismatic[static_cast<size_t>(i)], perJoint));
    return u;
  }
  if (key == "M" && v.shape == io::Value::Shape::Matrix && n > 0 && v.rows == n && v.cols == n) {
    std::vector<std::string> u;
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) u.push_back(inertiaUnit(prismatic[static_cast<size_t>(i)], prismatic[static_cast<size_t>(j)]));
    return u;
  }
  if (scalar && times.count(key) && (problem == "trajectory" || key != "T")) return {"s"};
  if (scalar && energies.count(key) && problem != "trajectory") return {"J"};
  // a bound on ||dg/dq|| or on a gain: one unit when every joint has the same type
  if (scalar && (key == "alpha" || key == "kp_min" || key == "alpha_upper") && n > 0 &&
      (std::all_of(prismatic.begin(), prismatic.end(), [](bool p) { return p; }) ||
       std::none_of(prismatic.begin(), prismatic.end(), [](bool p) { return p; })))
    return {jointUnit(prismatic[0], "stiffness")};
  return {};
}

void attachUnits(io::Report& r) {
  for (auto& section : r.sections)
    for (auto& item : section.items) {
      if (!item.numeric || item.label.find('[') != std::string::npos) continue;  // "duration [s]" says it
      const size_t slash = item.pointer.rfind('/');
      const std::string key = slash == std::string::npos ? item.pointer : item.pointer.substr(slash + 1);
      // each link's energy (kinetic_energy/links/0) is an energy too
      const bool energy = item.pointer.find("_energy/") != std::string::npos && item.value.shape == io::Value::Shape::Scalar;
      item.units = energy && item.value.kind == io::Value::Kind::Number ? std::vector<std::string>{"J"}
                                                                         : unitsOf(key, item.value, r.prismatic, r.problem);
    }
}

}  // namespace robosolve::problems
