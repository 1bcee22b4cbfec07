#include "robosolve/problems/trajectory/evaluate.hpp"

#include "robosolve/core/error.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include <boost/math/tools/minima.hpp>
#include <fmt/format.h>

namespace robosolve::trajectory {

namespace {

std::vector<core::symbol> modelVariables(int n) {
  std::vector<core::symbol> v = core::qSymbols(n);
  for (const auto& d : core::dqSymbols(n)) v.push_back(d);
  return v;
}

std::optional<std::vector<core::CompiledExpr>> compileAll(const std::vector<ex>& es, const std::vector<core::symbol>& vars,
                                                    const core::Values& values) {
  std::vector<core::CompiledExpr> out;
  try {
    for (const auto& e : es) out.emplace_back(values.subs(e), vars);
  } catch (const std::domain_error&) {  // a symbol without a value: no numeric results, said by the caller
    return std::nullopt;
  } catch (const std::range_error& e) {
    throw UnsolvableError(std::string("the model cannot be evaluated in double precision: ") + e.what());
  }
  return out;
}

int sgn(double x) { return (x > 0) - (x < 0); }

// The denominators of q(t): bases of negative powers, cos of tan (1/(t - 1/2), tan(pi t), 1/sin(t)).
void collectDenominators(const ex& e, const core::symbol& t, std::vector<ex>& out) {
  if (!e.has(t)) return;
  if (GiNaC::is_exactly_a<GiNaC::power>(e) && GiNaC::is_exactly_a<GiNaC::numeric>(e.op(1)) &&
      GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_negative() && e.op(0).has(t))
    out.push_back(e.op(0));
  if (GiNaC::is_exactly_a<GiNaC::function>(e) && GiNaC::ex_to<GiNaC::function>(e).get_name() == "tan")
    out.push_back(GiNaC::cos(e.op(0)));
  for (std::size_t i = 0; i < e.nops(); ++i) collectDenominators(e.op(i), t, out);
}

// The first instant of [a, b] where a denominator of q vanishes or changes sign between two of 2000 instants:
// a pole the grid of the searches may step over (tan(pi t) with T = 1.2).
std::optional<double> poleOn(const ex& q, double a, double b, const core::Values& values) {
  const core::symbol& t = timeSymbol();
  std::vector<ex> denominators;
  collectDenominators(q, t, denominators);
  for (const ex& d : denominators) {
    std::optional<core::CompiledExpr> f;
    try {
      f.emplace(values.subs(d), std::vector<core::symbol>{t});
    } catch (const std::exception&) {
      continue;  // no number: the numeric searches do not run either
    }
    constexpr int kSteps = 2000;
    double prev = 0;
    for (int k = 0; k <= kSteps; ++k) {
      const double x = a + (b - a) * k / kSteps;
      const double v = (*f)(&x);
      if (v == 0) return x;
      if (k > 0 && sgn(v) != sgn(prev) && std::isfinite(v) && std::isfinite(prev))
        return a + (b - a) * (k - 0.5) / kSteps;
      prev = v;
    }
  }
  return std::nullopt;
}

}  // namespace

std::optional<NumericModel> NumericModel::compile(const SymbolicModel& m, const core::Values& values) {
  const auto vars = modelVariables(m.n);
  auto M = compileAll(m.M, vars, values), c = compileAll(m.c, vars, values), g = compileAll(m.g, vars, values);
  if (!M || !c || !g) return std::nullopt;
  return NumericModel{m.n, std::move(*M), std::move(*c), std::move(*g)};
}

void NumericModel::eval(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::MatrixXd& Mq,
                        Eigen::VectorXd& cq, Eigen::VectorXd& gq) const {
  double x[64];
  for (int i = 0; i < n; ++i) {
    x[i] = q[i];
    x[n + i] = qdot[i];
  }
  Mq.resize(n, n);
  cq.resize(n);
  gq.resize(n);
  for (int i = 0; i < n; ++i) {
    for (int j = 0; j < n; ++j) Mq(i, j) = M[i * n + j](x);
    cq[i] = c[i](x);
    gq[i] = g[i](x);
  }
}

std::vector<double> gridInstants(double a, double b, int grid) {
  std::vector<double> t(grid + 1);
  for (int k = 0; k <= grid; ++k) t[k] = k == grid ? b : a + (b - a) * k / grid;
  return t;
}

std::optional<MotionEvaluator> MotionEvaluator::make(const Motion& m, const SymbolicModel& model,
                                                     const std::optional<Friction>& f, const core::Values& values) {
  if (!m.numericInstants) return std::nullopt;
  auto nm = NumericModel::compile(model, values);
  if (!nm) return std::nullopt;
  MotionEvaluator ev;
  ev.model_ = std::move(*nm);
  const int n = model.n;
  ev.Fv_ = Eigen::VectorXd::Zero(n);
  ev.Fc_ = Eigen::VectorXd::Zero(n);
  if (f)
    for (int i = 0; i < n; ++i) {
      if (!core::toDouble(values.subs(f->viscous[i]), ev.Fv_[i])) return std::nullopt;
      if (!core::toDouble(values.subs(f->coulomb[i]), ev.Fc_[i])) return std::nullopt;
    }
  if (!core::toDouble(values.subs(m.T), ev.T_)) return std::nullopt;
  const core::symbol& t = timeSymbol();
  const std::vector<core::symbol> tv = {t};
  for (const Segment& s : m.segments) {
    NumericSegment ns;
    ns.a = s.a;
    ns.b = s.b;
    for (std::size_t i = 0; i < s.q.size(); ++i)
      if (const auto at = poleOn(s.q[i], s.a, s.b, values))
        throw InputError(fmt::format("trajectory.joints[{}]", i),
                         fmt::format("the motion is not smooth on [0, T]: it has a pole near t = {:.6g}", *at));
    std::vector<ex> q, qd, qdd;
    for (const ex& e : s.q) {
      q.push_back(e);
      qd.push_back(e.diff(t));
      qdd.push_back(e.diff(t, 2));
    }
    auto cq = compileAll(q, tv, values), cqd = compileAll(qd, tv, values), cqdd = compileAll(qdd, tv, values);
    if (!cq || !cqd || !cqdd) return std::nullopt;
    ns.q = std::move(*cq);
    ns.qdot = std::move(*cqd);
    ns.qddot = std::move(*cqdd);
    // sign of qdot_i on the segment (the one-sided limits at its ends, section 3.2)
    for (int i = 0; i < n; ++i) {
      int pos = 0, neg = 0;
      double scale = 0;
      std::vector<double> v;
      for (double x : gridInstants(s.a, s.b, 200)) v.push_back(ns.qdot[i](&x));
      for (double x : v) scale = std::max(scale, std::fabs(x));
      for (double x : v) {
        if (x > 1e-12 * scale) ++pos;
        if (x < -1e-12 * scale) ++neg;
      }
      ns.coulombSign.push_back(scale == 0 || (pos == 0 && neg == 0) ? 0 : neg == 0 ? 1 : pos == 0 ? -1 : 2);
    }
    ev.segs_.push_back(std::move(ns));
  }
  ev.checkFinite();
  return ev;
}

// A pole or a branch point on [0, T] (1/(t - 1/2), sqrt(t) at 0, log(t), tan(pi t)) makes the motion, its velocity
// or its acceleration infinite, not real, or - where double precision misses the pole by a rounding - beyond 1e15;
// a model far beyond physics (a mass of 1e308) makes the torque overflow. Either is said with the instant, on the
// grid the searches use, never searched over as if it were a number.
void MotionEvaluator::checkFinite() const {
  constexpr double kLimit = 1e15;
  State s;
  for (std::size_t seg = 0; seg < segs_.size(); ++seg)
    for (double t : gridInstants(segs_[seg].a, segs_[seg].b, 200)) {
      at(static_cast<int>(seg), t, s);
      for (int i = 0; i < model_.n; ++i)
        for (const auto& [x, what] : {std::pair{s.q[i], "the motion"}, {s.qdot[i], "its velocity"},
                                      {s.qddot[i], "its acceleration"}})
          if (!(std::fabs(x) <= kLimit))
            throw InputError(fmt::format("trajectory.joints[{}]", i),
                             fmt::format("the motion is not smooth on [0, T]: {} is {} at t = {:.6g}", what,
                                         std::isnan(x)      ? "not a real number (or overflows double precision)"
                                         : std::isfinite(x) ? fmt::format("{:.3g}, beyond 1e15 (a pole double precision missed, or a value far beyond a robot's)", x)
                                                            : std::string("not finite"),
                                         t));
      for (int i = 0; i < model_.n; ++i)
        if (!std::isfinite(s.A[i]) || !std::isfinite(s.B[i]) || !std::isfinite(s.D[i]))
          throw UnsolvableError(fmt::format("the torque of joint {} overflows double precision at t = {:.6g} (a "
                                            "parameter far beyond physics?)",
                                            i + 1, t));
    }
}

void MotionEvaluator::at(int seg, double t, State& s) const {
  const NumericSegment& g = segs_[seg];
  const int n = model_.n;
  s.q.resize(n);
  s.qdot.resize(n);
  s.qddot.resize(n);
  for (int i = 0; i < n; ++i) {
    s.q[i] = g.q[i](&t);
    s.qdot[i] = g.qdot[i](&t);
    s.qddot[i] = g.qddot[i](&t);
  }
  model_.eval(s.q, s.qdot, Mq_, cq_, gq_);
  s.A = Mq_ * s.qddot + cq_;
  s.B = Fv_.cwiseProduct(s.qdot);
  s.D = gq_;
  for (int i = 0; i < n; ++i) {
    if (Fc_[i] == 0) continue;
    int sign = g.coulombSign[i];
    if (sign == 2) {  // changes sign inside: pointwise, a zero at an end takes the side inside
      sign = sgn(s.qdot[i]);
      if (sign == 0) {
        double inside = t + (t - g.a < g.b - t ? 1 : -1) * 1e-7 * (g.b - g.a);
        sign = sgn(g.qdot[i](&inside));
      }
    }
    s.D[i] += Fc_[i] * sign;
  }
}

State MotionEvaluator::at(int seg, double t) const {
  State s;
  at(seg, t, s);
  return s;
}

int MotionEvaluator::segmentOf(double t) const {
  for (int k = 0; k < static_cast<int>(segs_.size()); ++k)
    if (t < segs_[k].b - 1e-12 * T_) return k;
  return static_cast<int>(segs_.size()) - 1;
}

std::vector<Extremum> minimizeSampled(const std::vector<NumericSegment>& segs,
                                      const std::vector<std::vector<double>>& gridValues,
                                      const std::function<double(int, double)>& f, double tie) {
  constexpr double inf = std::numeric_limits<double>::infinity();
  double gridMin = inf;
  for (const auto& g : gridValues)
    for (double v : g) gridMin = std::min(gridMin, v);
  if (!(gridMin < inf)) return {};
  auto near = [](double v, double ref, double rel) { return v <= ref + rel * std::max(std::fabs(ref), 1e-300); };
  const double finiteBig = 1e300;
  std::vector<Extremum> found;
  for (int s = 0; s < static_cast<int>(segs.size()); ++s) {
    const auto& g = gridValues[s];
    const int N = static_cast<int>(g.size()) - 1;
    const auto ts = gridInstants(segs[s].a, segs[s].b, N);
    for (int j = 0; j <= N; ++j) {
      // a strict descent from the left (beyond round-off), so that a plateau gives one candidate, its start
      const double eps = 1e-12 * std::fabs(g[j]);
      bool localMin = (j == 0 || g[j] < g[j - 1] - eps) && (j == N || g[j] <= g[j + 1] + eps);
      if (!localMin || !near(g[j], gridMin, 1e-3)) continue;
      // the best of the grid points and the Brent minimum on the neighbouring intervals, earliest on ties
      Extremum best{s, ts[j], g[j]};
      const double lo = ts[std::max(j - 1, 0)], hi = ts[std::min(j + 1, N)];
      if (hi > lo) {
        auto fb = [&](double t) {
          double v = f(s, t);
          return std::isfinite(v) ? v : finiteBig;
        };
        boost::uintmax_t iters = 200;
        auto r = boost::math::tools::brent_find_minima(fb, lo, hi, 45, iters);
        if (r.second < best.value && !near(best.value, r.second, 1e-14)) best = {s, r.first, r.second};
        if (j > 0 && near(g[j - 1], best.value, 1e-14) && ts[j - 1] < best.t) best = {s, ts[j - 1], g[j - 1]};
      }
      found.push_back(best);
    }
  }
  double fmin = inf;
  for (const auto& e : found) fmin = std::min(fmin, e.value);
  std::vector<Extremum> ties;
  for (const auto& e : found)
    if (near(e.value, fmin, tie)) ties.push_back(e);
  std::sort(ties.begin(), ties.end(), [](const Extremum& a, const Extremum& b) {
    return a.seg != b.seg ? a.seg < b.seg : a.t < b.t;
  });
  // a plateau (every grid value between two ties within the tie tolerance) counts once, at its start
  std::vector<Extremum> out;
  for (const auto& e : ties) {
    if (!out.empty() && out.back().seg == e.seg) {
      const auto& g = gridValues[e.seg];
      const int N = static_cast<int>(g.size()) - 1;
      const double a = segs[e.seg].a, h = (segs[e.seg].b - a) / N;
      int j0 = static_cast<int>(std::floor((out.back().t - a) / h)), j1 = static_cast<int>(std::ceil((e.t - a) / h));
      bool flat = true;
      for (int j = std::max(j0, 0); j <= std::min(j1, N) && flat; ++j) flat = near(g[j], fmin, tie);
      if (flat || std::fabs(e.t - out.back().t) <= 1e-12 * std::max(1.0, std::fabs(e.t))) continue;
    }
    out.push_back(e);
  }
  return out;
}

}  // namespace robosolve::trajectory
