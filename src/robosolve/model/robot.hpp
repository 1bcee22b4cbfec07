#pragma once
// A planar serial chain (base frame x0 horizontal, y0 up), as written in a case file.
//
// Link i has direction angle phi_i and unit vectors u(phi) = (cos phi, sin phi), n(phi) = (-sin phi, cos phi):
//   DH coordinates:       phi_i = phi_{i-1} + offset_i (+ q_i for an R joint)
//   absolute coordinates: phi_i = q_i + offset_i for an R joint, phi_{i-1} + offset_i for a P joint
// Joint positions: p_1 = 0,  p_{i+1} = p_i + ((q_i if P else 0) + l_i) u(phi_i)
// CoM of link i:   p_ci = p_i + ((q_i if P else 0) + dc_i) u(phi_i) + dcy_i n(phi_i)
// A payload is a body at p_{n+1}, rigidly attached to link n (its energy is part of T_n).
#include <array>
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/expr.hpp"

namespace robosolve::model {

using core::ex;

enum class JointType { Revolute, Prismatic };
enum class Coordinates { DH, Absolute };

struct Joint {
  JointType type = JointType::Revolute;
  ex l = 0, offset = 0, dc = 0, dcy = 0, I = 0;
  std::optional<ex> m;  // absent: an error where the problem needs masses
};

struct Payload {
  ex m = 0, I = 0;
};

struct Robot {
  std::vector<Joint> joints;
  Coordinates coordinates = Coordinates::DH;
  std::optional<std::array<ex, 2>> gravity;  // acceleration of gravity in the base frame, e.g. (0, -g0)
  std::optional<Payload> payload;
  int dof() const { return static_cast<int>(joints.size()); }
};

/// The exam's generic nR chain: link i has symbolic length l<i>, CoM distance dc<i> on the link axis,
/// mass m<i> and inertia <inertia><i> (e.g. "Ic" gives Ic1, Ic2, ...).
Robot genericRevoluteChain(int n, Coordinates coordinates, const std::string& inertia = "I");

/// The same chain with every parameter a number: the input of the numeric (CAS-free) algorithms.
struct NumericJoint {
  JointType type = JointType::Revolute;
  double l = 0, offset = 0, m = 0, dc = 0, dcy = 0, I = 0;
};

struct NumericRobot {
  std::vector<NumericJoint> joints;
  Coordinates coordinates = Coordinates::DH;
  std::array<double, 2> gravity{0.0, 0.0};
  double payloadM = 0, payloadI = 0;  // payload at the tip of the last link
  int dof() const { return static_cast<int>(joints.size()); }
};

/// A parameter of a robot description and where it sits below "robot" ("joints[1].dc", "gravity[0]",
/// "payload.m"; "dh[0].com[2]", "dh[1].inertia" for a DH table).
struct RobotParameter {
  std::string path;
  ex value;
};
/// Every parameter of the planar chain (absent masses as 0): the one walk for the places that list or check them.
std::vector<RobotParameter> robotParameters(const Robot& robot);

}  // namespace robosolve::model
