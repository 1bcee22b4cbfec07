#pragma once
// Null-space methods for one (stacked) task J x = t - h, shared by the velocity level (`tasks` with
// "redundancy": x = qdot, t = v, h = 0) and the acceleration level (`acceleration`: x = qddot, t = a,
// h = J_dot qdot). Pure numerics: data in, data out, no case file. See docs/redundancy.md.
#include <optional>
#include <vector>

#include <Eigen/Core>

namespace robosolve::tasks {

/// Joint bounds lo <= x <= hi (-inf / +inf: no bound).
struct Bounds {
  Eigen::VectorXd lo, hi;
};

/// The feasibility tolerance eps = 1e-9 max(1, max finite |bound|): a joint exactly at a bound is feasible.
double boundsEpsilon(const Bounds& b);

/// lo - eps <= x <= hi + eps componentwise.
bool withinBounds(const Eigen::VectorXd& x, const Bounds& b, double eps);

/// Projected gradient (Liegeois) with a weighted, damped task term:
///   x_task = J_W#(damped) b,  J_W# = W^-1/2 (J W^-1/2)#   (damped: the truncated damped inverse of J W^-1/2)
///   P      = I - J_W# J       (exact, never damped; W P symmetric)
///   x_null = P x0,  x = x_task + x_null  (= x0 + J_W# (b - J x0) undamped)
/// Undamped, x minimizes |x - x0|_W^2 subject to J x = b (least squares when b is not in range J).
struct ProjectedGradient {
  Eigen::VectorXd x, xTask, xNull;
  Eigen::MatrixXd P;
  int rank = 0;  // rank of J W^-1/2
};
ProjectedGradient projectedGradient(const Eigen::MatrixXd& J, const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
                                    const std::optional<Eigen::MatrixXd>& W, double damping, double tol);

/// Task scaling: the largest s in [0, 1] with lo <= s x_task + x_null <= hi (1 when s = 1 is feasible).
/// Per joint with x_task,i != 0 (|x_task,i| > 1e-12 max|x_task|) s lies between (lo_i - x_null,i)/x_task,i and
/// (hi_i - x_null,i)/x_task,i; the other joints need lo_i <= x_null,i <= hi_i. No feasible s: scale 0, infeasible.
struct TaskScaling {
  double scale = 1;
  bool feasible = true;
};
TaskScaling taskScaling(const Eigen::VectorXd& xTask, const Eigen::VectorXd& xNull, const Bounds& b, double eps);

/// Reduced gradient (De Luca & Oriolo) with the split J = [J_a J_b] (a: m joints, b: the others ascending):
///   F = [-J_a^-1 J_b; I],  x_b = F^T (x0_a; x0_b),  x_a = J_a^-1 (v - J_b x_b)
/// x is returned in the original joint order; x_task = J_a^-1 v on a (0 on b), x_null = F x_b (in ker J).
struct ReducedGradient {
  std::vector<int> a, b;  // 0-based joints
  double detJa = 0;
  Eigen::MatrixXd F;      // n x (n - m), rows in (a, b) order
  Eigen::VectorXd x, xTask, xNull, xb;
};
/// The m-column subset with the largest |det J_a| (ties: the first in lexicographic order).
std::vector<int> automaticSplit(const Eigen::MatrixXd& J);
/// J_a must be invertible (the caller checks its smallest singular value).
ReducedGradient reducedGradient(const Eigen::MatrixXd& J, const Eigen::VectorXd& v, const Eigen::VectorXd& x0,
                                const std::vector<int>& a);
/// The joints not in a, ascending.
std::vector<int> complementOf(const std::vector<int>& a, int n);
/// (v_a; v_b) in split order.
Eigen::VectorXd splitOrder(const Eigen::VectorXd& v, const std::vector<int>& a, const std::vector<int>& b);

/// Saturation in the Null Space (Flacco, De Luca, Khatib) for J x = s t - h, lo <= x <= hi:
///   W = I, xN = 0, s* = 0; repeat: x = xN + (J W)# (t - h - J xN); feasible -> done (s = 1);
///   a = (J W)# t, b = x - a; (s, j) = scaling factor; keep the best (s*, W*, xN*); saturate the most
///   critical joint j (or the most violated one when j is within its bounds); when rank(J W) < rank(J):
///   x = xN* + (J W*)# (s* t - h - J xN*), scale s*.
struct SnsIteration {
  Eigen::VectorXd x;  // the candidate of this iteration
  double factor = 0;  // its scaling factor
  int saturated = -1; // the joint saturated next (0-based), -1 when it returned
};
struct SnsResult {
  Eigen::VectorXd x;
  double scale = 1;
  bool feasible = true;
  std::vector<int> saturated;  // 0-based, ascending, the joints saturated in x
  std::vector<SnsIteration> iterations;
};
SnsResult saturationInNullSpace(const Eigen::MatrixXd& J, const Eigen::VectorXd& t, const Eigen::VectorXd& h,
                                const Bounds& b, double tol);

/// SNS scaling factor of x = s a + b over the active joints: S_i = sorted((lo_i - b_i)/a_i, (hi_i - b_i)/a_i),
/// smax = min Smax_i (j = argmin), smin = max Smin_i; 0 if smin > smax, smax < 0 or smin > 1, else min(1, smax).
struct ScalingFactor {
  double factor = 0;
  int critical = -1;     // j, -1 when no active joint has a_i != 0
  bool feasible = true;  // some s in [0, 1] satisfies every bound
};
ScalingFactor scalingFactor(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Bounds& bounds,
                            const std::vector<bool>& active);

}  // namespace robosolve::tasks
