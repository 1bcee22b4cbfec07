#pragma once
// A dynamic model written as expressions in q1..qn instead of a robot (shared by `inertia` and
// `constrained`): "model": {"M": [[...]], "g": [...], "joints": "RRP"}. Revolute variables may appear only
// inside cos/sin, prismatic ones polynomially.
#include <optional>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/model/dh_chain.hpp"

namespace robosolve::problems {

struct GivenModel {
  core::TrigMatrix M;
  std::optional<std::vector<core::TrigPoly>> g;
  std::vector<bool> prismatic;
};

/// The angle variables of TrigPoly::fromEx for these joints (a placeholder for prismatic ones).
std::vector<core::symbol> angleVariables(const std::vector<bool>& prismatic);

/// An expression in q1..qn (n = vars.size()) in canonical trigonometric form; InputError naming the node when
/// it names another joint variable or is not a polynomial in sines and cosines of the angles.
core::TrigPoly readTrig(const io::Node& node, const std::vector<core::symbol>& vars, bool linearAngles = false);

/// The fields of "model", and the root field "model" itself.
const io::Table& modelTable();
io::Field modelField();

/// Reads "model": {"M", "g", "joints"} (M square and symmetric, g one entry per joint).
GivenModel readGivenModel(const io::Node& node);

/// A given M is an inertia matrix: positive definite at every q. With the case's values numeric, checked at the
/// case's q and at 32 configurations of the revolute angles (prismatic positions at the case's q; without a
/// numeric q only when M does not depend on them). InputError naming `path` (model.M) with the configuration and
/// the smallest eigenvalue otherwise; a symbolic M (or one with symbolic values) is not checked. q and qdot must
/// have one entry per row of M first (checkJointVectors, naming them).
void checkInertiaPositiveDefinite(const GivenModel& g, const io::CaseCommon& common, const io::Node& root);

/// Which of "robot" and "model" a case gives.
enum class DynamicsFrom { Robot, Model, Both };
/// The one rule for every kind: a "robot" or a "model" (both only where `bothAllowed`), "coordinates" only with a
/// robot. InputError naming the field otherwise ("robot: missing field (or give a \"model\")").
DynamicsFrom robotOrModel(const io::Node& root, bool bothAllowed = false);

/// A kind's dynamics as the case gives them: the robot (masses checked nonnegative) or the given model.
struct RobotOrModel {
  std::optional<model::Robot> robot;   // a planar chain
  std::optional<model::DHRobot> dh;    // or a DH table
  std::optional<GivenModel> given;     // or the model as expressions
  int dof() const { return robot ? robot->dof() : dh ? dh->dof() : given->M.rows; }
};
/// Reads "robot" (a planar chain or a DH table; every mass needed where `needMasses`) or "model", by
/// robotOrModel's rule (one of them). A given model's M is checked by checkInertiaPositiveDefinite.
RobotOrModel readRobotOrModel(const io::Node& root, const io::CaseCommon& common, bool needMasses);

}  // namespace robosolve::problems
