#pragma once
// The joint motion of a `trajectory` case: per joint an expression q_i(t) or a profile (cubic, quintic,
// bang-bang, trapezoidal) made of smooth phases, and the segments of [0, T] on which every q_i(t) is
// one smooth expression (the switching instants of all joints, sorted and merged within 1e-12 T).
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/expr.hpp"
#include "robosolve/io/case.hpp"

namespace robosolve::trajectory {

using core::ex;

/// The time variable t of motion expressions.
const core::symbol& timeSymbol();

/// q(t) on [from, to] (absolute instants).
struct Phase {
  ex from, to, q;
};

/// One joint: its phases, then held at `hold` after the last one.
struct JointMotion {
  std::string profile;  // "expression", "cubic", ...
  std::vector<Phase> phases;
  ex hold;
  ex duration;  // the profile's own T
};

/// A piece of [0, T] on which each q_i(t) is one expression. `a`, `b`: the ends as numbers (when known).
struct Segment {
  ex from, to;
  double a = 0, b = 0;
  std::vector<ex> q;
};

struct Motion {
  ex T;
  std::vector<JointMotion> joints;
  std::vector<Segment> segments;
  bool numericInstants = true;  // false: one symbolic segment [0, T]
};

/// The profile phases (q_i + Delta (3 s^2 - 2 s^3), ...), starting at t = 0.
JointMotion cubicProfile(const ex& qi, const ex& qf, const ex& T);
JointMotion quinticProfile(const ex& qi, const ex& qf, const ex& T);
JointMotion bangBangProfile(const ex& qi, const ex& qf, const ex& T, const ex& tSwitch);
/// Trapezoidal velocity with acceleration time Ts (no coast when Ts = T/2).
JointMotion trapezoidalProfile(const ex& qi, const ex& qf, const ex& T, const ex& Ts, bool coast);
/// Acceleration a1 on [0, t1], coast, deceleration on [t2, T] (the minimum-time profile; a1 t1 = v).
JointMotion bangCoastBang(const ex& qi, const ex& qf, const ex& T, const ex& t1, const ex& t2, const ex& v,
                          bool coast);

/// Reads "trajectory": {"T", "joints"} for n joints, with the case's values for the numeric checks.
/// The fields of "trajectory" and of a profile object of its "joints".
const io::Table& motionTable();
Motion readMotion(const io::Node& node, int n, const core::Values& values);

/// Sorts and merges the switching instants into segments (throws InputError at `where` when they need
/// values to be ordered, unless every joint is one phase of the same duration).
void buildSegments(Motion& m, const core::Values& values, const std::string& where);

}  // namespace robosolve::trajectory
