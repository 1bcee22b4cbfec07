#pragma once
// `inertia`: M(q) of a planar chain or a DH robot (inertia/spatial.hpp), kinetic energy per link, the DH <-> absolute change of
// coordinates, and (with dynamics) c(q, qdot), S(q, qdot) and g(q), and other factorizations of c.
#include <optional>
#include <string>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/given_model.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::inertia {

/// A model written as expressions in q1..qn instead of a robot (problems/given_model.hpp).
using GivenModel = problems::GivenModel;

struct InertiaCase {
  io::CaseCommon common;
  model::Robot robot;               // empty when the case gives a model or a DH table
  std::optional<model::DHRobot> dh;  // "robot": {"dh": [...]}
  std::optional<std::vector<core::ex>> qddot;  // tau = M qddot + c + g at (q, qdot, qddot)
  std::optional<GivenModel> given;  // "model" instead of "robot"
  bool dynamics = false;
  bool factorizations = false;  // "factorizations": true
  bool equilibria = false;      // "equilibria": true
};

struct InertiaOptions {
  bool dynamics = false;  // also c, S, g (or the case's "dynamics": true)
  bool steps = false;     // the derivation: p_ci, v_ci, omega_i, T_i per link
  std::string plot;       // an SVG file: the robot drawn at q
  bool factorizations = false;  // also the other factorizations of c = S qdot (implies dynamics)
  bool equilibria = false;      // also where g(q) = 0 (implies dynamics)
};

/// With c, S, g: --dynamics, --factorizations, --equilibria, or the case's "dynamics", "factorizations", "equilibria" or "qddot".
bool wantsDynamics(const InertiaCase& c, const InertiaOptions& opt);
bool wantsFactorizations(const InertiaCase& c, const InertiaOptions& opt);
bool wantsEquilibria(const InertiaCase& c, const InertiaOptions& opt);

/// The fields of a case (the reader checks them; the JSON Schema is generated from them).
const io::Table& caseTable();
InertiaCase readInertiaCase(const io::Node& root);
problems::Solution solveInertia(const InertiaCase& c, const InertiaOptions& opt);

/// The `inertia` kind (registry entry).
problems::Kind& kind();

}  // namespace robosolve::inertia
