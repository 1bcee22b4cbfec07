// energy: laws set by what they do to the robot's energy (no friction unless said).
//   target "kinetic": dT/dt = dq^T (tau - g - Fv dq) (Mdot - 2S skew-symmetric), so
//     tau = g + Fv dq - (gamma/2) M dq gives dT/dt = -gamma T;
//   target "max_decrease" (|tau_j| <= tau_max_j): dE/dt = dq^T tau. Moving: tau_j = -tau_max_j sign(dq_j),
//     Edot = -sum tau_max_j |dq_j|. At rest Edot = 0 for every tau and Eddot = qdd^T tau = (tau - g)^T M^-1 tau,
//     least at tau = g/2: Eddot = -g^T M^-1 g / 4, with Tddot = qdd^T M qdd = g^T M^-1 g / 4, Uddot = Eddot - Tddot.
#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/problems/control/laws.hpp"

namespace robosolve::control {

namespace {

void kineticTarget(io::Report& rep, const JointContext& x, const EnergyLaw& law) {
  const std::string sec = "Kinetic energy decay";
  rep.section(sec).notes.push_back("dT/dt = dq^T (tau - g" + std::string(x.js.friction ? " - Fv dq" : "") +
                                   ") since dq^T (Mdot - 2S) dq = 0: tau = g" + (x.js.friction ? " + Fv dq" : "") +
                                   " - (gamma/2) M dq gives dT/dt = -gamma T, T(t) = T(0) exp(-gamma t)");
  rep.add(sec, io::Item{"/gamma", "gamma", io::Value::expr(law.gamma), false, ""});
  std::vector<ex> Mdq = x.timesM(x.dq);
  std::vector<ex> tau = x.g;
  if (x.js.friction) tau = plus(tau, x.friction(x.dq));
  for (int i = 0; i < x.n; ++i) tau[static_cast<size_t>(i)] -= law.gamma / 2 * Mdq[static_cast<size_t>(i)];
  addTorque(rep, sec, x, tau, std::string("tau = g") + (x.js.friction ? " + Fv dq" : "") + " - (gamma/2) M dq");
  ex T = 0;
  for (int i = 0; i < x.n; ++i) T += x.dq[static_cast<size_t>(i)] * Mdq[static_cast<size_t>(i)];
  T = (T / 2).expand();
  cartesian::addResult(rep, sec, "T", "T = 1/2 dq^T M dq", io::Value::expr(T), x.ev);
  const io::Value Tdot = io::Value::expr(-law.gamma * T);
  if (auto v = cartesian::numbersAt(Tdot, x.ev)) rep.add(sec, io::Item{"/Tdot", "dT/dt = -gamma T at the state", *v, true, ""});
  else cartesian::addFormulaAtState(rep, sec, "Tdot", "dT/dt = -gamma T", Tdot, x.ev);
}

void maxDecrease(io::Report& rep, const JointContext& x, const EnergyLaw& law) {
  const std::string sec = "Fastest decrease of the energy";
  const int n = x.n;
  const auto M = x.ev.matrix(x.js.source.model.M);
  const auto g = x.ev.vector(x.js.source.model.terms.g);
  if (!M || !g || !x.ev.hasQdot())
    throw InputError("q", "the fastest decrease of E is found at a numeric state: give q and qdot as numbers and every parameter a value");
  Eigen::VectorXd tauMax(n), dq(n);
  for (int i = 0; i < n; ++i) {
    const auto b = x.ev.value(law.tauMax[static_cast<size_t>(i)]);
    const auto v = x.ev.value(x.dq[static_cast<size_t>(i)]);
    if (!b) throw InputError(fmt::format("tau_max[{}]", i), "needs a number (with the case's values)");
    tauMax[i] = *b;
    dq[i] = *v;
  }
  const bool moving = dq.cwiseAbs().maxCoeff() > 0;
  rep.add(sec, io::Item{"/checks/regime", "regime", io::Value::text(moving ? "moving" : "at rest"), true, ""});
  if (moving) {
    rep.section(sec).notes.push_back("dE/dt = dq^T tau is linear in tau: least at tau_j = -tau_max_j sign(dq_j) (0 where dq_j = 0)");
    Eigen::VectorXd tau(n);
    for (int i = 0; i < n; ++i) tau[i] = dq[i] > 0 ? -tauMax[i] : dq[i] < 0 ? tauMax[i] : 0.0;
    rep.add(sec, io::Item{"/tau", "tau = -tau_max sign(dq)", io::Value::numberVector(tau), true, ""});
    rep.add(sec, io::Item{"/Edot", "dE/dt = -sum tau_max_j |dq_j|", io::Value::number(dq.dot(tau)), true, ""});
    rep.add(sec, io::Item{"/checks/feasible", "|tau_j| <= tau_max_j", io::Value::text("yes"), true, ""});
    return;
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> lu(*M);
  if (lu.rank() < n || lu.rcond() <= 1e-13) throw InputError("q", "M is singular at q (a massless link?): qdd = M^-1 (tau - g) is not defined");
  rep.section(sec).notes.push_back("at rest dE/dt = 0 for every tau: the second derivative Eddot = (tau - g)^T M^-1 tau is least at tau = g/2");
  const Eigen::VectorXd tau = *g / 2;
  const double q = g->dot(lu.solve(*g));
  rep.add(sec, io::Item{"/tau", "tau = g(q)/2", io::Value::numberVector(tau), true, ""});
  rep.add(sec, io::Item{"/Edot", "dE/dt", io::Value::number(0), true, "at rest"});
  rep.add(sec, io::Item{"/Eddot", "Eddot = -g^T M^-1 g / 4", io::Value::number(-q / 4), true, ""});
  rep.add(sec, io::Item{"/Tddot", "Tddot = g^T M^-1 g / 4", io::Value::number(q / 4), true, ""});
  rep.add(sec, io::Item{"/Uddot", "Uddot = -g^T M^-1 g / 2", io::Value::number(-q / 2), true, ""});
  std::vector<std::string> over;
  for (int i = 0; i < n; ++i)
    if (std::fabs(tau[i]) > tauMax[i]) over.push_back(fmt::format("joint {}: |g_{}/2| = {:.4g} > {:.4g}", i + 1, i + 1, std::fabs(tau[i]), tauMax[i]));
  rep.add(sec, io::Item{"/checks/feasible", "|tau_j| <= tau_max_j", io::Value::text(over.empty() ? "yes" : "no"), true,
                        over.empty() ? "" : "g/2 exceeds the bounds (" + core::join(over, "; ") + ")"});
  if (!over.empty()) {  // the best torque within the bounds: min tau^T W tau - (W g)^T tau on the box (W = M^-1), by coordinates
    const Eigen::MatrixXd W = lu.inverse();
    const Eigen::MatrixXd Ws = (W + W.transpose()) / 2;
    const Eigen::VectorXd Wg = Ws * *g;
    Eigen::VectorXd t = tau.cwiseMax(-tauMax).cwiseMin(tauMax);
    for (int sweep = 0; sweep < 10000; ++sweep) {
      double moved = 0;
      for (int j = 0; j < n; ++j) {
        const double rest = Ws.row(j).dot(t) - Ws(j, j) * t[j];
        const double next = std::clamp((Wg[j] - 2 * rest) / (2 * Ws(j, j)), -tauMax[j], tauMax[j]);
        moved = std::max(moved, std::fabs(next - t[j]));
        t[j] = next;
      }
      if (moved <= 1e-15 * std::max(1.0, tauMax.maxCoeff())) break;
    }
    const double best = ((t - *g).transpose() * Ws * t).value();
    rep.add(sec, io::Item{"/tau_bounded", "the best tau with |tau_j| <= tau_max_j", io::Value::numberVector(t), true,
                          "min (tau - g)^T M^-1 tau on the box"});
    rep.add(sec, io::Item{"/Eddot_bounded", "Eddot there", io::Value::number(best), true, ""});
  }
  if (g->isZero()) rep.section(sec).notes.push_back("g(q) = 0 (an equilibrium): tau = 0 keeps the robot at rest, Eddot = 0");
}

}  // namespace

void solveEnergy(io::Report& rep, const JointContext& x) {
  const EnergyLaw& law = *x.c.energy;
  if (law.kinetic) kineticTarget(rep, x, law);
  else maxDecrease(rep, x, law);
}

}  // namespace robosolve::control
