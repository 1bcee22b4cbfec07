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

}  // namespace robosolve::model
