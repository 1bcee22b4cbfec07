// pdgain's gravity sections: the notes, U and g (with the feedforward g(qd)), dg/dq, and the derivation (--steps).
#include "robosolve/problems/pdgain/sections.hpp"
#include "robosolve/problems/model_sections.hpp"

#include <fmt/format.h>

#include "robosolve/model/dynamics.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::pdgain {

using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

/// Entry i of qd given as the name qd<i+1> (its number, if any, from "values").
bool namedDesired(const PdgainCase& c, int i) { return c.qd && (*c.qd)[static_cast<size_t>(i)].is_equal(core::qd(i)); }

bool allNamedDesired(const PdgainCase& c) {
  if (!c.qd) return false;
  for (int i = 0; i < c.dof(); ++i)
    if (!namedDesired(c, i)) return false;
  return true;
}

/// g(qd) as the report writes it: in the symbols qd1..qdn when qd is absent or given by those names, else
/// at the case's qd (with its values; entries given by name stay the symbols qd_i).
std::vector<ex> feedforwardSymbolic(const PdgainCase& c, const GravityModel& m, const GiNaC::lst& groupBy) {
  const int n = c.dof();
  const bool inSymbols = !c.qd || allNamedDesired(c);
  std::vector<ex> qdv;
  std::vector<core::symbol> qdSyms;
  for (int i = 0; i < n; ++i) {
    qdSyms.push_back(core::qd(i));
    qdv.push_back(inSymbols || namedDesired(c, i) ? ex(core::qd(i)) : c.common.values.subs((*c.qd)[i]));
  }
  GiNaC::exmap prism;  // prismatic positions in the coefficients of g: q_p -> qd_p
  for (int p = 0; p < n; ++p)
    if (m.inCoef[p]) prism[core::q(p)] = qdv[p];
  std::vector<ex> gqd;
  for (const auto& gi : m.g) {
    TrigPoly p = gi.mapCoefficients([&](const ex& x) { return x.subs(prism).expand(); });
    gqd.push_back(inSymbols ? core::presentTrig(p, qdSyms, groupBy)
                            : core::presentPolynomial(p.atAngles(qdv).expand(), groupBy));
  }
  return gqd;
}

/// g(qd) in numbers (nullopt when qd is absent or an entry or a parameter has no value).
std::optional<Eigen::VectorXd> feedforwardNumeric(const PdgainCase& c, const GravityModel& m) {
  if (!c.qd) return std::nullopt;
  const int n = c.dof();
  const auto qs = core::qSymbols(n);
  GiNaC::exmap at = c.common.values.map;
  for (int i = 0; i < n; ++i) at[qs[i]] = c.common.values.subs((*c.qd)[i]);
  Eigen::VectorXd num(n);
  for (int i = 0; i < n; ++i) {
    double x;
    if (!core::toDouble(m.g[i].toEx(qs).subs(at, GiNaC::subs_options::no_pattern), x)) return std::nullopt;
    num[i] = x;
  }
  return num;
}

/// U_i = -m_i g^T p_ci per link (the payload with the last link), each a trigonometric polynomial in q.
std::vector<TrigPoly> linkPotentials(const PdgainCase& c) {
  if (c.dh) return model::linkPotentialEnergies(*c.dh, model::dhKinematics(*c.dh));
  const model::Robot& robot = c.robot;
  const int n = robot.dof();
  const auto angles = model::linkAngles(robot);
  const auto& g0 = *robot.gravity;
  std::vector<TrigPoly> Ui;
  for (int k = 0; k < n; ++k) {
    TrigPoly::Builder b(n);
    const auto body = [&](const model::PlanarVector& p, const ex& mass) {
      if (mass.is_zero()) return;
      auto xy = model::components(p, angles);
      b.add(xy[0], -mass * g0[0]);
      b.add(xy[1], -mass * g0[1]);
    };
    body(model::comPosition(robot, k), robot.joints[static_cast<size_t>(k)].m.value());
    if (k == n - 1 && robot.payload) body(model::linkTip(robot, k), robot.payload->m);
    Ui.push_back(b.build());
  }
  return Ui;
}

}  // namespace

void addIntroNotes(io::Report& rep, const PdgainCase& c) {
  const model::Robot& robot = c.robot;
  const int n = c.dof();
  if (c.dh)
    problems::addJointsNote(rep, n, c.prismatic(), "DH table: alpha is computed numerically (the certified branch and bound "
                                                   "over the angles and the prismatic limits; no closed form for a spatial chain)");
  else
    problems::addJointsNote(rep, n, c.prismatic(), robot.coordinates == model::Coordinates::Absolute
                                                       ? "coordinates q (absolute link angles)"
                                                       : "coordinates q (DH joint variables)");
  rep.notes.push_back("control law tau = K_P (qd - q) - K_D qdot + g(qd), K_P and K_D diagonal and positive; qd is "
                      "globally asymptotically stable when K_P,min > alpha >= ||dg/dq|| for all q");
  if (robot.payload) rep.notes.push_back("the payload at the tip of link " + std::to_string(n) + " is part of U");
}

/// U = -sum_i m_i g^T p_ci, g = (dU/dq)^T, the feedforward g(qd), and g at the case's q.
void addGravitySection(io::Report& rep, const PdgainCase& c, const GravityModel& m, const problems::Presenter& pr,
                       const problems::Evaluator& ev) {
  rep.add(kSecG, Item{"/U", "U(q)", pr.scalar(m.U), false,
                      c.dh ? "U = -sum_i m_i g^T p_ci" : "U = -sum_i m_i g^T p_ci (payload included)"});
  rep.add(kSecG, Item{"/g", "g(q)", pr.vector(m.g), false, "g = (dU/dq)^T"});
  const std::string note = !c.qd                ? "the feedforward, in the desired values qd1..qdn"
                           : allNamedDesired(c) ? "the feedforward, in the case's desired values qd1..qdn"
                                                : "the feedforward at the case's qd";
  rep.add(kSecG, Item{"/g_qd", "g(qd)", Value::exprVector(feedforwardSymbolic(c, m, pr.groupBy())), false, note});
  if (auto num = feedforwardNumeric(c, m)) rep.add(kSecG, Item{"/g_qd", "g(qd)", Value::numberVector(*num), true, ""});
  if (ev.hasQ())
    if (auto v = ev.vector(m.g)) rep.add(kSecG, Item{"/g", "g at q", Value::numberVector(*v), true, ev.qNote()});
}

/// dg/dq = d^2U/dq^2 (symmetric), at the case's q with its spectral norm.
void addHessianSection(io::Report& rep, const GravityModel& m, const problems::Presenter& pr,
                       const problems::Evaluator& ev) {
  rep.add(kSecH, Item{"/dg_dq", "dg/dq", pr.matrix(m.H, true), false, "d^2U/dq^2, symmetric"});
  if (ev.hasQ())
    if (auto v = ev.matrix(m.H)) {
      rep.add(kSecH, Item{"/dg_dq", "dg/dq at q", Value::numberMatrix(*v, true), true, ev.qNote()});
      rep.add(kSecH, Item{"/dg_dq_norm", "||dg/dq|| at q", Value::number(spectralNorm(*v, true)), true, ""});
    }
}

/// U_i, U = sum U_i, g = (dU/dq)^T, g(qd), dg/dq, the argument for alpha, the gain conditions.
void addDerivation(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                   const problems::Presenter& pr) {
  const model::Robot& robot = c.robot;
  const int n = c.dof();
  const auto Ui = linkPotentials(c);
  for (int k = 0; k < n; ++k)
    rep.add(kSecD, Item{fmt::format("/steps/U_links/{}", k), fmt::format("U{}", k + 1), pr.scalar(Ui[static_cast<size_t>(k)]),
                        false, k == n - 1 && robot.payload ? "U_i = -m_i g^T p_ci (payload included)" : "U_i = -m_i g^T p_ci"});
  rep.add(kSecD, Item{"/steps/U", "U = " + std::string(n > 2 ? "U1 + ... + U" + std::to_string(n) : n == 2 ? "U1 + U2" : "U1"), pr.scalar(m.U), false, ""});
  rep.add(kSecD, Item{"/steps/g", "g(q) = (dU/dq)^T", pr.vector(m.g), false, "component i: dU/dq_i"});
  rep.add(kSecD, Item{"/steps/g_qd", "g(qd)", Value::exprVector(feedforwardSymbolic(c, m, pr.groupBy())), false,
                      "g(q) at q = qd (direct substitution): the feedforward"});
  rep.add(kSecD, Item{"/steps/dg_dq", "dg/dq = d^2U/dq^2", pr.matrix(m.H, true), false, "symmetric: the Hessian of U"});
  rep.add(kSecD, Item{"/steps/alpha/definition", "definition of alpha",
                      Value::text("||dg/dq|| = sqrt(lambda_max((dg/dq)^T dg/dq)) <= alpha for all q"),
                      false, ""});
  rep.add(kSecD, Item{"/steps/alpha/argument", "argument", Value::text(sa.method.empty() ? alphaKindName(sa.kind) : sa.method), false, ""});
  if (sa.C && !sa.numericOnly) rep.add(kSecD, Item{"/steps/alpha/C", "C (alpha = lambda_max(C))", Value::exprMatrix(n, n, *sa.C, true), false, ""});
  if (sa.kind == AlphaKind::Unbounded)
    rep.add(kSecD, Item{"/steps/alpha/exact", "alpha", Value::text("unbounded"), false, ""});
  else if (!sa.numericOnly)  // a DH robot's alpha has no exact form (docs/spatial.md)
    rep.add(kSecD, Item{"/steps/alpha/exact", sa.kind == AlphaKind::Exact ? "alpha (exact form)" : "alpha (upper bound, exact form)",
                        Value::expr(sa.value), false, ""});
  std::vector<std::string> conditions{"K_P,min > alpha (K_P,min the smallest diagonal element of K_P): sufficient for the "
                                      "global asymptotic stability of qd"};
  for (int i = 0; i < n; ++i)
    conditions.push_back(sa.support[static_cast<size_t>(i)]
                             ? fmt::format("K_P,{} > alpha", i + 1)
                             : fmt::format("K_P,{} > 0: row and column {} of dg/dq vanish identically", i + 1, i + 1));
  conditions.push_back("K_D > 0 (positive definite)");
  rep.add(kSecD, Item{"/steps/conditions", "gain conditions", Value::textList(conditions), false, ""});
}

}  // namespace robosolve::pdgain
