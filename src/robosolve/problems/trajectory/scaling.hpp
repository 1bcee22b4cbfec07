#pragma once
// Uniform time scaling q_k(t') = q(t'/k) under torque, velocity and acceleration bounds (section 4):
//   tau_k(k t) = A(t) s^2 + B(t) s + D(t),  s = 1/k,
// per instant and bound the first exit s_i(t) (smallest s > 0 leaving the bound), s* = min over t and
// bounds, k = 1/s*. Also the maxima along a (scaled) motion and the scaling from isolated samples.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/problems/trajectory/evaluate.hpp"

namespace robosolve::trajectory {

enum class BoundKind { TauMax = 0, TauMin = 1, QdotMax = 2, QddotMax = 3 };
const char* boundName(BoundKind b);

/// Numeric bounds per joint (nullopt: none). tauMin is already -tauMax where defaulted.
struct Bounds {
  std::vector<std::optional<double>> tauMax, tauMin, qdotMax, qddotMax;
  bool hasTorque(int i) const { return tauMax[i].has_value() || tauMin[i].has_value(); }
  bool hasAny(int i) const { return hasTorque(i) || qdotMax[i] || qddotMax[i]; }
};

/// The smallest s > 0 at which A s^2 + B s + D leaves (-inf, hi] (0 when D > hi, or D = hi moving out;
/// +inf when it never leaves).
double firstExitAbove(double A, double B, double D, double hi);

/// The exit s of one bound at one state (+inf when the bound is absent or never reached).
double exitOf(const State& st, int joint, BoundKind b, const Bounds& bounds);

/// max_t abs(f(t)) over the motion: the value, the instant (earliest on ties), the signed value.
struct MaxAbs {
  double value = 0, t = 0, signedValue = 0;
  int seg = 0;
};
/// `f(state)` per joint; `s` scales as in tauScaled. kind: 0 tau, 1 qdot, 2 qddot.
std::vector<MaxAbs> maxAbsAlong(const MotionEvaluator& ev, int kind, double s = 1.0);

struct CriticalInstant {
  double t = 0;
  int seg = 0, joint = 0;
  BoundKind bound = BoundKind::TauMax;
  Eigen::VectorXd staticTorque;  // D(t), one entry per joint, when infeasible
};

struct ScalingResult {
  std::vector<std::optional<double>> kJoint;  // nullopt: no bound; +inf: unbounded
  double k = 0;                                // +inf: no k works
  bool feasible = false, feasibleByScaling = true;
  std::vector<CriticalInstant> critical;
};

ScalingResult uniformScaling(const MotionEvaluator& ev, const Bounds& bounds);

/// Section 5: samples (q, tau) with the gravity torque g(q) of each; only the torque bounds.
struct SamplePoint {
  Eigen::VectorXd g;
  std::vector<std::optional<double>> tau;
};
struct SampleCritical {
  int index = 0, joint = 0;
  BoundKind bound = BoundKind::TauMax;
};
struct SampleScaling {
  std::vector<std::optional<double>> kJoint;
  double k = 0;
  bool feasible = false, feasibleByScaling = true;
  std::vector<SampleCritical> critical;
};
SampleScaling sampleScaling(const std::vector<SamplePoint>& points, const Bounds& bounds);

}  // namespace robosolve::trajectory
