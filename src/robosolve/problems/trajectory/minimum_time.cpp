#include "robosolve/problems/trajectory/minimum_time.hpp"

#include <array>
#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"

namespace robosolve::trajectory {

namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();
const char* kWhere = "minimum_time";

std::string num(double x) { return fmt::format("{:.10g}", x); }

struct Coefficients {
  double m = 0, kappa = 0, g = 0;
};

// m_ik, kappa_ik (c_i at qdot = e_k) and g_i at q.
Coefficients coefficientsAt(const NumericModel& nm, const Eigen::VectorXd& q, int i, int k) {
  const int n = nm.n;
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g, e = Eigen::VectorXd::Zero(n);
  e[k] = 1;
  nm.eval(q, e, M, c, g);
  return {M(i, k), c[i], g[i]};
}

// The configurations of the check: 5 values per moving joint between q_i and q_f (all combinations).
std::vector<Eigen::VectorXd> checkGrid(const Eigen::VectorXd& qi, const Eigen::VectorXd& qf, const std::vector<int>& moving) {
  std::vector<Eigen::VectorXd> out{qi};
  for (int k : moving) {
    std::vector<Eigen::VectorXd> next;
    for (const auto& q : out)
      for (int j = 0; j < 5; ++j) {
        Eigen::VectorXd p = q;
        p[k] = qi[k] + (qf[k] - qi[k]) * j / 4.0;
        next.push_back(p);
      }
    out = std::move(next);
  }
  return out;
}

bool same(double a, double b, double scale) { return std::fabs(a - b) <= 1e-9 * std::max(1.0, scale); }

// One end of the admissible acceleration interval, with its label and symbolic value.
struct End {
  double value;
  std::string by;
  ex sym;
};

// The interval ends and velocity bounds of each moving joint, from the limiting joints' torques.
struct JointLimits {
  std::vector<std::vector<End>> lower, upper, vel;
};

// Limiting joint i: its torque tau_i = m_ik a + kappa_ik v^2 + g_i must have constant coefficients along the
// motion, depend on one moving joint k only and not on both a and v^2; then lo_i <= tau_i <= hi_i bounds a_k
// (m_ik != 0) or v_k^2 (kappa_ik != 0), and g_i must be within the bounds.
void limitingJointBounds(int i, const std::vector<int>& moving, const std::vector<Eigen::VectorXd>& grid,
                         const Eigen::VectorXd& qi, const MinimumTimeSpec& spec, const SymbolicModel& model,
                         const NumericModel& nm, const SymbolicBounds& sb, const Bounds& bd, JointLimits& lim) {
  const int n = model.n;
  auto& lower = lim.lower;
  auto& upper = lim.upper;
  auto& vel = lim.vel;
  // symbolic coefficients at q_i (constant along the motion once checked)
  GiNaC::exmap atStart;
  for (int j = 0; j < n; ++j) atStart[core::q(j)] = spec.qi[j];
  auto symCoef = [&](int row, int k) {
    GiNaC::exmap rates = atStart;
    for (int j = 0; j < n; ++j) rates[core::dq(j)] = j == k ? 1 : 0;
    return std::array<ex, 3>{model.M[row * n + k].subs(atStart), model.c[row].subs(rates), model.g[row].subs(atStart)};
  };
  const std::string ji = std::to_string(i + 1);
  std::vector<int> dependsOn;
  Coefficients c0;
  for (int k : moving) {
    Coefficients ref = coefficientsAt(nm, qi, i, k);
    c0 = ref;
    for (const auto& q : grid) {
      Coefficients c = coefficientsAt(nm, q, i, k);
      const char* what = !same(c.m, ref.m, std::fabs(ref.m)) ? "M" : !same(c.kappa, ref.kappa, std::fabs(ref.kappa)) ? "the centripetal coefficient" : !same(c.g, ref.g, std::fabs(ref.g)) ? "g" : nullptr;
      if (what)
        throw InputError(kWhere, fmt::format("the torque of joint {0} is not constant along the motion ({1} varies); only "
                                             "constant-coefficient (bang-coast-bang) problems are solved: leave joint {0} "
                                             "out of \"limiting\"", ji, what));
    }
    if (std::fabs(ref.m) > 1e-12 || std::fabs(ref.kappa) > 1e-12) dependsOn.push_back(k);
    if (std::fabs(ref.m) > 1e-12 && std::fabs(ref.kappa) > 1e-12)
      throw InputError(kWhere, fmt::format("the torque of joint {} depends on both the acceleration and the squared velocity "
                                           "of joint {}: not a bang-coast-bang problem", ji, k + 1));
  }
  // products of two moving velocities: c_i(e_j + e_k) - c_i(e_j) - c_i(e_k) = 2 Gamma_ijk
  for (size_t a = 0; a < moving.size(); ++a)
    for (size_t b = a + 1; b < moving.size(); ++b) {
      Eigen::MatrixXd M;
      Eigen::VectorXd c, g, e = Eigen::VectorXd::Zero(n);
      e[moving[a]] = e[moving[b]] = 1;
      nm.eval(qi, e, M, c, g);
      double cross = c[i] - coefficientsAt(nm, qi, i, moving[a]).kappa - coefficientsAt(nm, qi, i, moving[b]).kappa;
      if (std::fabs(cross) > 1e-12 && dependsOn.size() < 2) dependsOn = {moving[a], moving[b]};
    }
  if (dependsOn.size() > 1) {
    std::string list;
    for (int k : dependsOn) list += (list.empty() ? "" : ", ") + std::to_string(k + 1);
    throw InputError(kWhere, fmt::format("the torque of joint {} depends on the motion of joints [{}]: the joints are not decoupled", ji, list));
  }
  const double hi = bd.tauMax[i].value_or(kInf), lo = bd.tauMin[i].value_or(-kInf);
  Coefficients c = moving.empty() ? Coefficients{} : coefficientsAt(nm, qi, i, dependsOn.empty() ? moving[0] : dependsOn[0]);
  if (moving.empty() || dependsOn.empty()) {
    Eigen::MatrixXd M;
    Eigen::VectorXd cv, g;
    nm.eval(qi, Eigen::VectorXd::Zero(n), M, cv, g);
    c.g = g[i];
  }
  if (c.g > hi * (1 + 1e-12) + 1e-12 || c.g < lo * (1 + 1e-12) - 1e-12)
    throw InputError(kWhere, fmt::format("joint {} cannot hold the static torque {} within its bounds", ji, num(c.g)));
  if (dependsOn.empty()) return;
  const int k = dependsOn[0];
  auto s = symCoef(i, k);
  const ex hiS = sb.tauMax[i] ? *sb.tauMax[i] : ex(0), loS = sb.tauMin[i] ? *sb.tauMin[i] : ex(0);
  const std::string hiBy = "tau" + ji + "_max", loBy = "tau" + ji + "_min";
  if (std::fabs(c.m) > 1e-12) {
    End fromHi{(hi - c.g) / c.m, hiBy, (hiS - s[2]) / s[0]}, fromLo{(lo - c.g) / c.m, loBy, (loS - s[2]) / s[0]};
    if (c.m < 0) std::swap(fromHi, fromLo);
    if (std::isfinite(fromHi.value)) upper[k].push_back(fromHi);
    if (std::isfinite(fromLo.value)) lower[k].push_back(fromLo);
  } else if (c.kappa > 0 && std::isfinite(hi)) {
    vel[k].push_back({std::sqrt((hi - c.g) / c.kappa), hiBy, GiNaC::sqrt((hiS - s[2]) / s[1])});
  } else if (c.kappa < 0 && std::isfinite(lo)) {
    vel[k].push_back({std::sqrt((lo - c.g) / c.kappa), loBy, GiNaC::sqrt((loS - s[2]) / s[1])});
  }
}

// The optimum of moving joint k: bang-bang when the peak velocity v_p = sqrt(2 D a1 a2 / (a1 + a2)) is within its
// velocity bound V, else bang-coast-bang (T = D/V + V/(2 a1) + V/(2 a2)), in numbers and symbolically.
JointOptimum jointOptimum(int k, const Eigen::VectorXd& qi, const Eigen::VectorXd& qf, const MinimumTimeSpec& spec,
                          const SymbolicBounds& sb, const Bounds& bd, JointLimits& lim) {
  auto& lower = lim.lower;
  auto& upper = lim.upper;
  auto& vel = lim.vel;
  const std::string jk = std::to_string(k + 1);
  if (bd.qddotMax[k]) {
    upper[k].push_back({*bd.qddotMax[k], "qddot" + jk + "_max", *sb.qddotMax[k]});
    lower[k].push_back({-*bd.qddotMax[k], "qddot" + jk + "_max", -*sb.qddotMax[k]});
  }
  if (bd.qdotMax[k]) vel[k].push_back({*bd.qdotMax[k], "qdot" + jk + "_max", *sb.qdotMax[k]});
  if (upper[k].empty() || lower[k].empty())
    throw InputError(kWhere, fmt::format("joint {} has no acceleration bound (the minimum time would be zero)", jk));
  End hiE = upper[k][0], loE = lower[k][0];
  for (const auto& e : upper[k]) if (e.value < hiE.value) hiE = e;
  for (const auto& e : lower[k]) if (e.value > loE.value) loE = e;
  if (!(loE.value < 0 && hiE.value > 0))
    throw InputError(kWhere, fmt::format("joint {} cannot accelerate in both directions (feasible accelerations [{}, {}])",
                                         jk, num(loE.value), num(hiE.value)));
  std::optional<End> vE;
  for (const auto& e : vel[k]) if (!vE || e.value < vE->value) vE = e;
  JointOptimum o;
  o.joint = k;
  o.aLo = loE.value;
  o.aHi = hiE.value;
  const double sigma = qf[k] > qi[k] ? 1 : -1, D = std::fabs(qf[k] - qi[k]);
  const End acc = sigma > 0 ? hiE : loE, dec = sigma > 0 ? loE : hiE;
  o.aAcc = acc.value;
  o.aDec = dec.value;
  o.accBy = acc.by;
  o.decBy = dec.by;
  const double a1 = std::fabs(acc.value), a2 = std::fabs(dec.value);
  const int sg = sigma > 0 ? 1 : -1;  // exact, so that the symbolic results keep exact numbers
  const ex a1S = sg * acc.sym, a2S = -sg * dec.sym, DS = sg * (spec.qf[k] - spec.qi[k]);
  const double vp = std::sqrt(2 * D * a1 * a2 / (a1 + a2));
  if (vE) o.vBound = vE->value;
  o.coast = vE && vp > vE->value;
  if (!o.coast) {
    o.T = std::sqrt(2 * D * (a1 + a2) / (a1 * a2));
    o.tSwitch = o.tDecStart = vp / a1;
    o.vPeak = sigma * vp;
    o.Ts = GiNaC::sqrt(2 * DS * (a1S + a2S) / (a1S * a2S));
    o.vPeakS = sg * GiNaC::sqrt(2 * DS * a1S * a2S / (a1S + a2S));
    o.tSwitchS = o.tDecStartS = GiNaC::sqrt(2 * DS * a2S / (a1S * (a1S + a2S)));
  } else {
    const double V = vE->value;
    const ex VS = vE->sym;
    o.T = D / V + V / (2 * a1) + V / (2 * a2);
    o.tSwitch = V / a1;
    o.tDecStart = o.T - V / a2;
    o.vPeak = sigma * V;
    o.vBy = vE->by;
    o.Ts = DS / VS + VS / (2 * a1S) + VS / (2 * a2S);
    o.tSwitchS = VS / a1S;
    o.tDecStartS = o.Ts - VS / a2S;
    o.vPeakS = sg * VS;
  }
  o.tCoast = o.tDecStart - o.tSwitch;
  o.aAccS = acc.sym;
  o.aDecS = dec.sym;
  return o;
}

// The optimal motion in numbers: each moving joint its own profile from t = 0, then held.
Motion optimalMotion(const MinimumTimeResult& r, const Eigen::VectorXd& qi, const Eigen::VectorXd& qf,
                     const core::Values& values) {
  const int n = static_cast<int>(qi.size());
  Motion mo;
  mo.T = GiNaC::numeric(r.T);
  for (int i = 0; i < n; ++i) {
    const JointOptimum* o = nullptr;
    for (const auto& j : r.joints) if (j.joint == i) o = &j;
    if (!o) {
      mo.joints.push_back({"held", {{0, mo.T, GiNaC::numeric(qi[i])}}, GiNaC::numeric(qi[i]), mo.T});
      continue;
    }
    mo.joints.push_back(bangCoastBang(GiNaC::numeric(qi[i]), GiNaC::numeric(qf[i]), GiNaC::numeric(o->T),
                                      GiNaC::numeric(o->tSwitch), GiNaC::numeric(o->tDecStart), GiNaC::numeric(o->vPeak),
                                      o->coast));
  }
  buildSegments(mo, values, kWhere);
  return mo;
}

}  // namespace

MinimumTimeResult minimumTime(const MinimumTimeSpec& spec, const SymbolicModel& model, const NumericModel& nm,
                              const SymbolicBounds& sb, const Bounds& bd, const core::Values& values) {
  const int n = model.n;
  Eigen::VectorXd qi(n), qf(n);
  for (int i = 0; i < n; ++i) {
    core::toDouble(values.subs(spec.qi[i]), qi[i]);
    core::toDouble(values.subs(spec.qf[i]), qf[i]);
  }
  MinimumTimeResult r;
  std::vector<int> moving;
  for (int i = 0; i < n; ++i) (qf[i] == qi[i] ? r.held : moving).push_back(i);
  if (spec.limiting) r.limiting = *spec.limiting;
  else
    for (int i = 0; i < n; ++i)
      if (bd.hasTorque(i)) r.limiting.push_back(i);
  const auto grid = checkGrid(qi, qf, moving);
  JointLimits lim{std::vector<std::vector<End>>(n), std::vector<std::vector<End>>(n), std::vector<std::vector<End>>(n)};
  for (int i : r.limiting) limitingJointBounds(i, moving, grid, qi, spec, model, nm, sb, bd, lim);
  r.T = 0;
  r.Ts = 0;
  for (int k : moving) {
    JointOptimum o = jointOptimum(k, qi, qf, spec, sb, bd, lim);
    if (o.T > r.T) {
      r.T = o.T;
      r.Ts = o.Ts;
    }
    r.joints.push_back(o);
  }
  r.motion = optimalMotion(r, qi, qf, values);
  return r;
}

}  // namespace robosolve::trajectory
