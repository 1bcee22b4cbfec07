#pragma once
// Report sections that several kinds print the same way: the joints note, M(q) (symbolic, at q),
// the kinetic energy T = 1/2 qdot^T M qdot, and the dynamic model c, S, (U,) g.
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/common.hpp"

namespace robosolve::problems {

/// "2 joints (RR), coordinates q (DH joint variables)" and the payload remark.
void addRobotNotes(io::Report& rep, const model::Robot& robot);

/// M(q), and at q: numbers when everything has a value, else M with what is known substituted.
/// Returns the presented M (for T).
io::Value addInertiaMatrix(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M);

/// T = 1/2 qdot^T M qdot (from the presented M), and its value at (q, qdot).
void addTotalKineticEnergy(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M,
                           const io::Value& Mshown);

/// The dynamic model terms besides M, as derived (or given) by the kind.
struct DynamicTerms {
  std::vector<core::TrigPoly> c;
  core::TrigMatrix S;
  std::optional<core::TrigPoly> U;  // when derived from a robot
  std::vector<core::TrigPoly> g;    // empty polynomials when there is no gravity
  std::string gNote;                // "g = (dU/dq)^T", "as given", "no gravity: ..."
};

/// c and S from the Christoffel symbols of M; U and g from the robot (g = 0 without "gravity").
/// `inCoefficients[j]`: q_j may appear in coefficients (prismatic positions).
/// The Lagrangian terms of any M(q) and U(q): c, S (Christoffel), g = (dU/dq)^T (g = 0 without U).
DynamicTerms lagrangianDynamics(const core::TrigMatrix& M, const std::vector<bool>& inCoefficients,
                                std::optional<core::TrigPoly> U);
DynamicTerms robotDynamics(const model::Robot& robot, const core::TrigMatrix& M);
DynamicTerms givenDynamics(const core::TrigMatrix& M, const std::vector<bool>& prismatic,
                           const std::optional<std::vector<core::TrigPoly>>& g);

/// Section "Dynamic model": c, S, U, g symbolic and, where they evaluate, at (q, qdot).
void addDynamicModel(io::Report& rep, const Presenter& pr, const Evaluator& ev, const DynamicTerms& d);

}  // namespace robosolve::problems
