#include "robosolve/problems/collision/collision.hpp"

#include <algorithm>
#include <cmath>
#include <memory>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/collision/simulate.hpp"
#include "robosolve/problems/units.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::collision {

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

struct Context {
  const CollisionCase& c;
  int n;
  problems::Presenter pr;
  problems::Evaluator ev;
  const model::DynamicModel& dyn;
};


std::optional<Eigen::VectorXd> numbers(const std::vector<ex>& v, const problems::Evaluator& ev) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) {
    const auto x = ev.value(v[i]);
    if (!x) return std::nullopt;
    out[static_cast<Eigen::Index>(i)] = *x;
  }
  return out;
}

/// The largest i (1-based) with |r_i| > 1e-9 max(1, max |r|): the last joint that sees the contact is on the link
/// hit (J_k^T has zero rows past joint k); 0 when nothing is detected.
int isolatedLink(const Eigen::VectorXd& r) {
  const double tol = 1e-9 * std::max(1.0, r.size() ? r.cwiseAbs().maxCoeff() : 0.0);
  for (Eigen::Index i = r.size(); i-- > 0;)
    if (std::fabs(r[i]) > tol) return static_cast<int>(i + 1);
  return 0;
}

std::string jointsSeeing(const Eigen::VectorXd& r) {
  const double tol = 1e-9 * std::max(1.0, r.size() ? r.cwiseAbs().maxCoeff() : 0.0);
  std::vector<std::string> on;
  for (Eigen::Index i = 0; i < r.size(); ++i)
    if (std::fabs(r[i]) > tol) on.push_back(std::to_string(i + 1));
  return core::join(on, ", ");
}

/// M qdot, S^T qdot = Mdot qdot - c, beta = g - S^T qdot, and T + U.
struct ResidualTerms {
  std::vector<TrigPoly> momentum, STqdot, beta;
  std::optional<TrigPoly> energy;
};

ResidualTerms residualTerms(const Context& x) {
  ResidualTerms t;
  const int n = x.n;
  t.momentum = core::timesRates(x.dyn.M);
  const std::vector<TrigPoly> Mdq = core::timesRates(core::timeDerivative(x.dyn.M, x.dyn.prismatic));
  TrigPoly T(n);
  for (int i = 0; i < n; ++i) {
    const size_t s = static_cast<size_t>(i);
    t.STqdot.push_back(Mdq[s] - x.dyn.terms.c[s]);
    t.beta.push_back(x.dyn.terms.g[s] - t.STqdot[s]);
    T = T + t.momentum[s].timesRate(i);
  }
  bool noGravity = true;  // g = 0: U = 0 (a constant)
  for (const auto& gi : x.dyn.terms.g) noGravity = noGravity && gi.isZero();
  if (x.dyn.terms.U) t.energy = T.scaled(GiNaC::numeric(1, 2)) + *x.dyn.terms.U;
  else if (noGravity) t.energy = T.scaled(GiNaC::numeric(1, 2));
  return t;
}

void addResidualTerms(io::Report& rep, const Context& x, const ResidualTerms& t) {
  const std::string sec = "Residual terms";
  rep.section(sec).notes.push_back("r = K (M qdot - p(0) - int_0^t (tau + S^T qdot - g + r) ds), r(0) = 0: r_dot = K (tau_ext - r), "
                                   "so r -> tau_ext with time constant 1/k_i");
  rep.add(sec, Item{"/K", "K (diagonal)", Value::exprVector(x.c.gains), false, ""});
  cartesian::addResult(rep, sec, "M", "M(q)", x.pr.matrix(x.dyn.M, true), x.ev);
  cartesian::addResult(rep, sec, "c", "c(q, qdot)", x.pr.vector(x.dyn.terms.c), x.ev, "from the Christoffel symbols of M(q)");
  cartesian::addResult(rep, sec, "g", "g(q)", x.pr.vector(x.dyn.terms.g), x.ev, x.dyn.terms.gNote);
  cartesian::addResult(rep, sec, "momentum", "p = M qdot", x.pr.vector(t.momentum), x.ev);
  cartesian::addResult(rep, sec, "ST_qdot", "S^T qdot = Mdot qdot - c", x.pr.vector(t.STqdot), x.ev,
                       "the same for every factorization with Mdot - 2S skew-symmetric");
  cartesian::addResult(rep, sec, "beta", "beta = g - S^T qdot", x.pr.vector(t.beta), x.ev, "r = K (p - p(0) - int (tau - beta + r) ds)");
  if (t.energy) {
    cartesian::addResult(rep, sec, "energy", "T + U", x.pr.scalar(*t.energy), x.ev,
                         "energy residual sigma = k0 (T + U - int (qdot^T tau + sigma) ds): sigma_dot = k0 (qdot^T tau_ext - sigma)");
  } else {
    rep.section(sec).notes.push_back("no U (g given as expressions, not as a potential): the energy residual needs T + U");
  }
}

void addContact(io::Report& rep, const Context& x, const Contact& ct) {
  const int n = x.n;
  const std::string sec = "Contact " + ct.name, key = "contacts/" + ct.name + "/";
  const cartesian::PointKinematics k = cartesian::pointKinematics(ct.point, x.c.source);
  const std::vector<TrigPoly> F = cartesian::constants(ct.F, n);
  std::vector<TrigPoly> tauExt, tauMin;
  TrigPoly power(n);
  for (int i = 0; i < n; ++i) {
    TrigPoly s(n);
    for (int r = 0; r < k.J.rows; ++r) s = s + k.J(r, i) * F[static_cast<size_t>(r)];
    tauExt.push_back(s);
    tauMin.push_back(x.dyn.terms.c[static_cast<size_t>(i)] + x.dyn.terms.g[static_cast<size_t>(i)] - s);
    power = power + s.timesRate(i);
  }
  std::vector<ex> rdot;
  for (int i = 0; i < n; ++i) rdot.push_back(x.c.gains[static_cast<size_t>(i)] * x.pr.expr(tauExt[static_cast<size_t>(i)]));
  const std::string label = ct.point.given ? "J" : fmt::format("J_{}", ct.point.link + 1);
  if (ct.point.at && x.c.source.robot) {
    const auto s = x.ev.value(*ct.point.at), l = x.ev.value(x.c.source.robot->joints[static_cast<size_t>(ct.point.link)].l);
    if (s && l && (*s < 0 || *s > *l))
      rep.section(sec).notes.push_back(fmt::format("at = {} is off link {} (0 <= at <= l_{}): the point is on its axis, beyond the link",
                                                   io::formatText(*ct.point.at), ct.point.link + 1, ct.point.link + 1));
  }
  std::vector<std::string> force;
  for (const auto& f : ct.F) force.push_back(io::formatText(f));
  rep.section(sec).notes.push_back(fmt::format("{}, F = ({}) in the base frame", cartesian::describePoint(ct.point), core::join(force, ", ")));
  cartesian::addResult(rep, sec, key + "J", label + "(q)", x.pr.matrix(k.J, false), x.ev);
  cartesian::addResult(rep, sec, key + "tau_ext", "tau_ext = " + label + "^T F", x.pr.vector(tauExt), x.ev);
  cartesian::addResult(rep, sec, key + "r_dot", "r_dot(t_c) = K tau_ext", Value::exprVector(rdot), x.ev, "at the impact t_c, r = 0");
  cartesian::addResult(rep, sec, key + "power", "qdot^T tau_ext = v_c^T F", x.pr.scalar(power), x.ev);
  cartesian::addResult(rep, sec, key + "tau_min_qddot", "tau giving qddot = 0: c + g - " + label + "^T F", x.pr.vector(tauMin), x.ev);
  const auto te = x.ev.vector(tauExt);
  if (!te) return;
  rep.add(sec, Item{"/" + key + "r_steady", "r in steady state = tau_ext", Value::numberVector(*te), true, ""});
  const int isolated = isolatedLink(*te);
  const bool detected = isolated > 0;
  const auto Fn = x.ev.vector(F);
  const bool noForce = Fn && Fn->stableNorm() == 0;
  rep.add(sec, Item{"/" + key + "detected_momentum", "detected by the momentum residual", Value::text(detected ? "yes" : "no"), true,
                    detected ? "" : noForce ? "F = 0" : "tau_ext = 0: F is along a singular direction of " + label + "^T"});
  if (const auto v = x.ev.hasQdot() ? x.ev.vector(core::timesRates(k.J)) : std::nullopt) {
    rep.add(sec, Item{"/" + key + "v_c", "v_c = " + label + " qdot", Value::numberVector(*v), true, ""});
    const auto p = x.ev.scalar(power);
    const bool seen = p && std::fabs(*p) > 1e-9 * std::max(1.0, te->stableNorm() * v->stableNorm());
    rep.add(sec, Item{"/" + key + "detected_energy", "detected by the energy residual", Value::text(seen ? "yes" : "no"), true,
                      seen ? "" : "qdot^T tau_ext = v_c^T F = 0: no power exchanged"});
  }
  rep.add(sec, Item{"/" + key + "isolated_link", "isolated link", Value::integer(isolated), true, ""});
  const bool correct = !ct.point.given && isolated == ct.point.link + 1;
  if (!ct.point.given)
    rep.add(sec, Item{"/" + key + "isolation_correct", "isolation finds the link hit", Value::text(correct ? "yes" : "no"), true,
                      correct    ? ""
                      : isolated ? fmt::format("the link hit is {}: joints past {} do not see F", ct.point.link + 1, isolated)
                                 : "not detected: tau_ext = 0"});
  if (detected)
    rep.section(sec).notes.push_back(fmt::format("r_dot(t_c) = K {}^T F: detected on joints {}; isolated link: {}", label,
                                                 jointsSeeing(*te), isolated));
}

/// The residual of a static equilibrium (r = g(q) - tau) or as given; its isolation.
std::optional<Eigen::VectorXd> addResidual(io::Report& rep, const Context& x) {
  const CollisionCase& c = x.c;
  const std::string sec = "Residual";
  std::optional<Eigen::VectorXd> r;
  if (c.r) {
    r = numbers(*c.r, x.ev);
    if (!r) throw InputError("r", "expected numbers (with the case's values)");
  } else if (c.tau || c.cartesianPD) {
    const auto g = x.ev.vector(x.dyn.terms.g);
    if (!g) throw InputError("q", "a static equilibrium's residual r = g(q) - tau needs q and every parameter as numbers");
    Eigen::VectorXd tau;
    if (c.tau) {
      const auto t = numbers(*c.tau, x.ev);
      if (!t) throw InputError("tau", "expected numbers (with the case's values)");
      tau = *t;
    } else {  // tau = J^T K_P (p_d - p) + g at rest
      const CartesianPD& law = *c.cartesianPD;
      const cartesian::PointKinematics k = cartesian::pointKinematics(law.point, c.source);
      const auto J = x.ev.matrix(k.J);
      const auto p = numbers(k.p, x.ev), pd = numbers(law.pd, x.ev), kp = numbers(law.kp, x.ev);
      if (!J || !p || !pd || !kp) throw InputError("tau.cartesian_pd", "expected numbers (with the case's values) for p_d, kp and the point");
      const Eigen::VectorXd Fc = kp->cwiseProduct(*pd - *p);
      rep.add(sec, Item{"/p", "the point's position at q", Value::numberVector(*p), true, cartesian::describePoint(law.point)});
      rep.add(sec, Item{"/F_control", "F = K_P (p_d - p)", Value::numberVector(Fc), true, "qdot = 0: the K_D term vanishes"});
      tau = J->transpose() * Fc + *g;
    }
    rep.add(sec, Item{"/tau", "tau", Value::numberVector(tau), true, "a static equilibrium: qdot = 0"});
    r = *g - tau;
    rep.section(sec).notes.push_back("static equilibrium: M qdd = 0 = tau + tau_ext - g, so r = tau_ext = g(q) - tau");
  } else {
    return std::nullopt;
  }
  rep.add(sec, Item{"/r", "r", Value::numberVector(*r), true, ""});
  const int isolated = isolatedLink(*r);
  rep.add(sec, Item{"/detected", "contact detected", Value::text(isolated ? "yes" : "no"), true, ""});
  rep.add(sec, Item{"/isolated_link", "isolated link", Value::integer(isolated), true,
                    isolated ? fmt::format("r is nonzero on joints {}", jointsSeeing(*r)) : ""});
  return r;
}

/// Every component of F seen (rank J_k^T = 2, 3 for a DH point), some, or none.
const char* identified(long rank, int dimensions) { return rank >= dimensions ? "complete" : rank >= 1 ? "partial" : "none"; }

void addEstimateItems(io::Report& rep, const std::string& sec, const std::string& key, const ForceEstimate& e, bool jsonOnly = false,
                      const std::optional<Eigen::Vector3d>& inFrame = std::nullopt) {
  const auto add = [&](Item item) {
    item.jsonOnly = jsonOnly;
    rep.add(sec, std::move(item));
  };
  add(Item{key + "/link", "link", Value::integer(e.link + 1), true, ""});
  if (inFrame) add(Item{key + "/at", fmt::format("at (frame {})", e.link + 1), Value::numberVector(*inFrame), true, ""});
  else add(Item{key + "/at", "at", Value::number(e.at), true, e.onLink ? "" : "outside the link (0 <= at <= l)"});
  add(Item{key + "/J", fmt::format("J_{} at q", e.link + 1), Value::numberMatrix(e.J), true, ""});
  add(Item{key + "/rank", fmt::format("rank J_{}^T", e.link + 1), Value::integer(e.rank), true, ""});
  add(Item{key + "/F", "F on the robot (base frame)", Value::numberVector(e.F), true, "F = (J^T)^# r"});
  add(Item{key + "/F_link", "F in the link frame", Value::numberVector(e.Flink), true,
           inFrame ? fmt::format("0R_{}^T F", e.link + 1) : "x along the link, y its normal"});
  add(Item{key + "/fit_error", "||J^T F - r||", Value::number(e.fitError), true, ""});
}

/// A force at that point that does not reproduce r: the contact is elsewhere (another point, another link, two contacts).
void addFitNote(io::Report& rep, const std::string& sec, const ForceEstimate& e, const Eigen::VectorXd& r) {
  if (e.fitError > 1e-6 * std::max(1.0, r.stableNorm()))
    rep.section(sec).notes.push_back("no force at this point gives r: ||J^T F - r|| = " + io::proseNumber(e.fitError) +
                                     " (the contact is elsewhere, or there are several)");
}

void addEstimate(io::Report& rep, const Context& x, const Eigen::VectorXd& r) {
  const CollisionCase& c = x.c;
  const Estimate& est = *c.estimate;
  const std::string sec = "Force estimate";
  const int isolated = isolatedLink(r);
  if (!est.link && isolated == 0) {
    rep.section(sec).notes.push_back("r = 0: no contact to estimate (identified: none)");
    rep.add(sec, Item{"/estimate/identified", "identified", Value::text("none"), true, ""});
    return;
  }
  const int link = est.link ? *est.link : isolated - 1;
  if (c.source.dh) {  // F = (J^T)^# r at the point of frame k, F_link = 0R_k^T F
    cartesian::PointSpec point;
    point.link = link;
    point.inFrame = est.inFrame;
    const auto J = x.ev.matrix(cartesian::pointKinematics(point, c.source).J);
    const auto R = x.ev.matrix(model::rotationOf(c.source.dhKin->T0[static_cast<size_t>(link + 1)]));
    std::optional<Eigen::Vector3d> at = Eigen::Vector3d::Zero();
    if (est.inFrame)
      for (int i = 0; i < 3; ++i) {
        const auto v = x.ev.value((*est.inFrame)[static_cast<size_t>(i)]);
        if (!v) at.reset();
        else if (at) (*at)[i] = *v;
      }
    if (!J || !R || !at) throw InputError(est.path, "needs q and every parameter of the robot as numbers");
    ForceEstimate e = estimateAtPoint(*J, *R, r);
    e.link = link;
    addEstimateItems(rep, sec, "/estimate", e, false, at);
    addFitNote(rep, sec, e, r);
    rep.add(sec, Item{"/estimate/identified", "identified", Value::text(identified(e.rank, 3)), true,
                      e.rank < 3 ? fmt::format("rank J^T = {} < 3: the component of F in the null space of J^T is not seen", e.rank) : ""});
    return;
  }
  const model::Robot& robot = *c.source.robot;
  const model::LinkAngle phi = model::linkAngles(robot)[static_cast<size_t>(link)];
  const auto phiN = x.ev.value(phi.expression());
  cartesian::PointSpec at0, at1;
  at0.link = at1.link = link;
  at0.at = 0;
  at1.at = 1;
  const auto A = x.ev.matrix(cartesian::pointKinematics(at0, c.source).J);
  const auto A1 = x.ev.matrix(cartesian::pointKinematics(at1, c.source).J);
  const auto length = x.ev.value(robot.joints[static_cast<size_t>(link)].l);
  if (!A || !A1 || !phiN || !length) throw InputError(est.path, "needs q and every parameter of the robot as numbers");
  const Eigen::MatrixXd B = *A1 - *A;  // J(s) = A + s B: the point moves along u(phi_k)
  if (est.unknownAt) {
    const int joints = link + 1;
    if (joints < 3)
      throw InputError(est.path + ".at", fmt::format("the contact location cannot be determined from r: link {} has {} joint{} up to it ({} "
                                                     "equation{} for 3 unknowns F_x, F_y, at); give the distance",
                                                     link + 1, joints, joints == 1 ? "" : "s", joints, joints == 1 ? "" : "s"));
    const std::vector<ForceEstimate> found = estimateWithUnknownDistance(*A, B, *phiN, *length, r);
    rep.section(sec).notes.push_back(fmt::format(
        "at unknown: J_{0}(s)^T F = r is linear in (F, z = s n_{0}^T F), solved exactly: {1}", link + 1,
        found.empty() ? "no solution" : found.size() == 1 ? "the one solution (estimate.candidates)" : "every solution in estimate.candidates"));
    for (size_t i = 0; i < found.size(); ++i) {
      ForceEstimate e = found[i];
      e.link = link;
      addEstimateItems(rep, sec, fmt::format("/estimate/candidates/{}", i), e, /*jsonOnly=*/found.size() == 1);
    }
    if (found.empty()) {
      rep.section(sec).notes.push_back("no solution: no force on this link gives r with one location (F along the link leaves the "
                                       "location unseen, or the joints' equations are dependent)");
      rep.add(sec, Item{"/estimate/identified", "identified", Value::text("none"), true, ""});
      return;
    }
    ForceEstimate best = found.front();
    best.link = link;
    addEstimateItems(rep, sec, "/estimate", best);
    addFitNote(rep, sec, best, r);
    rep.add(sec, Item{"/estimate/identified", "identified", Value::text(identified(best.rank, 2)), true, ""});
    return;
  }
  double s = *length;
  if (est.at) {
    const auto v = x.ev.value(*est.at);
    if (!v) throw InputError(est.path + ".at", "expected a number (with the case's values)");
    s = *v;
  }
  ForceEstimate e = estimateAtDistance(*A, B, s, *phiN, r);
  e.link = link;
  e.onLink = s >= -1e-9 * std::max(1.0, *length) && s <= *length * (1 + 1e-9) + 1e-9;
  addEstimateItems(rep, sec, "/estimate", e);
  addFitNote(rep, sec, e, r);
  rep.add(sec, Item{"/estimate/identified", "identified", Value::text(identified(e.rank, 2)), true,
                    e.rank < 2 ? "rank J^T < 2: the component of F in the null space of J^T is not seen" : ""});
}

/// A fault on joint j: r_j = k_j (int (u_j - alpha_j - r_j) ds - p_j), alpha_j = beta_j; r_dot_j = k_j (u_f - r_j).
void addFault(io::Report& rep, const Context& x, const ResidualTerms& t) {
  const Fault& f = *x.c.fault;
  const size_t j = static_cast<size_t>(f.joint);
  const std::string sec = fmt::format("Actuator fault on joint {}", f.joint + 1);
  const ex k = x.c.gains[j], r = core::sym(fmt::format("r{}", f.joint + 1)), time = core::sym("t");
  rep.section(sec).notes.push_back(fmt::format(
      "actuator {0} delivers u_{0} - u_f: to the residual above it is tau_ext,{0} = -u_f; the fault residual "
      "r_{0} = k_{0} (int (u_{0} - alpha_{0} - r_{0}) ds - p_{0}) has the opposite sign, so r_{0} -> +u_f", f.joint + 1));
  rep.add(sec, Item{"/fault/momentum", fmt::format("p_{} = (M qdot)_{}", f.joint + 1, f.joint + 1), Value::expr(x.pr.expr(t.momentum[j])), false, ""});
  rep.add(sec, Item{"/fault/alpha", fmt::format("alpha_{} = beta_{}", f.joint + 1, f.joint + 1), Value::expr(x.pr.expr(t.beta[j])), false, ""});
  rep.add(sec, Item{"/fault/r_dot", fmt::format("r_dot_{}", f.joint + 1), Value::expr(k * (f.uf - r)), false, ""});
  rep.add(sec, Item{"/fault/r_t", fmt::format("r_{}(t) from rest", f.joint + 1), Value::expr(f.uf * (1 - GiNaC::exp(-k * time))), false,
                    "constant u_f"});
  rep.add(sec, Item{"/fault/r_steady", "r in steady state", Value::expr(f.uf), false, ""});
  if (const auto v = x.ev.value(f.uf)) rep.add(sec, Item{"/fault/r_steady", "r in steady state", Value::number(*v), true, ""});
}

/// The residual observed on the robot hit by a contact from t_c on (simulate.hpp): r(t) -> tau_ext(t).
void addSimulation(io::Report& rep, std::vector<problems::OutputFile>& files, const Context& x, const ResidualTerms& t,
                   const CollisionOptions& opt) {
  const CollisionCase& c = x.c;
  const int n = x.n;
  const std::string sec = "Residual simulation";
  if (c.contacts.empty()) throw InputError("contacts", "missing field: --simulate needs a contact force");
  const Contact* ct = &c.contacts.front();
  for (const auto& k : c.contacts)
    if (c.simulation.contact && k.name == *c.simulation.contact) ct = &k;
  if (!x.ev.hasQ()) throw InputError("q", "missing field: --simulate starts from a numeric q (and qdot, default 0)");
  ResidualSimulationSpec spec;
  spec.q0 = Eigen::Map<const Eigen::VectorXd>(x.ev.qNumbers()->data(), n);
  spec.qdot0 = c.common.qdot ? cartesian::simulationVector(*c.common.qdot, x.ev, "qdot") : Eigen::VectorXd::Zero(n);
  spec.K = cartesian::simulationVector(c.gains, x.ev, "gains");
  for (int i = 0; i < n; ++i)
    if (!(spec.K[i] > 0)) throw InputError("gains", fmt::format("--simulate needs positive gains, k{} = {}", i + 1, spec.K[i]));
  spec.kp = c.simulation.kp ? cartesian::simulationVector(*c.simulation.kp, x.ev, "simulate.kp") : Eigen::VectorXd::Zero(n);
  spec.kd = c.simulation.kd ? cartesian::simulationVector(*c.simulation.kd, x.ev, "simulate.kd") : Eigen::VectorXd::Zero(n);
  spec.F = cartesian::simulationVector(ct->F, x.ev, ct->path + ".F");
  spec.tc = c.simulation.tc ? cartesian::simulationNumber(*c.simulation.tc, x.ev, "simulate.t_c") : 0.2;
  if (1 / spec.K.maxCoeff() < 1e-6)
    throw InputError("gains", fmt::format("--simulate: the residual's time constant 1/k = {:.3g} s is too short to integrate (at most "
                                          "k = 1e6)", 1 / spec.K.maxCoeff()));
  if (!c.simulation.duration && 6 / spec.K.minCoeff() > 1000)
    throw InputError("gains", fmt::format("--simulate: the residual's time constant 1/k = {:.3g} s: give simulate.duration",
                                          1 / spec.K.minCoeff()));
  spec.duration = c.simulation.duration ? cartesian::simulationNumber(*c.simulation.duration, x.ev, "simulate.duration")
                                        : spec.tc + 6 / spec.K.minCoeff();
  if (!(spec.tc >= 0)) throw InputError("simulate.t_c", "expected t_c >= 0");
  if (!(spec.duration > spec.tc)) throw InputError("simulate.duration", "expected a duration longer than t_c");
  const core::Values& values = c.common.values;
  const std::unique_ptr<model::NumericModel> plant = cartesian::numericPlant(c.source, values);
  const auto M = core::compile(x.dyn.M, values);
  const auto beta = core::compileColumn(t.beta, values);
  const auto J = core::compile(cartesian::pointKinematics(ct->point, c.source).J, values);
  if (!plant || !M || !beta || !J) throw InputError("values", "--simulate needs a value for every parameter");
  ResidualSimulation sim;
  try {
    sim = simulateResidual(*plant, ResidualObserver{*M, *beta, *J}, spec);
  } catch (const std::length_error& e) {
    throw InputError("simulate.duration", std::string(e.what()) + ": shorten the duration or lower the gains");
  } catch (const std::domain_error& e) {  // a state that overflows, or an M that is not positive definite
    const std::string why = e.what();
    if (why.find("positive definite") != std::string::npos)
      throw InputError(c.source.dh ? "robot.dh" : c.source.robot ? "robot.joints" : "model.M",
                       "--simulate: M(q) is not positive definite on the way (a massless link?): " + why);
    throw InputError("simulate.duration", "--simulate: " + why + " (the motion diverges: shorten the duration)");
  }
  const Eigen::VectorXd& rT = sim.r.back();
  const Eigen::VectorXd& extT = sim.tauExt.back();
  double before = 0;
  for (size_t k = 0; k < sim.t.size() && sim.t[k] < spec.tc; ++k) before = std::max(before, sim.r[k].cwiseAbs().maxCoeff());
  Eigen::VectorXd atTau(n), extAtTau(n);  // r_i and tau_ext,i one time constant 1/k_i after t_c
  for (int i = 0; i < n; ++i) {
    const double ti = spec.tc + 1 / spec.K[i];
    size_t k = 0;
    while (k + 1 < sim.t.size() && sim.t[k + 1] <= ti) ++k;
    atTau[i] = sim.r[k][i];
    extAtTau[i] = sim.tauExt[k][i];
  }
  rep.add(sec, Item{"/simulation/contact", "contact", Value::text(ct->name), true,
                    fmt::format("F from t_c = {:.4g} s; tau = g(q) + K_P (q(0) - q) - K_D qdot", spec.tc)});
  rep.add(sec, Item{"/simulation/t_c", "t_c [s]", Value::number(spec.tc), true, ""});
  rep.add(sec, Item{"/simulation/duration", "duration [s]", Value::number(spec.duration), true,
                    fmt::format("{} samples, dopri5 (abs/rel tolerance {:g})", sim.t.size(), spec.absTol)});
  rep.add(sec, Item{"/simulation/max_r_before_contact", "max |r| before t_c", Value::number(before), true, "no false alarm: r = 0 without contact"});
  rep.add(sec, Item{"/simulation/r_at_time_constant", "r_i(t_c + 1/k_i)", Value::numberVector(atTau), true,
                    "about (1 - 1/e) tau_ext,i = 0.632 tau_ext,i while tau_ext is nearly constant"});
  rep.add(sec, Item{"/simulation/tau_ext_at_time_constant", "tau_ext,i(t_c + 1/k_i)", Value::numberVector(extAtTau), true, ""});
  rep.add(sec, Item{"/simulation/final_r", "r(T)", Value::numberVector(rT), true, ""});
  rep.add(sec, Item{"/simulation/final_tau_ext", "tau_ext(T)", Value::numberVector(extT), true, ""});
  rep.add(sec, Item{"/simulation/final_error", "||r(T) - tau_ext(T)||", Value::number((rT - extT).norm()), true, ""});
  rep.add(sec, Item{"/simulation/rhs_evaluations", "dynamics evaluations", Value::integer(sim.rhsEvaluations), true, ""});
  if (!opt.csv.empty()) files.push_back({opt.csv, residualCsv(sim), fmt::format("r(t) ({} samples)", sim.t.size())});
  const std::string units = problems::axisUnit("force", c.source.prismatic);
  if (!opt.plot.empty())
    files.push_back({opt.plot, residualPlotSvg(sim, spec.tc, ct->point.given ? "J" : fmt::format("J_{}", ct->point.link + 1), units, c.common.name.empty() ? "momentum residual" : c.common.name),
                     "plot of r(t) against tau_ext(t)"});
}

}  // namespace

problems::Solution solveCollision(const CollisionCase& c, const CollisionOptions& opt) {
  const cartesian::Source& s = c.source;
  const int n = s.dof();
  io::Report rep = problems::newReport("collision", c.common);
  cartesian::addSourceNotes(rep, s);
  const Context x{c, n, s.presenter(), problems::Evaluator(c.common, n), s.model};
  if (c.common.q) rep.notes.push_back("state " + x.ev.qNote());
  const ResidualTerms t = residualTerms(x);
  addResidualTerms(rep, x, t);
  for (const auto& ct : c.contacts) addContact(rep, x, ct);
  const auto r = addResidual(rep, x);
  if (c.estimate && r) addEstimate(rep, x, *r);
  if (c.fault) addFault(rep, x, t);
  problems::Solution out{std::move(rep), {}};
  problems::runSimulation(opt.simulate, opt.plot, opt.csv, [&] { addSimulation(out.report, out.files, x, t, opt); });
  cartesian::requireFiniteNumbers(out.report);
  return out;
}

namespace {
std::vector<problems::Flag> collisionFlags(CollisionOptions& o) {
  return {{"--simulate", "simulate the robot hit by a contact force and its residual r(t)", &o.simulate, ""},
          {"--plot", "plot r(t) against tau_ext(t) into this SVG file (implies --simulate)", &o.plot, "", ".svg"},
          {"--csv", "write t, q(t), r(t), tau_ext(t) into this CSV file (implies --simulate)", &o.csv, "", ".csv"}};
}
}  // namespace

problems::Kind& kind() {
  static problems::KindOf<CollisionCase, CollisionOptions> k{
      "collision", "momentum-residual collision detection, isolation and force estimation", "docs/collision.md",
      readCollisionCase, solveCollision, collisionFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::collision
