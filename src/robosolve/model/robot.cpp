#include "robosolve/model/robot.hpp"

namespace robosolve::model {

Robot genericRevoluteChain(int n, Coordinates coordinates, const std::string& inertia) {
  Robot r;
  r.coordinates = coordinates;
  for (int i = 1; i <= n; ++i) {
    Joint j;
    const std::string k = std::to_string(i);
    j.l = core::sym("l" + k);
    j.dc = core::sym("dc" + k);
    j.m = core::sym("m" + k);
    j.I = core::sym(inertia + k);
    r.joints.push_back(j);
  }
  return r;
}

std::vector<RobotParameter> robotParameters(const Robot& robot) {
  std::vector<RobotParameter> out;
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const Joint& j = robot.joints[i];
    const std::string p = "joints[" + std::to_string(i) + "].";
    for (const auto& [key, e] : {std::pair<const char*, ex>{"l", j.l}, {"offset", j.offset}, {"dc", j.dc}, {"dcy", j.dcy},
                                 {"I", j.I}, {"m", j.m.value_or(0)}})
      out.push_back({p + key, e});
  }
  if (robot.gravity)
    for (int k = 0; k < 2; ++k) out.push_back({"gravity[" + std::to_string(k) + "]", (*robot.gravity)[static_cast<std::size_t>(k)]});
  if (robot.payload) {
    out.push_back({"payload.m", robot.payload->m});
    out.push_back({"payload.I", robot.payload->I});
  }
  return out;
}

}  // namespace robosolve::model
