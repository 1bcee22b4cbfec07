#pragma once
// Numbers along the motion, without the CAS: the model terms M(q), c(q, qdot), g(q) and each segment's
// q(t), qdot(t), qddot(t) compiled once, and the inverse dynamics split as the time scaling needs it:
//   tau = A + B + D,   A = M qddot + c,   B = Fv qdot,   D = g + Fc sign(qdot)
// plus the sampled search of section 4 (GRID + 1 instants per segment, Brent refinement of every grid
// local minimum close to the smallest one).
#include <functional>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/compiled.hpp"
#include "robosolve/problems/trajectory/motion.hpp"

namespace robosolve::trajectory {

/// M (row-major), c and g as expressions in q1..qn, dq1..dqn and the case's symbols.
struct SymbolicModel {
  int n = 0;
  std::vector<ex> M, c, g;
};

/// Fv_i qdot_i + Fc_i sign(qdot_i).
struct Friction {
  std::vector<ex> viscous, coulomb;
};

struct NumericModel {
  int n = 0;
  std::vector<core::CompiledExpr> M, c, g;  // variables q1..qn, dq1..dqn
  /// nullopt when some symbol has no value.
  static std::optional<NumericModel> compile(const SymbolicModel& m, const core::Values& values);
  void eval(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::MatrixXd& Mq, Eigen::VectorXd& cq,
            Eigen::VectorXd& gq) const;
};

/// The motion and the torque split at one instant.
struct State {
  Eigen::VectorXd q, qdot, qddot, A, B, D;
  Eigen::VectorXd tau() const { return A + B + D; }
  /// The motion slowed by k (s = 1/k) at its instant k t: qdot s, qddot s^2, A s^2 + B s + D.
  Eigen::VectorXd tauScaled(double s) const { return A * s * s + B * s + D; }
};

struct NumericSegment {
  double a = 0, b = 0;
  std::vector<core::CompiledExpr> q, qdot, qddot;  // variable t
  /// sign of qdot_i on the segment: -1, 0, +1, or 2 when it changes inside (then taken pointwise).
  std::vector<int> coulombSign;
};

class MotionEvaluator {
 public:
  /// nullopt when some symbol has no value (or a switching instant is not a number).
  static std::optional<MotionEvaluator> make(const Motion& m, const SymbolicModel& model,
                                             const std::optional<Friction>& f, const core::Values& values);
  int dof() const { return model_.n; }
  double T() const { return T_; }
  const std::vector<NumericSegment>& segments() const { return segs_; }
  /// The state on segment `seg` at t (one-sided at the segment's ends).
  State at(int seg, double t) const;
  void at(int seg, double t, State& out) const;
  /// The segment holding t: at a switching instant the one starting there, at T the last one.
  int segmentOf(double t) const;

 private:
  void checkFinite() const;
  NumericModel model_;
  std::vector<NumericSegment> segs_;
  Eigen::VectorXd Fv_, Fc_;
  double T_ = 0;
  mutable Eigen::MatrixXd Mq_;
  mutable Eigen::VectorXd cq_, gq_;
};

/// One extremum found by the search.
struct Extremum {
  int seg = 0;
  double t = 0, value = 0;
};

/// The grid of one segment: GRID + 1 equally spaced instants including both ends.
std::vector<double> gridInstants(double a, double b, int grid);

/// Minimizes f over [0, T] given its grid values (per segment, at gridInstants): refines every grid
/// local minimum within 1e-3 (relative) of the grid minimum by Brent on its two neighbouring intervals.
/// Returns every result within `tie` (relative) of the smallest, plateaus collapsed to their earliest
/// instant, sorted by time. f(seg, t) may return +infinity.
std::vector<Extremum> minimizeSampled(const std::vector<NumericSegment>& segs,
                                      const std::vector<std::vector<double>>& gridValues,
                                      const std::function<double(int, double)>& f, double tie = 1e-9);

constexpr int kGrid = 2000;

}  // namespace robosolve::trajectory
