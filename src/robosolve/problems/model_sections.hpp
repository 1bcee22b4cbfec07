#pragma once
#include <array>
#include <map>
// Report sections that several kinds print the same way: the joints note, M(q) (symbolic, at q),
// the kinetic energy T = 1/2 qdot^T M qdot, the dynamic model c, S, (U,) g, and other factorizations of c.
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/common.hpp"

namespace robosolve::problems {

/// "2 joints (RR), coordinates q (DH joint variables)" and the payload remark.
void addRobotNotes(io::Report& rep, const model::Robot& robot);

/// The note "3 joints (RRP), <description>" (without types when they are not known: prismatic empty),
/// and Report::prismatic with it: the one place a kind says what its joints are (units of q, tau, M).
void addJointsNote(io::Report& rep, int n, const std::vector<bool>& prismatic, const std::string& description);

/// The description of a DH table's joint variables, for addJointsNote.
inline constexpr const char* kDHJointVariables = "DH table: q_i is theta_i - theta_i0 (R) or d_i - d_i0 (P)";

/// M(q), and at q: numbers when everything has a value, else M with what is known substituted.
/// Returns the presented M (for T).
io::Value addInertiaMatrix(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M);

/// T = 1/2 qdot^T M qdot (from the presented M), and its value at (q, qdot).
void addTotalKineticEnergy(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M,
                           const io::Value& Mshown);

/// Section "Dynamic model": c, S, U, g symbolic and, where they evaluate, at (q, qdot).
void addDynamicModel(io::Report& rep, const Presenter& pr, const Evaluator& ev, const model::DynamicTerms& d);

/// Section "Factorizations of c": the factorizations of model/factorizations.hpp, each S with Mdot - 2S and
/// whether it is skew-symmetric, and S at (q, qdot) where it evaluates.
void addFactorizations(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M,
                       const std::vector<bool>& inCoefficients);

/// Section "Equilibria": where g(q) = 0 (the robot at rest stays at rest without torque), as a zero set
/// (problems/zero_sets: conditions, solutions q_j = value, parameter factors assumed nonzero) and, where the
/// case's values make a solution fix every joint to a number, numeric.equilibria[k] (q in (-pi, pi]); with
/// `limits` (prismatic joint -> [lo, hi]) the numeric ones outside them are left out, and said.
void addEquilibria(io::Report& rep, const Presenter& pr, const core::Values& values, const std::vector<core::TrigPoly>& g,
                   const std::map<int, std::array<core::ex, 2>>& limits = {}, bool steps = false);

}  // namespace robosolve::problems
