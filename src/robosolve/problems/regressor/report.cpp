#include "robosolve/problems/regressor/report.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/reader.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/core/sign.hpp"
#include "robosolve/io/robot.hpp"

namespace robosolve::regressor {

using io::Item;
using io::Value;

namespace {

using ExSet = std::set<ex, GiNaC::ex_is_less>;

std::string names(const std::vector<core::symbol>& s) {
  std::vector<std::string> out;
  for (const auto& x : s) out.push_back(x.get_name());
  return out.empty() ? "none" : core::join(out, ", ");
}

// Exam form of results: Y entries and tau through the trigonometric presenter, a collected on the
// known symbols (lengths first), then on the rest of the robot's geometry.
struct Shown {
  problems::Presenter pr;
  core::ExamForm coefficient;
};

Shown presenterFor(const RegressorCase& c, const Derived& d) {
  GiNaC::lst groupBy;
  for (const auto& s : d.known) groupBy.append(s);
  if (c.given || c.dh) return Shown{problems::Presenter::forJoints(d.prismatic), core::ExamForm(groupBy)};
  problems::Presenter pr(c.robot);
  for (const auto& s : pr.groupBy()) groupBy.append(s);
  return Shown{pr, core::ExamForm(groupBy)};
}

ex shownCoefficient(const Shown& sh, const ex& a) {
  if (GiNaC::is_a<GiNaC::add>(a)) return sh.coefficient.polynomial(a);
  return a;
}

Value shownY(const Shown& sh, const Parametrization& p, int n) {
  std::vector<ex> cells;
  for (int i = 0; i < n; ++i)
    for (int b = 0; b < p.rank(); ++b) cells.push_back(sh.pr.expr(p.Y[b][i]));
  return Value::exprMatrix(n, p.rank(), cells);
}

std::string tauLabel(const RegressorCase& c) {
  if (c.terms == Terms::Inertia) return "tau = M(q) qdd (terms \"inertia\")";
  if (c.terms == Terms::Gravity) return "tau = g(q) (terms \"gravity\")";
  std::string s = c.reference ? "tau = M(q) qdd_r + S(q, qdot) qdot_r + g(q)" : "tau = M(q) qdd + c(q, qdot) + g(q)";
  if (!c.friction.viscous.empty()) s += c.reference ? " + F_v qdot_r" : " + F_v qdot";
  if (!c.friction.coulomb.empty()) s += " + F_c sign(qdot)";
  return s;
}

// Unknown parameters of the case that tau never depends on (the reduction eliminates them).
std::vector<core::symbol> eliminated(const RegressorCase& c, const Derived& d) {
  ExSet known(d.known.begin(), d.known.end()), used(d.p.parameters.begin(), d.p.parameters.end());
  std::vector<ex> es;
  for (const auto& link : linkParameters(c)) {
    es.insert(es.end(), link.dynamic.begin(), link.dynamic.end());
    es.insert(es.end(), link.inertia.begin(), link.inertia.end());
  }
  for (const auto& v : c.friction.viscous) es.push_back(v);
  for (const auto& v : c.friction.coulomb) es.push_back(v);
  std::vector<core::symbol> out;
  ExSet seen;
  for (const auto& e : es) {
    auto syms = core::freeSymbols(e);  // by name: GiNaC's order changes from build to build
    std::sort(syms.begin(), syms.end(), [](const auto& a, const auto& b) { return a.get_name() < b.get_name(); });
    for (const auto& s : syms)
      if (!known.count(s) && !used.count(s) && seen.insert(s).second) {
        bool isKnown = false;
        for (const auto& k : (c.known ? *c.known : std::vector<core::symbol>{})) isKnown = isKnown || k.is_equal(s);
        if (!isKnown) out.push_back(s);
      }
  }
  return out;
}

void addNotes(io::Report& rep, const RegressorCase& c, const Derived& d) {
  if (c.given)
    problems::addJointsNote(rep, c.dof(), d.prismatic, "model given as expressions: every symbol not in \"known\" is a dynamic coefficient");
  else if (c.dh)
    problems::addJointsNote(rep, c.dof(), d.prismatic, "DH table: the DH parameters and gravity are known, the masses, CoMs and "
                                                       "inertias dynamic coefficients");
  else
    problems::addRobotNotes(rep, c.robot);
  rep.notes.push_back("unknown parameters (only in a): " + names(d.p.parameters));
  rep.notes.push_back("known symbols (may appear in Y): " + names(d.known));
  auto gone = eliminated(c, d);
  if (!gone.empty()) rep.notes.push_back("parameters that never affect tau (eliminated): " + names(gone));
  if (c.reference)
    rep.notes.push_back("Slotine-Li form: Y(q, qdot, qdot_r, qdd_r) a = M qdd_r + S qdot_r + g, S from the Christoffel symbols "
                        "(dqr_i, ddqr_i the reference velocity and acceleration)");
}

void addParametrization(io::Report& rep, const RegressorCase& c, const Derived& d, const Shown& sh) {
  const int n = c.dof();
  const std::string sec = "Linear parametrization";
  const Parametrization& p = d.p;
  if (p.rank() == 0) rep.notes.push_back("tau depends on no unknown parameter: p = 0, no regressor");
  if (p.rank() > 0)
    rep.add(sec, Item{"/Y", c.reference ? "Y(q, qdot, qdot_r, qdd_r)" : "Y(q, qdot, qdd)", shownY(sh, p, n), false,
                      fmt::format("{} x {}", n, p.rank())});
  std::vector<ex> a;
  for (const auto& x : p.a) a.push_back(shownCoefficient(sh, x));
  if (p.rank() > 0) rep.add(sec, Item{"/a", "a", Value::exprVector(a), false, "tau = Y a"});
  std::vector<ex> params(p.parameters.begin(), p.parameters.end());
  if (!params.empty()) rep.add(sec, Item{"/parameters", "unknown parameters", Value::exprVector(params), false, ""});
  rep.add(sec, Item{"/rank", "p (number of dynamic coefficients)", Value::integer(p.rank()), false, ""});
  bool rest = false;
  for (const auto& t : p.known) rest = rest || !t.isZero();
  if (rest) rep.add(sec, Item{"/tau_known", "tau_0 (free of unknowns)", sh.pr.vector(p.known), false, "tau = Y a + tau_0"});
}

void addChecks(io::Report& rep, const RegressorCase& c, const Derived& d) {
  const std::string sec = "Checks";
  bool zero = true;
  for (const auto& r : identityResidual(d.p, d.tau)) zero = zero && r.isZero();
  rep.add(sec, Item{"/checks/identity", "Y a - tau = 0", Value::text(zero ? "holds" : "fails"), false,
                    "symbolically, tau from the model's M, c (S), g"});
  std::mt19937 rng(7);
  const int n = c.dof(), p = d.p.rank();
  const int states = std::max(4, (2 * p + n - 1) / std::max(n, 1) + 2);
  int rows = 0;
  int r = stackedRank(d.p, states, rng, &rows);
  rep.add(sec, Item{"/checks/rank", "rank of Y stacked at random states", Value::integer(r), false,
                    fmt::format("{} states, {} x {}: {}", states, rows, p, r == p ? "full column rank, a is minimal" : "NOT full column rank")});
  Item minimal{"/checks/full_column_rank", "Y stacked has full column rank (no coefficient of a is a combination of the others)",
               Value::text(r == p ? "holds" : "fails"), false, ""};
  minimal.jsonOnly = true;  // the rank's note says it
  rep.add(sec, minimal);
}

// tau with the coefficients replaced by their expressions, reduced in the symbols of those expressions.
Parametrization physicalParametrization(const RegressorCase& c, const Derived& d, const GiNaC::exmap& defs, ExSet& phys) {
  std::vector<TrigPoly> tauPhys;
  for (const auto& t : d.tau) tauPhys.push_back(t.mapCoefficients([&](const ex& x) { return x.subs(defs).expand(); }));
  ExSet known(d.known.begin(), d.known.end());
  if (c.known)
    for (const auto& k : *c.known) known.insert(k);
  std::vector<core::symbol> syms;
  for (const auto& t : tauPhys)
    for (const auto& [k, x] : t.terms())
      for (const auto& s : core::freeSymbols(x))
        if (!core::isJointVariable(s.get_name()) && !known.count(s) && phys.insert(s).second) syms.push_back(s);
  std::sort(syms.begin(), syms.end(), [](const auto& a, const auto& b) { return a.get_name() < b.get_name(); });
  std::vector<Unknown> unknowns;
  for (const auto& s : syms) unknowns.push_back(Unknown{s, 0, static_cast<int>(unknowns.size()), s.get_name()[0] == 'I'});
  try {
    return parametrize(tauPhys, unknowns);
  } catch (const std::domain_error& e) {
    throw InputError("values", std::string("the coefficients' expressions: ") + e.what());
  }
}

// Given coefficients proportional in the physical parameters, a_j = r a_b (r free of them): a_j is dropped
// and its column, times r, added to a_b's.
struct Proportional {
  std::vector<std::string> relations;
  std::vector<std::vector<TrigPoly>> Y;
  std::vector<bool> dropped;
};

Proportional proportionalReduction(const Derived& d, const GiNaC::exmap& defs, const ExSet& phys, int n) {
  Proportional out{{}, d.p.Y, std::vector<bool>(d.p.a.size(), false)};
  const std::vector<ex>& a = d.p.a;
  for (size_t j = 0; j < a.size(); ++j)
    for (size_t b = 0; b < j && !out.dropped[j]; ++b) {
      if (out.dropped[b]) continue;
      ex ab = a[b].subs(defs).expand(), aj = a[j].subs(defs).expand();
      if (ab.is_zero()) continue;
      ex r = GiNaC::normal(aj / ab);
      bool free = true;
      for (const auto& s : phys) free = free && !r.has(s);
      if (!free) continue;
      out.dropped[j] = true;
      out.relations.push_back(io::formatText(a[j]) + " = " + io::formatText(GiNaC::normal(r * a[b])));
      for (int i = 0; i < n; ++i) {
        TrigPoly::Builder bld(n);
        bld.add(out.Y[b][i]);
        bld.add(out.Y[j][i], r);
        out.Y[b][i] = bld.build();
      }
    }
  return out;
}

// A given model whose coefficients have expressions in "values": is it minimal in those parameters?
void addGivenMinimality(io::Report& rep, const RegressorCase& c, const Derived& d, const Shown& sh) {
  GiNaC::exmap defs;
  std::vector<core::symbol> defined;
  for (const auto& s : d.p.parameters) {
    auto it = c.common.values.map.find(s);
    if (it != c.common.values.map.end() && !core::freeSymbols(it->second).empty()) {
      defs[s] = it->second;
      defined.push_back(s);
    }
  }
  if (defs.empty()) {
    rep.notes.push_back(fmt::format("the given coefficients are taken as independent: Y has full column rank {}, so they are "
                                    "minimal as given; whether they are minimal in physical parameters depends on their "
                                    "expressions (give them in \"values\" to check)", d.p.rank()));
    return;
  }
  ExSet phys;
  Parametrization pp = physicalParametrization(c, d, defs, phys);
  const std::vector<core::symbol> known = c.known ? *c.known : d.known;
  if (pp.rank() == d.p.rank()) {
    rep.notes.push_back(fmt::format("with the expressions of {} in \"values\" (known: {}), the {} given coefficients are minimal",
                                    names(defined), names(known), d.p.rank()));
    return;
  }
  const int n = c.dof();
  const std::string sec = "Minimality of the given coefficients";
  Proportional red = proportionalReduction(d, defs, phys, n);
  rep.notes.push_back(fmt::format("the {} given coefficients are NOT minimal: with the expressions of {} in \"values\" and {} known, "
                                  "tau needs only {}{}", d.p.rank(), names(defined), names(known), pp.rank(),
                                  red.relations.empty() ? "" : " (" + core::join(red.relations, "; ") + ")"));
  rep.add(sec, Item{"/reduced/relations", "relations among the given coefficients", Value::textList(red.relations), false, "", false,
                    /*prose=*/true});
  std::vector<ex> cells, kept;
  for (size_t b = 0; b < d.p.a.size(); ++b)
    if (!red.dropped[b]) kept.push_back(d.p.a[b]);
  const int p = static_cast<int>(kept.size());
  if (p == pp.rank()) {  // the proportionalities explain the whole reduction
    for (int i = 0; i < n; ++i)
      for (size_t b = 0; b < d.p.a.size(); ++b)
        if (!red.dropped[b]) cells.push_back(sh.pr.expr(red.Y[b][i]));
    rep.add(sec, Item{"/reduced/Y", "Y (minimal, in the given coefficients)", Value::exprMatrix(n, p, cells), false, ""});
    rep.add(sec, Item{"/reduced/a", "a (minimal)", Value::exprVector(kept), false, ""});
  }
  rep.add(sec, Item{"/reduced/Y_physical", "Y (minimal, physical parameters)", shownY(sh, pp, n), false, ""});
  std::vector<ex> physA;
  for (const auto& x : pp.a) physA.push_back(shownCoefficient(sh, x));
  rep.add(sec, Item{"/reduced/a_physical", "a (minimal, physical parameters)", Value::exprVector(physA), false, ""});
}

// Values of q, dq, ddq (and the case's values) for substitution.
GiNaC::exmap stateMap(const RegressorCase& c, const std::vector<ex>& q, const std::vector<ex>& qd, const std::vector<ex>& qdd) {
  GiNaC::exmap m = c.common.values.map;
  const auto& v = c.common.values;
  for (size_t i = 0; i < q.size(); ++i) m[core::q(static_cast<int>(i))] = v.subs(q[i]);
  for (size_t i = 0; i < qd.size(); ++i) m[core::dq(static_cast<int>(i))] = v.subs(qd[i]);
  for (size_t i = 0; i < qdd.size(); ++i) m[core::ddq(static_cast<int>(i))] = v.subs(qdd[i]);
  return m;
}

std::optional<double> numberAt(const ex& e, const GiNaC::exmap& m) {
  double x;
  if (!core::toDouble(e.subs(m, GiNaC::subs_options::no_pattern), x)) return std::nullopt;
  return x;
}

struct AtState {
  std::optional<Eigen::MatrixXd> Y;
  std::optional<Eigen::VectorXd> a, tau;
  std::vector<ex> Ysym;  // Y at the state, symbolic in what has no value
};

AtState atState(const RegressorCase& c, const Derived& d, const GiNaC::exmap& m) {
  const int n = c.dof(), p = d.p.rank();
  auto qs = core::qSymbols(n);
  AtState s;
  Eigen::MatrixXd Y(n, p);
  bool all = true;
  for (int i = 0; i < n; ++i)
    for (int b = 0; b < p; ++b) {
      ex e = d.p.Y[b][i].toEx(qs);
      auto v = numberAt(e, m);
      if (v)
        Y(i, b) = *v;
      else
        all = false;
      s.Ysym.push_back(e.subs(m, GiNaC::subs_options::no_pattern).expand());  // exact: pi/4, cos(5*pi/64)
    }
  if (all) s.Y = Y;
  Eigen::VectorXd a(p);
  bool aAll = true;
  for (int b = 0; b < p; ++b) {
    auto v = numberAt(d.p.a[b], c.common.values.map);
    if (v)
      a[b] = *v;
    else
      aAll = false;
  }
  if (aAll) s.a = a;
  if (s.Y && s.a) {
    Eigen::VectorXd t = *s.Y * *s.a;
    for (int i = 0; i < n; ++i) {
      auto v = numberAt(d.p.known[i].toEx(qs), m);
      if (!v) return s;
      t[i] += *v;
    }
    s.tau = t;
  }
  return s;
}

// tau of the numeric (CAS-free) model at the state: M qdd + c + g + friction.
std::optional<Eigen::VectorXd> numericModelTau(const RegressorCase& c, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                               const Eigen::VectorXd& qdd) {
  if (c.given || c.dh) return std::nullopt;  // a numeric model exists for planar chains
  auto nr = io::numericRobot(c.robot, c.common.values);
  if (!nr) return std::nullopt;
  model::NumericWorkspace ws(*nr);
  Eigen::MatrixXd M;
  Eigen::VectorXd cv, g;
  model::inertiaMatrix(*nr, q, ws, M);
  model::coriolisVector(*nr, q, qd, ws, cv);
  model::gravityVector(*nr, q, ws, g);
  if (c.terms == Terms::Inertia) return Eigen::VectorXd(M * qdd);
  if (c.terms == Terms::Gravity) return g;
  Eigen::VectorXd tau = M * qdd + cv + g;
  for (int i = 0; i < q.size(); ++i) {
    if (!c.friction.viscous.empty()) {
      auto fv = io::number(c.friction.viscous[i], c.common.values);
      if (!fv) return std::nullopt;
      tau[i] += *fv * qd[i];
    }
    if (!c.friction.coulomb.empty()) {
      auto fc = io::number(c.friction.coulomb[i], c.common.values);
      if (!fc) return std::nullopt;
      tau[i] += *fc * (qd[i] > 0 ? 1.0 : (qd[i] < 0 ? -1.0 : 0.0));
    }
  }
  return tau;
}

std::optional<Eigen::VectorXd> numbersOf(const std::vector<ex>& v, const GiNaC::exmap& m) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) {
    auto x = numberAt(v[i], m);
    if (!x) return std::nullopt;
    out[static_cast<Eigen::Index>(i)] = *x;
  }
  return out;
}

void addState(io::Report& rep, const RegressorCase& c, const Derived& d, const Shown& sh) {
  if (!c.common.q || c.reference || d.p.rank() == 0) return;
  const int n = c.dof(), p = d.p.rank();
  std::vector<ex> zero(n, ex(0));
  std::vector<ex> q = *c.common.q, qd = c.common.qdot ? *c.common.qdot : zero, qdd = c.qddot ? *c.qddot : zero;
  GiNaC::exmap m = stateMap(c, q, qd, qdd);
  const std::string sec = "At the state (q, qdot, qdd)";
  AtState s = atState(c, d, m);
  std::string note = "q = (" + [&] {
    std::vector<std::string> parts;
    for (const auto& x : q) parts.push_back(io::formatText(x));
    return core::join(parts, ", ");
  }() + ")" + (c.common.qdot ? "" : ", qdot = 0") + (c.qddot ? "" : ", qdd = 0");
  if (s.Y)
    rep.add(sec, Item{"/Y", "Y at the state", Value::numberMatrix(*s.Y), true, note});
  else
    rep.add(sec, Item{"/Y_at_state", "Y at the state", Value::exprMatrix(n, p, s.Ysym), false, note});
  if (s.a) rep.add(sec, Item{"/a", "a", Value::numberVector(*s.a), true, ""});
  if (!s.tau) return;
  rep.add(sec, Item{"/tau", "tau = Y a", Value::numberVector(*s.tau), true, ""});
  auto qn = numbersOf(q, m), qdn = numbersOf(qd, m), qddn = numbersOf(qdd, m);
  if (!qn || !qdn || !qddn) return;
  if (auto t = numericModelTau(c, *qn, *qdn, *qddn)) {
    double err = (*t - *s.tau).norm();
    rep.add(sec, Item{"/checks/numeric_model", "Y a = M qdd + c + g of the numeric model",
                      Value::text(err <= 1e-9 * std::max(1.0, t->norm()) ? "holds" : "fails"), true,
                      fmt::format("|difference| = {:.1e}", err)});
  }
  (void)sh;
}

// "motion": q(t) at the times, with qdot, qdd by differentiation; Y, tau there.
void addMotion(io::Report& rep, const RegressorCase& c, const Derived& d, const Shown& sh) {
  if (!c.motion || d.p.rank() == 0) return;
  const int n = c.dof(), p = d.p.rank();
  const core::symbol& t = core::sym("t");
  for (const auto& s : d.p.parameters)
    if (s.is_equal(t)) throw InputError("motion", "t is the time of the motion: the model may not use a symbol t");
  const std::string sec = "Along the motion";
  std::vector<ex> q, qd, qdd;
  for (int i = 0; i < n; ++i) {
    ex qi = c.common.values.subs(c.motion->q[i]);
    q.push_back(qi);
    qd.push_back(qi.diff(t));
    qdd.push_back(qi.diff(t, 2));
  }
  // The coefficients as symbols a1..ap when the case uses no such names (else their expressions).
  std::vector<ex> A;
  ExSet caseSymbols;
  for (const auto& s : d.p.parameters) caseSymbols.insert(s);
  for (const auto& s : d.known) caseSymbols.insert(s);
  for (int b = 0; b < p; ++b) {
    const core::symbol& s = core::sym(fmt::format("a{}", b + 1));
    A.push_back(c.given || caseSymbols.count(s) ? d.p.a[b] : ex(s));
  }
  const int T = static_cast<int>(c.motion->times.size());
  Eigen::MatrixXd Q(T, n), QD(T, n), QDD(T, n), TAU(T, n);
  bool tauNumeric = true;
  for (int k = 0; k < T; ++k) {
    GiNaC::exmap at{{t, core::exactNumber(c.motion->times[k])}};
    std::vector<ex> qk, qdk, qddk;
    for (int i = 0; i < n; ++i) {
      try {  // 1/t or sqrt(t) at t = 0: the motion or its derivatives have a pole there
        qk.push_back(core::substitute(q[i], at));
        qdk.push_back(core::substitute(qd[i], at));
        qddk.push_back(core::substitute(qdd[i], at));
      } catch (const std::exception& err) {
        throw InputError(fmt::format("motion.q[{}]", i),
                         fmt::format("the motion, its velocity or its acceleration cannot be evaluated at t = {:.6g}: {}",
                                     c.motion->times[k], core::evaluationFailure(err)));
      }
      double a, b, e;
      if (!core::toDouble(qk[i], a) || !core::toDouble(qdk[i], b) || !core::toDouble(qddk[i], e))
        throw InputError(fmt::format("motion.q[{}]", i), "does not evaluate to a number at t = " + io::formatNumber(c.motion->times[k], 4) +
                                                             " (give its symbols values)");
      Q(k, i) = a, QD(k, i) = b, QDD(k, i) = e;
    }
    GiNaC::exmap m = stateMap(c, qk, qdk, qddk);
    AtState s = atState(c, d, m);
    const std::string base = fmt::format("/motion/points/{}", k), label = fmt::format("t = {}", io::formatNumber(c.motion->times[k], 4));
    std::vector<ex> tauk;
    for (int i = 0; i < n; ++i) {
      ex e = 0;
      for (int b = 0; b < p; ++b) e += s.Ysym[i * p + b] * A[b];
      tauk.push_back((e + d.p.known[i].toEx(core::qSymbols(n)).subs(m, GiNaC::subs_options::no_pattern)).expand());
    }
    if (s.Y)
      rep.add(sec, Item{base + "/Y", "Y at " + label, Value::numberMatrix(*s.Y), true, ""});
    else
      rep.add(sec, Item{base + "/Y", "Y at " + label, Value::exprMatrix(n, p, s.Ysym), false, ""});
    rep.add(sec, Item{base + "/tau", "tau = Y a at " + label, Value::exprVector(tauk), false, ""});
    if (s.tau)
      TAU.row(k) = s.tau->transpose();
    else
      tauNumeric = false;
  }
  Eigen::VectorXd times = Eigen::Map<const Eigen::VectorXd>(c.motion->times.data(), T);
  rep.add(sec, Item{"/motion/times", "t", Value::numberVector(times), true, ""});
  rep.add(sec, Item{"/motion/q", "q(t) (one row per time)", Value::numberMatrix(Q), true, ""});
  rep.add(sec, Item{"/motion/qdot", "qdot(t)", Value::numberMatrix(QD), true, ""});
  rep.add(sec, Item{"/motion/qddot", "qdd(t)", Value::numberMatrix(QDD), true, ""});
  if (tauNumeric) {
    Eigen::VectorXd a(p);
    for (int b = 0; b < p; ++b) a[b] = numberAt(d.p.a[b], c.common.values.map).value_or(0.0);
    rep.add(sec, Item{"/motion/a", "a", Value::numberVector(a), true, ""});
    rep.add(sec, Item{"/motion/tau", "tau(t) (one row per time)", Value::numberMatrix(TAU), true, ""});
  }
  (void)sh;
}

// --steps: the candidate monomials, their contents, and how they were grouped.
void addSteps(io::Report& rep, const Derived& d, const Shown& sh) {
  const std::string sec = "Derivation";
  const Parametrization& p = d.p;
  std::vector<std::string> cand;
  for (const auto& c : p.candidates) {
    std::string s = io::formatText(c.monomial);
    if (!c.content.is_equal(1)) s += " (column content " + io::formatText(c.content) + ")";
    cand.push_back(s);
  }
  rep.add(sec, Item{"/steps/candidates", "monomials of the unknowns in tau (column candidates, in order)", Value::textList(cand), false,
                    "tau = sum_j k_j N_j mu_j"});
  std::vector<std::string> groups;
  for (int b = 0; b < p.rank(); ++b) {
    std::vector<std::string> parts;
    for (size_t j = 0; j < p.candidates.size(); ++j) {
      const auto& c = p.candidates[j];
      for (const auto& [k, factor] : c.contributions) {
        if (k != b) continue;
        std::string s = io::formatText(c.monomial);
        if (static_cast<int>(j) == p.base[b]) s += " (base)";
        if (!factor.is_equal(1)) s += " x " + io::formatText(factor);
        parts.push_back(s);
      }
    }
    groups.push_back(fmt::format("a{} = {}: {}", b + 1, io::formatText(shownCoefficient(sh, p.a[b])), core::join(parts, ", ")));
  }
  rep.add(sec, Item{"/steps/groups", "grouping (each column N_j = sum_b R_bj N_b adds R_bj k_j mu_j to a_b)", Value::textList(groups),
                    false, ""});
}

}  // namespace

io::Report regressorReport(const RegressorCase& c, const Derived& d, const RegressorOptions& opt) {
  io::Report rep = problems::newReport("regressor", c.common);
  Shown sh = presenterFor(c, d);
  addNotes(rep, c, d);
  rep.add("Dynamic model", Item{"/tau", "tau", sh.pr.vector(d.tau), false, tauLabel(c)});
  if (opt.steps) addSteps(rep, d, sh);
  addParametrization(rep, c, d, sh);
  addChecks(rep, c, d);
  if (c.given) addGivenMinimality(rep, c, d, sh);
  addState(rep, c, d, sh);
  addMotion(rep, c, d, sh);
  return rep;
}

}  // namespace robosolve::regressor
