#pragma once
// What the kinds taskspace and collision share: the case's robot and/or model (the model gives the dynamics,
// the robot the geometry of points), and a point of the chain with its differential kinematics:
//   planar chain {"link": k, "at": s}: p = p_k + ((q_k if P) + s) u(phi_k), s = l_k by default (the tip);
//     "angle": true appends phi_k; "axis": "x" | "y" keeps one row;
//   DH table {"link": k, "at": [x, y, z]}: p = 0T_k (at, 1), the origin of frame k by default; "axis" x, y or z;
//   without a robot {"p": [expressions in q]};
//   J = dp/dq,  J_dot = sum_k dJ/dq_k dq_k.
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/fields.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/model/numeric_model.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/given_model.hpp"

namespace robosolve::cartesian {

using core::ex;

/// The case's "robot" (a planar chain or a DH table) and/or "model"; the dynamic model of whichever gives the dynamics.
struct Source {
  std::optional<model::Robot> robot;           // the geometry of points; the dynamics too without a model
  std::optional<model::DHRobot> dh;            // or a DH table
  std::optional<model::DHKinematics> dhKin;    // its A_i and 0T_i
  std::optional<problems::GivenModel> given;   // M and g as expressions
  model::DynamicModel model;                   // M, c, S, g
  std::vector<bool> prismatic;
  int dof() const { return static_cast<int>(prismatic.size()); }
  /// Coordinates of a point and of a force: 3 for a DH table, else 2.
  int dimensions() const { return dh ? 3 : 2; }
  bool hasGeometry() const { return robot || dh; }
  problems::Presenter presenter() const;
};
/// Reads "robot" and/or "model" (both: the model's joints must be the robot's). Every mass is needed when the robot
/// gives the dynamics. `kind` names the kind in the joint-count message of a symbolic DH model.
Source readSource(const io::Node& root, const io::CaseCommon& common, const std::string& kind);
/// The CAS-free plant of the source with these values: the robot's own numeric dynamics (planar chain, DH table), or
/// the model's M, c, g compiled; null when a parameter has no number.
std::unique_ptr<model::NumericModel> numericPlant(const Source& s, const core::Values& values);

struct PointSpec {
  int link = 0;                   // 0-based
  std::optional<ex> at;           // distance along the link from its joint (absent: its length)
  std::optional<model::Vector3> inFrame;  // DH: coordinates in frame link + 1 (absent: its origin)
  bool angle = false;             // append phi_link
  std::optional<int> axis;        // 0 = x, 1 = y: one row
  std::vector<core::TrigPoly> p;  // given as expressions (no robot)
  bool given = false;
};

/// The fields of a point; `withRows`: "angle" and "axis" (a task point) besides link, at and p.
const io::Table& pointTable();
/// Reads a point object (`withRows`: angle and axis allowed; `ownFields`: the object has only the point's fields,
/// else its caller checked them). Link numbers 1..n.
PointSpec readPoint(const io::Node& node, const Source& s, bool withRows, bool ownFields = true);
/// `count` entries of a task-space or per-joint list (one scalar for all where `oneForAll`), none a joint variable;
/// "expected 2 entries (one per task row), got 3" otherwise (`what` says what the entries are).
std::vector<ex> readEntries(const io::Node& node, int count, bool oneForAll, const char* what);
/// Constants (no q) as trigonometric polynomials in n angles.
std::vector<core::TrigPoly> constants(const std::vector<ex>& v, int n);

/// The joints note: "2 joints (RR), coordinates q (...)", "3 joints (RRR), DH table: ...", "model given as expressions".
void addSourceNotes(io::Report& rep, const Source& s);
/// The rows of the point's p and J.
int rowsOf(const PointSpec& p, const Source& s);
/// The tip of the last link (a robot is needed: InputError naming `path` otherwise).
PointSpec lastTip(const Source& s, const std::string& path);
/// "the tip of link 2", "the point at s = 0.5 of link 1 and phi_1", "the given point p(q)".
std::string describePoint(const PointSpec& p);

struct PointKinematics {
  std::vector<ex> p;         // rows in exam form (the angle row phi_k = a . q + offset)
  core::TrigMatrix J, Jdot;  // m x n, J_dot in q and dq
  int rows() const { return J.rows; }
};
PointKinematics pointKinematics(const PointSpec& spec, const Source& s);

/// p with every rate dq_k set to 0 (a state at rest).
core::TrigPoly atRest(const core::TrigPoly& p, int n);
/// Whether p depends on no joint variable (no angle, no rate, no prismatic position in a coefficient).
bool isConstantInQ(const core::TrigPoly& p, const std::vector<bool>& prismatic);

}  // namespace robosolve::cartesian

namespace robosolve::cartesian {

/// A result as a formula (`shown`, key `key` in "symbolic") and at the case's state: numbers (key `key` in
/// "numeric") when every entry evaluates, else, with q given, the formula at the state (`key`_at_state).
void addResult(io::Report& rep, const std::string& section, const std::string& key, const std::string& label,
               const io::Value& shown, const problems::Evaluator& ev, const std::string& note = "");
/// With q given and some entry of `shown` not a number at the state: the formula at the state, `key`_at_state.
void addFormulaAtState(io::Report& rep, const std::string& section, const std::string& key, const std::string& label,
                       const io::Value& shown, const problems::Evaluator& ev);
/// The entries of `shown` as numbers at the case's state (nullopt when one does not evaluate, or divides by 0 there).
std::optional<io::Value> numbersAt(const io::Value& shown, const problems::Evaluator& ev);

/// A number a simulation needs: InputError naming `path` when `e` is not a finite number with the case's values.
double simulationNumber(const ex& e, const problems::Evaluator& ev, const std::string& path);
/// The same entry by entry (paths `path`[i]).
Eigen::VectorXd simulationVector(const std::vector<ex>& v, const problems::Evaluator& ev, const std::string& path);

/// Every number of the report is a finite double: NumberOverflowError (which names the case's largest number)
/// otherwise. A result of these kinds is never "none".
void requireFiniteNumbers(const io::Report& rep);

/// num / den, without "/1".
ex ratio(const ex& num, const ex& den);

/// The roots of s^2 + kd s + kp per axis as [re, im] rows, ascending; the "yes"/"no" of kd^2 < 4 kp and the damping
/// ratio kd / (2 sqrt(kp)): the prescribed error dynamics e_dd + K_D e_d + K_P e = 0, axis by axis.
void addErrorDynamics(io::Report& rep, const std::string& section, const std::vector<double>& kp, const std::vector<double>& kd);

}  // namespace robosolve::cartesian
