#pragma once
// One robot's symbolic dynamic model, whatever describes it (a planar chain, a DH table, or M and g given as
// expressions), in canonical trigonometric form:
//   M(q);  c = S qdot from the Christoffel symbols of M;  g = (dU/dq)^T from U(q), or g as given.
// Every kind that needs M, c, S, U or g takes them from here.
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::model {

/// The terms of the model besides M.
struct DynamicTerms {
  std::vector<core::TrigPoly> c;
  core::TrigMatrix S;
  std::optional<core::TrigPoly> U;  // when derived from a robot
  std::vector<core::TrigPoly> g;    // zero polynomials when there is no gravity
  std::string gNote;                // "g = (dU/dq)^T", "as given", "no gravity: ..."
};

/// c, S (Christoffel) of any M(q), and g = (dU/dq)^T (g = 0 without U).
/// `inCoefficients[j]`: q_j may appear in coefficients (prismatic positions).
DynamicTerms lagrangianTerms(const core::TrigMatrix& M, const std::vector<bool>& inCoefficients,
                             std::optional<core::TrigPoly> U);

/// U(q) and g = (dU/dq)^T of a robot without M: what gravity-only problems need (pdgain, potential objectives).
/// Needs gravity and every mass.
struct GravityTerms {
  std::vector<bool> prismatic;  // a prismatic q_j lives in the coefficients
  core::TrigPoly U;
  std::vector<core::TrigPoly> g;
  static GravityTerms fromRobot(const Robot& robot);
  static GravityTerms fromDH(const DHRobot& robot, const DHKinematics& kin);
};

struct DynamicModel {
  core::TrigMatrix M;
  std::vector<bool> prismatic;  // joint types; a prismatic q_j lives in the coefficients
  DynamicTerms terms;
  int dof() const { return M.rows; }

  /// A planar chain: M = sum of the links' M_i (payload included), U from the CoMs (needs every mass).
  static DynamicModel fromRobot(const Robot& robot);
  static DynamicModel fromRobot(const Robot& robot, const std::vector<core::TrigMatrix>& links);  // the M_i known
  /// A DH table: M from the links' Jacobians, U = -sum m_i gravity^T p_ci.
  static DynamicModel fromDH(const DHRobot& robot, const DHKinematics& kin);
  static DynamicModel fromDH(const DHRobot& robot, const DHKinematics& kin, const std::vector<core::TrigMatrix>& links);
  /// M and (optionally) g given as expressions.
  static DynamicModel fromGiven(const core::TrigMatrix& M, const std::vector<bool>& prismatic,
                                const std::optional<std::vector<core::TrigPoly>>& g);
};

}  // namespace robosolve::model
