#include "robosolve/problems/task_space/redundancy.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <Eigen/LU>

#include "robosolve/core/linalg.hpp"

namespace robosolve::tasks {

double boundsEpsilon(const Bounds& b) {
  double m = 1;
  for (Eigen::Index i = 0; i < b.lo.size(); ++i) {
    if (std::isfinite(b.lo[i])) m = std::max(m, std::fabs(b.lo[i]));
    if (std::isfinite(b.hi[i])) m = std::max(m, std::fabs(b.hi[i]));
  }
  return 1e-9 * m;
}

bool withinBounds(const Eigen::VectorXd& x, const Bounds& b, double eps) {
  for (Eigen::Index i = 0; i < x.size(); ++i)
    if (!(x[i] >= b.lo[i] - eps && x[i] <= b.hi[i] + eps)) return false;
  return true;
}

ProjectedGradient projectedGradient(const Eigen::MatrixXd& J, const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
                                    const std::optional<Eigen::MatrixXd>& W, double damping, double tol) {
  const Eigen::Index n = J.cols();
  const Eigen::MatrixXd Wih = W ? core::inverseSquareRoot(*W) : Eigen::MatrixXd::Identity(n, n);
  const Eigen::MatrixXd JW = J * Wih;
  const core::Pinv exact = core::pseudoInverse(JW, tol);
  const Eigen::MatrixXd JWpinv = Wih * exact.pinv;  // J_W#
  const Eigen::MatrixXd taskInv =
      damping > 0 ? Eigen::MatrixXd(Wih * core::truncatedDampedPseudoInverse(JW, damping, tol).pinv) : JWpinv;
  ProjectedGradient out;
  out.rank = exact.rank;
  out.P = Eigen::MatrixXd::Identity(n, n) - JWpinv * J;
  out.xTask = taskInv * b;
  out.xNull = out.P * x0;
  out.x = out.xTask + out.xNull;
  return out;
}

ScalingFactor scalingFactor(const Eigen::VectorXd& a, const Eigen::VectorXd& b, const Bounds& bounds,
                            const std::vector<bool>& active) {
  ScalingFactor out;
  double amax = 0;
  for (Eigen::Index i = 0; i < a.size(); ++i)
    if (active[static_cast<std::size_t>(i)]) amax = std::max(amax, std::fabs(a[i]));
  const double eps = boundsEpsilon(bounds);
  double smax = std::numeric_limits<double>::infinity(), smin = -smax;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    if (!active[static_cast<std::size_t>(i)]) continue;
    if (!(std::fabs(a[i]) > 1e-12 * amax) || amax == 0) {
      if (b[i] < bounds.lo[i] - eps || b[i] > bounds.hi[i] + eps) return {0, -1, false};
      continue;
    }
    double s1 = (bounds.lo[i] - b[i]) / a[i], s2 = (bounds.hi[i] - b[i]) / a[i];
    if (s1 > s2) std::swap(s1, s2);
    if (s2 < smax) smax = s2, out.critical = static_cast<int>(i);
    smin = std::max(smin, s1);
  }
  if (smin > smax || smax < 0 || smin > 1) return {0, out.critical, false};
  out.factor = std::min(1.0, smax);
  return out;
}

TaskScaling taskScaling(const Eigen::VectorXd& xTask, const Eigen::VectorXd& xNull, const Bounds& b, double eps) {
  if (withinBounds(xTask + xNull, b, eps)) return {1, true};
  const ScalingFactor f = scalingFactor(xTask, xNull, b, std::vector<bool>(static_cast<std::size_t>(xTask.size()), true));
  if (!f.feasible) return {0, false};
  return {std::max(0.0, f.factor), true};
}

std::vector<int> complementOf(const std::vector<int>& a, int n) {
  std::vector<int> b;
  for (int j = 0; j < n; ++j)
    if (std::find(a.begin(), a.end(), j) == a.end()) b.push_back(j);
  return b;
}

Eigen::VectorXd splitOrder(const Eigen::VectorXd& v, const std::vector<int>& a, const std::vector<int>& b) {
  Eigen::VectorXd out(v.size());
  Eigen::Index k = 0;
  for (int j : a) out[k++] = v[j];
  for (int j : b) out[k++] = v[j];
  return out;
}

namespace {
Eigen::MatrixXd columns(const Eigen::MatrixXd& J, const std::vector<int>& cols) {
  Eigen::MatrixXd out(J.rows(), static_cast<Eigen::Index>(cols.size()));
  for (std::size_t k = 0; k < cols.size(); ++k) out.col(static_cast<Eigen::Index>(k)) = J.col(cols[k]);
  return out;
}
}  // namespace

std::vector<int> automaticSplit(const Eigen::MatrixXd& J) {
  const int m = static_cast<int>(J.rows()), n = static_cast<int>(J.cols());
  std::vector<int> subset(static_cast<std::size_t>(m)), best;
  for (int k = 0; k < m; ++k) subset[static_cast<std::size_t>(k)] = k;
  double bestDet = -1;
  while (true) {  // subsets in lexicographic order; strict > keeps the first of equal ones
    const double d = std::fabs(columns(J, subset).determinant());
    if (d > bestDet * (1 + 1e-12) + 1e-300) bestDet = d, best = subset;
    int k = m - 1;
    while (k >= 0 && subset[static_cast<std::size_t>(k)] == n - m + k) --k;
    if (k < 0) break;
    ++subset[static_cast<std::size_t>(k)];
    for (int i = k + 1; i < m; ++i) subset[static_cast<std::size_t>(i)] = subset[static_cast<std::size_t>(i - 1)] + 1;
  }
  return best;
}

ReducedGradient reducedGradient(const Eigen::MatrixXd& J, const Eigen::VectorXd& v, const Eigen::VectorXd& x0,
                                const std::vector<int>& a) {
  const int n = static_cast<int>(J.cols()), m = static_cast<int>(J.rows());
  ReducedGradient out;
  out.a = a;
  out.b = complementOf(a, n);
  const Eigen::MatrixXd Ja = columns(J, out.a), Jb = columns(J, out.b);
  const Eigen::PartialPivLU<Eigen::MatrixXd> lu(Ja);
  out.detJa = Ja.determinant();
  out.F.resize(n, n - m);
  out.F.topRows(m) = -lu.solve(Jb);
  out.F.bottomRows(n - m).setIdentity();
  out.xb = out.F.transpose() * splitOrder(x0, out.a, out.b);
  const Eigen::VectorXd xa = lu.solve(v - Jb * out.xb), taskA = lu.solve(v);
  const Eigen::VectorXd nullSplit = out.F * out.xb;
  out.x = Eigen::VectorXd::Zero(n);
  out.xTask = Eigen::VectorXd::Zero(n);
  out.xNull = Eigen::VectorXd::Zero(n);
  for (int k = 0; k < m; ++k) {
    out.x[out.a[static_cast<std::size_t>(k)]] = xa[k];
    out.xTask[out.a[static_cast<std::size_t>(k)]] = taskA[k];
    out.xNull[out.a[static_cast<std::size_t>(k)]] = nullSplit[k];
  }
  for (int k = 0; k < n - m; ++k) {
    out.x[out.b[static_cast<std::size_t>(k)]] = out.xb[k];
    out.xNull[out.b[static_cast<std::size_t>(k)]] = out.xb[k];
  }
  return out;
}

namespace {

/// J W: the columns of the saturated joints zeroed.
Eigen::MatrixXd activeColumns(const Eigen::MatrixXd& J, const std::vector<bool>& active) {
  Eigen::MatrixXd JW = J;
  for (std::size_t j = 0; j < active.size(); ++j)
    if (!active[j]) JW.col(static_cast<Eigen::Index>(j)).setZero();
  return JW;
}

std::vector<int> inactiveJoints(const std::vector<bool>& active) {
  std::vector<int> out;
  for (std::size_t j = 0; j < active.size(); ++j)
    if (!active[j]) out.push_back(static_cast<int>(j));
  return out;
}

}  // namespace

SnsResult saturationInNullSpace(const Eigen::MatrixXd& J, const Eigen::VectorXd& t, const Eigen::VectorXd& h,
                                const Bounds& b, double tol) {
  const Eigen::Index n = J.cols();
  const double eps = boundsEpsilon(b);
  const int r0 = core::numericalRank(J, tol);
  std::vector<bool> active(static_cast<std::size_t>(n), true), bestActive = active;
  Eigen::VectorXd xN = Eigen::VectorXd::Zero(n), bestXN = xN;
  double best = 0;
  SnsResult out;
  auto finish = [&]() {
    const Eigen::MatrixXd JW = activeColumns(J, bestActive);
    out.x = bestXN + core::pseudoInverse(JW, tol).pinv * (best * t - h - J * bestXN);
    out.scale = best;
    out.feasible = best > 0 && withinBounds(out.x, b, eps);
    out.saturated = inactiveJoints(bestActive);
    return out;
  };
  while (true) {
    const Eigen::MatrixXd JW = activeColumns(J, active);
    const Eigen::MatrixXd JWpinv = core::pseudoInverse(JW, tol).pinv;
    const Eigen::VectorXd x = xN + JWpinv * (t - h - J * xN);
    SnsIteration it{x, 1, -1};
    if (withinBounds(x, b, eps)) {
      out.iterations.push_back(it);
      out.x = x;
      out.scale = 1;
      out.feasible = true;
      out.saturated = inactiveJoints(active);
      return out;
    }
    const Eigen::VectorXd a = JWpinv * t, bb = x - a;
    const ScalingFactor f = scalingFactor(a, bb, b, active);
    it.factor = f.factor;
    if (f.factor > best) best = f.factor, bestActive = active, bestXN = xN;
    int j = f.critical;
    auto violation = [&](Eigen::Index i) { return std::max(b.lo[i] - x[i], x[i] - b.hi[i]); };
    if (j < 0 || !(violation(j) > eps)) {
      double worst = -std::numeric_limits<double>::infinity();
      for (Eigen::Index i = 0; i < n; ++i)
        if (active[static_cast<std::size_t>(i)] && violation(i) > worst) worst = violation(i), j = static_cast<int>(i);
    }
    if (j < 0) {  // no active joint left
      out.iterations.push_back(it);
      return finish();
    }
    it.saturated = j;
    out.iterations.push_back(it);
    active[static_cast<std::size_t>(j)] = false;
    xN[j] = x[j] > b.hi[j] ? b.hi[j] : b.lo[j];
    const int rank = core::numericalRank(activeColumns(J, active), tol);
    if (rank < r0 || std::none_of(active.begin(), active.end(), [](bool x) { return x; })) return finish();
  }
}

}  // namespace robosolve::tasks
