#include "robosolve/problems/trajectory/trajectory.hpp"

#include <cmath>
#include <limits>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/sign.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/trajectory/output.hpp"
#include "robosolve/problems/trajectory/scaling.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::trajectory {

using io::Item;
using io::Value;

using core::sign;  // the Coulomb factor of a segment whose sign is not known in numbers

namespace {

const core::symbol& tSym() { return timeSymbol(); }

struct ModelTerms {
  core::TrigMatrix M;
  model::DynamicTerms d;
  GiNaC::lst groupBy;
};

ModelTerms modelTerms(const TrajectoryCase& c) {
  model::DynamicModel m = c.given ? model::DynamicModel::fromGiven(c.given->M, c.given->prismatic, c.given->g)
                          : c.dh  ? model::DynamicModel::fromDH(*c.dh, model::dhKinematics(*c.dh))
                                  : model::DynamicModel::fromRobot(c.robot);
  ModelTerms t{std::move(m.M), std::move(m.terms), {}};
  if (c.given || c.dh)
    for (int j = 0; j < t.M.rows; ++j)
      if (m.prismatic[j]) t.groupBy.append(core::q(j));
  return t;
}

}  // namespace

std::vector<bool> TrajectoryCase::prismatic() const {
  if (given) return given->prismatic;
  if (dh) return dh->prismatic();
  std::vector<bool> out;
  for (const auto& j : robot.joints) out.push_back(j.type == model::JointType::Prismatic);
  return out;
}

namespace {

SymbolicModel toSymbolic(const ModelTerms& t) {
  const int n = t.M.rows;
  const auto qs = core::qSymbols(n);
  SymbolicModel m;
  m.n = n;
  for (const auto& p : t.M.data) m.M.push_back(p.toEx(qs));
  for (const auto& p : t.d.c) m.c.push_back(p.toEx(qs));
  for (const auto& p : t.d.g) m.g.push_back(p.toEx(qs));
  return m;
}

// --------------------------------------------------------------------------------- symbolic torque
// tau(t) = M(q) qddot + c(q, qdot) + g(q) + Fv qdot, without the Coulomb term.
std::vector<ex> torqueWithoutCoulomb(const SymbolicModel& m, const std::vector<ex>& q, const std::optional<Friction>& f) {
  const int n = m.n;
  GiNaC::exmap sub;
  std::vector<ex> qd, qdd;
  for (int j = 0; j < n; ++j) {
    qd.push_back(q[j].diff(tSym()));
    qdd.push_back(q[j].diff(tSym(), 2));
    sub[core::q(j)] = q[j];
    sub[core::dq(j)] = qd[j];
  }
  std::vector<ex> tau;
  for (int i = 0; i < n; ++i) {
    ex s = m.c[i].subs(sub) + m.g[i].subs(sub);
    for (int j = 0; j < n; ++j) s += m.M[i * n + j].subs(sub) * qdd[j];
    if (f) s += f->viscous[i] * qd[i];
    tau.push_back(s.expand());
  }
  return tau;
}

// The Coulomb factor at a rest instant: sign(d^j q/dt^j) side^(j-1), j the first non-vanishing order.
ex coulombSignAt(const ex& q, const ex& instant, int side) {
  for (int j = 1; j <= 6; ++j) {
    ex d = q.diff(tSym(), j).subs(tSym() == instant).normal();
    if (!d.is_zero()) return sign(d) * ((j - 1) % 2 == 0 ? 1 : side);
  }
  return 0;
}

Value numberOrNull(std::optional<double> x) {
  return Value::number(x ? *x : std::numeric_limits<double>::quiet_NaN());
}
Value kValue(double k) { return std::isinf(k) ? Value::text("unbounded") : Value::number(k); }
Value integers(const std::vector<int>& v, int plus = 1) {
  Eigen::VectorXd x(v.size());
  for (size_t i = 0; i < v.size(); ++i) x[i] = v[i] + plus;
  Value out = Value::numberVector(x);
  out.kind = Value::Kind::Integer;
  return out;
}

struct Solver {
  const TrajectoryCase& c;
  const TrajectoryOptions& opt;
  io::Report& rep;
  ModelTerms terms;
  SymbolicModel model;
  std::optional<NumericModel> numeric;
  std::optional<Bounds> bounds;

  void addModel();
  void addTrajectory(problems::Solution& out);
  std::optional<MotionEvaluator> addInverseDynamics(const Motion& m, const std::string& base, const std::string& sec,
                                                    bool numericOnly);
  void addTauAt(const Motion& m, const std::optional<MotionEvaluator>& ev);
  std::optional<double> addScaling(const MotionEvaluator& ev);
  void addSamples();
  void addMinimumTime(problems::Solution& out);
  void addFiles(problems::Solution& out, const std::optional<MotionEvaluator>& ev, std::optional<double> k,
                bool minimumTime);
};

void Solver::addModel() {
  problems::Presenter pr = c.given || c.dh ? problems::Presenter(c.dof(), terms.groupBy) : problems::Presenter(c.robot);
  if (c.given) problems::addJointsNote(rep, c.dof(), c.given->prismatic, "model given as expressions");
  else if (c.dh) problems::addJointsNote(rep, c.dof(), c.dh->prismatic(), problems::kDHJointVariables);
  else problems::addRobotNotes(rep, c.robot);
  const std::string sec = "Dynamic model";
  rep.add(sec, Item{"/M", "M(q)", pr.matrix(terms.M, true), false, ""});
  rep.add(sec, Item{"/c", "c(q, qdot)", pr.vector(terms.d.c), false, "from the Christoffel symbols of M(q)"});
  rep.add(sec, Item{"/g", "g(q)", pr.vector(terms.d.g), false, terms.d.gNote});
  if (c.friction) {
    rep.add(sec, Item{"/friction/viscous", "Fv", Value::exprVector(c.friction->viscous), false, ""});
    rep.add(sec, Item{"/friction/coulomb", "Fc", Value::exprVector(c.friction->coulomb), false,
                      "tau_f = Fv qdot + Fc sign(qdot), at rest the sign of the coming (or ending) motion"});
  }
}

std::optional<MotionEvaluator> Solver::addInverseDynamics(const Motion& m, const std::string& base, const std::string& sec,
                                                          bool numericOnly) {
  auto ev = MotionEvaluator::make(m, model, c.friction, c.common.values);
  const int n = model.n;
  if (!numericOnly) {
    for (size_t k = 0; k < m.segments.size(); ++k) {
      const Segment& s = m.segments[k];
      std::vector<ex> tau = torqueWithoutCoulomb(model, s.q, c.friction);
      if (c.friction)
        for (int i = 0; i < n; ++i) {
          ex sg = ev ? ex(ev->segments()[k].coulombSign[i]) : ex(2);
          if (sg.is_equal(2)) sg = sign(s.q[i].diff(tSym()));
          tau[i] = tau[i] + c.friction->coulomb[i] * sg;
        }
      const std::string p = fmt::format("/trajectory/{}", k), seg = fmt::format("segment {}", k + 1);
      // the interval in the label of q(t) ("segment 1, 0 <= t <= T/2: q(t)"): from and to for scripts
      rep.add(sec, Item{p + "/from", seg + ": from", Value::expr(s.from), false, "", /*jsonOnly=*/true});
      rep.add(sec, Item{p + "/to", seg + ": to", Value::expr(s.to), false, "", /*jsonOnly=*/true});
      rep.add(sec, Item{p + "/q", fmt::format("{}, {} <= t <= {}: q(t)", seg, io::formatText(s.from), io::formatText(s.to)),
                        Value::exprVector(s.q), false, ""});
      if (opt.steps) {
        std::vector<ex> qd, qdd;
        for (const auto& q : s.q) {
          qd.push_back(q.diff(tSym()).expand());
          qdd.push_back(q.diff(tSym(), 2).expand());
        }
        rep.add(sec, Item{fmt::format("/steps/trajectory/{}/qdot", k), seg + ": qdot(t)", Value::exprVector(qd), false, ""});
        rep.add(sec, Item{fmt::format("/steps/trajectory/{}/qddot", k), seg + ": qddot(t)", Value::exprVector(qdd), false, ""});
      }
      rep.add(sec, Item{p + "/tau", seg + ": tau(t)", Value::exprVector(tau), false,
                        k == 0 ? "tau = M(q) qddot + c(q, qdot) + g(q)" + std::string(c.friction ? " + Fv qdot + Fc sign(qdot)" : "") : ""});
    }
  }
  if (!ev) return ev;
  const std::string nsec = numericOnly ? sec : "Inverse dynamics (numbers)";
  rep.add(nsec, Item{base + "/T", "T", Value::number(ev->T()), true, ""});
  for (size_t k = 0; k < ev->segments().size(); ++k) {
    const auto& s = ev->segments()[k];
    const std::string p = fmt::format("{}/segments/{}", base, k), lab = fmt::format("segment {}", k + 1);
    rep.add(nsec, Item{p + "/from", lab + ": from", Value::number(s.a), true, "", /*jsonOnly=*/true});  // in the labels below
    rep.add(nsec, Item{p + "/to", lab + ": to", Value::number(s.b), true, "", /*jsonOnly=*/true});
    rep.add(nsec, Item{p + "/tau_start", fmt::format("{}: tau at its start t = {:g} (right limit)", lab, s.a),
                       Value::numberVector(ev->at(k, s.a).tau()), true, ""});
    rep.add(nsec, Item{p + "/tau_end", fmt::format("{}: tau at its end t = {:g} (left limit)", lab, s.b),
                       Value::numberVector(ev->at(k, s.b).tau()), true, ""});
  }
  auto tauMax = maxAbsAlong(*ev, 0);
  Eigen::VectorXd mx(n), tm(n), sv(n), qdm(n), qddm(n);
  auto qdMax = maxAbsAlong(*ev, 1), qddMax = maxAbsAlong(*ev, 2);
  for (int i = 0; i < n; ++i) {
    mx[i] = tauMax[i].value;
    tm[i] = tauMax[i].t;
    sv[i] = tauMax[i].signedValue;
    qdm[i] = qdMax[i].value;
    qddm[i] = qddMax[i].value;
  }
  rep.add(nsec, Item{base + "/max_abs_tau", "max |tau_i|", Value::numberVector(mx), true, ""});
  rep.add(nsec, Item{base + "/t_max_abs_tau", "at t", Value::numberVector(tm), true, ""});
  if (base != "/minimum_time") {
    rep.add(nsec, Item{base + "/tau_at_max", "tau_i there", Value::numberVector(sv), true, ""});
    rep.add(nsec, Item{base + "/max_abs_qdot", "max |qdot_i|", Value::numberVector(qdm), true, ""});
    rep.add(nsec, Item{base + "/max_abs_qddot", "max |qddot_i|", Value::numberVector(qddm), true, ""});
  }
  return ev;
}

void Solver::addTauAt(const Motion& m, const std::optional<MotionEvaluator>& ev) {
  const std::string sec = "Torque at the given instants";
  const int n = model.n;
  for (size_t k = 0; k < c.at.size(); ++k) {
    const ex& instant = c.at[k];
    double x = 0;
    const bool isNum = core::toDouble(c.common.values.subs(instant), x);
    int seg = 0;
    if (ev && isNum) seg = ev->segmentOf(x);
    else if (m.segments.size() != 1) continue;
    const Segment& s = m.segments[seg];
    const bool atEnd = isNum && ev ? std::fabs(x - ev->segments()[seg].b) <= 1e-12 * ev->T() && x > ev->segments()[seg].a
                                   : (instant - s.to).expand().is_zero();
    // symbolic: the segment's torque at the instant, the Coulomb factor one-sided at rest
    std::vector<ex> tau = torqueWithoutCoulomb(model, s.q, c.friction);
    for (int i = 0; i < n; ++i) {
      tau[i] = tau[i].subs(tSym() == instant);
      if (c.friction) {
        ex v = s.q[i].diff(tSym()).subs(tSym() == instant).normal();
        ex sg = v.is_zero() ? coulombSignAt(s.q[i], instant, atEnd ? -1 : 1) : sign(v);
        tau[i] += c.friction->coulomb[i] * sg;
      }
      tau[i] = tau[i].expand();
    }
    const std::string lab = "t = " + io::formatText(instant);
    rep.add(sec, Item{fmt::format("/tau_at/{}/t", k), lab + ": t", Value::expr(instant), false, "", true});
    rep.add(sec, Item{fmt::format("/tau_at/{}/tau", k), lab + ": tau", Value::exprVector(tau), false, ""});
    if (!ev || !isNum) continue;
    State st = ev->at(seg, x);
    const std::string p = fmt::format("/tau_at/{}", k);
    rep.add(sec, Item{p + "/t", lab + ": t", Value::number(x), true, "", true});
    rep.add(sec, Item{p + "/q", lab + ": q", Value::numberVector(st.q), true, ""});
    rep.add(sec, Item{p + "/qdot", lab + ": qdot", Value::numberVector(st.qdot), true, ""});
    rep.add(sec, Item{p + "/qddot", lab + ": qddot", Value::numberVector(st.qddot), true, ""});
    rep.add(sec, Item{p + "/tau", lab + ": tau", Value::numberVector(st.tau()), true,
                      atEnd ? "left limit (end of the motion)" : ""});
  }
}

std::optional<double> Solver::addScaling(const MotionEvaluator& ev) {
  const std::string sec = "Uniform time scaling";
  const int n = model.n;
  ScalingResult r = uniformScaling(ev, *bounds);
  for (int i = 0; i < n; ++i)
    rep.add(sec, Item{fmt::format("/scaling/k_joint/{}", i), fmt::format("k{}", i + 1),
                      r.kJoint[i] ? kValue(*r.kJoint[i]) : numberOrNull(std::nullopt), true,
                      r.kJoint[i] ? "" : "no bound on this joint"});
  rep.add(sec, Item{"/scaling/k", "k", kValue(r.k), true,
                    "q_k(t') = q(t'/k); tau_k(k t) = A/k^2 + B/k + D, A = M qddot + c, B = Fv qdot, D = g + Fc sign(qdot)"});
  rep.add(sec, Item{"/scaling/T", "T_scaled = k T", kValue(r.k * ev.T()), true, ""});
  rep.add(sec, Item{"/scaling/feasible", "the given motion is feasible", Value::boolean(r.feasible), true, ""});
  rep.add(sec, Item{"/scaling/feasible_by_scaling", "feasible by scaling", Value::boolean(r.feasibleByScaling), true,
                    r.feasibleByScaling ? "" : "gravity (and Coulomb friction) alone break a bound: no k works"});
  if (r.critical.empty()) rep.add(sec, Item{"/scaling/critical", "critical instants", Value::numberVector(Eigen::VectorXd()), true, ""});
  const double s = r.k > 0 && std::isfinite(r.k) ? 1.0 / r.k : 1.0;
  for (size_t k = 0; k < r.critical.size(); ++k) {
    const auto& cr = r.critical[k];
    const std::string p = fmt::format("/scaling/critical/{}", k), lab = fmt::format("critical {}", k + 1);
    rep.add(sec, Item{p + "/t", lab + ": t", Value::number(cr.t), true, ""});
    if (r.feasibleByScaling) rep.add(sec, Item{p + "/t_scaled", lab + ": t_scaled = k t", Value::number(r.k * cr.t), true, ""});
    rep.add(sec, Item{p + "/joint", lab + ": joint", Value::integer(cr.joint + 1), true, ""});
    rep.add(sec, Item{p + "/bound", lab + ": bound", Value::text(boundName(cr.bound)), true, ""});
    if (!r.feasibleByScaling) {
      rep.add(sec, Item{p + "/static_torque", lab + ": static torque D(t)", Value::numberVector(cr.staticTorque), true, ""});
      continue;
    }
    State st = ev.at(cr.seg, cr.t);
    rep.add(sec, Item{p + "/tau_scaled", lab + ": tau of the scaled motion", Value::numberVector(st.tauScaled(s)), true, ""});
    rep.add(sec, Item{p + "/qdot_scaled", lab + ": qdot of the scaled motion", Value::numberVector(st.qdot * s), true, ""});
    rep.add(sec, Item{p + "/qddot_scaled", lab + ": qddot of the scaled motion", Value::numberVector(st.qddot * s * s), true, ""});
  }
  if (!r.feasibleByScaling || r.k == 0) return std::nullopt;
  auto tauMax = maxAbsAlong(ev, 0, s), qd = maxAbsAlong(ev, 1, s), qdd = maxAbsAlong(ev, 2, s);
  Eigen::VectorXd mx(n), tm(n), qdm(n), qddm(n);
  for (int i = 0; i < n; ++i) {
    mx[i] = tauMax[i].value;
    tm[i] = tauMax[i].t * r.k;
    qdm[i] = qd[i].value;
    qddm[i] = qdd[i].value;
  }
  rep.add(sec, Item{"/scaling/max_abs_tau", "scaled motion: max |tau_i|", Value::numberVector(mx), true, ""});
  rep.add(sec, Item{"/scaling/t_max_abs_tau", "at t'", Value::numberVector(tm), true, ""});
  rep.add(sec, Item{"/scaling/max_abs_qdot", "scaled motion: max |qdot_i|", Value::numberVector(qdm), true, ""});
  rep.add(sec, Item{"/scaling/max_abs_qddot", "scaled motion: max |qddot_i|", Value::numberVector(qddm), true, ""});
  if (opt.steps) {
    bool closedForm = true;
    for (int i = 0; i < n; ++i) {
      closedForm = closedForm && !bounds->qdotMax[i] && !bounds->qddotMax[i] &&
                   (!bounds->tauMax[i] || (bounds->tauMin[i] && *bounds->tauMin[i] == -*bounds->tauMax[i]));
      for (const auto& ge : model.g) closedForm = closedForm && c.common.values.subs(ge).is_zero();
    }
    if (closedForm && !c.friction) {
      auto orig = maxAbsAlong(ev, 0);
      double k = 0;
      for (int i = 0; i < n; ++i)
        if (bounds->tauMax[i]) k = std::max(k, std::sqrt(orig[i].value / *bounds->tauMax[i]));
      rep.add(sec, Item{"/steps/scaling/closed_form_k", "k = sqrt(max_i max_t |tau_i| / tau_max_i)", Value::number(k), true,
                        "g = 0, no friction, symmetric torque bounds"});
    }
  }
  return r.k;
}

void Solver::addSamples() {
  const std::string sec = "Scaling from samples";
  const auto& sp = *c.samples;
  const int n = model.n;
  std::vector<SamplePoint> pts;
  for (size_t k = 0; k < sp.points.size(); ++k) {
    const auto& p = sp.points[k];
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i)
      if (!core::toDouble(c.common.values.subs(p.q[i]), q[i]))
        throw InputError(fmt::format("samples.points[{}].q[{}]", k, i), "needs a numeric value (\"values\")");
    SamplePoint sp2;
    Eigen::MatrixXd M;
    Eigen::VectorXd cv;
    numeric->eval(q, Eigen::VectorXd::Zero(n), M, cv, sp2.g);
    for (int i = 0; i < n; ++i) {
      std::optional<double> tau;
      if (p.tau[i]) {
        double x;
        if (!core::toDouble(c.common.values.subs(*p.tau[i]), x))
          throw InputError(fmt::format("samples.points[{}].tau[{}]", k, i), "needs a numeric value (\"values\")");
        tau = x;
      }
      sp2.tau.push_back(tau);
    }
    pts.push_back(sp2);
  }
  SampleScaling r = sampleScaling(pts, *bounds);
  for (int i = 0; i < n; ++i)
    rep.add(sec, Item{fmt::format("/samples/k_joint/{}", i), fmt::format("k{}", i + 1),
                      r.kJoint[i] ? kValue(*r.kJoint[i]) : numberOrNull(std::nullopt), true, ""});
  rep.add(sec, Item{"/samples/k", "k", kValue(r.k), true, "scaled torque (tau - g(q))/k^2 + g(q)"});
  double T = 0;
  if (sp.T && core::toDouble(c.common.values.subs(*sp.T), T))
    rep.add(sec, Item{"/samples/T", "T_scaled = k T", kValue(r.k * T), true, ""});
  rep.add(sec, Item{"/samples/feasible", "the samples are feasible", Value::boolean(r.feasible), true, ""});
  rep.add(sec, Item{"/samples/feasible_by_scaling", "feasible by scaling", Value::boolean(r.feasibleByScaling), true, ""});
  if (r.critical.empty()) rep.add(sec, Item{"/samples/critical", "critical samples", Value::numberVector(Eigen::VectorXd()), true, ""});
  for (size_t k = 0; k < r.critical.size(); ++k) {
    const std::string p = fmt::format("/samples/critical/{}", k), lab = fmt::format("critical {}", k + 1);
    rep.add(sec, Item{p + "/index", lab + ": at point", Value::integer(r.critical[k].index), true, ""});
    rep.add(sec, Item{p + "/joint", lab + ": joint", Value::integer(r.critical[k].joint + 1), true, ""});
    rep.add(sec, Item{p + "/bound", lab + ": bound", Value::text(boundName(r.critical[k].bound)), true, ""});
  }
  const double s = r.k > 0 && std::isfinite(r.k) ? 1.0 / r.k : 1.0;
  for (size_t k = 0; k < pts.size(); ++k) {
    const std::string p = fmt::format("/samples/points/{}", k), lab = fmt::format("point {}", k);
    rep.add(sec, Item{p + "/g", lab + ": g(q)", Value::numberVector(pts[k].g), true, ""});
    Eigen::VectorXd ts(n);
    for (int i = 0; i < n; ++i)
      ts[i] = pts[k].tau[i] ? (*pts[k].tau[i] - pts[k].g[i]) * s * s + pts[k].g[i] : std::numeric_limits<double>::quiet_NaN();
    rep.add(sec, Item{p + "/tau_scaled", lab + ": tau of the scaled motion", Value::numberVector(ts), true, ""});
    double t;
    if (sp.points[k].t && core::toDouble(c.common.values.subs(*sp.points[k].t), t))
      rep.add(sec, Item{p + "/t_scaled", lab + ": t_scaled = k t", Value::number(r.k * t), true, ""});
  }
}

void Solver::addMinimumTime(problems::Solution& out) {
  const std::string sec = "Minimum time (rest to rest)";
  SymbolicBounds sb = *c.bounds;
  MinimumTimeResult r = minimumTime(*c.minimumTime, model, *numeric, sb, *bounds, c.common.values);
  rep.add(sec, Item{"/minimum_time/T", "T", Value::number(r.T), true, ""});
  rep.add(sec, Item{"/minimum_time/T", "T", Value::expr(r.Ts), false, "from the bounds active at the given numbers"});
  for (size_t k = 0; k < r.joints.size(); ++k) {
    const auto& o = r.joints[k];
    const std::string p = fmt::format("/minimum_time/joints/{}", k), lab = fmt::format("joint {}", o.joint + 1);
    auto num = [&](const char* key, const std::string& label, Value v) {
      rep.add(sec, Item{p + "/" + key, lab + ": " + label, std::move(v), true, ""});
    };
    rep.add(sec, Item{p + "/joint", lab + ": joint", Value::integer(o.joint + 1), true, "", true});
    num("T", "T", Value::number(o.T));
    num("t_switch", "t_switch", Value::number(o.tSwitch));
    num("t_dec_start", "t_dec_start", Value::number(o.tDecStart));
    num("t_coast", "t_coast", Value::number(o.tCoast));
    num("a_acc", "a_acc", Value::number(o.aAcc));
    num("a_dec", "a_dec", Value::number(o.aDec));
    num("v_peak", "v_peak", Value::number(o.vPeak));
    Eigen::Vector2d ab(o.aLo, o.aHi);
    num("a_bounds", "a_bounds [a_lo, a_hi]", Value::numberVector(ab));
    num("v_bound", "v_bound", numberOrNull(o.vBound));
    num("limited_by/acc", "acceleration limited by", Value::text(o.accBy));
    num("limited_by/dec", "deceleration limited by", Value::text(o.decBy));
    num("limited_by/v", "velocity limited by", o.vBy.empty() ? numberOrNull(std::nullopt) : Value::text(o.vBy));
    auto sym = [&](const char* key, const std::string& label, const ex& e) {
      rep.add(sec, Item{p + "/" + key, lab + ": " + label, Value::expr(e), false, ""});
    };
    rep.add(sec, Item{p + "/joint", lab + ": joint", Value::integer(o.joint + 1), false, "", true});
    sym("T", "T", o.Ts);
    sym("t_switch", "t_switch", o.tSwitchS);
    sym("t_dec_start", "t_dec_start", o.tDecStartS);
    sym("a_acc", "a_acc", o.aAccS);
    sym("a_dec", "a_dec", o.aDecS);
    sym("v_peak", "v_peak", o.vPeakS);
    rep.add(sec, Item{p + "/profile", lab + ": profile", Value::text(o.coast ? "bang-coast-bang" : "bang-bang"), false, ""});
  }
  rep.add(sec, Item{"/minimum_time/held", "held joints", integers(r.held), true, ""});
  rep.add(sec, Item{"/minimum_time/limiting", "limiting joints", integers(r.limiting), true, ""});
  auto ev = addInverseDynamics(r.motion, "/minimum_time", sec, true);
  if (ev) {
    ScalingResult check = uniformScaling(*ev, *bounds);
    rep.add(sec, Item{"/minimum_time/feasible", "every bound holds along the optimal motion",
                      Value::boolean(check.feasibleByScaling && check.k <= 1 + 1e-9), true, ""});
  }
  if (!c.trajectory) addFiles(out, ev, std::nullopt, true);  // with a trajectory: that one
}

// --plot and --csv of a motion (the case's trajectory, or the minimum-time motion when there is none)
void Solver::addFiles(problems::Solution& out, const std::optional<MotionEvaluator>& ev, std::optional<double> k,
                      bool minimumTime) {
  const std::string name = minimumTime ? "minimum-time motion" : "given motion";
  const std::string what = minimumTime ? "the minimum-time motion" : "the trajectory";
  const std::string field = minimumTime ? "values" : "trajectory";  // what lacks the numbers
  if (!opt.plot.empty()) {
    if (!ev) throw FileOptionError(field, "--plot: the motion needs numeric values to be drawn");
    out.files.push_back({opt.plot, plotSvg(*ev, bounds, k, c.common.name, c.prismatic(), name), "plot of " + what});
  }
  if (!opt.csv.empty()) {
    if (!ev) throw FileOptionError(field, "--csv: the motion needs numeric values to be sampled");
    out.files.push_back({opt.csv, samplesCsv(*ev, k), "samples of q, qdot, qddot, tau along " + what});
  }
}

void Solver::addTrajectory(problems::Solution& out) {
  const Motion& m = *c.trajectory;
  auto ev = addInverseDynamics(m, "/inverse_dynamics", "Motion and torque per segment", false);
  addTauAt(m, ev);
  std::optional<double> k;
  if (ev && bounds) k = addScaling(*ev);
  addFiles(out, ev, k, false);
}

std::optional<Bounds> numericBounds(const SymbolicBounds& b, const core::Values& values) {
  Bounds out;
  auto conv = [&](const std::vector<std::optional<ex>>& v, std::vector<std::optional<double>>& dst) {
    for (const auto& e : v) {
      if (!e) {
        dst.push_back(std::nullopt);
        continue;
      }
      double x;
      if (!core::toDouble(values.subs(*e), x)) return false;
      dst.push_back(x);
    }
    return true;
  };
  if (!conv(b.tauMax, out.tauMax) || !conv(b.tauMin, out.tauMin) || !conv(b.qdotMax, out.qdotMax) ||
      !conv(b.qddotMax, out.qddotMax))
    return std::nullopt;
  return out;
}

}  // namespace

SymbolicModel symbolicModel(const TrajectoryCase& c) { return toSymbolic(modelTerms(c)); }

problems::Solution solveTrajectory(const TrajectoryCase& c, const TrajectoryOptions& opt) {
  problems::Solution out;
  out.report = problems::newReport("trajectory", c.common);
  out.report.source = c.source;
  Solver s{c, opt, out.report, modelTerms(c), {}, std::nullopt, std::nullopt};
  s.model = toSymbolic(s.terms);
  s.numeric = NumericModel::compile(s.model, c.common.values);
  if (c.bounds) s.bounds = numericBounds(*c.bounds, c.common.values);
  s.addModel();
  if (c.trajectory) s.addTrajectory(out);
  if (c.samples || c.minimumTime) {
    if (!s.numeric) throw InputError("values", "samples and minimum_time need a value for every symbol of the model");
    if (!s.bounds) throw InputError("bounds", "samples and minimum_time need numeric bounds (\"values\")");
  }
  if (!c.trajectory && !c.minimumTime)  // samples only: points, no motion in time to draw
    for (const std::string* o : {&opt.plot, &opt.csv})
      if (!o->empty())
        throw FileOptionError("samples", fmt::format("{}: the case has samples only, no motion to draw or sample (give a "
                                                "\"trajectory\" or \"minimum_time\")",
                                                o == &opt.plot ? "--plot" : "--csv"));
  if (c.samples) s.addSamples();
  if (c.minimumTime) s.addMinimumTime(out);
  return out;
}

namespace {
std::vector<problems::Flag> trajectoryFlags(TrajectoryOptions& o) {
  return {{"--steps", "show q', q'' per segment and the closed-form scaling check", &o.steps, ""},
          {"--plot", "draw q(t), qdot(t), tau(t) with the bounds (original and scaled) into this SVG file", &o.plot, "", ".svg"},
          {"--csv", "write t, q, qdot, qddot, tau (original and scaled) into this CSV file", &o.csv, "", ".csv"}};
}
}  // namespace

problems::Kind& kind() {
  static problems::KindOf<TrajectoryCase, TrajectoryOptions> k{
      "trajectory", "torque along a motion, uniform time scaling under bounds, minimum time", "docs/trajectory.md",
      readTrajectoryCase, solveTrajectory, trajectoryFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::trajectory
