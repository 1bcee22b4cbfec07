#pragma once
// Symbolic planar kinematics in phasor form: every point of the chain is a sum of terms
// along_k u(phi_k) + normal_k n(phi_k), one per link k it depends on. Derivatives stay in that form
// (d/dq_j u(phi_k) = (dphi_k/dq_j) n(phi_k), d/dq_j n(phi_k) = -(dphi_k/dq_j) u(phi_k)), and dot products
// give canonical trigonometric polynomials directly:
//   (a u(phi_1) + b n(phi_1)) . (c u(phi_2) + d n(phi_2)) = (ac + bd) cos(phi_1 - phi_2) + (ad - bc) sin(phi_1 - phi_2).
#include <array>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::model {

using core::TrigPoly;

/// phi_k = coeffs . q + offset.
struct LinkAngle {
  core::AngleCoeffs coeffs;
  ex offset = 0;
  /// phi_k as an expression in q1..qn.
  ex expression() const;
};

struct Phasor {
  int link = 0;
  ex along = 0, normal = 0;
};

struct PlanarVector {
  std::vector<Phasor> terms;
};

/// Direction angles phi_1..phi_n of the links in the robot's own coordinates.
std::vector<LinkAngle> linkAngles(const Robot& robot);

/// The point at distance `at` along link k (0-based) from its joint: p_k + ((q_k if P) + at) u(phi_k).
PlanarVector linkPoint(const Robot& robot, int k, const ex& at);
/// The tip of link k: linkPoint(k, l_k).
PlanarVector linkTip(const Robot& robot, int k);
/// The centre of mass of link k: p_k + ((q_k if P) + dc_k) u(phi_k) + dcy_k n(phi_k).
PlanarVector comPosition(const Robot& robot, int k);

/// d p / d q_j.
PlanarVector partial(const PlanarVector& p, const std::vector<LinkAngle>& angles, int j);
/// The columns d p / d q_j, j = 0..n-1.
std::vector<PlanarVector> jacobianColumns(const PlanarVector& p, const std::vector<LinkAngle>& angles);

/// Cartesian components (x, y) as trigonometric polynomials in q.
std::array<TrigPoly, 2> components(const PlanarVector& p, const std::vector<LinkAngle>& angles);
/// a . b as a trigonometric polynomial in q.
TrigPoly dot(const PlanarVector& a, const PlanarVector& b, const std::vector<LinkAngle>& angles);

/// The symbolic 2 x n Jacobian of a point, entries in canonical form.
core::TrigMatrix pointJacobian(const PlanarVector& p, const std::vector<LinkAngle>& angles);

}  // namespace robosolve::model
