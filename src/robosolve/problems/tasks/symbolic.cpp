#include "robosolve/problems/tasks/symbolic.hpp"

#include <algorithm>
#include <random>

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/core/trig_zeros.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/task_space/reading.hpp"
#include "robosolve/problems/zero_sets.hpp"

namespace robosolve::tasks {

using core::ex;
using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

/// Formulas built for the symbolic answers of one case stop at this many terms (then a note says why).
constexpr double kSymbolicBudget = 100000;
/// Maximal minors examined for the rank of a wide Jacobian (C(n, m)).
constexpr std::size_t kMaxMinors = 35;

/// sin(...) and cos(...) replaced by 1: what is left of q_j is outside them.
struct OutsideTrig : GiNaC::map_function {
  ex operator()(const ex& e) override {
    if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) return 1;
    return e.map(*this);
  }
};

/// True when q_j is an argument of some sin or cos in e.
bool insideTrig(const ex& e, const ex& qj) {
  if ((GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) && e.has(qj)) return true;
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (insideTrig(e.op(i), qj)) return true;
  return false;
}

/// The variables an explicit J is read in: q_j, or a placeholder where q_j enters polynomially (a prismatic
/// position, kept in the coefficients as the robot route keeps it). A q_j both inside sin/cos and outside is an error.
std::vector<GiNaC::symbol> explicitVariables(const TaskSpec& t, int n) {
  std::vector<GiNaC::symbol> vars = core::qSymbols(n);
  OutsideTrig strip;
  for (int j = 0; j < n; ++j) {
    bool outside = false, inside = false;
    for (const auto& row : t.J)
      for (const auto& e : row) {
        outside = outside || strip(e).has(core::q(j));
        inside = inside || insideTrig(e, core::q(j));
      }
    if (!outside) continue;
    if (inside)
      throw InputError(t.path + ".J", fmt::format("q{0} enters both inside sin/cos (an angle) and outside them (a "
                                                  "position): a joint is one or the other",
                                                  j + 1));
    vars[static_cast<std::size_t>(j)] = GiNaC::symbol(fmt::format("position{}", j + 1));
  }
  return vars;
}

/// J of a task as trigonometric polynomials in q, the fixed joints substituted exactly.
TrigMatrix taskJacobian(const TasksCase& c, const TaskSpec& t) {
  if (t.kind == TaskKind::Distance)
    throw InputError(t.path, "a distance task's J = (p - p_t)^T J_p / rho has a square root: with q symbolic give a numeric "
                             "q (or task the point itself)");
  const auto qs = core::qSymbols(c.dof);
  SymbolicJacobian J = symbolicJacobian(c, t);
  TrigMatrix out;
  if (J.trig) {
    out = *J.trig;
  } else {
    const auto vars = explicitVariables(t, c.dof);
    out = TrigMatrix(J.rows, J.cols, c.dof);
    for (int i = 0; i < J.rows; ++i)
      for (int j = 0; j < J.cols; ++j) try {
          out(i, j) = TrigPoly::fromEx(J.entries[static_cast<std::size_t>(i * J.cols + j)], vars);
        } catch (const std::domain_error& e) {
          throw InputError(fmt::format("{}.J[{}][{}]", t.path, i, j),
                           std::string("with q symbolic an entry must be a polynomial in sines and cosines of q (give "
                                       "a numeric q otherwise): ") +
                               e.what());
        }
  }
  for (int i = 0; i < c.dof; ++i) {
    if (c.qFree[static_cast<std::size_t>(i)]) continue;
    const ex v = c.common.values.subs((*c.common.q)[static_cast<std::size_t>(i)]);
    for (auto& p : out.data) p = core::substituteJoint(p, i, v, qs);
  }
  return out;
}

/// Every choice of m columns out of n, in lexicographic order.
std::vector<std::vector<int>> columnChoices(int n, int m) {
  std::vector<std::vector<int>> out;
  std::vector<int> pick(static_cast<std::size_t>(m));
  for (int i = 0; i < m; ++i) pick[static_cast<std::size_t>(i)] = i;
  while (true) {
    out.push_back(pick);
    int i = m - 1;
    while (i >= 0 && pick[static_cast<std::size_t>(i)] == n - m + i) --i;
    if (i < 0) return out;
    ++pick[static_cast<std::size_t>(i)];
    for (int k = i + 1; k < m; ++k) pick[static_cast<std::size_t>(k)] = pick[static_cast<std::size_t>(k - 1)] + 1;
  }
}

TrigMatrix selectColumns(const TrigMatrix& J, const std::vector<int>& cols) {
  TrigMatrix out(J.rows, static_cast<int>(cols.size()), J.data.empty() ? 0 : J.data[0].angles());
  for (int i = 0; i < J.rows; ++i)
    for (std::size_t k = 0; k < cols.size(); ++k) out(i, static_cast<int>(k)) = J(i, cols[k]);
  return out;
}

/// Where a Jacobian loses rank: det J (square) or the common zeros of its maximal minors (wide), with
/// det(J J^T) = sum of the squared minors (Cauchy-Binet) for the reader.
struct RankLoss {
  std::string always;                // nonempty: rank-deficient for every q, and why
  std::string skipped;               // nonempty: not analysed, and why
  std::string detLabel;              // "det J_e", "det(J_e J_e^T)"
  ex detShown;                       // det J factored, or det(J J^T) as the sum of the squared factored minors
  std::vector<TrigPoly> minors;      // the nonzero maximal minors (square: det J)
  std::vector<std::vector<int>> minorColumns;
  problems::ZeroSet zeros;
};

/// det(J W^-1 J^T) = sum over column sets S of (prod_{j in S} 1/w_j) det(J_S)^2 (Cauchy-Binet, W diagonal), each
/// minor factored: l1^2*l2^2*s2^2 + ... reads where the expanded determinant does not.
ex cauchyBinet(const RankLoss& r, const std::vector<ex>& inverseWeights, const problems::Presenter& pr, int n) {
  const auto qs = core::qSymbols(n);
  ex sum = 0;
  for (std::size_t k = 0; k < r.minors.size(); ++k) {
    ex w = 1;
    for (int j : r.minorColumns[k]) w *= inverseWeights[static_cast<std::size_t>(j)];
    sum += w * GiNaC::pow(problems::factoredForm(core::factorTrig(r.minors[k], qs), pr), 2);
  }
  return sum;
}

RankLoss rankLoss(const TrigMatrix& J, const std::string& label, int n, const problems::Presenter& pr, const core::Values& values) {
  RankLoss out;
  const auto qs = core::qSymbols(n);
  const int m = J.rows;
  if (m > n) {
    out.always = fmt::format("{} rows > {} joints: rank {} <= {} < {} everywhere", m, n, label, n, m);
    return out;
  }
  const auto choices = columnChoices(n, m);
  if (choices.size() > kMaxMinors) {
    out.skipped = fmt::format("{} has {} maximal minors (more than {}): give a numeric q", label, choices.size(), kMaxMinors);
    return out;
  }
  try {
    core::TermBudget scope(kSymbolicBudget);
    if (m == n) {
      out.detLabel = "det " + label;
      const TrigPoly d = core::determinant(J);
      if (!d.isZero()) {
        out.minors.push_back(d);
        out.minorColumns.push_back(choices[0]);
      }
      out.detShown = problems::factoredForm(core::factorTrig(d, qs), pr);
    } else {
      out.detLabel = fmt::format("det({0} {0}^T)", label);
      for (const auto& cols : choices) {
        TrigPoly d = core::determinant(selectColumns(J, cols));
        if (d.isZero()) continue;
        out.minors.push_back(std::move(d));
        out.minorColumns.push_back(cols);
      }
      out.detShown = cauchyBinet(out, std::vector<ex>(static_cast<std::size_t>(n), ex(1)), pr, n);
    }
    if (out.minors.empty()) {
      out.always = fmt::format("every maximal minor of {} is zero: it has less than full rank {} for every q", label, m);
      return out;
    }
    out.zeros = problems::zeroSet(out.minors, n, values);
  } catch (const core::TermBudgetExceeded&) {
    out.skipped = fmt::format("the minors of {} exceed {} terms: give a numeric q", label, core::termCount(kSymbolicBudget));
  } catch (const std::length_error& e) {
    out.skipped = fmt::format("{}: {}", label, e.what());
  }
  return out;
}

void addRankLoss(io::Report& rep, const std::string& sec, const std::string& base, const std::string& label,
                 const RankLoss& r, const problems::Presenter& pr, const core::Values& values, bool steps) {
  if (!r.always.empty()) {
    rep.add(sec, Item{base + "/always", label + " loses rank", Value::text("for every q"), false, r.always});
    return;
  }
  if (!r.skipped.empty()) {
    rep.section(sec).notes.push_back(r.skipped);
    return;
  }
  rep.add(sec, Item{base + "/det", r.detLabel, Value::expr(r.detShown), false,
                    r.minors.size() > 1 && r.detLabel.rfind("det(", 0) == 0 ? "Cauchy-Binet: the squares of the maximal minors, added" : ""});
  const problems::ZeroSetWords words{label + " loses rank", "singular configuration", "singular configurations"};
  if (steps) problems::addZeroSetSteps(rep, base, words, r.zeros, pr);
  problems::addZeroSet(rep, sec, base, base, words, r.zeros, pr, values);
}

/// True when the fixed joints of a branch make every maximal minor of a task zero (the task itself is singular).
bool singularOn(const RankLoss& task, const core::ZeroBranch& b, int n) {
  if (!task.always.empty()) return true;
  if (!task.skipped.empty()) return false;
  const auto qs = core::qSymbols(n);
  for (TrigPoly m : task.minors) {
    for (const auto& [j, v] : b.fixed) m = core::substituteJoint(m, j, v, qs);
    if (!m.isZero()) return false;
  }
  return true;
}

/// W^-1 as exact constants (W: the case's numbers, each read as its shortest decimal).
TrigMatrix inverseWeights(const TasksCase& c) {
  const int n = c.dof;
  TrigMatrix W(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      W(i, j) = TrigPoly::constant(n, c.options.weights ? core::exactNumber((*c.options.weights)(i, j)) : ex(i == j ? 1 : 0));
  if (!c.options.weights) return W;
  const TrigPoly d = core::determinant(W);
  return core::scaled(core::adjugate(W), 1 / d.toEx(core::qSymbols(n)));
}

/// J^# = W^-1 J^T (J W^-1 J^T)^-1 (square and unweighted: J^-1 = adj J / det J), and qdot = J^# v. Two rows:
/// G = J W^-1 J^T is shown, and each entry is written as sum_k (W^-1 J^T)_ik adj(G)_kj over det G, unexpanded.
void addPseudoinverse(io::Report& rep, const std::string& sec, const TasksCase& c, const TaskSpec& t, const TrigMatrix& J,
                      const RankLoss& loss, const problems::Presenter& pr) {
  const int m = J.rows, n = c.dof;
  const auto qs = core::qSymbols(n);
  const std::string label = sub("J", t.name);
  if (m > 2 || n > 3 || m > n) {
    rep.section(sec).notes.push_back(fmt::format("{} ({} x {}): its pseudoinverse is given as a formula for 1 or 2 rows and "
                                                 "at most 3 joints; give a numeric q for its numbers",
                                                 label, m, n));
    return;
  }
  if (!loss.always.empty() || !loss.skipped.empty()) {
    rep.section(sec).notes.push_back(fmt::format("{}: no pseudoinverse formula ({})", label,
                                                 loss.always.empty() ? loss.skipped : "it never has full rank"));
    return;
  }
  const bool weighted = c.options.weights.has_value(), square = m == n && !weighted;
  try {
    core::TermBudget scope(kSymbolicBudget);
    const TrigMatrix Wi = inverseWeights(c);
    const std::string name = label + (square ? "^-1" : weighted ? "^#_W" : "^#");
    const std::string G = weighted ? fmt::format("{0} W^-1 {0}^T", label) : fmt::format("{0} {0}^T", label);
    std::vector<ex> cells, qdot;
    ex den;
    if (square) {
      den = loss.detShown;
      const TrigMatrix adj = core::adjugate(J);
      for (const auto& p : adj.data) cells.push_back(pr.expr(p) / den);
      for (int i = 0; i < n; ++i) {
        TrigPoly sum(n);
        for (int k = 0; k < n; ++k) sum += adj(i, k).scaled(core::exactNumber(t.v[k]));
        qdot.push_back(pr.expr(sum) / den);
      }
    } else {
      const TrigMatrix WiJt = core::multiply(Wi, core::transpose(J));
      const TrigMatrix Gm = core::multiply(J, WiJt);  // m x m: its determinant when W is not diagonal
      std::vector<ex> wInv;
      bool diagonal = true;
      for (int i = 0; i < n; ++i) {
        wInv.push_back(Wi(i, i).toEx(qs));
        for (int j = 0; j < n; ++j) diagonal = diagonal && (i == j || Wi(i, j).isZero());
      }
      den = diagonal ? cauchyBinet(loss, wInv, pr, n) : problems::factoredForm(core::factorTrig(core::determinant(Gm), qs), pr);
      // G_ij = sum_k J_ik (W^-1 J^T)_kj unexpanded: sums of squares of J's entries read, their expansion does not
      std::vector<ex> g(static_cast<std::size_t>(m * m));
      for (int i = 0; i < m; ++i)
        for (int j = 0; j < m; ++j)
          for (int k = 0; k < n; ++k)
            g[static_cast<std::size_t>(i * m + j)] += pr.expr(J(i, k)) * pr.expr(WiJt(k, j));
      auto adjG = [&](int i, int j) -> ex {  // adj of a 1 x 1 or 2 x 2 G
        if (m == 1) return 1;
        return i == j ? g[static_cast<std::size_t>(3 - 3 * i)] : ex(-g[static_cast<std::size_t>(i * 2 + j)]);
      };
      if (m == 2) {
        rep.add(sec, Item{"/gram/" + t.name, G, Value::exprMatrix(2, 2, g, true), false, ""});
        rep.add(sec, Item{"/gram_adjugate/" + t.name, "adj(" + G + ")", Value::exprMatrix(2, 2, {g[3], -g[1], -g[2], g[0]}, true),
                          false, ""});
        rep.add(sec, Item{"/gram_det/" + t.name, "det(" + G + ")", Value::expr(den), false, ""});
      }
      for (int i = 0; i < n; ++i) {
        ex q = 0;
        for (int j = 0; j < m; ++j) {
          ex e = 0;
          for (int k = 0; k < m; ++k) e += pr.expr(WiJt(i, k)) * adjG(k, j);
          cells.push_back(e / den);
          q += e * core::exactNumber(t.v[j]);
        }
        qdot.push_back(q / den);
      }
    }
    const std::string formula = square     ? fmt::format("adj {0} / det {0}", label)
                                : weighted ? fmt::format("W^-1 {}^T ({})^-1", label, G)
                                           : fmt::format("{}^T ({})^-1", label, G);
    // two rows: the entries run to hundreds of characters; the text gives the formula with G, adj G, det G above
    const bool long_ = !square && m == 2;
    Item pinv{"/pseudoinverses/" + t.name, name + "(q)", Value::exprMatrix(n, m, cells), false,
              formula + ", where " + label + " has full rank"};
    Item qd{"/qdot/" + t.name, fmt::format("qdot = {} {}", name, sub("v", t.name)), Value::exprVector(qdot), false,
            "task " + t.name + " alone, minimum " + (weighted ? "weighted norm" : "norm")};
    pinv.jsonOnly = qd.jsonOnly = long_;
    rep.add(sec, pinv);
    rep.add(sec, qd);
    if (long_)
      rep.section(sec).notes.push_back(fmt::format("{0} = {1}{2}^T adj({3}) / det({3}), with {3}, adj({3}) and det({3}) above; "
                                                   "the entries of {0} and qdot = {0} {4} are in the JSON output "
                                                   "(symbolic.pseudoinverses, symbolic.qdot)",
                                                   name, weighted ? "W^-1 " : "", label, G, sub("v", t.name)));
  } catch (const core::TermBudgetExceeded&) {
    rep.section(sec).notes.push_back(
        fmt::format("{}: its pseudoinverse exceeds {} terms: give a numeric q", label, core::termCount(kSymbolicBudget)));
  }
}


/// |u|^2 as an examiner writes it: the factors common to every u_i taken out squared, the rest reduced with
/// c^2 + s^2 = 1 (u = l1 l2 c12 (s1, -c1) gives l1^2 l2^2 c12^2), or the plain sum of squares where that is shorter.
ex squaredNorm(const std::vector<TrigPoly>& u, const std::vector<core::symbol>& qs, const problems::Presenter& pr) {
  const int n = static_cast<int>(qs.size());
  std::vector<core::TrigFactorization> f;
  ex plain = 0;
  for (const auto& e : u) {
    f.push_back(core::factorTrig(e, qs));
    plain += GiNaC::pow(problems::factoredForm(f.back(), pr), 2);
  }
  std::vector<std::pair<TrigPoly, int>> common;  // (factor, power) in every nonzero u_i
  for (const auto& x : f.front().factors) {
    int power = x.power;
    for (std::size_t i = 1; i < f.size() && power > 0; ++i) {
      int here = 0;
      for (const auto& y : f[i].factors)
        if ((y.poly - x.poly).isZero()) here = y.power;
      power = std::min(power, here);
    }
    if (power > 0) common.emplace_back(x.poly, power);
  }
  TrigPoly rest(n);
  for (const auto& fi : f) {
    TrigPoly r = TrigPoly::constant(n, fi.constant);
    for (const auto& x : fi.factors) {
      int power = x.power;
      for (const auto& [p, k] : common)
        if ((p - x.poly).isZero()) power -= k;
      for (int k = 0; k < power; ++k) r = r * x.poly;
    }
    rest += r * r;
  }
  ex out = rest.isZero() ? ex(0) : problems::factoredForm(core::factorTrig(rest, qs), pr);
  for (const auto& [p, k] : common) out *= GiNaC::pow(pr.expr(p), 2 * k);
  return core::shorterPrinted(out, plain);
}

std::size_t taskIndex(const TasksCase& c, const std::string& name) {
  for (std::size_t i = 0; i < c.tasks.size(); ++i)
    if (c.tasks[i].name == name) return i;
  return c.tasks.size();
}

/// qdot = J_1^# v_1 + (J_2 P_1)^# (v_2 - J_2 J_1^# v_1) for two one-row tasks, in closed form: with d_i = J_i J_i^T,
/// c = J_2 J_1^T and w = d_1 J_2 - c J_1 (so J_2 P_1 = w / d_1, and w w^T = d_1 Delta, Delta = d_1 d_2 - c^2),
/// qdot = J_1^T v_1 / d_1 + w^T (d_1 v_2 - c v_1) / (d_1 Delta). Delta = 0 is the pair's algorithmic singularity.
void addTwoLevelPriority(io::Report& rep, const std::string& sec, const TasksCase& c, const Scheme& scheme,
                         const std::vector<TrigMatrix>& Js, const problems::Presenter& pr) {
  const int n = c.dof;
  const std::size_t i1 = taskIndex(c, scheme.levels[0][0]), i2 = taskIndex(c, scheme.levels[1][0]);
  const TrigMatrix &J1 = Js[i1], &J2 = Js[i2];
  const auto qs = core::qSymbols(n);
  try {
    core::TermBudget scope(kSymbolicBudget);
    const TrigPoly d1 = core::multiply(J1, core::transpose(J1))(0, 0), d2 = core::multiply(J2, core::transpose(J2))(0, 0),
                   cc = core::multiply(J2, core::transpose(J1))(0, 0);
    const TrigPoly delta = d1 * d2 - cc * cc;  // only to know whether the tasks conflict everywhere
    const ex v1 = core::exactNumber(c.tasks[i1].v[0]), v2 = core::exactNumber(c.tasks[i2].v[0]);
    if (delta.isZero()) {
      rep.section(sec).notes.push_back(fmt::format("{}: the two tasks conflict for every q (d_1 d_2 - c^2 = 0)", scheme.text));
      return;
    }
    // written with J's entries unexpanded: d_1 = sum J1_j^2, c = sum J2_j J1_j, Delta = sum_{i<j} (J1_i J2_j - J1_j J2_i)^2
    // (Lagrange's identity), each minor factored; expanded, these products run to pages
    ex D1 = 0, C = 0, Delta = 0;
    for (int j = 0; j < n; ++j) {
      D1 += GiNaC::pow(pr.expr(J1(0, j)), 2);
      C += pr.expr(J2(0, j)) * pr.expr(J1(0, j));
      for (int k = j + 1; k < n; ++k) {
        const TrigPoly minor = J1(0, j) * J2(0, k) - J1(0, k) * J2(0, j);
        if (!minor.isZero()) Delta += GiNaC::pow(problems::factoredForm(core::factorTrig(minor, qs), pr), 2);
      }
    }
    const ex rhs = D1 * v2 - C * v1;  // d_1 v_2 - c v_1
    std::vector<ex> qdot;
    for (int j = 0; j < n; ++j) {
      const ex w = D1 * pr.expr(J2(0, j)) - C * pr.expr(J1(0, j));
      qdot.push_back(pr.expr(J1(0, j)) * v1 / D1 + w * rhs / (D1 * Delta));
    }
    const std::string a = sub("J", scheme.levels[0][0]), b = sub("J", scheme.levels[1][0]);
    rep.add(sec, Item{"/priority/" + scheme.text + "/delta", fmt::format("Delta = d_1 d_2 - c^2"), Value::expr(Delta), false,
                      fmt::format("d_1 = {0} {0}^T, d_2 = {1} {1}^T, c = {1} {0}^T; Delta = 0: the algorithmic singularity of {2}",
                                  a, b, scheme.text)});
    if (D1.is_zero()) return;
    rep.add(sec, Item{"/priority/" + scheme.text + "/qdot", fmt::format("qdot ({})", scheme.text), Value::exprVector(qdot), false,
                      fmt::format("{0}^# v_1 + ({1} P_1)^# (v_2 - {1} {0}^# v_1) = {0}^T v_1/d_1 + w^T (d_1 v_2 - c v_1)/(d_1 Delta), "
                                  "w = d_1 {1} - c {0}",
                                  a, b)});
  } catch (const core::TermBudgetExceeded&) {
    rep.section(sec).notes.push_back(fmt::format("{}: the priority solution exceeds {} terms", scheme.text,
                                                 core::termCount(kSymbolicBudget)));
  }
}

/// Two levels whose row counts fill the joints (m_1 + m_2 = n): where the stack S = [J_1; J_2] is nonsingular, J_2 P_1
/// has full rank and the priority solution meets both tasks, so qdot = S^-1 (v_1, v_2) = adj S (v_1, v_2) / det S.
/// det S = 0 with J_1 of full rank is the algorithmic singularity.
void addFilledPriority(io::Report& rep, const std::string& sec, const TasksCase& c, const Scheme& scheme, std::size_t i1,
                       std::size_t i2, const std::vector<TrigMatrix>& Js, const problems::Presenter& pr) {
  const int n = c.dof;
  const auto qs = core::qSymbols(n);
  TrigMatrix S(n, n, n);
  std::vector<double> v;
  int row = 0;
  for (std::size_t t : {i1, i2})
    for (int r = 0; r < Js[t].rows; ++r, ++row) {
      for (int j = 0; j < n; ++j) S(row, j) = Js[t](r, j);
      v.push_back(c.tasks[t].v[r]);
    }
  const TrigPoly det = core::determinant(S);
  if (det.isZero()) {
    rep.section(sec).notes.push_back(fmt::format("{}: the two tasks conflict for every q (det [J_1; J_2] = 0)", scheme.text));
    return;
  }
  const ex detShown = problems::factoredForm(core::factorTrig(det, qs), pr);
  const TrigMatrix adj = core::adjugate(S);
  std::vector<ex> qdot;
  for (int i = 0; i < n; ++i) {
    TrigPoly sum(n);
    ex cofactors = 0;  // sum_k adj_ik v_k with each cofactor factored: shorter where the sum brings multiple angles
    for (int k = 0; k < n; ++k) {
      sum += adj(i, k).scaled(core::exactNumber(v[static_cast<std::size_t>(k)]));
      if (!adj(i, k).isZero())
        cofactors += problems::factoredForm(core::factorTrig(adj(i, k), qs), pr) * core::exactNumber(v[static_cast<std::size_t>(k)]);
    }
    qdot.push_back(core::shorterPrinted(pr.expr(sum), cofactors) / detShown);
  }
  const std::string a = sub("J", scheme.levels[0][0]), b = sub("J", scheme.levels[1][0]);
  rep.add(sec, Item{"/priority/" + scheme.text + "/delta", fmt::format("Delta = det [{}; {}]", a, b), Value::expr(detShown), false,
                    fmt::format("Delta = 0 with {} of full rank: the algorithmic singularity of {}", a, scheme.text)});
  rep.add(sec, Item{"/priority/" + scheme.text + "/qdot", fmt::format("qdot ({})", scheme.text), Value::exprVector(qdot), false,
                    fmt::format("{0}^# v_1 + ({1} P_1)^# (v_2 - {1} {0}^# v_1) = [{0}; {1}]^-1 (v_1, v_2) where Delta != 0: "
                                "both tasks are met",
                                a, b)});
}

/// Two levels where J_1 (full rank) leaves one free direction (n - m_1 = 1) and J_2 has more rows than it can meet:
/// with z spanning the null space of J_1 (the cross product of its rows for n = 3, (-J_12, J_11) for n = 2), P_1 =
/// z z^T / |z|^2 and J_2 P_1 = u z^T / |z|^2 with u = J_2 z, so (J_2 P_1)^# = z u^T / |u|^2 and
/// qdot = qdot_1 + z u^T (v_2 - J_2 qdot_1) / |u|^2,  qdot_1 = J_1^# v_1.  u = 0 is the algorithmic singularity.
void addOneDirectionPriority(io::Report& rep, const std::string& sec, const TasksCase& c, const Scheme& scheme,
                             std::size_t i1, std::size_t i2, const std::vector<TrigMatrix>& Js, const problems::Presenter& pr) {
  const int n = c.dof;
  const auto qs = core::qSymbols(n);
  const TrigMatrix &J1 = Js[i1], &J2 = Js[i2];
  const int m1 = J1.rows, m2 = J2.rows;
  std::vector<TrigPoly> z;
  if (n == 2) {
    z = {-J1(0, 1), J1(0, 0)};
  } else {
    for (int j = 0; j < 3; ++j) {
      const int a = (j + 1) % 3, b = (j + 2) % 3;
      z.push_back(J1(0, a) * J1(1, b) - J1(0, b) * J1(1, a));
    }
  }
  std::vector<ex> zShown, uShown;
  for (const auto& e : z) zShown.push_back(problems::factoredForm(core::factorTrig(e, qs), pr));
  TrigPoly uu(n);  // |u|^2: only whether it vanishes identically
  std::vector<TrigPoly> us;
  for (int i = 0; i < m2; ++i) {
    TrigPoly u(n);
    for (int j = 0; j < n; ++j) u += J2(i, j) * z[static_cast<std::size_t>(j)];
    uShown.push_back(problems::factoredForm(core::factorTrig(u, qs), pr));
    us.push_back(u);
    uu += u * u;
  }
  const ex Delta = uu.isZero() ? ex(0) : squaredNorm(us, qs, pr);
  if (Delta.is_zero()) {
    rep.section(sec).notes.push_back(fmt::format("{}: the second task is orthogonal to J_1's null space for every q", scheme.text));
    return;
  }
  const std::string a = sub("J", scheme.levels[0][0]), b = sub("J", scheme.levels[1][0]);
  rep.add(sec, Item{"/priority/" + scheme.text + "/null_direction", fmt::format("z (the null space of {})", a), Value::exprVector(zShown),
                    false, n == 3 ? "the cross product of its rows" : ""});
  rep.add(sec, Item{"/priority/" + scheme.text + "/u", fmt::format("u = {} z", b), Value::exprVector(uShown), false, ""});
  rep.add(sec, Item{"/priority/" + scheme.text + "/delta", "Delta = |u|^2", Value::expr(Delta), false,
                    fmt::format("Delta = 0 with {} of full rank: the algorithmic singularity of {}", a, scheme.text)});
  const std::string formula = fmt::format("qdot = qdot_1 + z u^T (v_2 - {1} qdot_1) / |u|^2, qdot_1 = {0}^# v_1 (P_1 = z z^T / |z|^2)", a, b);
  if (m1 == 2) {  // qdot_1 of a two-row task over the cross products: its entries run to pages
    rep.section(sec).notes.push_back(fmt::format("{}: {}; not written out (its entries run to pages): give a numeric q for its "
                                                 "numbers",
                                                 scheme.text, formula));
    return;
  }
  // qdot_1 = J_1^T v_1 / d_1, and u^T (v_2 - J_2 qdot_1) = N / d_1 with N = d_1 u^T v_2 - v_1 u^T J_2 J_1^T, kept unexpanded
  std::vector<TrigPoly> row1;
  for (int j = 0; j < n; ++j) row1.push_back(J1(0, j));
  const ex D = squaredNorm(row1, qs, pr), v1 = core::exactNumber(c.tasks[i1].v[0]);
  ex uv2 = 0, uJJ = 0;
  for (int i = 0; i < m2; ++i) {
    TrigPoly J2J1(n);
    for (int j = 0; j < n; ++j) J2J1 += J2(i, j) * J1(0, j);
    uv2 += uShown[static_cast<std::size_t>(i)] * core::exactNumber(c.tasks[i2].v[i]);
    if (!J2J1.isZero()) uJJ += uShown[static_cast<std::size_t>(i)] * problems::factoredForm(core::factorTrig(J2J1, qs), pr);
  }
  const ex N = D * uv2 - v1 * uJJ;
  std::vector<ex> qdot;
  for (int j = 0; j < n; ++j) qdot.push_back(pr.expr(J1(0, j)) * v1 / D + zShown[static_cast<std::size_t>(j)] * N / (D * Delta));
  rep.add(sec, Item{"/priority/" + scheme.text + "/qdot", fmt::format("qdot ({})", scheme.text), Value::exprVector(qdot), false, formula});
}

/// The rank of J at a random configuration (and random numbers for parameters without a value): its generic rank.
int genericRank(const TasksCase& c, const TrigMatrix& J) {
  std::mt19937 rng(20261224);
  std::uniform_real_distribution<double> angle(-3.0, 3.0), length(0.5, 1.5);
  GiNaC::exmap at = c.common.values.map;
  for (int i = 0; i < c.dof; ++i) at[core::q(i)] = angle(rng);
  const auto qs = core::qSymbols(c.dof);
  Eigen::MatrixXd A(J.rows, J.cols);
  for (int i = 0; i < J.rows; ++i)
    for (int j = 0; j < J.cols; ++j) {
      ex e = J(i, j).toEx(qs).subs(at);
      for (const auto& s : core::freeSymbols(e)) at[s] = length(rng);
      e = e.subs(at).evalf();
      A(i, j) = GiNaC::is_a<GiNaC::numeric>(e) ? GiNaC::ex_to<GiNaC::numeric>(e).to_double() : 0;
    }
  return core::numericalRank(A, core::defaultRankTolerance(core::largestSingularValue(A)));
}

}  // namespace

problems::Solution solveSymbolicTasks(const TasksCase& c, const TasksOptions& opt) {
  if (!opt.plot.empty()) throw FileOptionError("q", "--plot: the robot is drawn at a numeric q (give q)");
  const int n = c.dof;
  io::Report rep = problems::newReport("tasks", c.common);
  addJointsNote(rep, c);
  std::vector<std::string> free;
  for (int i = 0; i < n; ++i)
    if (c.qFree[static_cast<std::size_t>(i)]) free.push_back(core::q(i).get_name());
  rep.notes.push_back(fmt::format("q symbolic ({}): the results are formulas in q; the numbers of the schemes need a numeric q",
                                  core::join(free, ", ")));
  if (c.options.damping) rep.notes.push_back("damping acts on the numeric schemes only: the pseudoinverses here are exact");
  problems::Presenter pr = c.robot ? problems::Presenter(*c.robot) : problems::Presenter(n, GiNaC::lst{});

  const std::string secT = "Tasks";
  for (const auto& t : c.tasks)
    rep.add(secT, Item{"/tasks/" + t.name + "/v", sub("v", t.name), Value::numberVector(t.v), true, describeTask(t)});

  const std::string secJ = "Task Jacobians";
  std::vector<TrigMatrix> Js;
  for (const auto& t : c.tasks) {
    Js.push_back(taskJacobian(c, t));
    const std::string label = sub("J", t.name);
    rep.add(secJ, Item{"/jacobians/" + t.name, label + "(q)", pr.matrix(Js.back(), false), false, ""});
    rep.add(secJ, Item{"/ranks/" + t.name, "rank " + label + " (generic)", Value::integer(genericRank(c, Js.back())), true,
                       "at a random q: the rank away from the singularities"});
  }

  const std::string secS = "Singularities";
  std::vector<RankLoss> losses;
  for (std::size_t i = 0; i < c.tasks.size(); ++i) {
    const std::string label = sub("J", c.tasks[i].name);
    losses.push_back(rankLoss(Js[i], label, n, pr, c.common.values));
    addRankLoss(rep, secS, "/singularities/" + c.tasks[i].name, label, losses.back(), pr, c.common.values, opt.steps);
  }
  if (c.tasks.size() > 1) {
    TrigMatrix stacked = Js[0];
    std::vector<std::string> parts{sub("J", c.tasks[0].name)};
    for (std::size_t i = 1; i < Js.size(); ++i) {
      stacked = core::stackRows(stacked, Js[i]);
      parts.push_back(sub("J", c.tasks[i].name));
    }
    const std::string label = "J = (" + core::join(parts, "; ") + ")";
    const RankLoss all = rankLoss(stacked, "J", n, pr, c.common.values);
    rep.add(secS, Item{"/singularities/stacked/jacobian", label, Value::text(fmt::format("{} x {}", stacked.rows, n)), false,
                       "the tasks stacked", false, /*prose=*/true});
    addRankLoss(rep, secS, "/singularities/stacked", "J", all, pr, c.common.values, opt.steps);
    // algorithmic: the stack loses rank where no task does (there J_2 P_1 loses rank with J_1, J_2 of full rank)
    if (all.always.empty() && all.skipped.empty() && all.zeros.unsolvedReason.empty()) {
      std::vector<io::Relation> none;
      std::size_t k = 0, undecided = 0;
      for (const auto& b : all.zeros.symbolic.branches) {
        if (!b.unsolved.empty()) {
          ++undecided;
          continue;
        }
        bool kinematic = false;
        for (const auto& l : losses) kinematic = kinematic || singularOn(l, b, n);
        if (kinematic) continue;
        std::vector<io::Relation> s;
        auto fixed = b.fixed;
        std::sort(fixed.begin(), fixed.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
        for (const auto& [j, v] : fixed) s.push_back(io::Relation{core::q(j), "=", v});
        for (const auto& d : b.domain) s.push_back(io::Relation{d.lhs, d.rel, d.rhs});
        rep.add(secS, Item{fmt::format("/singularities/algorithmic/{}", k), fmt::format("algorithmic singularity {}", k + 1),
                           Value::relationList(s), false,
                           "the tasks keep full rank there (except where a task's own conditions above hold), the stack not"});
        ++k;
      }
      if (k == 0 && undecided == 0)
        rep.add(secS, Item{"/singularities/algorithmic", "algorithmic singularities", Value::relationList(none), false,
                           "none: every configuration where the stack loses rank is a task's own"});
      if (undecided > 0)
        rep.section(secS).notes.push_back(fmt::format(
            "{} of the stack's solutions keep a condition without a closed form: whether they are algorithmic "
            "singularities is not decided here (compare them with the tasks' conditions)",
            undecided));
    } else if (!all.always.empty()) {
      rep.section(secS).notes.push_back(fmt::format("the stack loses rank for every q ({}): task priority always leaves a "
                                                    "conflict (J_k P_{{k-1}} cannot have full rank at every level)",
                                                    all.always));
    }
  }

  const std::string secP = "Pseudoinverses";
  for (std::size_t i = 0; i < c.tasks.size(); ++i) addPseudoinverse(rep, secP, c, c.tasks[i], Js[i], losses[i], pr);
  // two levels of one-row tasks (n <= 3) in closed form; other schemes need a numeric q
  const std::string secQ = "Task priority";
  std::vector<std::string> numericOnly;
  for (const auto& scheme : c.schemes) {
    if (scheme.levels.size() == 1) continue;  // one level: the pseudoinverses above
    const bool small = scheme.levels.size() == 2 && n <= 3 && !c.options.weights && scheme.levels[0].size() == 1 &&
                       scheme.levels[1].size() == 1;
    const std::size_t i1 = small ? taskIndex(c, scheme.levels[0][0]) : 0, i2 = small ? taskIndex(c, scheme.levels[1][0]) : 0;
    const int m1 = small ? Js[i1].rows : 0, m2 = small ? Js[i2].rows : 0;
    try {
      core::TermBudget scope(kSymbolicBudget);
      if (small && m1 == n)
        rep.section(secQ).notes.push_back(fmt::format("{}: P_1 = 0 where {} is nonsingular, so qdot = {}^-1 v_1 (above) and the "
                                                      "second task has no effect",
                                                      scheme.text, sub("J", scheme.levels[0][0]), sub("J", scheme.levels[0][0])));
      else if (!small || m2 > 2 || m1 > 2)
        numericOnly.push_back(scheme.text);
      else if (m1 == 1 && m2 == 1)
        addTwoLevelPriority(rep, secQ, c, scheme, Js, pr);
      else if (m1 + m2 == n)
        addFilledPriority(rep, secQ, c, scheme, i1, i2, Js, pr);
      else
        addOneDirectionPriority(rep, secQ, c, scheme, i1, i2, Js, pr);
    } catch (const core::TermBudgetExceeded&) {
      rep.section(secQ).notes.push_back(fmt::format("{}: the priority solution exceeds {} terms", scheme.text,
                                                    core::termCount(kSymbolicBudget)));
    }
  }
  if (!numericOnly.empty())
    rep.notes.push_back(fmt::format("scheme{} {}: task priority is given as a formula for two levels of one task each of at "
                                    "most 2 rows (at most 3 joints, the first task leaving a free direction, no weights); "
                                    "give a numeric q for {}",
                                    numericOnly.size() > 1 ? "s" : "", core::join(numericOnly, ", "),
                                    numericOnly.size() > 1 ? "their numbers" : "its numbers"));
  return problems::Solution{std::move(rep), {}};
}

}  // namespace robosolve::tasks
