// adaptive (Slotine-Li): the reference torque is linear in the dynamic coefficients,
//   tau_r = M ddqr + S dqr + g + Fv dqr = Y_r(q, dq, dqr, ddqr) a + Y_K a_K   (a_K: what is known),
// and tau = Y_r a_hat + Y_K a_K + Kd s with a_hat' = Gamma Y_r^T s: V = 1/2 s^T M s + 1/2 a_tilde^T Gamma^-1 a_tilde
// has Vdot = -s^T (Kd + Fv) s (a_tilde = a - a_hat). Y_r and a are the regressor kind's minimal parametrization of
// tau_r with the `known` parameters split off; p = dim a coefficients are adapted.
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/problems/control/laws.hpp"
#include "robosolve/problems/regressor/report.hpp"

namespace robosolve::control {

regressor::Derived adaptiveRegressor(const JointContext& x) {
  const cartesian::Source& src = x.js.source;
  regressor::RegressorCase rc;
  rc.common = x.c.common;
  if (src.robot) rc.robot = *src.robot;
  rc.dh = src.dh;
  if (src.given) rc.given = *src.given;
  if (x.js.friction) rc.friction.viscous = x.js.fv;
  rc.known = x.c.adaptive->known;
  rc.reference = true;
  return regressor::deriveRegressor(rc);
}

void solveAdaptive(io::Report& rep, const JointContext& x) {
  solveSlotineLi(rep, x);  // tau at a_hat = a, tau_r, dqr, s
  const std::string sec = "Adaptive law";
  const regressor::Derived d = adaptiveRegressor(x);
  const int n = x.n, p = d.p.rank();
  rep.section(sec).notes.push_back("tau_r = Y_r a + Y_K a_K; tau = Y_r a_hat + Y_K a_K + Kd s, a_hat' = Gamma Y_r^T s "
                                   "(Gamma > 0): Vdot = -s^T " + std::string(x.js.friction ? "(Kd + Fv)" : "Kd") + " s");
  std::vector<ex> Y, a, known;
  for (int i = 0; i < n; ++i)
    for (int b = 0; b < p; ++b) Y.push_back(x.pr.expr(d.p.Y[static_cast<size_t>(b)][static_cast<size_t>(i)]));
  for (const auto& e : d.p.a) a.push_back(e);
  for (const auto& e : d.p.known) known.push_back(x.pr.expr(e));
  std::vector<std::string> unknown, knownNames;
  for (const auto& u : d.unknowns) unknown.push_back(u.s.get_name());
  for (const auto& k : d.known) knownNames.push_back(k.get_name());
  rep.add(sec, io::Item{"/unknown", "unknown parameters", io::Value::textList(unknown), false,
                        knownNames.empty() ? (unknown.empty() ? "tau_r has no parameter" : "nothing is known")
                                           : "known: " + core::join(knownNames, ", ")});
  if (p == 0) {  // every coefficient known: tau = tau_r + Kd s, the Slotine-Li law above
    rep.add(sec, io::Item{"/p", "p = dim a", io::Value::integer(0), true, "nothing to adapt: the law is the Slotine-Li law above"});
    rep.add(sec, io::Item{"/tau_known", "Y_K a_K (tau_r with every unknown 0)", io::Value::exprVector(known), false, "= tau_r"});
    return;
  }
  cartesian::addResult(rep, sec, "a", "a (the adapted coefficients)", io::Value::exprVector(a), x.ev);
  rep.add(sec, io::Item{"/p", "p = dim a", io::Value::integer(p), true, "the minimal number of coefficients to adapt"});
  rep.add(sec, io::Item{"/Y_r", "Y_r(q, dq, dqr, ddqr)", io::Value::exprMatrix(n, p, Y), false, "one column per entry of a"});
  rep.add(sec, io::Item{"/tau_known", "Y_K a_K (tau_r with every unknown 0)", io::Value::exprVector(known), false, ""});
  // the update a_hat' = Gamma Y_r^T s, with s = dqr - dq in the symbols of Y_r
  std::vector<ex> update;
  for (int b = 0; b < p; ++b) {
    ex u = 0;
    for (int i = 0; i < n; ++i) u += Y[static_cast<size_t>(i * p + b)] * (core::dqr(i) - core::dq(i));
    update.push_back(u);
  }
  rep.add(sec, io::Item{"/update", "Y_r^T s (a_hat' = Gamma Y_r^T s)", io::Value::exprVector(update), false, "s = dqr - dq"});
}

}  // namespace robosolve::control
