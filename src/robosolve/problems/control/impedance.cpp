// impedance: the target Md (ddq - ddqd) + D (dq - dqd) + K (q - qd) = F for the robot M qdd + c + g + Fv dq = tau + F
// (F the external force in the joint coordinates):
//   tau = M ddqd + c + g + Fv dq + M Md^-1 (D de + K e) + (M Md^-1 - I) F,
// since then qdd = ddqd + Md^-1 (D de + K e + F). F must be measured unless M Md^-1 = I (Md = M(q), the default).
// At rest with a constant qd the robot settles at q = qd + K^-1 F.
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/problems/control/laws.hpp"

namespace robosolve::control {

namespace {

GiNaC::matrix matrixOf(const std::vector<ex>& cells, int n) {
  GiNaC::matrix m(static_cast<unsigned>(n), static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) m(static_cast<unsigned>(i), static_cast<unsigned>(j)) = cells[static_cast<size_t>(i * n + j)];
  return m;
}

std::vector<ex> cellsOf(const GiNaC::matrix& m) {
  std::vector<ex> out;
  for (unsigned i = 0; i < m.rows(); ++i)
    for (unsigned j = 0; j < m.cols(); ++j) out.push_back(m(i, j).normal());
  return out;
}

}  // namespace

void solveImpedance(io::Report& rep, const JointContext& x) {
  const std::string sec = "Impedance control";
  const ImpedanceLaw& law = *x.c.impedance;
  const int n = x.n;
  const TrackingGains& k = *x.c.gains;
  rep.section(sec).notes.push_back("target Md (ddq - ddqd) + D (dq - dqd) + K (q - qd) = F, F the external force on the joints "
                                   "(M qdd + c + g" + std::string(x.js.friction ? " + Fv dq" : "") + " = tau + F)");
  // K = Md Kp, D = Md Kd when the gains come per unit desired mass (poles, omega and zeta)
  const std::vector<ex>& unitMass = law.md ? law.md->cells : x.M;  // poles without md: the robot's constant diagonal M
  const Gain K = k.from == "kp and kd" ? k.kp : Gain{n, cellsOf(matrixOf(unitMass, n).mul(matrixOf(k.kp.cells, n))), true};
  const Gain D = k.from == "kp and kd" ? k.kd : Gain{n, cellsOf(matrixOf(unitMass, n).mul(matrixOf(k.kd.cells, n))), true};
  rep.add(sec, io::Item{"/Md", "Md", law.md ? law.md->value() : io::Value::exprMatrix(n, n, x.M, true), false,
                        law.md ? "" : "the robot's own M(q) (no inertia shaping)"});
  rep.add(sec, io::Item{"/K", "K", K.value(), false, k.from == "kp and kd" ? "" : "Md Kp, Kp from the " + k.from + (law.md ? "" : " (Md = M, constant)")});
  rep.add(sec, io::Item{"/D", "D", D.value(), false, k.from == "kp and kd" ? "" : "Md Kd"});
  for (const auto& [key, G] : {std::pair{"K", &K}, std::pair{"D", &D}})
    if (auto v = cartesian::numbersAt(G->value(), x.ev)) rep.add(sec, io::Item{std::string("/") + key, key, *v, true, ""});
  // M Md^-1, and whether it is the identity (then no force sensor)
  std::vector<ex> MMd = x.M;
  bool identity = true;
  if (law.md) {
    MMd = cellsOf(matrixOf(x.M, n).mul(matrixOf(law.md->cells, n).inverse()));
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) identity = identity && (MMd[static_cast<size_t>(i * n + j)] - (i == j ? 1 : 0)).normal().is_zero();
  }
  std::vector<ex> F = law.force;
  const std::vector<ex> feedback = plus(D.times(x.de), K.times(x.e));
  std::vector<ex> tau = plus(plus(x.timesM(x.js.desired.ddq), x.cq), x.g);
  if (x.js.friction) tau = plus(tau, x.friction(x.dq));
  if (identity) {
    tau = plus(tau, feedback);
  } else {
    rep.add(sec, io::Item{"/steps/M_Md_inverse", "M Md^-1", io::Value::exprMatrix(n, n, MMd), false, ""});
    const std::vector<ex> shaped = times(MMd, n, plus(feedback, F));
    for (int i = 0; i < n; ++i) tau[static_cast<size_t>(i)] += shaped[static_cast<size_t>(i)] - F[static_cast<size_t>(i)];
  }
  addTorque(rep, sec, x, tau,
            identity ? std::string("tau = M ddqd + c + g") + (x.js.friction ? " + Fv dq" : "") + " + D de + K e"
                     : std::string("tau = M ddqd + c + g") + (x.js.friction ? " + Fv dq" : "") + " + M Md^-1 (D de + K e) + (M Md^-1 - I) F");
  rep.add(sec, io::Item{"/checks/force_sensor", "force sensor", io::Value::text(identity ? "not needed" : "needed"), true,
                        identity ? "M Md^-1 = I: F cancels out of the law" : "M Md^-1 != I: the law uses the measured F"});
  // the equilibrium at rest: K (q - qd) = F (none with a singular K: a pure damping target)
  const ex detK = matrixOf(K.cells, n).determinant().normal();
  const auto detKn = x.ev.value(detK);
  if (detK.is_zero() || (detKn && *detKn == 0)) {
    rep.section(sec).notes.push_back("K is singular: no unique rest position (a pure damping target in some direction)");
    return;
  }
  GiNaC::matrix Kinv = matrixOf(K.cells, n).inverse();
  std::vector<ex> eq;
  for (int i = 0; i < n; ++i) {
    ex s = x.js.desired.q[static_cast<size_t>(i)];
    for (int j = 0; j < n; ++j) s += Kinv(static_cast<unsigned>(i), static_cast<unsigned>(j)) * F[static_cast<size_t>(j)];
    eq.push_back(s.normal());
  }
  const io::Value eqShown = io::Value::exprVector(eq);
  rep.add(sec, io::Item{"/equilibrium", "q at rest = qd + K^-1 F", eqShown, false, "with a constant qd"});
  if (!x.js.desired.inTime)
    if (auto v = cartesian::numbersAt(eqShown, x.ev)) rep.add(sec, io::Item{"/equilibrium", "q at rest", *v, true, ""});
  // per joint, a diagonal constant target: the poles of Md_i s^2 + D_i s + K_i
  if (!law.md || !law.md->diagonal || !K.diagonal || !D.diagonal) return;
  std::vector<double> kp, kd;
  for (int i = 0; i < n; ++i) {
    const auto m = x.ev.value((*law.md)(i, i)), p = x.ev.value(K(i, i)), d = x.ev.value(D(i, i));
    if (!m || !p || !d || *m <= 0) return;
    kp.push_back(*p / *m);
    kd.push_back(*d / *m);
  }
  cartesian::addErrorDynamics(rep, "Target dynamics", kp, kd);
}

}  // namespace robosolve::control
