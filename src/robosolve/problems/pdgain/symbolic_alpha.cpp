// The symbolic alpha of pdgain: the support of dg/dq, its angle terms, the blocks of coupled joints and the
// closed form or bound alpha >= max_q ||dg/dq|| (symbolicAlpha).
#include "robosolve/problems/pdgain/structure.hpp"
#include "robosolve/problems/pdgain/structure_algebra.hpp"
#include <algorithm>
#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/present.hpp"

namespace robosolve::pdgain {

using core::TrigKey;
using core::TrigMatrix;
using core::TrigPoly;
using core::Wave;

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

/// L = max(|lo|, |hi|) >= |q_p| on [lo, hi], without assuming a sign for a symbolic end (a lower limit is often
/// negative): the numbers decide where they can (the case's values included); lo = 0 gives hi and hi = 0 gives
/// -lo, and [-d, d] gives d (lo <= hi makes those ends nonnegative); otherwise Max(|lo|, |hi|), each |end| as
/// the end itself or its negative where its value decides the sign, else abs(end).
ex limitMagnitude(const std::array<ex, 2>& range, const core::Values* values) {
  const ex &lo = range[0], &hi = range[1];
  double a, b;
  auto number = [&](const ex& e, double& x) { return core::toDouble(values ? values->subs(e) : e, x); };
  const bool loKnown = number(lo, a), hiKnown = number(hi, b);
  if (loKnown && hiKnown) return std::fabs(a) >= std::fabs(b) ? (a < 0 ? ex(-lo) : lo) : (b < 0 ? ex(-hi) : hi);
  if (lo.is_zero()) return hi;
  if (hi.is_zero()) return (-lo).expand();
  if ((lo + hi).expand().is_zero()) return hi;
  const ex A = loKnown ? (a < 0 ? ex(-lo) : lo) : GiNaC::abs(lo), B = hiKnown ? (b < 0 ? ex(-hi) : hi) : GiNaC::abs(hi);
  if ((A - B).expand().is_zero()) return A;
  return Max(A, B);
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
