#include "robosolve/problems/regressor/parametrization.hpp"

#include <algorithm>
#include <cmath>
#include <set>
#include <stdexcept>
#include <tuple>

#include <Eigen/Core>
#include <Eigen/QR>

#include "robosolve/core/text.hpp"
#include "robosolve/core/sign.hpp"

namespace robosolve::regressor {

namespace {

using ExLess = GiNaC::ex_is_less;
using UnknownSet = std::map<ex, const Unknown*, ExLess>;

// q3, dq1, ddq2, dqr1, ddqr4 (no regex: this runs for every factor of tau).
bool isJointName(const std::string& n) {
  for (const char* stem : {"ddqr", "dqr", "ddq", "dq", "q"}) {
    size_t k = std::char_traits<char>::length(stem);
    if (n.size() > k && n.compare(0, k, stem) == 0 && n.find_first_not_of("0123456789", k) == std::string::npos)
      return true;
  }
  return false;
}

// A factor of a term: exponent and base.
std::pair<ex, long> baseAndPower(const ex& f) {
  if (GiNaC::is_a<GiNaC::power>(f) && f.op(1).info(GiNaC::info_flags::integer))
    return {f.op(0), GiNaC::ex_to<GiNaC::numeric>(f.op(1)).to_long()};
  return {f, 1};
}

struct Split {
  ex monomial = 1, joint = 1, known = 1;
};

// term = monomial of unknowns x joint-side factors x known factors.
Split splitTerm(const ex& term, const UnknownSet& unknowns) {
  Split s;
  GiNaC::exvector mono, joint, known;
  auto visit = [&](const ex& f) {
    if (GiNaC::is_a<GiNaC::numeric>(f)) {
      known.push_back(f);
      return;
    }
    auto [b, k] = baseAndPower(f);
    if (GiNaC::is_a<GiNaC::symbol>(b)) {
      if (unknowns.count(b)) {
        if (k <= 0 || !GiNaC::is_a<GiNaC::symbol>(b))
          throw std::domain_error("tau is not polynomial in the unknown " + GiNaC::ex_to<GiNaC::symbol>(b).get_name());
        mono.push_back(f);
      } else if (isJointName(GiNaC::ex_to<GiNaC::symbol>(b).get_name())) {
        joint.push_back(f);
      } else {
        known.push_back(f);
      }
      return;
    }
    for (const auto& [u, info] : unknowns)
      if (f.has(u))
        throw std::domain_error("tau is not polynomial in the unknown " + info->s.get_name() + " (it appears in " +
                                core::toString(f) + ")");
    if (isJointSide(f))
      joint.push_back(f);
    else
      known.push_back(f);
  };
  if (GiNaC::is_a<GiNaC::mul>(term))
    for (size_t i = 0; i < term.nops(); ++i) visit(term.op(i));
  else
    visit(term);
  s.monomial = GiNaC::mul(mono);
  s.joint = GiNaC::mul(joint);
  s.known = GiNaC::mul(known);
  return s;
}

// The content of a set of polynomials in the known symbols: the smallest power of each symbol over all
// terms, times the integer gcd when every coefficient is an integer (always positive).
ex contentOf(const std::vector<const ex*>& polys) {
  std::map<ex, long, ExLess> common;
  bool first = true, allInteger = true;
  GiNaC::numeric g = 0;
  for (const ex* p : polys) {
    const size_t terms = GiNaC::is_a<GiNaC::add>(*p) ? p->nops() : 1;
    for (size_t t = 0; t < terms; ++t) {
      ex term = GiNaC::is_a<GiNaC::add>(*p) ? p->op(t) : *p;
      std::map<ex, long, ExLess> pw;
      GiNaC::numeric c = 1;
      auto visit = [&](const ex& f) {
        if (GiNaC::is_a<GiNaC::numeric>(f)) {
          c *= GiNaC::ex_to<GiNaC::numeric>(f);
          return;
        }
        auto [b, k] = baseAndPower(f);
        if (GiNaC::is_a<GiNaC::symbol>(b) && k > 0) pw[b] += k;
      };
      if (GiNaC::is_a<GiNaC::mul>(term))
        for (size_t i = 0; i < term.nops(); ++i) visit(term.op(i));
      else
        visit(term);
      if (first) {
        common = pw;
        first = false;
      } else {
        for (auto it = common.begin(); it != common.end();) {
          auto f = pw.find(it->first);
          if (f == pw.end()) {
            it = common.erase(it);
          } else {
            it->second = std::min(it->second, f->second);
            ++it;
          }
        }
      }
      if (c.is_integer())
        g = GiNaC::gcd(g, GiNaC::abs(c));
      else
        allInteger = false;
    }
  }
  ex content = 1;
  for (const auto& [s, k] : common) content *= GiNaC::pow(s, k);
  if (allInteger && g > 1) content *= g;
  return content;
}

// Sort key of a monomial: its last group, inertias first, higher degree first, then the order of its symbols.
struct MonomialKey {
  int group = 0, inertia = 1, degree = 0;
  std::vector<int> orders;
  bool operator<(const MonomialKey& o) const {
    return std::tie(group, inertia, degree, orders) < std::tie(o.group, o.inertia, o.degree, o.orders);
  }
};

MonomialKey keyOf(const ex& mono, const UnknownSet& unknowns) {
  MonomialKey k;
  auto visit = [&](const ex& f) {
    auto [b, p] = baseAndPower(f);
    const Unknown* u = unknowns.at(b);
    k.group = std::max(k.group, u->group);
    if (u->inertia) k.inertia = 0;
    k.degree -= static_cast<int>(p);
    for (long i = 0; i < p; ++i) k.orders.push_back(u->order);
  };
  if (GiNaC::is_a<GiNaC::mul>(mono))
    for (size_t i = 0; i < mono.nops(); ++i) visit(mono.op(i));
  else
    visit(mono);
  std::sort(k.orders.begin(), k.orders.end());
  return k;
}

ex normalForm(const ex& e) {
  ex nd = GiNaC::normal(e).numer_denom();
  if (nd.op(1).is_equal(1)) return nd.op(0).expand();
  return nd.op(0).expand() / nd.op(1).expand();
}

bool hasDenominator(const ex& e) { return !GiNaC::normal(e).denom().is_equal(1); }

// A row of the coordinate matrix: (entry of tau, trigonometric key, joint-side monomial).
struct RowKey {
  int entry;
  core::TrigKey key;
  ex joint;
  bool operator<(const RowKey& o) const {
    if (entry != o.entry) return entry < o.entry;
    if (!(key == o.key)) return key < o.key;
    return ExLess()(joint, o.joint);
  }
};

// A column candidate while it is being collected.
struct Collected {
  ex monomial;
  std::vector<TrigPoly::Builder> entries;
  std::map<int, GiNaC::exvector> pieces;
};

struct Columns {
  std::vector<Candidate> candidates;
  std::vector<std::map<int, ex>> coords;  // normalized coordinates, by row id
  int rows = 0;
  std::vector<TrigPoly> known;
};

Columns collectColumns(const std::vector<TrigPoly>& tau, const UnknownSet& unknowns) {
  const int n = static_cast<int>(tau.size());
  std::map<RowKey, int> rowIds;
  std::map<ex, Collected, ExLess> byMonomial;
  std::vector<TrigPoly::Builder> known(n, TrigPoly::Builder(n));
  for (int i = 0; i < n; ++i)
    for (const auto& [key, c] : tau[i].terms()) {
      const size_t terms = GiNaC::is_a<GiNaC::add>(c) ? c.nops() : 1;
      for (size_t t = 0; t < terms; ++t) {
        Split s = splitTerm(GiNaC::is_a<GiNaC::add>(c) ? c.op(t) : c, unknowns);
        if (s.monomial.is_equal(1)) {
          known[i].add(key, s.joint * s.known);
          continue;
        }
        auto it = byMonomial.find(s.monomial);
        if (it == byMonomial.end())
          it = byMonomial.emplace(s.monomial, Collected{s.monomial, std::vector<TrigPoly::Builder>(n, TrigPoly::Builder(n)), {}}).first;
        it->second.entries[i].add(key, s.joint * s.known);
        auto row = rowIds.emplace(RowKey{i, key, s.joint}, static_cast<int>(rowIds.size())).first->second;
        it->second.pieces[row].push_back(s.known);
      }
    }
  // Order the candidates, then normalize each by its content.
  std::vector<std::pair<MonomialKey, Collected*>> order;
  for (auto& [m, col] : byMonomial) order.emplace_back(keyOf(m, unknowns), &col);
  std::stable_sort(order.begin(), order.end(), [](const auto& a, const auto& b) { return a.first < b.first; });
  Columns out;
  out.rows = static_cast<int>(rowIds.size());
  for (auto& b : known) out.known.push_back(b.build());
  for (auto& [key, col] : order) {
    std::map<int, ex> coords;
    for (auto& [row, v] : col->pieces) {
      ex s = ex(GiNaC::add(v)).expand();
      if (!s.is_zero()) coords.emplace(row, s);
    }
    if (coords.empty()) continue;  // the monomial cancels out of tau
    std::vector<const ex*> polys;
    for (const auto& [row, s] : coords) polys.push_back(&s);
    Candidate c;
    c.monomial = col->monomial;
    c.content = contentOf(polys);
    const bool unit = c.content.is_equal(1);
    for (auto& [row, s] : coords)
      if (!unit) s = (s / c.content).expand();
    for (auto& b : col->entries) {
      TrigPoly e = b.build();
      c.column.push_back(unit ? e : e.mapCoefficients([&](const ex& x) { return (x / c.content).expand(); }));
    }
    out.candidates.push_back(std::move(c));
    out.coords.push_back(std::move(coords));
  }
  return out;
}

// Exact R with N_j = sum_{s in S} R_s N_{base[s]}, or false when S does not give an identity.
bool exactCombination(const Columns& cols, int j, const std::vector<int>& S, const Eigen::MatrixXd& A,
                      std::vector<ex>& R) {
  const int k = static_cast<int>(S.size());
  // k rows on which the support columns are independent: pivots of a QR of their transpose.
  Eigen::MatrixXd At(k, A.rows());
  for (int s = 0; s < k; ++s) At.row(s) = A.col(S[s]).transpose();
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(At);
  if (qr.rank() < k) return false;
  GiNaC::matrix M(k, k), rhs(k, 1), vars(k, 1);
  auto coord = [&](int c, int row) {
    auto it = cols.coords[c].find(row);
    return it == cols.coords[c].end() ? ex(0) : it->second;
  };
  std::vector<symbol> unknownsR;
  for (int r = 0; r < k; ++r) {
    int row = qr.colsPermutation().indices()[r];
    for (int s = 0; s < k; ++s) M(r, s) = coord(S[s], row);
    rhs(r, 0) = coord(j, row);
    unknownsR.emplace_back();
    vars(r, 0) = unknownsR.back();
  }
  GiNaC::matrix sol;
  try {
    sol = M.solve(vars, rhs);
  } catch (const std::exception&) {
    return false;
  }
  R.clear();
  for (int s = 0; s < k; ++s) R.push_back(normalForm(sol(s, 0)));
  // Verified on every row where one of the columns is non-zero.
  std::set<int> rows;
  for (const auto& [row, v] : cols.coords[j]) rows.insert(row);
  for (int s = 0; s < k; ++s)
    for (const auto& [row, v] : cols.coords[S[s]]) rows.insert(row);
  bool polynomial = true;
  for (const auto& r : R) polynomial = polynomial && !hasDenominator(r);
  for (int row : rows) {
    ex d = coord(j, row);
    for (int s = 0; s < k; ++s) d -= R[s] * coord(S[s], row);
    if (!(polynomial ? d.expand() : normalForm(d)).is_zero()) return false;
  }
  return true;
}

}  // namespace

bool isJointSide(const ex& f) {
  if (core::isSign(f)) return true;
  if (GiNaC::is_a<GiNaC::symbol>(f)) return isJointName(GiNaC::ex_to<GiNaC::symbol>(f).get_name());
  for (size_t i = 0; i < f.nops(); ++i)
    if (isJointSide(f.op(i))) return true;
  return false;
}

namespace {

// Exact R for a column the numeric solution x (over the base columns `base`) says is dependent: first on
// the support of x, then (should that not give an identity) on every base column.
std::pair<std::vector<int>, std::vector<ex>> dependency(const Columns& cols, int j, const std::vector<int>& base,
                                                        const Eigen::VectorXd& x, const Eigen::MatrixXd& A) {
  const double vn = A.col(j).norm();
  std::vector<int> S;
  for (size_t s = 0; s < base.size(); ++s)
    if (std::fabs(x[s]) * A.col(base[s]).norm() > 1e-9 * vn) S.push_back(base[s]);
  std::vector<ex> R;
  if (exactCombination(cols, j, S, A, R)) return {S, R};
  if (exactCombination(cols, j, base, A, R)) return {base, R};
  throw std::runtime_error("the base-parameter reduction found no exact combination for the column of " +
                           core::toString(cols.candidates[j].monomial));
}

// N_j = sum_s R_s N_{S_s}: mu_j contributes R_s k_j mu_j to the coefficient of each S_s.
void mergeColumn(Candidate& c, const std::vector<int>& S, const std::vector<ex>& R, const std::vector<Candidate>& all,
           Parametrization& p) {
  for (size_t s = 0; s < S.size(); ++s) {
    if (R[s].is_zero()) continue;
    int b = all[S[s]].coefficient;
    p.a[b] += R[s] * c.content * c.monomial;
    c.contributions.emplace_back(b, normalForm(R[s] * c.content));
    if (c.coefficient < 0) {
      c.coefficient = b;
      c.factor = R[s] * c.content;
    }
  }
}

}  // namespace

Parametrization parametrize(const std::vector<TrigPoly>& tau, const std::vector<Unknown>& unknownList) {
  UnknownSet unknowns;
  for (const auto& u : unknownList) unknowns.emplace(u.s, &u);
  Columns cols = collectColumns(tau, unknowns);
  Parametrization p;
  p.known = cols.known;
  const int P = static_cast<int>(cols.candidates.size());
  // The coordinates at random values of the known symbols (fixed seed: the same choice every run).
  std::mt19937 rng(20240611);
  NumericPoint knownValues;
  Eigen::MatrixXd A = Eigen::MatrixXd::Zero(std::max(cols.rows, 1), P);
  for (int j = 0; j < P; ++j)
    for (const auto& [row, v] : cols.coords[j]) A(row, j) = evaluate(v, knownValues, &rng);
  // Greedy choice in the candidates' order: a column is a base column when it is not in the span of the
  // base columns before it.
  std::vector<int> base;
  Eigen::MatrixXd AB(A.rows(), 0);
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr;
  for (int j = 0; j < P; ++j) {
    Candidate& c = cols.candidates[j];
    if (!base.empty()) {
      Eigen::VectorXd x = qr.solve(A.col(j));
      if ((AB * x - A.col(j)).norm() <= 1e-8 * A.col(j).norm()) {
        auto [S, R] = dependency(cols, j, base, x, A);
        mergeColumn(c, S, R, cols.candidates, p);
        continue;
      }
    }
    c.coefficient = static_cast<int>(base.size());
    c.factor = c.content;
    c.contributions.emplace_back(c.coefficient, c.content);
    p.a.push_back(c.content * c.monomial);
    p.Y.push_back(c.column);
    p.base.push_back(j);
    base.push_back(j);
    AB.conservativeResize(Eigen::NoChange, static_cast<Eigen::Index>(base.size()));
    AB.col(AB.cols() - 1) = A.col(j);
    qr.compute(AB);
  }
  for (auto& a : p.a) a = normalForm(a);
  for (const auto& u : unknownList) {
    bool used = false;
    for (const auto& c : cols.candidates) used = used || c.monomial.has(u.s);
    if (used) p.parameters.push_back(u.s);
  }
  p.candidates = std::move(cols.candidates);
  return p;
}

std::vector<TrigPoly> identityResidual(const Parametrization& p, const std::vector<TrigPoly>& tau) {
  bool polynomial = true;  // then the sums are already in canonical (expanded) form
  for (const auto& a : p.a) polynomial = polynomial && !hasDenominator(a);
  std::vector<TrigPoly> out;
  for (size_t i = 0; i < tau.size(); ++i) {
    const int n = tau[i].angles() ? tau[i].angles() : static_cast<int>(tau.size());
    TrigPoly::Builder b(n);
    for (int k = 0; k < p.rank(); ++k) b.add(p.Y[k][i], p.a[k]);
    b.add(p.known[i]);
    b.add(tau[i], -1);
    TrigPoly r = b.build();
    out.push_back(polynomial ? r : r.mapCoefficients([](const ex& c) { return normalForm(c); }));
  }
  return out;
}

double evaluate(const ex& e, NumericPoint& at, std::mt19937* draw) {
  if (GiNaC::is_a<GiNaC::numeric>(e)) return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    auto it = at.find(e);
    if (it != at.end()) return it->second;
    if (!draw) throw std::domain_error(GiNaC::ex_to<GiNaC::symbol>(e).get_name() + " has no value");
    double v = std::uniform_real_distribution<double>(0.6, 1.6)(*draw);
    at.emplace(e, v);
    return v;
  }
  if (GiNaC::is_a<GiNaC::add>(e)) {
    double s = 0;
    for (size_t i = 0; i < e.nops(); ++i) s += evaluate(e.op(i), at, draw);
    return s;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    double s = 1;
    for (size_t i = 0; i < e.nops(); ++i) s *= evaluate(e.op(i), at, draw);
    return s;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    double b = evaluate(e.op(0), at, draw);
    if (e.op(1).info(GiNaC::info_flags::integer)) {
      long k = GiNaC::ex_to<GiNaC::numeric>(e.op(1)).to_long();
      double r = 1;
      for (long i = 0; i < std::labs(k); ++i) r *= b;
      return k < 0 ? 1 / r : r;
    }
    return std::pow(b, evaluate(e.op(1), at, draw));
  }
  if (GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) return std::cos(evaluate(e.op(0), at, draw));
  if (GiNaC::is_the_function<GiNaC::sin_SERIAL>(e)) return std::sin(evaluate(e.op(0), at, draw));
  if (core::isSign(e)) {
    double x = evaluate(e.op(0), at, draw);
    return x > 0 ? 1.0 : (x < 0 ? -1.0 : 0.0);
  }
  // constants (pi) and other functions: through the CAS, with the symbols the point has values for
  GiNaC::exmap m;
  for (const auto& [s, v] : at) m[s] = v;
  double x;
  if (!core::toDouble(e.subs(m), x)) throw std::domain_error(core::toString(e) + " does not evaluate to a number");
  return x;
}

double evaluate(const TrigPoly& p, NumericPoint& at, std::mt19937* draw) {
  double s = 0;
  for (const auto& [k, c] : p.terms()) {
    double v = evaluate(c, at, draw);
    for (size_t i = 0; i < k.rates.size(); ++i)
      for (int r = 0; r < k.rates[i]; ++r) v *= evaluate(core::dq(static_cast<int>(i)), at, draw);
    if (!k.isConstant()) {
      double arg = 0;
      for (size_t i = 0; i < k.angle.size(); ++i)
        if (k.angle[i]) arg += k.angle[i] * evaluate(core::q(static_cast<int>(i)), at, draw);
      v *= k.wave == core::Wave::Cos ? std::cos(arg) : std::sin(arg);
    }
    s += v;
  }
  return s;
}

int stackedRank(const Parametrization& p, int states, std::mt19937& rng, int* rowsOut) {
  const int n = p.Y.empty() ? 0 : static_cast<int>(p.Y[0].size());
  Eigen::MatrixXd Ys(states * n, p.rank());
  std::uniform_real_distribution<double> joint(-2.0, 2.0);
  NumericPoint known;  // the known symbols: drawn once, the same at every state
  for (int s = 0; s < states; ++s) {
    NumericPoint at = known;
    for (int i = 0; i < n; ++i)
      for (const symbol& v : {core::q(i), core::dq(i), core::ddq(i), core::dqr(i), core::ddqr(i)}) at[v] = joint(rng);
    for (int b = 0; b < p.rank(); ++b)
      for (int i = 0; i < n; ++i) Ys(s * n + i, b) = evaluate(p.Y[b][i], at, &rng);
    for (const auto& [sym, v] : at)
      if (!isJointSide(sym)) known[sym] = v;
  }
  if (rowsOut) *rowsOut = static_cast<int>(Ys.rows());
  if (p.rank() == 0) return 0;
  Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Ys);
  qr.setThreshold(1e-9);
  return static_cast<int>(qr.rank());
}

}  // namespace robosolve::regressor
