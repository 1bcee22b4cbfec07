#pragma once
// Random planar chains for property tests: symbolic Robot with numeric values, and its NumericRobot.
#include <random>

#include <fmt/format.h>

#include "robosolve/core/expr.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::testing {

struct RandomChain {
  model::Robot robot;        // symbolic parameters l1, dc1, m1, ...
  core::Values values;       // their numbers
  model::NumericRobot numeric;
};

inline RandomChain randomChain(std::mt19937& rng, int n, bool allowPrismatic, bool absolute, bool withOffsets = true,
                               bool symbolicOffsets = false) {
  std::uniform_real_distribution<double> len(0.3, 1.5), mass(0.5, 4.0), off(-1.0, 1.0);
  std::bernoulli_distribution coin(0.35);
  RandomChain rc;
  rc.robot.coordinates = absolute ? model::Coordinates::Absolute : model::Coordinates::DH;
  rc.numeric.coordinates = rc.robot.coordinates;
  std::vector<std::pair<std::string, core::ex>> raw;
  auto param = [&](const std::string& name, double v) {
    raw.emplace_back(name, core::exactNumber(std::round(v * 1000) / 1000));
    return core::ex(core::sym(name));
  };
  for (int i = 0; i < n; ++i) {
    model::Joint j;
    model::NumericJoint nj;
    std::string k = std::to_string(i + 1);
    if (allowPrismatic && coin(rng)) j.type = nj.type = model::JointType::Prismatic;
    double l = std::round(len(rng) * 1000) / 1000, dc = std::round(len(rng) * 500) / 1000,
           dcy = withOffsets ? std::round(off(rng) * 200) / 1000 : 0, m = std::round(mass(rng) * 1000) / 1000,
           I = std::round(mass(rng) * 100) / 1000, o = withOffsets ? std::round(off(rng) * 1000) / 1000 : 0;
    j.l = param("l" + k, l);
    j.dc = param("dc" + k, dc);
    j.dcy = param("dcy" + k, dcy);
    j.m = param("m" + k, m);
    j.I = param("I" + k, I);
    j.offset = symbolicOffsets ? param("o" + k, o) : core::exactNumber(o);
    nj.l = l, nj.dc = dc, nj.dcy = dcy, nj.m = m, nj.I = I, nj.offset = o;
    rc.robot.joints.push_back(j);
    rc.numeric.joints.push_back(nj);
  }
  rc.robot.gravity = std::array<core::ex, 2>{core::ex(0), -core::sym("g0")};
  raw.emplace_back("g0", core::exactNumber(9.81));
  rc.numeric.gravity = {0.0, -9.81};
  rc.robot.payload = model::Payload{core::sym("mp"), core::sym("Ip")};
  raw.emplace_back("mp", core::exactNumber(0.75));
  raw.emplace_back("Ip", core::exactNumber(0.05));
  rc.numeric.payloadM = 0.75;
  rc.numeric.payloadI = 0.05;
  rc.values = core::resolveValues(raw, "values");
  return rc;
}

}  // namespace robosolve::testing
