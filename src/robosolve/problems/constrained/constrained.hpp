#pragma once
// `constrained`: reduced dynamics and control of a robot under holonomic constraints h(q) = 0 (the exam's
// Exercise 4): c, g, A = dh/dq, a completion D, [A; D]^-1 = [E F] with det [A; D] factored out, Adot, Ddot,
// v = D qdot and its meaning, the reduced inertia F^T M F, the control law
//   tau = M (F vdot_d - (E Adot + F Ddot) qdot) + c + g - A^T lambda_d,
// a quintic (cyclic) motion of one coordinate with its command vdot_d(t), the motion's min |det [A; D]|,
// and the closed loop simulated on the numeric model (reaction force, tracking, constraint drift).
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "robosolve/core/error.hpp"
#include "robosolve/core/trig.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/problems/given_model.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::constrained {

using core::ex;

/// One constraint: an expression h(q) = 0, or a point on a line ("link", "axis", "value", "at").
/// A point of a link: on a planar chain at a distance along the link, on a DH table at coordinates in the
/// link's frame; the default is the link's tip (the origin of frame k of a DH table).
struct LinkPointSpec {
  std::optional<ex> along;                   // planar
  std::optional<model::Vector3> inFrame;     // DH
};

struct ConstraintSpec {
  std::string path;
  std::optional<core::TrigPoly> h;  // given as an expression
  int link = -1;                     // geometric: 0-based link ...
  int axis = 0;                      // ... 0 = x, 1 = y, 2 = z (DH)
  ex value = 0;
  LinkPointSpec at;
};

struct TrajectorySpec {
  std::string path;
  bool cycle = true;            // "quintic-cycle" (period) or "quintic" (duration)
  int axis = 1;                 // 0 = x, 1 = y, 2 = z (DH) of a point ...
  int joint = -1;               // ... or q_<joint+1>
  bool alongV = false;          // ... or "v": the coordinate s whose rate is v = D qdot (a given completion of one row)
  std::optional<int> link;      // the tracked point: the tip of this link (0-based)
  ex from = 0, to = 0, time = 1;  // time: the period or the duration
};

struct SimulateSpec {
  std::optional<ex> duration, dt;
  std::vector<std::pair<std::string, ex>> values;  // extra values for the simulation only
  std::optional<std::vector<ex>> q0;
  std::string path;
};

struct ConstrainedCase {
  io::CaseCommon common;
  int dof = 0;
  std::vector<bool> prismatic;
  std::optional<model::Robot> robot;         // geometry (and dynamics when there is no model): a planar chain ...
  std::optional<model::DHRobot> dh;          // ... or a DH table
  std::optional<model::DHKinematics> dhKin;  // its A_i and 0T_i, computed once when it is read
  std::optional<problems::GivenModel> given;  // dynamics as expressions
  std::vector<ConstraintSpec> constraints;
  std::optional<core::TrigMatrix> D;          // "completion": {"D"}
  std::optional<TrajectorySpec> trajectory;
  std::vector<ex> lambdaD;                    // one per constraint (default 0)
  std::optional<std::vector<ex>> u;           // the joint input for lambda and vdot at (q, qdot)
  std::optional<std::vector<ex>> kv;          // velocity feedback K_v, (n-k) x (n-k) row-major ("kv")
  std::optional<std::vector<ex>> kf;          // force feedback K_f, k x k row-major ("kf")
  std::optional<SimulateSpec> simulate;
};

struct ConstrainedOptions {
  bool steps = false;
  bool simulate = false;  // simulate even without "simulate" in the case (also implied by --plot, --csv)
  std::string plot, csv;
};

/// The fields of a case (the reader checks them; the JSON Schema is generated from them).
const io::Table& caseTable();
ConstrainedCase readConstrainedCase(const io::Node& root);
/// A simulation of a trajectory along "v": refused (the motion needs the tracked coordinate as a function of q).
InputError alongVSimulationError(const TrajectorySpec& t);
problems::Solution solveConstrained(const ConstrainedCase& c, const ConstrainedOptions& opt);

/// The `constrained` kind (registry entry).
problems::Kind& kind();

}  // namespace robosolve::constrained
