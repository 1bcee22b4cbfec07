#pragma once
// `pdgain`: regulation by PD + gravity compensation, tau = K_P (qd - q) - K_D qdot + g(qd).
// U(q), g(q) = (dU/dq)^T, the feedforward g(qd), dg/dq, alpha >= max_q ||dg/dq||_2 (symbolic: exact or a
// closed-form bound; numeric: the certified global maximum over the revolute angles), the per-joint
// conditions K_P,i > alpha (K_P,i > 0 for joints whose row and column of dg/dq vanish), a check of given
// gains, and (with --simulate) the closed loop on the robot's own numeric dynamics.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/kind.hpp"
#include "robosolve/problems/pdgain/alpha.hpp"

namespace robosolve::pdgain {

using core::ex;

struct PdgainCase {
  io::CaseCommon common;
  model::Robot robot;                       // empty with a DH table
  std::optional<model::DHRobot> dh;         // "robot": {"dh": [...]}: alpha numeric only (docs/spatial.md)
  std::optional<std::vector<ex>> qd;        // desired configuration (absent: symbols qd1..qdn)
  std::map<int, std::array<ex, 2>> limits;  // prismatic joint (0-based) -> [lo, hi]
  std::optional<std::vector<ex>> kp, kd;    // diagonals of K_P, K_D
  bool kpScalar = false, kdScalar = false;  // given as one number for every joint
  std::optional<std::vector<ex>> q0, qdot0; // simulation start
  std::optional<double> duration;           // simulated time [s]
  bool equilibria = false;                  // "equilibria": true
  std::string path;                         // JSON path of the case root ("" or "[2]")
  int dof() const { return dh ? dh->dof() : robot.dof(); }
  std::vector<bool> prismatic() const;
};

struct PdgainOptions {
  bool steps = false;     // the derivation in the exam's order (U_i, U, g, g(qd), dg/dq, alpha, conditions)
  bool simulate = false;  // closed loop from q0 (also implied by plot or csv)
  bool equilibria = false;  // also where g(q) = 0
  std::string plot;       // SVG of q(t) against qd
  std::string csv;        // t, q(t), qdot(t)
  AlphaOptions alpha;     // the numeric maximisation
};

/// The fields of a case (the reader checks them; the JSON Schema is generated from them).
const io::Table& caseTable();
PdgainCase readPdgainCase(const io::Node& root);
problems::Solution solvePdgain(const PdgainCase& c, const PdgainOptions& opt);

/// The `pdgain` kind (registry entry).
problems::Kind& kind();

}  // namespace robosolve::pdgain
