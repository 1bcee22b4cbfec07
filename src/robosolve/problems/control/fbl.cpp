// fbl: feedback linearization in the joints,
//   tau = M (ddqd + Kd de + Kp e) + c + g + Fv dq,
// so that M (qdd - a) = 0 with a = ddqd + Kd de + Kp e: the error obeys dde + Kd de + Kp e = 0, joint by joint for
// diagonal gains (poles the roots of s^2 + Kd_i s + Kp_i).
#include <fmt/format.h>

#include "robosolve/problems/control/laws.hpp"

namespace robosolve::control {

void solveFbl(io::Report& rep, const JointContext& x) {
  const std::string sec = "Feedback linearization";
  const TrackingGains& k = *x.c.gains;
  rep.section(sec).notes.push_back("tau = M(q) (ddqd + Kd de + Kp e) + c(q, dq) + g(q)" + std::string(x.js.friction ? " + Fv dq" : "") +
                                   ": M qdd + c + g" + (x.js.friction ? " + Fv dq" : "") + " = tau gives dde + Kd de + Kp e = 0");
  rep.add(sec, io::Item{"/Kp", "Kp", k.kp.value(), false, k.from == "kp and kd" ? "" : "from the " + k.from});
  rep.add(sec, io::Item{"/Kd", "Kd", k.kd.value(), false, ""});
  const std::vector<ex> a = plus(x.js.desired.ddq, plus(k.kd.times(x.de), k.kp.times(x.e)));
  rep.add(sec, io::Item{"/steps/a", "a = ddqd + Kd de + Kp e", io::Value::exprVector(a), false, "the commanded acceleration"});
  const std::string label = std::string("tau = M a + c + g") + (x.js.friction ? " + Fv dq" : "");
  const auto law = [&](const std::vector<ex>& acc) {
    std::vector<ex> tau = plus(plus(x.timesM(acc), x.cq), x.g);
    return x.js.friction ? plus(tau, x.friction(x.dq)) : tau;
  };
  std::vector<ex> aSymbols;
  for (int i = 0; i < x.n; ++i) aSymbols.push_back(core::sym(fmt::format("a_{}", i + 1)));
  rep.add(sec, io::Item{"/steps/tau_of_a", label, io::Value::exprVector(law(aSymbols)), false, "in the components a_i of a"});
  addTorque(rep, sec, x, law(a), label, /*printed=*/false);
  const std::string err = "Error dynamics";
  const core::symbol& s = core::sym("s");
  if (!k.kp.diagonal || !k.kd.diagonal) {
    GiNaC::matrix P(static_cast<unsigned>(x.n), static_cast<unsigned>(x.n));
    for (int i = 0; i < x.n; ++i)
      for (int j = 0; j < x.n; ++j)
        P(static_cast<unsigned>(i), static_cast<unsigned>(j)) = (i == j ? GiNaC::pow(s, 2) : ex(0)) + k.kd(i, j) * s + k.kp(i, j);
    rep.add(err, io::Item{"/error_dynamics", "det(s^2 I + Kd s + Kp)", io::Value::expr(P.determinant().expand().collect(s)), false,
                          "dde + Kd de + Kp e = 0 couples the joints (a gain is not diagonal): its poles are the roots"});
    return;
  }
  std::vector<ex> poly;
  for (int i = 0; i < x.n; ++i) poly.push_back(GiNaC::pow(s, 2) + k.kd(i, i) * s + k.kp(i, i));
  rep.add(err, io::Item{"/error_dynamics", "s^2 + Kd_i s + Kp_i (joint by joint)", io::Value::exprVector(poly), false,
                        "the characteristic polynomial of dde_i + Kd_i de_i + Kp_i e_i = 0"});
  std::vector<double> kp, kd;
  for (int i = 0; i < x.n; ++i) {
    const auto p = x.ev.value(k.kp(i, i)), d = x.ev.value(k.kd(i, i));
    if (!p || !d) return;
    kp.push_back(*p);
    kd.push_back(*d);
  }
  cartesian::addErrorDynamics(rep, err, kp, kd);
}

}  // namespace robosolve::control
