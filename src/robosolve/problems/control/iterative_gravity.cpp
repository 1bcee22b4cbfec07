// iterative_gravity: regulation to qd without knowing g, by PD steps that each settle and update a bias:
//   u = Kp (qd - q) - Kd dq + u_{i-1};  at rest q_i solves g(q_i) = Kp (qd - q_i) + u_{i-1};  u_i = u_{i-1} + Kp (qd - q_i).
// Since u_{i-1} = g(q_{i-1}) from i = 1 on, Kp e_i = g(q_i) - g(q_{i-1}) and ||g(a) - g(b)|| <= alpha ||a - b||
// (alpha = max ||dg/dq||) give ||e_i|| <= ratio ||e_{i-1}||, ratio = alpha / (kp_min - alpha): a contraction when
// kp_min > 2 alpha, and u_i -> g(qd).
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/problems/control/laws.hpp"
#include "robosolve/problems/pdgain/alpha.hpp"

namespace robosolve::control {

namespace {

constexpr int kMaxSteps = 200;

Eigen::VectorXd numbers(const std::vector<ex>& v, const problems::Evaluator& ev, const std::string& where) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) {
    const auto x = ev.value(v[i]);
    if (!x) throw InputError(fmt::format("{}[{}]", where, i), "needs a number (iterative_gravity is numeric: give every parameter a value)");
    out[static_cast<Eigen::Index>(i)] = *x;
  }
  return out;
}

/// q with g(q) + Kp q = b (Newton with step halving on the residual) from `start`; nullopt when it does not converge.
std::optional<Eigen::VectorXd> newton(const core::CompiledMatrix& g, const pdgain::NumericTrigMatrix& H, const Eigen::MatrixXd& Kp,
                                      const Eigen::VectorXd& b, Eigen::VectorXd q) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(q.size());
  const auto residual = [&](const Eigen::VectorXd& x) {
    Eigen::MatrixXd gx;
    g.evaluate(x, zero, gx);
    return Eigen::VectorXd(gx.col(0) + Kp * x - b);
  };
  Eigen::VectorXd r = residual(q);
  for (int it = 0; it < 100 && r.norm() > 1e-13 * std::max(1.0, b.norm()); ++it) {
    Eigen::MatrixXd Hq;
    H.evaluate(q, Hq);
    const Eigen::VectorXd step = (Hq + Kp).fullPivLu().solve(-r);
    double t = 1;
    Eigen::VectorXd next = q + step, rn = residual(next);
    while (rn.norm() >= r.norm() && t > 1e-6) {
      t /= 2;
      next = q + t * step;
      rn = residual(next);
    }
    q = next;
    r = rn;
  }
  if (!(r.norm() <= 1e-9 * std::max(1.0, b.norm()))) return std::nullopt;
  return q;
}

/// The equilibrium the robot settles at from `start`: Newton from there, else (Kp small: several equilibria) the
/// nearest one found from a grid of starts around it.
Eigen::VectorXd equilibrium(const core::CompiledMatrix& g, const pdgain::NumericTrigMatrix& H, const Eigen::MatrixXd& Kp,
                            const Eigen::VectorXd& b, const Eigen::VectorXd& start) {
  if (auto q = newton(g, H, Kp, b, start)) return *q;
  const int n = static_cast<int>(start.size());
  std::optional<Eigen::VectorXd> best;
  const int per = n <= 3 ? 7 : 3;
  long cells = 1;
  for (int i = 0; i < n; ++i) cells *= per;
  for (long k = 0; k < cells; ++k) {
    Eigen::VectorXd q0 = start;
    long rest = k;
    for (int i = 0; i < n; ++i, rest /= per) q0[i] += -3.0 + 6.0 * static_cast<double>(rest % per) / (per - 1);
    if (auto q = newton(g, H, Kp, b, q0))
      if (!best || (*q - start).norm() < (*best - start).norm()) best = q;
  }
  if (!best)
    throw InputError("kp", "the equilibrium g(q) = Kp (qd - q) + u of a step was not found (Newton from a grid of starts): "
                           "Kp is too small for this gravity");
  return *best;
}

}  // namespace

void solveIterativeGravity(io::Report& rep, const JointContext& x) {
  const std::string sec = "Iterative gravity compensation";
  const IterativeGravityLaw& law = *x.c.iterative;
  const int n = x.n;
  const model::DynamicModel& d = x.js.source.model;
  rep.section(sec).notes.push_back("u = Kp (qd - q) - Kd dq + u_{i-1}; at rest g(q_i) = Kp (qd - q_i) + u_{i-1}, then "
                                   "u_i = u_{i-1} + Kp (qd - q_i)");
  Eigen::MatrixXd Kp(n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      const auto v = x.ev.value(x.c.gains->kp(i, j));
      if (!v) throw InputError("kp", "needs numbers (iterative_gravity is numeric)");
      Kp(i, j) = *v;
    }
  const Eigen::VectorXd qd = numbers(law.qd, x.ev, law.qdPath), q0 = numbers(law.q0, x.ev, "q0"), u0 = numbers(law.u0, x.ev, "u0");
  // alpha: pdgain's certified global maximum of ||dg/dq||
  const core::TrigMatrix Hs = core::jacobian(d.terms.g, d.prismatic);
  std::vector<std::string> missing;
  const auto H = pdgain::numericMatrix(Hs, x.c.common.values, missing);
  const auto g = core::compileColumn(d.terms.g, x.c.common.values);
  if (!H || !g) throw InputError("values", "needs a value for " + core::join(missing, ", ") + " (iterative_gravity is numeric)");
  pdgain::TrigAlphaResult found;
  try {
    found = pdgain::maximizeTrigNorm(*H, std::vector<std::optional<std::array<double, 2>>>(static_cast<size_t>(n)));
  } catch (const std::invalid_argument& e) {
    throw InputError(x.js.source.given ? "model.g" : "robot", std::string("alpha = max ||dg/dq|| cannot be bounded: ") + e.what() +
                                                                   " (a prismatic position in dg/dq has no range)");
  }
  const double alpha = found.search.alpha;
  const double kpMin = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>((Kp + Kp.transpose()) / 2).eigenvalues().minCoeff();
  if (!(kpMin > 0)) throw InputError("kp", fmt::format("expected a positive definite Kp (smallest eigenvalue {:.4g})", kpMin));
  if (kpMin > 1e12 * std::max(1.0, found.search.upperBound))
    throw InputError("kp", "Kp is more than 1e12 times alpha: every step lands at qd within rounding (give a smaller Kp)");
  rep.add(sec, io::Item{"/alpha", "alpha = max ||dg/dq||", io::Value::number(alpha), true,
                        fmt::format("certified: ||dg/dq|| <= {:.6g} for every q", found.search.upperBound)});
  rep.add(sec, io::Item{"/kp_eig_min", "smallest eigenvalue of Kp", io::Value::number(kpMin), true, ""});
  const bool converges = kpMin > 2 * alpha;
  rep.add(sec, io::Item{"/checks/converges", "converges (kp_eig_min > 2 alpha)", io::Value::text(converges ? "yes" : "no"), true,
                        converges ? "" : "the contraction bound does not hold: the sequence may not converge"});
  Eigen::MatrixXd gq;
  g->evaluate(qd, Eigen::VectorXd::Zero(n), gq);
  rep.add(sec, io::Item{"/g_qd", "g(qd) (the limit of u_i)", io::Value::numberVector(gq.col(0)), true, ""});
  const double ratio = kpMin > alpha ? alpha / (kpMin - alpha) : std::nan("");
  if (std::isfinite(ratio)) rep.add(sec, io::Item{"/ratio", "ratio = alpha / (kp_eig_min - alpha)", io::Value::number(ratio), true,
                                                  "||e_i|| <= ratio ||e_{i-1}||"});
  // the sequence of equilibria
  std::vector<Eigen::VectorXd> qs, us, es;
  Eigen::VectorXd u = u0, q = q0;
  int steps = 0, iMin = -1;
  double e0 = 0;
  for (int i = 0; i <= kMaxSteps; ++i) {
    q = equilibrium(*g, *H, Kp, Kp * qd + u, q);
    const Eigen::VectorXd e = qd - q;
    u = u + Kp * e;
    qs.push_back(q);
    us.push_back(u);
    es.push_back(e);
    steps = i;
    if (i == 0) e0 = e.norm();
    const double bound = e0 * std::pow(ratio, i);
    if (converges && bound < law.tolerance) {
      iMin = i;
      break;
    }
    if (!converges && i >= 10) break;
  }
  if (converges) {
    Eigen::VectorXd bounds(steps + 1);
    for (int i = 0; i <= steps; ++i) bounds[i] = e0 * std::pow(ratio, i);
    rep.add(sec, io::Item{"/bounds", "bounds ||e_0|| ratio^i", io::Value::numberVector(bounds), true, ""});
    if (iMin >= 0)
      rep.add(sec, io::Item{"/i_min", fmt::format("i_min (first bound below {:g})", law.tolerance), io::Value::integer(iMin), true, ""});
    else
      rep.section(sec).notes.push_back(fmt::format("the bound is still above the tolerance after {} steps (ratio {:.4g})", kMaxSteps, ratio));
  } else {
    rep.section(sec).notes.push_back("kp_eig_min <= 2 alpha: no bound; the first 11 equilibria are given");
  }
  const auto rows = [&](const std::vector<Eigen::VectorXd>& v) {
    Eigen::MatrixXd m(static_cast<Eigen::Index>(v.size()), n);
    for (size_t i = 0; i < v.size(); ++i) m.row(static_cast<Eigen::Index>(i)) = v[i].transpose();
    return m;
  };
  Eigen::VectorXd norms(static_cast<Eigen::Index>(es.size()));
  for (size_t i = 0; i < es.size(); ++i) norms[static_cast<Eigen::Index>(i)] = es[i].norm();
  rep.add(sec, io::Item{"/q", "equilibria q_i (one row per step i = 0, 1, ...)", io::Value::numberMatrix(rows(qs)), true, ""});
  rep.add(sec, io::Item{"/u", "u_i = u_{i-1} + Kp (qd - q_i)", io::Value::numberMatrix(rows(us)), true, ""});
  rep.add(sec, io::Item{"/e", "e_i = qd - q_i", io::Value::numberMatrix(rows(es)), true, ""});
  rep.add(sec, io::Item{"/e_norm", "||e_i||", io::Value::numberVector(norms), true, ""});
}

}  // namespace robosolve::control
