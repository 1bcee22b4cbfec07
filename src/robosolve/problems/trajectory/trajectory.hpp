#pragma once
// `trajectory`: the torque along a joint motion (inverse dynamics per segment, max |tau|, tau at
// instants), uniform time scaling under torque / velocity / acceleration bounds, scaling from sampled
// (q, tau) data, and the rest-to-rest minimum time of one joint (docs/trajectory.md).
#include <optional>
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/given_model.hpp"
#include "robosolve/problems/kind.hpp"
#include "robosolve/problems/trajectory/minimum_time.hpp"
#include "robosolve/problems/trajectory/motion.hpp"

namespace robosolve::trajectory {

/// "samples": isolated configurations with the torque measured there.
struct SamplesSpec {
  std::optional<ex> T;
  struct Point {
    std::vector<ex> q;
    std::vector<std::optional<ex>> tau;
    std::optional<ex> t;
  };
  std::vector<Point> points;
};

struct TrajectoryCase {
  io::CaseCommon common;
  std::string source;
  model::Robot robot;                        // a planar chain; empty with a DH table or a given model
  std::optional<model::DHRobot> dh;          // a DH table
  std::optional<problems::GivenModel> given;  // "model" instead of "robot"
  std::optional<Friction> friction;
  std::optional<Motion> trajectory;
  std::vector<ex> at;
  std::optional<SymbolicBounds> bounds;
  std::optional<SamplesSpec> samples;
  std::optional<MinimumTimeSpec> minimumTime;
  int dof() const { return given ? given->M.rows : dh ? dh->dof() : robot.dof(); }
  std::vector<bool> prismatic() const;
};

struct TrajectoryOptions {
  bool steps = false;  // q', q'' per segment, the scaling formulas
  std::string plot;    // SVG: q, qdot, tau (original and scaled) with the bounds
  std::string csv;     // CSV: t, q, qdot, qddot, tau (original and scaled)
};

/// The fields of a case (the reader checks them; the JSON Schema is generated from them).
const io::Table& caseTable();
TrajectoryCase readTrajectoryCase(const io::Node& root);
problems::Solution solveTrajectory(const TrajectoryCase& c, const TrajectoryOptions& opt);

/// The symbolic model terms M, c, g of the case (robot or given model) as expressions.
SymbolicModel symbolicModel(const TrajectoryCase& c);

/// The `trajectory` kind (registry entry).
problems::Kind& kind();

}  // namespace robosolve::trajectory
