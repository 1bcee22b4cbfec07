#include "robosolve/problems/pdgain/structure.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/present.hpp"

namespace robosolve::pdgain {

// Max(a, b): the larger of two values that no sign decides (SymPy's Max in JSON, \max in LaTeX).
namespace {
void maxPrint(const ex& a, const ex& b, const GiNaC::print_context& c) {
  c.s << "Max(";
  a.print(c);
  c.s << ", ";
  b.print(c);
  c.s << ")";
}
void maxPrintLatex(const ex& a, const ex& b, const GiNaC::print_context& c) {
  c.s << "\\max(";
  a.print(c);
  c.s << ", ";
  b.print(c);
  c.s << ")";
}
}  // namespace
DECLARE_FUNCTION_2P(Max)
REGISTER_FUNCTION(Max, print_func<GiNaC::print_context>(maxPrint).print_func<GiNaC::print_latex>(maxPrintLatex))

using core::TrigKey;
using core::TrigMatrix;
using core::TrigPoly;
using core::Wave;

const char* alphaKindName(AlphaKind k) {
  switch (k) {
    case AlphaKind::Exact: return "exact";
    case AlphaKind::Bound: return "bound";
    case AlphaKind::Unbounded: return "unbounded";
  }
  return "";
}

namespace {

int factorSign(const ex& f, const core::Values* values) {
  if (GiNaC::is_a<GiNaC::numeric>(f)) {
    const auto& x = GiNaC::ex_to<GiNaC::numeric>(f);
    if (!x.is_real() || x.is_zero()) return 0;
    return x.is_positive() ? 1 : -1;
  }
  if (GiNaC::is_a<GiNaC::symbol>(f)) {
    double v;
    if (values && values->has(GiNaC::ex_to<GiNaC::symbol>(f)) && core::toDouble(values->subs(f), v)) return v < 0 ? -1 : 1;
    return 1;
  }
  if (GiNaC::is_a<GiNaC::power>(f)) {
    const ex& e = f.op(1);
    if (e.info(GiNaC::info_flags::even)) return 1;
    if (e.info(GiNaC::info_flags::integer)) return factorSign(f.op(0), values);
    if (e.info(GiNaC::info_flags::rational)) return factorSign(f.op(0), values) > 0 ? 1 : 0;
    return 0;
  }
  if (GiNaC::is_a<GiNaC::mul>(f)) {
    int s = 1;
    for (size_t i = 0; i < f.nops(); ++i) s *= factorSign(f.op(i), values);
    return s;
  }
  if (GiNaC::is_a<GiNaC::add>(f)) return definiteSign(f, values);
  double v;
  if (core::toDouble(f, v) && v != 0.0) return v > 0 ? 1 : -1;
  return 0;
}

bool hasSymbols(const ex& e) { return !core::freeSymbols(e).empty(); }

ex present(const ex& e, const GiNaC::lst& groupBy) {
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::numeric>(e)) {
    bool polynomial = true;
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (GiNaC::is_a<GiNaC::function>(*it) ||
          (GiNaC::is_a<GiNaC::power>(*it) && !it->op(1).info(GiNaC::info_flags::integer)))
        polynomial = false;
    if (polynomial) return core::presentPolynomial(e.expand(), groupBy);
    return e;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    // A polynomial product is presented as a whole (its common factors come out); otherwise factorwise.
    bool polynomial = true;
    for (size_t i = 0; i < e.nops(); ++i) {
      const ex& f = e.op(i);
      if (GiNaC::is_a<GiNaC::function>(f) || (GiNaC::is_a<GiNaC::power>(f) && !f.op(1).info(GiNaC::info_flags::integer)))
        polynomial = false;
    }
    if (polynomial) return core::presentPolynomial(e.expand(), groupBy);
    ex out = 1, poly = 1;
    for (size_t i = 0; i < e.nops(); ++i) {
      const ex& f = e.op(i);
      if (GiNaC::is_a<GiNaC::function>(f) || (GiNaC::is_a<GiNaC::power>(f) && !f.op(1).info(GiNaC::info_flags::integer)))
        out *= present(f, groupBy);
      else
        poly *= f;
    }
    return present(poly, groupBy) * out;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) return GiNaC::pow(present(e.op(0), groupBy), e.op(1));
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
    if (GiNaC::is_the_function<GiNaC::abs_SERIAL>(e)) return GiNaC::abs(present(e.op(0), groupBy));
  }
  return e;
}

/// The rank of integer vectors (as doubles: small integers, exact enough).
int rankOf(const std::vector<core::AngleCoeffs>& rows, int n) {
  if (rows.empty()) return 0;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), n);
  for (size_t t = 0; t < rows.size(); ++t)
    for (int j = 0; j < n; ++j) A(static_cast<Eigen::Index>(t), j) = rows[t][j];
  return static_cast<int>(Eigen::FullPivLU<Eigen::MatrixXd>(A).rank());
}

ex wrapPi(const ex& angle) {
  double v;
  if (!core::toDouble(angle, v)) return angle;
  const double k = std::floor((v + M_PI) / (2 * M_PI));
  ex out = angle - 2 * k * GiNaC::Pi;
  if (core::toDouble(out, v) && v <= -M_PI + 1e-12) out += 2 * GiNaC::Pi;
  return out;
}

/// sum over the terms of a polynomial coefficient of |term| with each prismatic |q_p| <= L_p.
ex absBound(const ex& c, const std::map<int, ex>& L, bool& assumed, const core::Values* values) {
  ex e = c.expand();
  GiNaC::exvector terms;
  auto addTerm = [&](const ex& t) {
    ex rest = t, scale = 1;
    for (const auto& [p, Lp] : L) {
      int d = rest.degree(core::q(p));
      if (d > 0) {
        rest = rest.coeff(core::q(p), d);
        scale *= GiNaC::pow(Lp, d);
      }
    }
    bool decided = false;
    terms.push_back(absNonneg(rest, &decided, values) * scale);
    assumed = assumed || (decided && hasSymbols(rest));
  };
  if (GiNaC::is_a<GiNaC::add>(e))
    for (size_t i = 0; i < e.nops(); ++i) addTerm(e.op(i));
  else if (!e.is_zero())
    addTerm(e);
  return GiNaC::add(terms);
}

/// sqrt(sum of the squares of `entries`) written as |g| sqrt(sum_k c_k P_k^2): g the common polynomial
/// factor, equal entries P_k (up to sign) counted c_k times.
ex frobenius(const std::vector<ex>& entries, const GiNaC::lst& groupBy, const core::Values* values) {
  std::vector<ex> e;
  for (const auto& x : entries) {
    ex y = x.expand();
    if (!y.is_zero()) e.push_back(y);
  }
  if (e.empty()) return 0;
  ex g = e[0];
  try {
    for (size_t i = 1; i < e.size(); ++i) g = GiNaC::gcd(g, e[i]);
    if (definiteSign(g, values) < 0) g = (-g).expand();
  } catch (const std::exception&) {
    g = 1;
  }
  std::vector<ex> quotients;
  for (const auto& y : e) {
    ex qt;
    if (g.is_equal(1) || !GiNaC::divide(y, g, qt)) {
      g = 1;
      quotients = e;
      break;
    }
    quotients.push_back(qt.expand());
  }
  std::vector<std::pair<ex, int>> uniq;
  for (const auto& qt : quotients) {
    auto it = std::find_if(uniq.begin(), uniq.end(), [&](const std::pair<ex, int>& u) {
      return (u.first - qt).expand().is_zero() || (u.first + qt).expand().is_zero();
    });
    if (it == uniq.end())
      uniq.emplace_back(qt, 1);
    else
      ++it->second;
  }
  if (uniq.size() == 1)
    return present((absNonneg(g, nullptr, values) * absNonneg(uniq[0].first, nullptr, values)).expand(), groupBy) *
           GiNaC::sqrt(ex(uniq[0].second));
  GiNaC::exvector parts;
  for (const auto& [qt, c] : uniq) parts.push_back(c * GiNaC::pow(present(qt, groupBy), 2));
  return present(absNonneg(g, nullptr, values), groupBy) * GiNaC::sqrt(GiNaC::add(parts));
}

}  // namespace

int definiteSign(const ex& e0, const core::Values* values) {
  ex e = e0.expand();
  if (e.is_zero()) return 0;
  if (!GiNaC::is_a<GiNaC::add>(e)) return factorSign(e, values);
  int s = 0;
  bool mixed = false;
  for (size_t i = 0; i < e.nops(); ++i) {
    int t = factorSign(e.op(i), values);
    if (t == 0 || (s != 0 && t != s)) {
      mixed = true;
      break;
    }
    s = t;
  }
  if (!mixed) return s;
  // e = m r with m the common monomial of the terms: decided when r is a number (or has one with the values).
  ex m = 1;
  for (const auto& sy : core::freeSymbols(e)) {
    int d = e.ldegree(sy);
    if (d > 0) m *= GiNaC::pow(sy, d);
  }
  ex r = (e / m).expand();
  double v;
  if (core::toDouble(values ? values->subs(r) : r, v) && v != 0.0) {
    int sm = factorSign(m, values);
    return sm == 0 ? 0 : (v > 0 ? sm : -sm);
  }
  return 0;
}

ex absNonneg(const ex& e, bool* decided, const core::Values* values) {
  ex x = e.expand();
  int s = definiteSign(x, values);
  if (decided) *decided = s != 0 || x.is_zero();
  if (x.is_zero()) return 0;
  if (s > 0) return x;
  if (s < 0) return (-x).expand();
  return GiNaC::abs(x);
}

ex sqrtNonneg(const ex& e, const core::Values* values) {
  // sin(o)^2 = 1 - cos(o)^2 (constant offsets), so that c^2 + s^2 of a phase-shifted wave simplifies
  ex x = e.expand().subs(GiNaC::pow(GiNaC::sin(GiNaC::wild()), 2) == 1 - GiNaC::pow(GiNaC::cos(GiNaC::wild()), 2),
                         GiNaC::subs_options::algebraic).expand();
  if (x.is_zero()) return 0;
  ex f = GiNaC::factor(x);
  GiNaC::exvector factors;
  if (GiNaC::is_a<GiNaC::mul>(f))
    for (size_t i = 0; i < f.nops(); ++i) factors.push_back(f.op(i));
  else
    factors.push_back(f);
  ex outside = 1, inside = 1;
  for (const ex& g : factors) {
    if (GiNaC::is_a<GiNaC::power>(g) && g.op(1).info(GiNaC::info_flags::posint)) {
      long k = GiNaC::ex_to<GiNaC::numeric>(g.op(1)).to_long();
      outside *= GiNaC::pow(absNonneg(g.op(0), nullptr, values), k / 2);
      if (k % 2) inside *= g.op(0);
    } else if (GiNaC::is_a<GiNaC::numeric>(g)) {
      outside *= GiNaC::sqrt(g);
    } else {
      inside *= g;
    }
  }
  inside = inside.expand();
  return inside.is_equal(1) ? outside : outside * GiNaC::sqrt(inside);
}

namespace {

/// "q1, q3".
std::string variableNames(const std::vector<int>& joints) {
  std::string s;
  for (int p : joints) s += (s.empty() ? "" : ", ") + fmt::format("q{}", p + 1);
  return s;
}

/// "1,3".
std::string jointList(const std::vector<int>& js) {
  std::string s;
  for (int j : js) s += (s.empty() ? "" : ",") + std::to_string(j + 1);
  return s;
}

/// The rows (= columns) of dg/dq that do not vanish identically, and the prismatic joints whose position
/// appears in a coefficient of dg/dq.
void supportOf(const TrigMatrix& H, const std::vector<bool>& inCoefficients, SymbolicAlpha& out) {
  const int n = H.rows;
  out.support.assign(n, false);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j)
      if (!H(i, j).isZero()) out.support[i] = out.support[j] = true;
  for (int p = 0; p < n; ++p) {
    if (!inCoefficients[p]) continue;
    bool in = false;
    for (const auto& e : H.data)
      for (const auto& [k, c] : e.terms()) in = in || c.has(core::q(p));
    if (in) out.prismaticInH.push_back(p);
  }
}

/// The general bound sqrt(sum_ij (sum_k |c_ijk|)^2) over the terms of each entry of dg/dq, the prismatic
/// positions bounded by |q_p| <= L_p: ||H||_2 <= ||H||_F <= ||entrywise bound||_F.
void setGeneralBound(SymbolicAlpha& out, const TrigMatrix& H, const std::map<int, ex>& L, const std::string& why,
                     const GiNaC::lst& groupBy, const core::Values* values) {
  const int n = H.rows;
  out.kind = AlphaKind::Bound;
  std::vector<ex> B;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      GiNaC::exvector parts;
      for (const auto& [k, c] : H(i, j).terms()) parts.push_back(absBound(c, L, out.assumesNonnegative, values));
      B.push_back(GiNaC::add(parts));
    }
  out.value = frobenius(B, groupBy, values);
  out.method = why + "; bound sqrt(sum_ij (sum_k |c_ijk|)^2) over the terms c_ijk cos|sin(...) of each entry of dg/dq";
}

/// L = max(|lo|, |hi|) >= |q_p| on [lo, hi]: decided by the numbers, else |lo| + |hi| (or the nonzero end).
ex limitMagnitude(const std::array<ex, 2>& range, const core::Values* values) {
  const ex &lo = range[0], &hi = range[1];
  double a, b;
  if (core::toDouble(lo, a) && core::toDouble(hi, b))
    return std::fabs(a) >= std::fabs(b) ? absNonneg(lo, nullptr, values) : absNonneg(hi, nullptr, values);
  if (lo.is_zero()) return absNonneg(hi, nullptr, values);
  if (hi.is_zero()) return absNonneg(lo, nullptr, values);
  return absNonneg(lo, nullptr, values) + absNonneg(hi, nullptr, values);
}

/// A prismatic position in dg/dq: ||dg/dq|| grows with it, so alpha is unbounded without its limits and
/// the general bound within them.
void setPrismaticAlpha(SymbolicAlpha& out, const TrigMatrix& H, const std::map<int, std::array<ex, 2>>& limits,
                       const GiNaC::lst& groupBy, const core::Values* values) {
  std::vector<int> missing;
  std::map<int, ex> L;
  for (int p : out.prismaticInH) {
    auto it = limits.find(p);
    if (it == limits.end())
      missing.push_back(p);
    else
      L[p] = limitMagnitude(it->second, values);
  }
  const char* plural = out.prismaticInH.size() > 1 ? "s" : "";
  if (!missing.empty()) {
    out.kind = AlphaKind::Unbounded;
    out.value = 0;
    out.method = fmt::format("dg/dq depends on the prismatic position{} {}: ||dg/dq|| grows without bound, no global "
                             "alpha exists (give \"limits\" for {})",
                             plural, variableNames(out.prismaticInH), variableNames(missing));
    return;
  }
  setGeneralBound(out, H, L,
                  fmt::format("dg/dq depends on the prismatic position{} {}: no global bound exists (||dg/dq|| "
                              "grows with it); bound valid within the limits",
                              plural, variableNames(out.prismaticInH)),
                  groupBy, values);
}

/// U = sum_t (c_t cos a_t.q + s_t sin a_t.q) + const over the distinct link angles a_t.q.
struct AngleTerms {
  std::vector<core::AngleCoeffs> angles;  // a_t
  std::vector<ex> cosC, sinC;             // c_t, s_t
};

/// The angle terms of U; nullopt when U has rates or a prismatic position in a trigonometric coefficient.
std::optional<AngleTerms> angleTermsOf(const TrigPoly& U, const std::vector<bool>& inCoefficients, int n) {
  AngleTerms a;
  bool structured = true;
  for (const auto& [k, c] : U.terms()) {
    if (!k.rates.empty()) structured = false;
    if (k.isConstant()) continue;
    for (int p = 0; p < n; ++p)
      if (inCoefficients[p] && c.has(core::q(p))) structured = false;
    auto it = std::find(a.angles.begin(), a.angles.end(), k.angle);
    size_t t = static_cast<size_t>(it - a.angles.begin());
    if (it == a.angles.end()) {
      a.angles.push_back(k.angle);
      a.cosC.push_back(0);
      a.sinC.push_back(0);
    }
    (k.wave == Wave::Cos ? a.cosC : a.sinC)[t] += c;
  }
  if (!structured) return std::nullopt;
  return a;
}

/// The a_t are linearly independent and dg/dq = -sum_t a_t a_t^T (c_t cos + s_t sin)(a_t.q), term by term.
bool isIndependentAngleSum(const AngleTerms& a, const TrigMatrix& H, int n) {
  const int K = static_cast<int>(a.angles.size());
  if (rankOf(a.angles, n) != K) return false;
  TrigMatrix R(n, n, n);
  for (int t = 0; t < K; ++t)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) {
        int aa = a.angles[t][i] * a.angles[t][j];
        if (!aa) continue;
        R(i, j) += TrigPoly::wave(a.angles[t], Wave::Cos, -aa * a.cosC[t]) + TrigPoly::wave(a.angles[t], Wave::Sin, -aa * a.sinC[t]);
      }
  for (int e = 0; e < n * n; ++e) {
    TrigPoly d = (R.data[e] - H.data[e]).mapCoefficients([](const ex& c) { return c.expand(); });
    if (!d.isZero()) return false;
  }
  return true;
}

/// R_t = sqrt(c_t^2 + s_t^2) (|c_t| or |s_t| when the other vanishes), signs decided as absNonneg does.
std::vector<ex> amplitudes(const AngleTerms& a, const core::Values* values, bool& assumesNonnegative) {
  const size_t K = a.angles.size();
  std::vector<ex> Rt(K);
  for (size_t t = 0; t < K; ++t) {
    bool decided = true;
    if (a.cosC[t].expand().is_zero())
      Rt[t] = absNonneg(a.sinC[t], &decided, values);
    else if (a.sinC[t].expand().is_zero())
      Rt[t] = absNonneg(a.cosC[t], &decided, values);
    else
      Rt[t] = sqrtNonneg(GiNaC::pow(a.cosC[t], 2) + GiNaC::pow(a.sinC[t], 2), values);
    assumesNonnegative = assumesNonnegative || (decided && hasSymbols(Rt[t]));
    if (!decided) assumesNonnegative = true;
  }
  return Rt;
}

/// C = sum_t R_t a_t a_t^T (row-major, presented).
std::vector<ex> alphaMatrix(const AngleTerms& a, const std::vector<ex>& Rt, int n, const GiNaC::lst& groupBy) {
  std::vector<ex> C(static_cast<size_t>(n) * n, 0);
  for (size_t t = 0; t < a.angles.size(); ++t)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) C[static_cast<size_t>(i) * n + j] += Rt[t] * (a.angles[t][i] * a.angles[t][j]);
  std::vector<ex> Cp;
  for (auto& c : C) Cp.push_back(present(c.expand(), groupBy));
  return Cp;
}

/// A diagonal block of C: joints coupled by an angle, the angles on them, and lambda_max of the block.
struct Block {
  std::vector<int> joints, angles;
  ex value;
  bool exact = true;
  std::string rule;
};

/// The blocks of C (connected components of the joints, two joints linked when an angle has both), in the
/// order of their first joint; lambda_max(C) is the largest of the blocks' values.
std::vector<Block> coupledBlocks(const AngleTerms& a, int n) {
  std::vector<int> parent(n);
  for (int i = 0; i < n; ++i) parent[i] = i;
  auto root = [&](int i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  };
  std::vector<bool> inSupport(n, false);
  for (const auto& angle : a.angles) {
    int first = -1;
    for (int i = 0; i < n; ++i) {
      if (!angle[i]) continue;
      inSupport[i] = true;
      if (first < 0)
        first = i;
      else
        parent[root(i)] = root(first);
    }
  }
  std::vector<Block> blocks;
  for (int i = 0; i < n; ++i) {
    if (!inSupport[i]) continue;
    auto it = std::find_if(blocks.begin(), blocks.end(), [&](const Block& b) { return root(b.joints[0]) == root(i); });
    if (it == blocks.end())
      blocks.push_back({{i}, {}, 0, true, ""});
    else
      it->joints.push_back(i);
  }
  for (auto& b : blocks)
    for (size_t t = 0; t < a.angles.size(); ++t)
      for (int i = 0; i < n; ++i)
        if (a.angles[t][i] && root(i) == root(b.joints[0])) {
          b.angles.push_back(static_cast<int>(t));
          break;
        }
  return blocks;
}

/// C_ij restricted to the block's angles.
ex blockEntry(const Block& b, const AngleTerms& a, const std::vector<ex>& Rt, int i, int j) {
  ex v = 0;
  for (int t : b.angles) v += Rt[t] * (a.angles[t][i] * a.angles[t][j]);
  return v.expand();
}

/// sqrt(d^2 + 4 b^2) with the common polynomial factor of d and b taken out (|d| when b = 0).
ex twoJointRoot(const ex& dE, const ex& bE, const GiNaC::lst& groupBy, const core::Values* values) {
  if (bE.is_zero()) return present(absNonneg(dE, nullptr, values), groupBy);
  ex g = 1;
  try {
    g = dE.is_zero() ? bE : GiNaC::gcd(dE, bE);
    if (definiteSign(g, values) < 0) g = -g;
  } catch (const std::exception&) {
    g = 1;
  }
  ex dq, bq;
  if (!GiNaC::divide(dE, g, dq) || !GiNaC::divide(bE, g, bq)) {
    g = 1;
    dq = dE;
    bq = bE;
  }
  ex inner = GiNaC::pow(present(dq, groupBy), 2) + 4 * GiNaC::pow(present(bq, groupBy), 2);
  return present(absNonneg(g, nullptr, values), groupBy) * GiNaC::sqrt(inner);
}

/// lambda_max of the block: R |a|^2 for one angle, the 2 x 2 formula for two joints, else ||C_b||_F (a bound).
void evaluateBlock(Block& b, const AngleTerms& a, const std::vector<ex>& Rt, const GiNaC::lst& groupBy,
                   const core::Values* values) {
  if (b.angles.size() == 1) {
    const int t = b.angles[0];
    int a2 = 0;
    for (int v : a.angles[t]) a2 += v * v;
    b.value = present((Rt[t] * a2).expand(), groupBy);
    b.rule = "one angle: alpha = R |a|^2";
  } else if (b.joints.size() == 2) {
    const int i = b.joints[0], j = b.joints[1];
    const ex cii = blockEntry(b, a, Rt, i, i), cjj = blockEntry(b, a, Rt, j, j);
    ex tr = present((cii + cjj).expand(), groupBy);
    b.value = GiNaC::numeric(1, 2) * (tr + twoJointRoot((cii - cjj).expand(), blockEntry(b, a, Rt, i, j), groupBy, values));
    b.rule = "two joints: alpha = (C11 + C22 + sqrt((C11 - C22)^2 + 4 C12^2)) / 2";
  } else {
    std::vector<ex> entries;
    for (int i : b.joints)
      for (int j : b.joints) entries.push_back(blockEntry(b, a, Rt, i, j));
    b.value = frobenius(entries, groupBy, values);
    b.exact = false;
    b.rule = fmt::format("{} joints: lambda_max of a {} x {} matrix has no closed form here, the bound given is its "
                         "Frobenius norm ||C||_F",
                         b.joints.size(), b.joints.size(), b.joints.size());
  }
}

/// The block whose value dominates every other (by the sign of the difference); -1 when no sign decides.
int dominantBlock(const std::vector<Block>& blocks, const core::Values* values) {
  for (size_t i = 0; i < blocks.size(); ++i) {
    bool dominates = true;
    for (size_t j = 0; j < blocks.size() && dominates; ++j)
      if (j != i) dominates = blocks[i].value.is_equal(blocks[j].value) || definiteSign(blocks[i].value - blocks[j].value, values) > 0;
    if (dominates) return static_cast<int>(i);
  }
  return -1;
}

/// How alpha was obtained: the decomposition, then the rule of each block.
std::string blocksMethod(const std::vector<Block>& blocks, int top, bool allExact) {
  const std::string decomposition =
      "dg/dq = -sum_t R_t w_t(q) a_t a_t^T over independent angles a_t.q (|w_t| <= 1, all = 1 together), so "
      "alpha = max ||dg/dq|| = lambda_max(C), C = sum_t R_t a_t a_t^T";
  if (blocks.size() == 1) return decomposition + (allExact ? "; " : " exactly; ") + blocks[0].rule;
  std::string parts;
  for (const auto& b : blocks) parts += (parts.empty() ? "" : "; ") + fmt::format("joints {}: {}", jointList(b.joints), b.rule);
  std::string method = decomposition + fmt::format(" = the largest of {} independent blocks ({})", blocks.size(), parts);
  if (top >= 0) method += fmt::format(", the largest being joints {}", jointList(blocks[top].joints));
  return method;
}

/// A maximiser: every w_t = 1 on the block (each angle a single wave: theta_t = +-pi/2 for sin, 0 or pi for
/// cos), solved for the block's joints; the other joints 0. nullopt when it cannot be written.
std::optional<std::vector<ex>> blockMaximiser(const Block& b, const AngleTerms& a, int n, const core::Values* values) {
  const int Kb = static_cast<int>(b.angles.size());
  std::vector<ex> theta(Kb);
  for (int k = 0; k < Kb; ++k) {
    const int t = b.angles[k];
    bool hasCos = !a.cosC[t].expand().is_zero(), hasSin = !a.sinC[t].expand().is_zero();
    if (hasCos && hasSin) return std::nullopt;
    int sg = definiteSign(hasSin ? a.sinC[t] : a.cosC[t], values);
    if (sg == 0) return std::nullopt;
    theta[k] = hasSin ? ex(sg * GiNaC::Pi / 2) : ex(sg > 0 ? ex(0) : ex(GiNaC::Pi));
  }
  std::vector<ex> qv(n, 0);
  if (Kb == 1) {
    const auto& angle = a.angles[b.angles[0]];
    for (int i : b.joints)
      if (angle[i]) {
        qv[i] = wrapPi(theta[0] / angle[i]);
        break;
      }
    return qv;
  }
  if (static_cast<int>(b.joints.size()) != Kb) return std::nullopt;
  GiNaC::matrix A(Kb, Kb), th(Kb, 1);  // A x = theta, x the block's joints
  for (int k = 0; k < Kb; ++k) {
    th(k, 0) = theta[k];
    for (int c = 0; c < Kb; ++c) A(k, c) = a.angles[b.angles[k]][b.joints[c]];
  }
  GiNaC::matrix x = A.inverse().mul(th);
  for (int c = 0; c < Kb; ++c) qv[b.joints[c]] = wrapPi(x(c, 0).expand());
  return qv;
}

/// The structured case: alpha = lambda_max(C) = the largest block value (Max(...) when no sign decides).
void setStructuredAlpha(SymbolicAlpha& out, const AngleTerms& a, int n, const GiNaC::lst& groupBy,
                        const core::Values* values) {
  const std::vector<ex> Rt = amplitudes(a, values, out.assumesNonnegative);
  out.C = alphaMatrix(a, Rt, n, groupBy);
  if (a.angles.empty()) {
    out.kind = AlphaKind::Exact;
    out.value = 0;
    out.method = "dg/dq = 0: gravity does not act on the angles";
    out.at = std::vector<ex>(n, 0);
    return;
  }
  std::vector<Block> blocks = coupledBlocks(a, n);
  for (auto& b : blocks) evaluateBlock(b, a, Rt, groupBy, values);
  const int top = dominantBlock(blocks, values);
  bool allExact = true;
  for (const auto& b : blocks) allExact = allExact && b.exact;
  out.kind = allExact ? AlphaKind::Exact : AlphaKind::Bound;
  if (top >= 0) {
    out.value = blocks[top].value;
  } else {
    out.value = blocks[0].value;
    for (size_t i = 1; i < blocks.size(); ++i) out.value = Max(out.value, blocks[i].value);
  }
  out.method = blocksMethod(blocks, top, allExact);
  if (out.kind == AlphaKind::Exact && top >= 0) out.at = blockMaximiser(blocks[top], a, n, values);
}

}  // namespace

SymbolicAlpha symbolicAlpha(const TrigPoly& U, const TrigMatrix& H, const std::vector<bool>& inCoefficients,
                            const std::map<int, std::array<ex, 2>>& limits, const GiNaC::lst& groupBy,
                            const core::Values* values) {
  const int n = H.rows;
  SymbolicAlpha out;
  supportOf(H, inCoefficients, out);
  if (!out.prismaticInH.empty()) {
    setPrismaticAlpha(out, H, limits, groupBy, values);
    return out;
  }
  const std::optional<AngleTerms> a = angleTermsOf(U, inCoefficients, n);
  if (!a || !isIndependentAngleSum(*a, H, n)) {
    setGeneralBound(out, H, {}, "dg/dq is not a sum of independent single-angle terms", groupBy, values);
    return out;
  }
  setStructuredAlpha(out, *a, n, groupBy, values);
  return out;
}

}  // namespace robosolve::pdgain
