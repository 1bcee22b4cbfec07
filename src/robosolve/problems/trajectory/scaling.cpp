#include "robosolve/problems/trajectory/scaling.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

namespace robosolve::trajectory {

namespace {
constexpr double kInf = std::numeric_limits<double>::infinity();

bool tied(double v, double ref, double rel) { return std::fabs(v - ref) <= rel * std::max(std::fabs(ref), 1e-300); }

// the grid states of every segment, computed once
std::vector<std::vector<State>> gridStates(const MotionEvaluator& ev) {
  std::vector<std::vector<State>> out;
  for (int s = 0; s < static_cast<int>(ev.segments().size()); ++s) {
    const auto ts = gridInstants(ev.segments()[s].a, ev.segments()[s].b, kGrid);
    std::vector<State> row(ts.size());
    for (size_t j = 0; j < ts.size(); ++j) ev.at(s, ts[j], row[j]);
    out.push_back(std::move(row));
  }
  return out;
}

template <class F>
std::vector<Extremum> minimizeState(const MotionEvaluator& ev, const std::vector<std::vector<State>>& grid, F fn,
                                    double tie = 1e-9) {
  std::vector<std::vector<double>> values;
  for (const auto& row : grid) {
    std::vector<double> v;
    v.reserve(row.size());
    for (const auto& st : row) v.push_back(fn(st));
    values.push_back(std::move(v));
  }
  State scratch;
  return minimizeSampled(ev.segments(), values, [&](int s, double t) {
    ev.at(s, t, scratch);
    return fn(scratch);
  }, tie);
}
}  // namespace

const char* boundName(BoundKind b) {
  switch (b) {
    case BoundKind::TauMax: return "tau_max";
    case BoundKind::TauMin: return "tau_min";
    case BoundKind::QdotMax: return "qdot_max";
    case BoundKind::QddotMax: return "qddot_max";
  }
  return "";
}

double firstExitAbove(double A, double B, double D, double hi) {
  const double c = D - hi;  // the polynomial A s^2 + B s + c starts at c <= 0
  if (c > 0) return 0;
  if (c == 0 && (B > 0 || (B == 0 && A > 0))) return 0;
  if (A == 0) return B > 0 ? -c / B : kInf;
  const double disc = B * B - 4 * A * c;
  if (disc < 0) return kInf;
  const double q = -0.5 * (B + std::copysign(std::sqrt(disc), B));
  double best = kInf;
  for (double r : {q / A, q != 0 ? c / q : kInf})
    if (r > 0 && r < best) best = r;
  return best;
}

double exitOf(const State& st, int i, BoundKind b, const Bounds& bd) {
  switch (b) {
    case BoundKind::TauMax:
      return bd.tauMax[i] ? firstExitAbove(st.A[i], st.B[i], st.D[i], *bd.tauMax[i]) : kInf;
    case BoundKind::TauMin:
      return bd.tauMin[i] ? firstExitAbove(-st.A[i], -st.B[i], -st.D[i], -*bd.tauMin[i]) : kInf;
    case BoundKind::QdotMax:
      return bd.qdotMax[i] && st.qdot[i] != 0 ? *bd.qdotMax[i] / std::fabs(st.qdot[i]) : kInf;
    case BoundKind::QddotMax:
      return bd.qddotMax[i] && st.qddot[i] != 0 ? std::sqrt(*bd.qddotMax[i] / std::fabs(st.qddot[i])) : kInf;
  }
  return kInf;
}

std::vector<MaxAbs> maxAbsAlong(const MotionEvaluator& ev, int kind, double s) {
  const auto grid = gridStates(ev);
  std::vector<MaxAbs> out;
  for (int i = 0; i < ev.dof(); ++i) {
    auto value = [&](const State& st) {
      return kind == 0 ? st.tauScaled(s)[i] : kind == 1 ? st.qdot[i] * s : st.qddot[i] * s * s;
    };
    auto ext = minimizeState(ev, grid, [&](const State& st) { return -std::fabs(value(st)); });
    MaxAbs m;
    if (!ext.empty()) {
      m.value = -ext.front().value;
      m.t = ext.front().t;
      m.seg = ext.front().seg;
      m.signedValue = value(ev.at(m.seg, m.t));
    }
    out.push_back(m);
  }
  return out;
}

namespace {

// The instant of the largest relative static violation max(D - hi, lo - D)/max(|hi|, |lo|).
CriticalInstant worstStatic(const MotionEvaluator& ev, const std::vector<std::vector<State>>& grid, const Bounds& bd) {
  CriticalInstant worst;
  double best = -kInf;
  for (int i = 0; i < ev.dof(); ++i) {
    if (!bd.hasTorque(i)) continue;
    const double hi = bd.tauMax[i].value_or(kInf), lo = bd.tauMin[i].value_or(-kInf);
    const double scale = std::max(std::isfinite(hi) ? std::fabs(hi) : 0.0, std::isfinite(lo) ? std::fabs(lo) : 0.0);
    auto viol = [&](const State& st) { return std::max(st.D[i] - hi, lo - st.D[i]) / std::max(scale, 1e-300); };
    auto ext = minimizeState(ev, grid, [&](const State& st) { return -viol(st); });
    if (!ext.empty() && -ext.front().value > best) {
      best = -ext.front().value;
      worst.t = ext.front().t;
      worst.seg = ext.front().seg;
      worst.joint = i;
      State st = ev.at(worst.seg, worst.t);
      worst.bound = st.D[i] - hi >= lo - st.D[i] ? BoundKind::TauMax : BoundKind::TauMin;
      worst.staticTorque = st.D;
    }
  }
  return worst;
}

}  // namespace

ScalingResult uniformScaling(const MotionEvaluator& ev, const Bounds& bd) {
  const int n = ev.dof();
  const auto grid = gridStates(ev);
  ScalingResult r;
  struct Found {
    int joint;
    BoundKind bound;
    std::vector<Extremum> ext;
  };
  std::vector<Found> found;
  double sStar = kInf;
  for (int i = 0; i < n; ++i) {
    double sJoint = kInf;
    for (BoundKind b : {BoundKind::TauMax, BoundKind::TauMin, BoundKind::QdotMax, BoundKind::QddotMax}) {
      auto ext = minimizeState(ev, grid, [&](const State& st) { return exitOf(st, i, b, bd); });
      if (ext.empty()) continue;
      sJoint = std::min(sJoint, ext.front().value);
      found.push_back({i, b, std::move(ext)});
    }
    if (!bd.hasAny(i)) r.kJoint.push_back(std::nullopt);
    else r.kJoint.push_back(sJoint == 0 ? kInf : sJoint == kInf ? 0.0 : 1.0 / sJoint);
    sStar = std::min(sStar, sJoint);
  }
  if (sStar == 0) {  // gravity (or Coulomb friction) alone breaks a bound
    r.k = kInf;
    r.feasible = false;
    r.feasibleByScaling = false;
    r.critical.push_back(worstStatic(ev, grid, bd));
    return r;
  }
  if (sStar == kInf) {
    r.k = 0;
    r.feasible = true;
    return r;
  }
  r.k = 1.0 / sStar;
  r.feasible = r.k <= 1 + 1e-9;
  for (const auto& f : found)
    for (const auto& e : f.ext)
      if (tied(e.value, sStar, 1e-9)) r.critical.push_back({e.t, e.seg, f.joint, f.bound, {}});
  const double T = ev.T();
  std::sort(r.critical.begin(), r.critical.end(), [&](const CriticalInstant& a, const CriticalInstant& b) {
    if (std::fabs(a.t - b.t) > 1e-9 * T) return a.t < b.t;
    if (a.joint != b.joint) return a.joint < b.joint;
    return std::string(boundName(a.bound)) < boundName(b.bound);
  });
  r.critical.erase(std::unique(r.critical.begin(), r.critical.end(),
                               [&](const CriticalInstant& a, const CriticalInstant& b) {
                                 return std::fabs(a.t - b.t) <= 1e-9 * T && a.joint == b.joint && a.bound == b.bound &&
                                        a.seg == b.seg;
                               }),
                   r.critical.end());
  return r;
}

SampleScaling sampleScaling(const std::vector<SamplePoint>& points, const Bounds& bd) {
  const int n = points.empty() ? 0 : static_cast<int>(points[0].g.size());
  SampleScaling r;
  struct Exit {
    double s;
    int index, joint;
    BoundKind bound;
  };
  std::vector<Exit> exits;
  double sStar = kInf;
  for (int i = 0; i < n; ++i) {
    double sJoint = kInf;
    for (size_t p = 0; p < points.size(); ++p) {
      if (!points[p].tau[i]) continue;
      State st;
      st.A = Eigen::VectorXd::Zero(n);
      st.B = Eigen::VectorXd::Zero(n);
      st.D = points[p].g;
      st.A[i] = *points[p].tau[i] - points[p].g[i];  // the velocity-dependent part, scaled by 1/k^2
      for (BoundKind b : {BoundKind::TauMax, BoundKind::TauMin}) {
        double s = exitOf(st, i, b, bd);
        exits.push_back({s, static_cast<int>(p), i, b});
        sJoint = std::min(sJoint, s);
      }
    }
    if (!bd.hasTorque(i)) r.kJoint.push_back(std::nullopt);
    else r.kJoint.push_back(sJoint == 0 ? kInf : sJoint == kInf ? 0.0 : 1.0 / sJoint);
    sStar = std::min(sStar, sJoint);
  }
  r.k = sStar == 0 ? kInf : sStar == kInf ? 0.0 : 1.0 / sStar;
  r.feasibleByScaling = sStar > 0;
  r.feasible = r.feasibleByScaling && r.k <= 1 + 1e-9;
  if (sStar < kInf)
    for (const auto& e : exits)
      if (sStar == 0 ? e.s == 0 : tied(e.s, sStar, 1e-9)) r.critical.push_back({e.index, e.joint, e.bound});
  std::sort(r.critical.begin(), r.critical.end(), [](const SampleCritical& a, const SampleCritical& b) {
    if (a.index != b.index) return a.index < b.index;
    if (a.joint != b.joint) return a.joint < b.joint;
    return std::string(boundName(a.bound)) < boundName(b.bound);
  });
  return r;
}

}  // namespace robosolve::trajectory
