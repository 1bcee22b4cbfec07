// The constrained kind's report sections: the constraint, the completion and [E F], the reduced inertia, the
// constraint force lambda(q, qdot, u) with the reduced dynamics, the control law, the derivation (--steps) and
// the desired profile.
#include "robosolve/problems/constrained/parts.hpp"

#include <cmath>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/problems/constrained/multiplier.hpp"
#include "robosolve/problems/constrained/present.hpp"

namespace robosolve::constrained {

using core::columnMatrix;

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

Value presentedMatrix(const Context& x, const TrigMatrix& m) { return x.pr.matrix(m, false); }

// Entries of adj / det as expressions (E, F): each entry a fraction with the determinant as denominator.
Value overDet(const Context& x, const TrigMatrix& adj) {
  std::vector<ex> cells;
  for (const auto& p : adj.data) cells.push_back(ratio(x.pr.expr(p), x.detShown));
  return Value::exprMatrix(adj.rows, adj.cols, cells);
}

void addNumericMatrix(io::Report& rep, const std::string& sec, const Context& x, const std::string& ptr,
                      const std::string& label, const TrigMatrix& m, bool needsQdot, double divideBy = 1) {
  if (!x.ev.hasQ() || (needsQdot && !x.ev.hasQdot())) return;
  if (auto v = x.ev.matrix(m)) rep.add(sec, Item{ptr, label, Value::numberMatrix(*v / divideBy), true, ""});
}

// Does vdot_d = (J_y F)^# (y_d'' - J_y_dot qdot + J_y (E A_dot + F D_dot) qdot) reduce to y_d''?
bool commandIsProfileAcceleration(const ConstrainedModel& m, const Tracked& t) {
  if (m.n - m.k != 1) return false;
  const TrigPoly JyAdjF = multiply(t.Jy, m.adjF)(0, 0);
  const TrigPoly JyDrift = multiply(t.Jy, columnMatrix(m.drift))(0, 0);
  const TrigPoly JydotQdot = timesRates(t.Jydot)[0];
  return (JyAdjF - m.det).isZero() && (JyDrift - m.det * JydotQdot).isZero();
}

}  // namespace

void addConstraint(io::Report& rep, const Context& x, const ConstrainedModel& m) {
  const std::string sec = "Constraint";
  std::vector<std::string> origin;
  for (const auto& s : x.c.constraints)
    origin.push_back(s.h ? "given" : fmt::format("{} on the {} {} = {}", pointName(s.link, s.at), x.c.dh ? "plane" : "line",
                                                 axisName(s.axis), io::formatText(s.value)));
  rep.add(sec, Item{"/h", "h(q)", x.pr.vector(m.h), false, core::join(origin, "; ")});
  rep.add(sec, Item{"/A", "A(q) = dh/dq", presentedMatrix(x, m.A), false, ""});
  if (x.ev.hasQ())
    if (auto v = x.ev.vector(m.h)) rep.add(sec, Item{"/h", "h at q", Value::numberVector(*v), true, ""});
  addNumericMatrix(rep, sec, x, "/A", "A at q", m.A, false);
}

void addCompletion(io::Report& rep, const Context& x, const ConstrainedModel& m, const Completion& comp) {
  const std::string sec = "Completion and inverse";
  rep.add(sec, Item{"/D", "D(q)", presentedMatrix(x, m.D), false, comp.note});
  rep.add(sec, Item{"/det_AD", "det [A; D]", x.pr.scalar(m.det), false, ""});
  rep.add(sec, Item{"/adj_AD", "adj [A; D] = det [A; D] [E F]", presentedMatrix(x, m.adj), false,
                    "[A; D]^-1 = [E F] = 1/det [A; D] adj [A; D]"});
  rep.add(sec, Item{"/E", "E(q)", overDet(x, m.adjE), false, ""});
  rep.add(sec, Item{"/F", "F(q)", overDet(x, m.adjF), false, ""});
  rep.add(sec, Item{"/A_dot", "A_dot(q, qdot)", presentedMatrix(x, m.Adot), false, ""});
  rep.add(sec, Item{"/D_dot", "D_dot(q, qdot)", presentedMatrix(x, m.Ddot), false, ""});
  rep.add(sec, Item{"/v", "v = D(q) qdot", x.pr.vector(m.v), false, ""});
  std::vector<std::string> meaning;
  for (size_t i = 0; i < comp.meaning.size(); ++i)
    meaning.push_back(comp.meaning[i].empty() ? fmt::format("v{} = row {} of D times qdot (no simpler meaning found)", i + 1, i + 1)
                                              : comp.meaning[i]);
  rep.add(sec, Item{"/v_meaning", "meaning of v", meaning.size() == 1 ? Value::text(meaning[0]) : Value::textList(meaning), false, "",
                    false, /*prose=*/true});
  if (!x.ev.hasQ()) return;
  auto det = x.ev.scalar(m.det);
  addNumericMatrix(rep, sec, x, "/D", "D at q", m.D, false);
  if (!det) return;
  rep.add(sec, Item{"/det_AD", "det [A; D] at q", Value::number(*det), true,
                    std::fabs(*det) < 1e-9 ? "singular at q: D does not complete A here" : ""});
  if (std::fabs(*det) < 1e-9) return;
  addNumericMatrix(rep, sec, x, "/E", "E at q", m.adjE, false, *det);
  addNumericMatrix(rep, sec, x, "/F", "F at q", m.adjF, false, *det);
  addNumericMatrix(rep, sec, x, "/A_dot", "A_dot at (q, qdot)", m.Adot, true);
  addNumericMatrix(rep, sec, x, "/D_dot", "D_dot at (q, qdot)", m.Ddot, true);
  if (x.ev.hasQdot())
    if (auto v = x.ev.vector(m.v)) rep.add(sec, Item{"/v", "v at (q, qdot)", Value::numberVector(*v), true, ""});
}

// F^T M F = adjF^T M adjF / det^2, each entry in the shorter of product and canonical form.
namespace {

// F^T M F's entries as printed: adj_F^T M adj_F in the shorter of product and canonical form, over det^2.
std::vector<ex> reducedInertiaShown(const Context& x, const ConstrainedModel& m) {
  const int r = m.n - m.k;
  std::vector<ex> cells;
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j) {
      GiNaC::exvector prod;
      for (int a = 0; a < m.n; ++a)
        for (int b = 0; b < m.n; ++b)
          if (!m.M(a, b).isZero())
            prod.push_back(m.adjF(a, i).toEx(x.qs) * m.M(a, b).toEx(x.qs) * m.adjF(b, j).toEx(x.qs));
      ex num = shorterForm(m.reducedNumerator(i, j), GiNaC::add(prod), x.form, x.qs);
      cells.push_back(ratio(num, GiNaC::pow(x.detShown, 2)));
    }
  return cells;
}

}  // namespace

void addReducedInertia(io::Report& rep, const Context& x, const ConstrainedModel& m) {
  const std::string sec = "Reduced inertia";
  const int r = m.n - m.k;
  const std::vector<ex> cells = reducedInertiaShown(x, m);
  Value shown = r == 1 ? Value::expr(cells[0]) : Value::exprMatrix(r, r, cells, true);
  rep.add(sec, Item{"/reduced_inertia", "F^T M F", shown, false, "= adj_F^T M adj_F / det[A; D]^2"});
  if (!x.ev.hasQ()) return;
  auto det = x.ev.scalar(m.det);
  auto num = x.ev.matrix(m.reducedNumerator);
  if (!det || !num || std::fabs(*det) < 1e-9) return;
  Eigen::MatrixXd R = *num / (*det * *det);
  Eigen::LLT<Eigen::MatrixXd> llt(R);
  rep.add(sec, Item{"/reduced_inertia", "F^T M F at q", r == 1 ? Value::number(R(0, 0)) : Value::numberMatrix(R, true),
                    true, llt.info() == Eigen::Success ? "positive definite" : "NOT positive definite: check M"});
}

namespace {

/// vdot_c = vdot_d + K_v (v_d - v) with v = D qdot (vdot_d alone without K_v).
std::vector<TrigPoly> commandedAcceleration(const Context& x, const ConstrainedModel& m) {
  const int r = m.n - m.k;
  const auto vdotD = pseudoAccelerationSymbols(r), vd = indexedSymbols("vd", r);
  std::vector<TrigPoly> a;
  for (int i = 0; i < r; ++i) {
    TrigPoly ai = TrigPoly::constant(m.n, vdotD[static_cast<std::size_t>(i)]);
    if (x.c.kv)
      for (int j = 0; j < r; ++j) {
        const ex K = (*x.c.kv)[static_cast<std::size_t>(i * r + j)];
        if (!K.is_zero()) ai += (TrigPoly::constant(m.n, vd[static_cast<std::size_t>(j)]) - m.v[static_cast<std::size_t>(j)]).scaled(K);
      }
    a.push_back(std::move(ai));
  }
  return a;
}

/// lambda_c = lambda_d + K_f (lambda_d - lambda_m), lambda_m the measured constraint force (lambda_d alone without K_f).
std::vector<ex> commandedForce(const Context& x, const ConstrainedModel& m) {
  const auto lambda = indexedSymbols("lambda_m", m.k);
  std::vector<ex> out;
  for (int i = 0; i < m.k; ++i) {
    ex li = x.c.lambdaD[static_cast<std::size_t>(i)];
    if (x.c.kf)
      for (int j = 0; j < m.k; ++j)
        li += (*x.c.kf)[static_cast<std::size_t>(i * m.k + j)] * (x.c.lambdaD[static_cast<std::size_t>(j)] - lambda[static_cast<std::size_t>(j)]);
    out.push_back(li);
  }
  return out;
}

/// The closed loop under the law with feedback: (vdot_d - vdot) + K_v (v_d - v) = 0 and (I + K_f)(lambda_m - lambda_d) = 0
/// (the measured force is the true one).
std::vector<io::Relation> closedLoop(const Context& x, const ConstrainedModel& m) {
  const int r = m.n - m.k;
  const auto vdotD = pseudoAccelerationSymbols(r), vdot = indexedSymbols("vdot", r), vd = indexedSymbols("vd", r),
             v = indexedSymbols("v", r), lambda = indexedSymbols("lambda_m", m.k);
  std::vector<io::Relation> out;
  for (int i = 0; i < r; ++i) {
    ex lhs = vdotD[static_cast<std::size_t>(i)] - vdot[static_cast<std::size_t>(i)];
    if (x.c.kv)
      for (int j = 0; j < r; ++j)
        lhs += (*x.c.kv)[static_cast<std::size_t>(i * r + j)] * (vd[static_cast<std::size_t>(j)] - v[static_cast<std::size_t>(j)]);
    out.push_back({lhs, "=", 0});
  }
  for (int i = 0; i < m.k; ++i) {
    ex lhs = 0;
    for (int j = 0; j < m.k; ++j) {
      const ex K = (i == j ? ex(1) : ex(0)) + (x.c.kf ? (*x.c.kf)[static_cast<std::size_t>(i * m.k + j)] : ex(0));
      lhs += K * (lambda[static_cast<std::size_t>(j)] - x.c.lambdaD[static_cast<std::size_t>(j)]);
    }
    out.push_back({lhs, "=", 0});
  }
  return out;
}

}  // namespace

void addControlLaw(io::Report& rep, const Context& x, const ConstrainedModel& m) {
  const std::string sec = "Control law";
  const int r = m.n - m.k;
  const bool feedback = x.c.kv || x.c.kf;
  const std::vector<TrigPoly> a = commandedAcceleration(x, m);
  const std::vector<ex> lambdaC = commandedForce(x, m);
  // the formulas keep the command as a name (vdot_c, given below), as the law is written; the numbers use a itself
  std::vector<ex> shownCommand;
  for (const auto& s : x.c.kv ? indexedSymbols("vdot_c", r) : pseudoAccelerationSymbols(r)) shownCommand.push_back(s);
  const auto scaledQdd = scaledDesiredAcceleration(m, shownCommand);
  const ControlLaw shownLaw = controlLaw(m, shownCommand, lambdaC), law = controlLaw(m, a, lambdaC);
  std::vector<ex> qdd, tau;
  for (int i = 0; i < m.n; ++i) {
    qdd.push_back(ratio(x.pr.expr(scaledQdd[i]), x.detShown));
    // M_i. (det qdd_d) / det + (c + g - A^T lambda_d)_i, the products left unexpanded (as the law reads)
    GiNaC::exvector prod;
    for (int j = 0; j < m.n; ++j)
      if (!m.M(i, j).isZero() && !scaledQdd[j].isZero()) prod.push_back(x.pr.expr(m.M(i, j)) * x.pr.expr(scaledQdd[j]));
    tau.push_back(ratio(GiNaC::add(prod), x.detShown) + x.pr.expr(shownLaw.rest[i]));
  }
  rep.add(sec, Item{"/lambda_d", "lambda_d", Value::exprVector(x.c.lambdaD), false, "the desired constraint force"});
  if (x.c.kv)
    rep.add(sec, Item{"/velocity_command", "vdot_c = vdot_d + K_v (v_d - v)", x.pr.vector(a), false,
                      fmt::format("v = D qdot; v_d ({}) the desired v", r == 1 ? "vd" : "vd1, vd2, ...")});
  if (x.c.kf)
    rep.add(sec, Item{"/force_command", "lambda_c = lambda_d + K_f (lambda_d - lambda_m)", Value::exprVector(lambdaC), false,
                      m.k == 1 ? "lambda_m the measured constraint force" : "lambda_m1, lambda_m2, ... the measured constraint forces"});
  const std::string a_ = x.c.kv ? "vdot_c" : "vdot_d", l_ = x.c.kf ? "lambda_c" : "lambda_d";
  rep.add(sec, Item{"/qddot_d", fmt::format("qdd_d = F {} - (E A_dot + F D_dot) qdot", a_), Value::exprVector(qdd), false, ""});
  rep.add(sec, Item{"/tau", "tau", Value::exprVector(tau), false,
                    feedback ? fmt::format("tau = M (F {} - (E A_dot + F D_dot) qdot) + c + g - A^T {}", a_, l_)
                             : "tau = M (F vdot_d - (E A_dot + F D_dot) qdot) + c + g - A^T lambda_d: vdot = vdot_d, lambda = lambda_d"});
  if (feedback)
    rep.section(sec).notes.push_back("the simulation (when asked) applies the law without feedback: with the exact model and "
                                     "a start on the desired motion, v = v_d and lambda = lambda_d, so the feedback terms stay zero");
  if (x.c.kf) {  // I + K_f singular: the force error is not regulated
    GiNaC::matrix IK(m.k, m.k);
    for (int i = 0; i < m.k; ++i)
      for (int j = 0; j < m.k; ++j) IK(i, j) = (i == j ? ex(1) : ex(0)) + (*x.c.kf)[static_cast<std::size_t>(i * m.k + j)];
    if (x.c.common.values.subs(IK.determinant()).expand().is_zero())
      rep.section(sec).notes.push_back("WARNING: I + K_f is singular: the closed loop does not fix lambda = lambda_d");
  }
  if (feedback)
    rep.add(sec, Item{"/closed_loop", "closed loop", Value::relationList(closedLoop(x, m)), false,
                      "vdot = vdot_c and lambda = lambda_c: e_v = v_d - v obeys e_v' + K_v e_v = 0, and with lambda_m = lambda "
                      "(I + K_f)(lambda - lambda_d) = 0 gives lambda = lambda_d where I + K_f is nonsingular"});
  if (!x.ev.hasQ() || !x.ev.hasQdot()) return;
  auto det = x.ev.scalar(m.det);
  auto in = x.ev.vector(law.inertial);
  auto rest = x.ev.vector(law.rest);
  if (det && in && rest && std::fabs(*det) > 1e-9)
    rep.add(sec, Item{"/tau", "tau at (q, qdot)", Value::numberVector(*in / *det + *rest), true,
                      feedback ? "with the values of vdot_d, lambda_d, vd, lambda_m and the gains" : "with values.vdot_d and lambda_d"});
  else if (feedback)
    rep.section(sec).notes.push_back("tau at (q, qdot) needs values for vdot_d, vd, lambda_m (and the gains)");
  if (auto l = io::numbers(x.c.lambdaD, x.c.common.values))
    rep.add(sec, Item{"/lambda_d", "lambda_d", Value::numberVector(*l), true, ""});
}

namespace {

// More terms than this in lambda (or in the reduced dynamics) is a page, not a formula: the numbers at the
// state are given instead (a 4R arm under two constraints has thousands).
constexpr size_t kReadableTerms = 400;

// ... and building one stops at this many terms (the case's own budget is not spent on it).
constexpr double kFormulaBudget = 20000;

size_t termsOf(const std::vector<TrigPoly>& ps) {
  size_t t = 0;
  for (const auto& p : ps) t += p.terms().size();
  return t;
}

// lambda and vdot at (q, qdot) with the case's u, in numbers (M, c, g, A, A_dot qdot, [E F] evaluated, then
// Eigen): the same formulas as multiplier.hpp, whatever the size of the symbolic ones.
void addConstraintForceAtState(io::Report& rep, const std::string& sec, const Context& x, const ConstrainedModel& m) {
  if (!x.c.u) return;
  auto& notes = rep.section(sec).notes;
  const auto withheld = [&](const std::string& why) { notes.push_back("lambda and vdot at (q, qdot, u) are not given: " + why); };
  if (!x.ev.hasQ() || !x.ev.hasQdot()) return withheld("they need numeric q and qdot");
  const auto u = io::numbers(*x.c.u, x.c.common.values);
  if (!u) return withheld("u needs a number for every entry (give the values)");
  const auto M = x.ev.matrix(m.M), A = x.ev.matrix(m.A), adjF = x.ev.matrix(m.adjF);
  const auto c = x.ev.vector(m.c), g = x.ev.vector(m.g), Adq = x.ev.vector(timesRates(m.Adot)), drift = x.ev.vector(m.drift);
  const auto det = x.ev.scalar(m.det);
  std::vector<TrigPoly> rates;
  for (int j = 0; j < m.n; ++j) rates.push_back(TrigPoly::rate(m.n, j));
  const auto qdot = x.ev.vector(rates);
  if (!M || !A || !adjF || !c || !g || !Adq || !drift || !det || !qdot)
    return withheld("M, c, g and A need a value for every parameter");
  const Eigen::VectorXd force = *u - *c - *g;
  Eigen::FullPivLU<Eigen::MatrixXd> luM(*M);
  Eigen::FullPivLU<Eigen::MatrixXd> luW;
  if (luM.isInvertible()) luW.compute(*A * luM.solve(A->transpose()));
  if (!luM.isInvertible())
    notes.push_back("lambda at (q, qdot, u) is not given: M is singular at q");
  else if (!luW.isInvertible())
    notes.push_back("lambda at (q, qdot, u) is not given: A M^-1 A^T is singular at q (the constraints' rows are dependent there)");
  else
    rep.add(sec, Item{"/lambda", "lambda at (q, qdot, u)", Value::numberVector(-luW.solve(*A * luM.solve(force) + *Adq)), true, ""});
  const Eigen::VectorXd Aq = *A * *qdot;
  if (Aq.norm() > 1e-9 * (1 + qdot->norm())) {
    notes.push_back(fmt::format("vdot at (q, qdot, u) is not given: the reduced dynamics hold on the constraint, and "
                                "the case's qdot has |A qdot| = {}", io::proseNumber(Aq.norm())));
    return;
  }
  if (std::fabs(*det) < 1e-12) return notes.push_back("vdot at (q, qdot, u) is not given: det [A; D] = 0 at q");
  const Eigen::MatrixXd F = *adjF / *det;
  Eigen::FullPivLU<Eigen::MatrixXd> luR(F.transpose() * *M * F);
  if (!luR.isInvertible()) return notes.push_back("vdot at (q, qdot, u) is not given: F^T M F is singular at q");
  const Eigen::VectorXd vdot = luR.solve(F.transpose() * (force + *M * *drift / *det));
  rep.add(sec, Item{"/vdot", "vdot at (q, qdot, u)", m.n - m.k == 1 ? Value::number(vdot(0)) : Value::numberVector(vdot), true,
                    "the pseudo-acceleration the input u gives"});
}

}  // namespace

void addConstraintForce(io::Report& rep, const Context& x, const ConstrainedModel& m) {
  const std::string sec = "Constraint force and reduced dynamics";
  const int r = m.n - m.k;
  std::vector<ex> u;
  for (const auto& s : inputSymbols(m.n)) u.push_back(s);
  const auto tooLong = [&](const std::string& what, const std::string& terms) {
    rep.section(sec).notes.push_back(fmt::format("{} has {} terms: not printed (more than {}); give u with q and qdot "
                                                 "for its value", what, terms, kReadableTerms));
  };
  const std::string lambdaRule = "lambda(q, qdot, u) = -(A M^-1 A^T)^-1 (A M^-1 (u - c - g) + A_dot qdot)";
  try {
    core::TermBudget scope(kFormulaBudget);  // a formula nobody reads is not built past this
    const Multiplier mu = constraintMultiplier(m, u);
    const size_t terms = termsOf(mu.numerator) + mu.denominator.terms().size();
    if (mu.denominator.isZero())
      rep.section(sec).notes.push_back(lambdaRule + ": A M^-1 A^T is singular for every q (M is singular, or "
                                                    "the constraints' rows are dependent), so the dynamics do not determine lambda");
    else if (terms > kReadableTerms)
      tooLong(lambdaRule, std::to_string(terms));
    else {
      std::vector<ex> lambda;
      if (m.k == 1) {  // -(A adj(M) (u - c - g) + det(M) A_dot qdot) / (A adj(M) A^T), products kept
        const TrigMatrix adjM = core::adjugate(m.M);
        const auto Adq = timesRates(m.Adot);
        ex num = core::determinant(m.M).toEx(x.qs) * Adq[0].toEx(x.qs), den = 0;
        for (int a = 0; a < m.n; ++a)
          for (int b = 0; b < m.n; ++b) {
            const ex AadjM = m.A(0, b).toEx(x.qs) * adjM(b, a).toEx(x.qs);
            num += AadjM * (u[a] - m.c[a].toEx(x.qs) - m.g[a].toEx(x.qs));
            den += AadjM * m.A(0, a).toEx(x.qs);
          }
        lambda.push_back(cancelledRatio(-num, den, x.form));
      } else {
        const ex den = x.pr.expr(mu.denominator);
        for (const auto& p : mu.numerator) lambda.push_back(ratio(x.pr.expr(p), den));
      }
      rep.add(sec, Item{"/lambda", "lambda(q, qdot, u)", Value::exprVector(lambda), false,
                        "lambda = -(A M^-1 A^T)^-1 (A M^-1 (u - c - g) + A_dot qdot) for M qdd + c + g = u + A^T lambda"});
    }
  } catch (const core::TermBudgetExceeded&) {
    tooLong(lambdaRule, "more than " + core::termCount(kFormulaBudget));
  }
  const std::string reducedRule = "the reduced dynamics F^T M F vdot = F^T (u - c - g - M F_dot v)";
  try {
    core::TermBudget scope(kFormulaBudget);
    const std::vector<TrigPoly> rhs = reducedDynamicsRhs(m, u);
    const size_t terms = termsOf(rhs) + termsOf(m.reducedNumerator.data);
    if (terms > kReadableTerms) {
      tooLong(reducedRule, std::to_string(terms));
    } else {
      std::vector<core::symbol> vdot;
      for (int i = 0; i < r; ++i) vdot.push_back(core::sym(r == 1 ? std::string("vdot") : fmt::format("vdot{}", i + 1)));
      const ex det2 = GiNaC::pow(x.detShown, 2);
      const std::vector<ex> inertia = reducedInertiaShown(x, m);
      std::vector<io::Relation> rows;
      for (int i = 0; i < r; ++i) {
        ex lhs = 0;
        for (int j = 0; j < r; ++j) lhs += inertia[i * r + j] * vdot[j];
        // sum_a adj_F(a, i) (det (u - c - g)_a + (M drift)_a), products kept
        ex product = 0;
        for (int a = 0; a < m.n; ++a) {
          ex inner = m.det.toEx(x.qs) * (u[a] - m.c[a].toEx(x.qs) - m.g[a].toEx(x.qs));
          for (int b = 0; b < m.n; ++b) inner += m.M(a, b).toEx(x.qs) * m.drift[b].toEx(x.qs);
          product += m.adjF(a, i).toEx(x.qs) * inner;
        }
        rows.push_back({lhs, "=", ratio(shorterForm(rhs[i], product, x.form, x.qs), det2)});
      }
      rep.add(sec, Item{"/reduced_dynamics", "reduced dynamics F^T M F vdot = F^T (u - c - g - M F_dot v)",
                        Value::relationList(rows), false,
                        "on the constraint (qdot = F v, F_dot v = -(E A_dot + F D_dot) qdot), v = D qdot; u = (u1, ..., u_n) the joint input"});
    }
  } catch (const core::TermBudgetExceeded&) {
    tooLong(reducedRule, "more than " + core::termCount(kFormulaBudget));
  }
  addConstraintForceAtState(rep, sec, x, m);
}

// --steps: the derivation in the exam's order (each step's intermediate result).
void addSteps(io::Report& rep, const Context& x, const ConstrainedModel& m, const model::DynamicTerms& dyn) {
  const std::string sec = "Derivation";
  for (int k = 0; k < m.n; ++k) {
    TrigMatrix dM(m.n, m.n, m.n);
    for (size_t e = 0; e < dM.data.size(); ++e) dM.data[e] = m.M.data[e].diff(k, core::q(k), m.inCoefficients[k]);
    rep.add(sec, Item{fmt::format("/steps/dM_dq/{}", k), fmt::format("dM/dq{}", k + 1), x.pr.matrix(dM, true), false,
                      k == 0 ? "c_i = sum_jk Gamma_ijk dq_j dq_k, Gamma_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)" : ""});
  }
  if (dyn.U) rep.add(sec, Item{"/steps/U", "U(q)", x.pr.scalar(*dyn.U), false, "g(q) = (dU/dq)^T"});
  rep.add(sec, Item{"/steps/AD", "[A; D]", x.pr.matrix(stackRows(m.A, m.D), false), false,
                    "A = dh/dq (row i: the gradient of h_i), completed by D"});
  rep.add(sec, Item{"/steps/det_AD", "det [A; D]", x.pr.scalar(m.det), false,
                    "cofactor expansion; [A; D] adj [A; D] = det [A; D] I, so [A; D]^-1 = adj / det"});
  rep.add(sec, Item{"/steps/drift", "det [A; D] (E A_dot + F D_dot) qdot", x.pr.vector(m.drift), false,
                    "A_dot = sum_k dA/dq_k dq_k, D_dot likewise"});
  rep.add(sec, Item{"/steps/reduced_inertia_canonical", "det^2 F^T M F (canonical form)",
                    m.n - m.k == 1 ? x.pr.scalar(m.reducedNumerator(0, 0)) : x.pr.matrix(m.reducedNumerator, true), false,
                    "adj_F^T M adj_F, products turned into sums"});
  rep.add(sec, Item{"/steps/control", "the law",
                    Value::textList({"on the constraint A qdot = 0, so A qdd + A_dot qdot = 0; with v = D qdot, D qdd + D_dot qdot = vdot",
                                     "[A; D] qdd = (-A_dot qdot, vdot - D_dot qdot), so qdd = F vdot - (E A_dot + F D_dot) qdot",
                                     "tau = M (F vdot_d - (E A_dot + F D_dot) qdot) + c + g - A^T lambda_d in M qdd + c + g = tau + A^T lambda",
                                     "gives M (qdd - qdd_d) = A^T (lambda - lambda_d) with A (qdd - qdd_d) = 0 (A E = I, A F = 0)",
                                     "so (A M^-1 A^T)(lambda - lambda_d) = 0: lambda = lambda_d, and then qdd = qdd_d, vdot = vdot_d"}),
                    false, ""});
  if (x.c.kv || x.c.kf) {
    std::vector<std::string> fb;
    if (x.c.kv)
      fb.push_back("velocity feedback: vdot_c = vdot_d + K_v (v_d - v) takes the place of vdot_d in tau, so vdot = vdot_c: "
                   "e_v' + K_v e_v = 0 with e_v = v_d - v (e_v -> 0 for K_v > 0)");
    if (x.c.kf)
      fb.push_back("force feedback: lambda_c = lambda_d + K_f (lambda_d - lambda_m) takes the place of lambda_d in tau, so "
                   "lambda = lambda_c; with the measured lambda_m = lambda: (I + K_f)(lambda - lambda_d) = 0, lambda = lambda_d "
                   "where I + K_f is nonsingular");
    fb.push_back("the same argument as above with the commanded vdot_c, lambda_c: M (qdd - qdd_c) = A^T (lambda - lambda_c) and "
                 "A (qdd - qdd_c) = 0 give lambda = lambda_c and vdot = vdot_c");
    rep.add(sec, Item{"/steps/feedback", "the law with feedback", Value::textList(fb), false, ""});
  }
  if (x.c.trajectory)
    rep.add(sec, Item{"/steps/profile", "the profile",
                      Value::textList({"y(0) = from, y(Ts) = to, y' = y'' = 0 at both ends of each segment of length Ts",
                                       "gives the quintic 10 sigma^3 - 15 sigma^4 + 6 sigma^5, sigma = t/Ts, whose second derivative "
                                       "60 (sigma - 3 sigma^2 + 2 sigma^3)/Ts^2 vanishes at the switches: qdd is continuous"}),
                      false, ""});
}

void addProfile(io::Report& rep, const Context& x, const ConstrainedModel& m, const Tracked& t) {
  const std::string sec = "Trajectory";
  const TrajectorySpec& tr = *x.c.trajectory;
  const bool exact = commandIsProfileAcceleration(m, t);
  const std::string yname = t.name + ",d";
  ProfileFormulas f = profileFormulas(tr.cycle, tr.from, tr.to, tr.time, yname, exact ? "vdot_d" : yname + "''");
  rep.add(sec, Item{"/tracked", "tracked coordinate", Value::text(t.description), false, "", false, /*prose=*/true});
  rep.add(sec, Item{"/vdot_d_profile/position", yname + "(t)", Value::textList(f.position), false,
                    tr.cycle ? "quintic rest to rest, out and back in one period" : "quintic rest to rest", false,
                    /*prose=*/true});
  rep.add(sec, Item{"/vdot_d_profile/acceleration", exact ? "vdot_d(t) = " + yname + "''(t)" : yname + "''(t)",
                    Value::textList(f.acceleration), false, "", false, /*prose=*/true});
  // the tracked coordinate's own Jacobian: J_x for p_x, J_y for p_y, J_q3 for a joint
  const std::string J = "J_" + (t.name.rfind("p_", 0) == 0 ? t.name.substr(2) : t.name);
  rep.add(sec, Item{"/vdot_d_profile/command", "vdot_d",
                    Value::text(exact ? yname + "''(t)"
                                      : fmt::format("({0} F)^# ({1}'' - {0}_dot qdot + {0} (E A_dot + F D_dot) qdot)", J, yname)),
                    false, exact ? fmt::format("{0} F = 1 and {0} (E A_dot + F D_dot) qdot = {0}_dot qdot identically "
                                               "({0} = {1})",
                                               J, t.joint < 0 && !t.y ? "D" : "d" + t.name + "/dq")
                                 : J + " = d" + t.name + "/dq: the command that makes the coordinate follow the profile", false, /*prose=*/true});
}

}  // namespace robosolve::constrained
