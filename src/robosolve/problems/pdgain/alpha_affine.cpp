// alpha + sum_p beta_p |q_p| >= ||dg/dq|| when prismatic positions enter dg/dq and have no limits.
//
// A chain's link positions are affine in its prismatic positions together (a prismatic joint translates,
// the rotations come from the revolute ones), so U = U_0(theta) + sum_p q_p U_p(theta) and
//
//   dg/dq = G_0(theta) + sum_p q_p G_p(theta),   G_p = d(dg/dq)/dq_p = [d^2 U_p / dtheta^2, 0; 0, 0].
//
// By the triangle inequality ||dg/dq|| <= alpha + sum_p beta_p |q_p| with beta_p = max ||G_p|| and
// alpha = max ||G_0||. No smaller slope exists (the others at 0 and q_p -> infinity, ||dg/dq|| / |q_p| ->
// ||G_p||), and for these slopes no smaller alpha (q_p = 0 gives ||G_0||). Each maximum is the certified branch
// and bound of alpha.hpp; the symbolic forms are symbolicAlpha's on (U_p, G_p) and on G_0.
#include "robosolve/problems/pdgain/sections.hpp"

#include "robosolve/io/format.hpp"

#include <cmath>

#include <fmt/format.h>

namespace robosolve::pdgain {

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

/// Every coefficient of U and dg/dq has degree <= 1 in the prismatic positions together.
bool isAffineIn(const GravityModel& m, const std::vector<int>& prismatic) {
  const core::symbol t("affine_scale");
  GiNaC::exmap scale;
  for (int p : prismatic) scale[core::q(p)] = t * core::q(p);
  auto affine = [&](const TrigPoly& e) {
    for (const auto& [k, c] : e.terms())
      if (c.subs(scale).expand().degree(t) > 1) return false;
    return true;
  };
  if (!affine(m.U)) return false;
  for (const auto& e : m.H.data)
    if (!affine(e)) return false;
  return true;
}

TrigPoly coefficientOf(const TrigPoly& e, int p) {
  return e.mapCoefficients([p](const ex& c) { return c.expand().coeff(core::q(p), 1); });
}

TrigPoly atZero(const TrigPoly& e, const GiNaC::exmap& zero) {
  return e.mapCoefficients([&zero](const ex& c) { return c.subs(zero).expand(); });
}

TrigMatrix mapEntries(const TrigMatrix& H, const std::function<TrigPoly(const TrigPoly&)>& f) {
  TrigMatrix out = H;
  for (auto& e : out.data) e = f(e);
  return out;
}

/// max ||G|| with the case's numbers by the certified search: (attained, upper bound); nullopt with a reason.
std::optional<NumericAlpha> maximumNorm(const TrigMatrix& G, const PdgainCase& c, const AlphaOptions& opt,
                                        std::string& why) {
  std::vector<std::string> missing;
  const auto Gn = numericMatrix(G, c.common.values, missing);
  if (!Gn) {
    why = missing.empty() ? "the coefficients are not finite numbers with the case's values"
                          : "needs a value for " + core::join(missing, ", ");
    return std::nullopt;
  }
  const std::vector<std::optional<std::array<double, 2>>> ranges(static_cast<size_t>(c.dof()));
  try {
    const TrigAlphaResult r = maximizeTrigNorm(*Gn, ranges, c.dh ? searchOptions(*Gn, opt) : opt);
    if (!std::isfinite(r.search.alpha) || !std::isfinite(r.search.upperBound)) {
      why = "the norm overflows floating point with these numbers";
      return std::nullopt;
    }
    return NumericAlpha{r.search.alpha, r.search.upperBound};
  } catch (const std::invalid_argument& e) {  // too many search coordinates, or curvatures that overflow
    why = e.what();
    return std::nullopt;
  }
}

}  // namespace

void addAffineAlpha(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                    const problems::Presenter& pr, const AlphaOptions& opt, bool steps) {
  const std::vector<int>& P = sa.prismaticInH;
  if (P.empty()) return;
  if (!isAffineIn(m, P)) {
    rep.section(kSecA).notes.push_back("alpha_affine: dg/dq is not affine in the prismatic positions: no bound "
                                       "alpha + beta |q_p| exists");
    return;
  }
  const int n = c.dof();
  GiNaC::exmap zero;
  for (int p : P) zero[core::q(p)] = 0;
  const TrigMatrix G0 = mapEntries(m.H, [&zero](const TrigPoly& e) { return atZero(e, zero); });
  const std::vector<bool> noPrismatic(static_cast<size_t>(n), false);
  std::vector<std::string> terms;
  for (int p : P) terms.push_back(fmt::format("beta_{} |q{}|", p + 1, p + 1));
  std::vector<std::string> split, zeros, norms;
  for (int p : P) {
    split.push_back(fmt::format("q{} G_{}", p + 1, p + 1));
    zeros.push_back(fmt::format("q{} = 0", p + 1));
    norms.push_back(fmt::format("|q{}| ||G_{}||", p + 1, p + 1));
  }
  if (steps)
    rep.add(kSecD, Item{"/steps/alpha/affine", "the affine bound",
                        Value::textList({fmt::format("dg/dq = G_0 + {}: U is affine in the prismatic positions", core::join(split, " + ")),
                                         fmt::format("||dg/dq|| <= ||G_0|| + {} <= alpha + {} (triangle inequality)",
                                                     core::join(norms, " + "), core::join(terms, " + ")),
                                         "alpha = max ||G_0||, beta_p = max ||G_p|| over the angles: no smaller beta_p "
                                         "(q_p -> infinity), and for these no smaller alpha (q_p = 0)"}),
                        false, ""});
  rep.section(kSecA).notes.push_back(fmt::format(
      "alpha_affine: dg/dq = G_0 + {} (affine in the prismatic positions), so ||dg/dq|| <= alpha + {} for every q "
      "with alpha = max ||G_0||, beta_p = max ||G_p||: the smallest slopes, and for them the smallest alpha",
      core::join(split, " + "), core::join(terms, " + ")));

  if (!sa.numericOnly) {  // a DH robot's bound is numeric only, as its alpha
    rep.add(kSecA, Item{"/alpha_affine/G0", "G_0", pr.matrix(G0, true), false, "dg/dq at " + core::join(zeros, ", ")});
    const SymbolicAlpha a0 = symbolicAlpha(atZero(m.U, zero), G0, noPrismatic, {}, pr.groupBy(), &c.common.values);
    rep.add(kSecA, Item{"/alpha_affine/alpha", a0.kind == AlphaKind::Exact ? "alpha (affine bound)" : "alpha (affine bound, upper bound)",
                        Value::expr(a0.value), false, a0.kind == AlphaKind::Exact ? "max ||G_0||" : "bounds max ||G_0||"});
    for (int p : P) {
      const TrigMatrix Gp = mapEntries(m.H, [p](const TrigPoly& e) { return coefficientOf(e, p); });
      const SymbolicAlpha b = symbolicAlpha(coefficientOf(m.U, p), Gp, noPrismatic, {}, pr.groupBy(), &c.common.values);
      rep.add(kSecA, Item{fmt::format("/alpha_affine/G/q{}", p + 1), fmt::format("G_{}", p + 1),
                          pr.matrix(Gp, true), false, fmt::format("the coefficient of q{} in dg/dq", p + 1)});
      rep.add(kSecA, Item{fmt::format("/alpha_affine/beta/q{}", p + 1),
                          fmt::format("beta_{}{}", p + 1, b.kind == AlphaKind::Exact ? "" : " (upper bound)"), Value::expr(b.value),
                          false, fmt::format("{} ||G_{}||", b.kind == AlphaKind::Exact ? "max" : "bounds max", p + 1)});
    }
  }

  std::string why;
  const auto alpha = maximumNorm(G0, c, opt, why);
  if (!alpha) {
    rep.section(kSecA).notes.push_back("numeric alpha_affine: not computed (" + why + ")");
    return;
  }
  std::vector<std::pair<int, NumericAlpha>> betas;
  for (int p : P) {
    const TrigMatrix Gp = mapEntries(m.H, [p](const TrigPoly& e) { return coefficientOf(e, p); });
    const auto b = maximumNorm(Gp, c, opt, why);
    if (!b) {
      rep.section(kSecA).notes.push_back("numeric alpha_affine: not computed (" + why + ")");
      return;
    }
    betas.emplace_back(p, *b);
  }
  rep.add(kSecA, Item{"/alpha_affine/alpha", "alpha (affine bound)", Value::number(*alpha->value), true,
                      "max ||G_0||, attained"});
  rep.add(kSecA, Item{"/alpha_affine/alpha_upper", "certified upper bound of alpha", Value::number(*alpha->upper), true, ""});
  double constant = *alpha->upper;  // plus beta_p L_p for the prismatic joints the case gives limits
  std::vector<std::string> bound, limits, given;
  for (const auto& [p, b] : betas) {
    rep.add(kSecA, Item{fmt::format("/alpha_affine/beta/q{}", p + 1), fmt::format("beta_{}", p + 1), Value::number(*b.value),
                        true, fmt::format("max ||G_{}||, attained", p + 1)});
    rep.add(kSecA, Item{fmt::format("/alpha_affine/beta_upper/q{}", p + 1), fmt::format("certified upper bound of beta_{}", p + 1),
                        Value::number(*b.upper), true, ""});
    double lo = 0, hi = 0;
    if (auto it = c.limits.find(p); it != c.limits.end() && core::toDouble(c.common.values.subs(it->second[0]), lo) &&
                                    core::toDouble(c.common.values.subs(it->second[1]), hi)) {
      constant += *b.upper * std::max(std::fabs(lo), std::fabs(hi));
      given.push_back(fmt::format("q{}", p + 1));
      continue;
    }
    bound.push_back(fmt::format("{} L_{}", io::proseNumber(*b.upper), p + 1));
    limits.push_back(fmt::format("|q{}| <= L_{}", p + 1, p + 1));
  }
  bound.insert(bound.begin(), io::proseNumber(constant));
  rep.section(kSecK).notes.push_back(fmt::format(
      "no constant K_P suffices for every q; with {} (\"limits\"), K_P,min > {} does (by alpha_affine{})",
      core::join(limits, ", "), core::join(bound, " + "),
      given.empty() ? "" : ", with the case's limits of " + core::join(given, ", ")));
}

}  // namespace robosolve::pdgain
