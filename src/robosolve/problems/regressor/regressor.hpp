#pragma once
// `regressor`: the linear parametrization tau = Y(q, qdot, qddot) a of a planar chain's dynamic model
// (or of a model given as expressions) with a minimal set of dynamic coefficients a; optionally with
// friction, in the Slotine-Li form Y(q, qdot, qdot_r, qddot_r) a, and along a motion q(t).
#include <optional>
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/given_model.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::regressor {

using core::ex;

/// "friction": {"viscous": [fv1, ...], "coulomb": [fc1, ...]}: tau gains F_v qdot + F_c sign(qdot).
struct Friction {
  std::vector<ex> viscous, coulomb;  // one per joint (0 when absent)
  bool any() const { return !viscous.empty() || !coulomb.empty(); }
};

/// "motion": {"q": [q1(t), ...], "times": [t0, ...]}: joint trajectories in t, evaluated at the times.
struct Motion {
  std::vector<ex> q;
  std::vector<double> times;
};

/// "terms": which part of the model is parametrized.
enum class Terms { All, Inertia, Gravity };  // M qdd + c + g (+ friction) | M qdd | g

/// The symbols of one link's description: dynamic ones (m, CoM; inertias flagged, preferred as a group's
/// base) and kinematic ones (lengths, offsets, DH parameters: known by default). The one walk over a robot's
/// parameters for the places that list them.
struct LinkParameters {
  std::vector<ex> dynamic, inertia, kinematic;
};

struct RegressorCase {
  io::CaseCommon common;
  model::Robot robot;                          // empty when the case gives a model or a DH table
  std::optional<model::DHRobot> dh;            // "robot": {"dh": [...]}
  std::optional<problems::GivenModel> given;   // "model" instead of "robot"
  Friction friction;
  std::optional<std::vector<core::symbol>> known;  // "known" (default: lengths, offsets, gravity)
  std::optional<std::vector<ex>> qddot;
  bool reference = false;                      // Slotine-Li: M qdd_r + S qdot_r + g
  std::optional<Motion> motion;
  Terms terms = Terms::All;
  int dof() const { return given ? given->M.rows : dh ? dh->dof() : robot.dof(); }
};

struct RegressorOptions {
  bool steps = false;  // tau, the candidate monomials, the grouping, then Y and a
};

/// Link by link (planar joints, DH rows; the payload as one more link), then the gravity symbols as the
/// kinematic part of a last entry. Empty for a given model.
std::vector<LinkParameters> linkParameters(const RegressorCase& c);

/// "known": an array of parameter names (no joint variable), for the kinds that split known parameters off.
std::vector<core::symbol> readKnown(const io::Node& node);

/// The fields of a case (the reader checks them; the JSON Schema is generated from them).
const io::Table& caseTable();
RegressorCase readRegressorCase(const io::Node& root);
problems::Solution solveRegressor(const RegressorCase& c, const RegressorOptions& opt);

/// The `regressor` kind (registry entry).
problems::Kind& kind();

}  // namespace robosolve::regressor
