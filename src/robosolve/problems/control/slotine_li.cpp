// slotine_li: the reference motion dqr = dqd + Lambda e, ddqr = ddqd + Lambda de, s = dqr - dq, and
//   tau = M ddqr + S dqr + g + Fv dqr + Kd s,
// so that M s_dot + (S + Fv + Kd) s = 0; with Lambda = Kd^-1 Kp, Kd s = Kp e + Kd de (the exams' form).
#include <fmt/format.h>

#include "robosolve/problems/control/laws.hpp"

namespace robosolve::control {

void solveSlotineLi(io::Report& rep, const JointContext& x) {
  const std::string sec = "Slotine-Li law";
  const TrackingGains& k = *x.c.gains;
  const Gain& L = *k.lambda;
  const std::string fv = x.js.friction ? " + Fv dqr" : "";
  rep.section(sec).notes.push_back("dqr = dqd + Lambda e, s = dqr - dq; tau = M ddqr + S dqr + g" + fv +
                                   " + Kd s gives M s_dot + (S" + (x.js.friction ? " + Fv" : "") + " + Kd) s = 0");
  rep.add(sec, io::Item{"/Lambda", "Lambda", L.value(), false, k.lambdaFromKp ? "Kd^-1 Kp" : ""});
  rep.add(sec, io::Item{"/Kd", "Kd", k.kd.value(), false, ""});
  if (k.lambdaFromKp) rep.add(sec, io::Item{"/Kp", "Kp", k.kp.value(), false, ""});
  const std::vector<ex> dqr = plus(x.js.desired.dq, L.times(x.e));
  const std::vector<ex> ddqr = plus(x.js.desired.ddq, L.times(x.de));
  std::vector<ex> s;
  for (int i = 0; i < x.n; ++i) s.push_back(dqr[static_cast<size_t>(i)] - x.dq[static_cast<size_t>(i)]);
  cartesian::addResult(rep, sec, "dqr", "dqr = dqd + Lambda e", io::Value::exprVector(dqr), x.ev);
  rep.add(sec, io::Item{"/steps/ddqr", "ddqr = ddqd + Lambda de", io::Value::exprVector(ddqr), false, ""});
  cartesian::addResult(rep, sec, "s", "s = dqr - dq", io::Value::exprVector(s), x.ev);
  // tau_r in the symbols dqr_i, ddqr_i: the part a regressor parametrizes
  std::vector<ex> r, rr;
  for (int i = 0; i < x.n; ++i) {
    r.push_back(core::dqr(i));
    rr.push_back(core::ddqr(i));
  }
  const auto reference = [&](const std::vector<ex>& v, const std::vector<ex>& a) {
    std::vector<ex> t = plus(plus(x.timesM(a), x.timesS(v)), x.g);
    return x.js.friction ? plus(t, x.friction(v)) : t;
  };
  rep.add(sec, io::Item{"/tau_r", "tau_r = M ddqr + S dqr + g" + fv, io::Value::exprVector(reference(r, rr)), false,
                        "in the symbols dqr_i, ddqr_i"});
  const std::vector<ex> feedback = k.lambdaFromKp ? plus(k.kp.times(x.e), k.kd.times(x.de)) : k.kd.times(s);
  addTorque(rep, sec, x, plus(reference(dqr, ddqr), feedback),
            "tau = M ddqr + S dqr + g" + fv + (k.lambdaFromKp ? " + Kp e + Kd de" : " + Kd s"));
  addPositiveDefinite(rep, sec, x, L, "Lambda_positive_definite", "Lambda");
  addPositiveDefinite(rep, sec, x, k.kd, "Kd_positive_definite", "Kd");
}

}  // namespace robosolve::control
