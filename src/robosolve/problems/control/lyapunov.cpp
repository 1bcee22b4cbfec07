// lyapunov (Paden-Panja, "GLB"): tau = M ddqd + S(q, dq) dqd + g + Fv dqd + Kp e + Kd de.
// With V = 1/2 de^T M de + 1/2 e^T Kp e and Mdot - 2S skew-symmetric, Vdot = -de^T (Kd + Fv) de <= 0; LaSalle
// gives e -> 0 for Kp, Kd > 0.
#include "robosolve/problems/control/laws.hpp"

namespace robosolve::control {

void solveLyapunov(io::Report& rep, const JointContext& x) {
  const std::string sec = "Lyapunov-based tracking law";
  const TrackingGains& k = *x.c.gains;
  const std::string fv = x.js.friction ? " + Fv dqd" : "";
  rep.section(sec).notes.push_back("tau = M(q) ddqd + S(q, dq) dqd + g(q)" + fv + " + Kp e + Kd de, S the Christoffel factorization "
                                   "(Mdot - 2S skew-symmetric): V = 1/2 de^T M de + 1/2 e^T Kp e has Vdot = -de^T (Kd" +
                                   (x.js.friction ? " + Fv" : "") + ") de");
  rep.add(sec, io::Item{"/Kp", "Kp", k.kp.value(), false, ""});
  rep.add(sec, io::Item{"/Kd", "Kd", k.kd.value(), false, ""});
  std::vector<ex> tau = plus(plus(x.timesM(x.js.desired.ddq), x.timesS(x.js.desired.dq)), x.g);
  if (x.js.friction) tau = plus(tau, x.friction(x.js.desired.dq));
  tau = plus(tau, plus(k.kp.times(x.e), k.kd.times(x.de)));
  addTorque(rep, sec, x, tau, "tau = M ddqd + S dqd + g" + fv + " + Kp e + Kd de");
  addPositiveDefinite(rep, sec, x, k.kp, "Kp_positive_definite", "Kp");
  addPositiveDefinite(rep, sec, x, k.kd, "Kd_positive_definite", "Kd");
}

}  // namespace robosolve::control
