// pdgain's alpha sections: alpha symbolic and with numbers (closed form, lambda_max(C) or the certified search), the
// gain conditions and the checks of a given K_P and K_D.
#include "robosolve/problems/pdgain/sections.hpp"

#include "robosolve/io/format.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"

namespace robosolve::pdgain {

using io::Item;
using io::Value;

namespace {

/// "q1, q3 do not enter dg/dq (...)": the joints whose variable is in no angle and no coefficient of dg/dq.
std::string absentVariablesNote(const GravityModel& m, int n) {
  std::vector<std::string> absent;
  for (int j = 0; j < n; ++j) {
    bool in = false;
    for (const auto& e : m.H.data)
      for (const auto& [k, cf] : e.terms()) in = in || k.angle[j] != 0 || (m.inCoef[j] && cf.has(core::q(j)));
    if (!in) absent.push_back(fmt::format("q{}", j + 1));
  }
  return absent.empty() ? "" : core::join(absent, ", ") + " do not enter dg/dq (any value; 0 shown)";
}

/// The search ranges: [lo, hi] of each prismatic joint in dg/dq; the symbols lacking a value go to `missing`.
bool prismaticRanges(const PdgainCase& c, const SymbolicAlpha& sa,
                     std::vector<std::optional<std::array<double, 2>>>& ranges, std::vector<std::string>& missing) {
  ranges.assign(static_cast<size_t>(c.dof()), std::nullopt);
  bool ok = true;
  for (int p : sa.prismaticInH) {
    const auto& lim = c.limits.at(p);
    auto lo = io::number(lim[0], c.common.values), hi = io::number(lim[1], c.common.values);
    if (!lo || !hi) {
      ok = false;
      for (const auto& e : {lim[0], lim[1]})
        for (const auto& s : core::freeSymbols(c.common.values.subs(e))) missing.push_back(s.get_name());
      continue;
    }
    ranges[p] = std::array<double, 2>{*lo, *hi};
  }
  return ok;
}

/// lambda_max of a symmetric matrix.
double largestEigenvalue(const Eigen::MatrixXd& C) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

/// Beyond the branch and bound's size the structure still gives the exact maximum: alpha = lambda_max(C)
/// (structure.hpp), with C in numbers.
NumericAlpha lambdaMaxAlpha(io::Report& rep, const SymbolicAlpha& sa, const core::Values& values, int n,
                            const std::string& tooLarge) {
  const std::optional<Eigen::MatrixXd> Cn = numericC(sa, values, n);
  if (!Cn) {
    rep.section(kSecA).notes.push_back("numeric alpha: not computed (" + tooLarge + "); the symbolic alpha holds");
    return {};
  }
  const double lam = largestEigenvalue(*Cn);
  rep.add(kSecA, Item{"/alpha", "alpha", Value::number(lam), true,
                      "lambda_max(C) with the case's numbers, the exact maximum of ||dg/dq|| by the structure "
                      "above (the branch and bound was not run: " + tooLarge + ")"});
  return {lam, lam};
}

/// The exact structured alpha is tried before the search: with C known, alpha = lambda_max(C) exactly
/// (structure.hpp), in microseconds at any size. Up to this many joints the branch and bound still runs
/// (it also gives a maximiser and a certified bound, and cross-checks the structure).
constexpr int kSearchCrossCheckJoints = 3;

NumericAlpha structuredAlpha(io::Report& rep, const Eigen::MatrixXd& C) {
  const double lam = largestEigenvalue(C);
  if (!std::isfinite(lam)) throw InputError("robot", "lambda_max(C) overflows floating point with these numbers (they are too large)");
  rep.add(kSecA, Item{"/alpha", "alpha", Value::number(lam), true,
                      "lambda_max(C) with the case's numbers: the exact maximum of ||dg/dq|| over all q by the "
                      "structure above (no search needed)"});
  return {lam, lam};
}

/// The branch and bound's result (alpha.hpp): the maximum attained, where, and the certified upper bound.
NumericAlpha addSearchResult(io::Report& rep, const TrigAlphaResult& r, const SymbolicAlpha& sa, int n,
                             const std::string& numbersPath) {
  if (!std::isfinite(r.search.alpha) || !std::isfinite(r.search.upperBound))
    throw InputError(numbersPath, "||dg/dq|| overflows floating point with these numbers (they are too large)");
  std::vector<std::string> free;
  for (int j = 0; j < n; ++j)
    if (!r.relevant[j]) free.push_back(fmt::format("q{}", j + 1));
  rep.add(kSecA, Item{"/alpha", "alpha", Value::number(r.search.alpha), true,
                      fmt::format("global maximum of ||dg/dq|| over {}{}", sa.prismaticInH.empty() ? "all q" : "q within the limits",
                                  r.dimension ? fmt::format(" ({} search coordinates{})", r.dimension,
                                                            r.angleCoordinates ? ": the independent angles a_t.q" : "")
                                              : "")});
  std::string atNote = free.empty() ? "" : core::join(free, ", ") + " do not enter dg/dq (any value; 0 shown)";
  if (r.blocks > 1)
    atNote += fmt::format("{}dg/dq is block diagonal ({} blocks on disjoint variables): the variables of the other "
                          "blocks are set to 0",
                          atNote.empty() ? "" : "; ", r.blocks);
  rep.add(kSecA, Item{"/alpha_at", "alpha attained at q", Value::numberVector(r.q), true, atNote});
  rep.add(kSecA, Item{"/alpha_upper", "certified upper bound", Value::number(r.search.upperBound), true,
                      fmt::format("||dg/dq|| <= this for every q: branch and bound, {} boxes{}", r.search.boxes,
                                  r.search.converged ? "" : " (stopped at its evaluation budget)")});
  rep.add(kSecA, Item{"/alpha_evaluations", "evaluations of dg/dq", Value::integer(r.search.evaluations), true, ""});
  return {r.search.alpha, r.search.upperBound};
}

/// The symbolic alpha with the case's numbers against the numeric one: equal when exact, above when a bound.
void compareAlphas(io::Report& rep, const SymbolicAlpha& sa, const core::Values& values, const NumericAlpha& num) {
  if (sa.numericOnly) return;
  auto sv = io::number(sa.value, values);
  if (!sv || !num.value) return;
  const double alphaNum = *num.value;
  const double tol = 1e-7 * std::max(1.0, std::fabs(alphaNum));
  if (sa.kind == AlphaKind::Exact && std::fabs(*sv - alphaNum) > tol)
    rep.section(kSecA).notes.push_back(fmt::format("WARNING: the exact symbolic alpha evaluates to {} but the search "
                                                   "found {}",
                                                   io::proseNumber(*sv), io::proseNumber(alphaNum)));
  if (sa.kind == AlphaKind::Bound)
    rep.section(kSecA).notes.push_back(fmt::format("the closed-form bound evaluates to {} (the true maximum is {})",
                                                   io::proseNumber(*sv), io::proseNumber(alphaNum)));
}

/// "K_P > alpha I holds: kp_min = 136.4 < K_P,min = 200" (the bound over the joints that need it), or why not.
std::string kpSentence(const std::string& verdict, const std::vector<std::string>& details,
                       const std::optional<Eigen::VectorXd>& kp, const std::optional<double>& bound, const SymbolicAlpha& sa) {
  if (verdict != "holds") return fmt::format("K_P > alpha I {}: {}", verdict == "fails" ? "fails" : "is undecided", core::join(details, "; "));
  if (!kp || !bound) return "K_P > alpha I holds";
  double smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kp->size(); ++i)
    if (sa.support[static_cast<size_t>(i)]) smallest = std::min(smallest, (*kp)[i]);
  if (!std::isfinite(smallest)) return "K_P > 0 holds (dg/dq = 0: every positive K_P will do)";
  return fmt::format("K_P > alpha I holds: kp_min = {} < {} = {}", io::proseNumber(*bound),
                     std::count(sa.support.begin(), sa.support.end(), true) == static_cast<long>(sa.support.size())
                         ? "K_P,min"
                         : "the smallest K_P,i of the joints in dg/dq",
                     io::proseNumber(smallest));
}

}  // namespace

/// The search's evaluation budget scaled to the cost of one evaluation of dg/dq (its terms times its entries), so
/// that a spatial chain's many-termed dg/dq stays within seconds: a budget stop still gives a certified upper bound
/// (and kp_min uses it). Applied to DH robots only (planar chains keep the given budget).
AlphaOptions searchOptions(const NumericTrigMatrix& H, AlphaOptions opt) {
  constexpr double kTermEvaluations = 4e8;
  const double cost = std::max<double>(1.0, static_cast<double>(H.terms.size()) * H.rows * H.cols);
  opt.maxEvaluations = std::min<long>(opt.maxEvaluations, std::max<long>(10000, static_cast<long>(kTermEvaluations / cost)));
  return opt;
}

/// The symbolic alpha (structure.hpp): exact, a closed-form bound, or unbounded; C and a maximiser.
void addSymbolicAlpha(io::Report& rep, const SymbolicAlpha& sa, const GravityModel& m, int n) {
  if (sa.numericOnly && sa.kind != AlphaKind::Unbounded) {
    rep.add(kSecA, Item{"/alpha_kind", "alpha_kind", Value::text("numeric"), false, "", /*jsonOnly=*/true});
    rep.section(kSecA).notes.push_back("alpha: " + sa.method);
    return;
  }
  // for scripts: the labels say it ("alpha", "alpha (upper bound)", "alpha: unbounded")
  rep.add(kSecA, Item{"/alpha_kind", "alpha_kind", Value::text(alphaKindName(sa.kind)), false, "", /*jsonOnly=*/true});
  if (sa.kind == AlphaKind::Unbounded)
    rep.add(kSecA, Item{"/alpha", "alpha", Value::text("unbounded"), false, sa.method});
  else if (isPureNumber(sa.value))  // every parameter a number: the number below; the exact form in --steps
    rep.section(kSecA).notes.push_back("alpha: " + sa.method + " (the exact form with --steps: /steps/alpha/exact)");
  else
    rep.add(kSecA, Item{"/alpha", sa.kind == AlphaKind::Exact ? "alpha" : "alpha (upper bound)", Value::expr(sa.value),
                        false, sa.method});
  if (sa.assumesNonnegative) rep.section(kSecA).notes.push_back(
        "signs of symbolic coefficients decided with the case's values, assuming nonnegative parameters (masses, "
        "lengths, g0) where there is none");
  if (sa.C) {
    std::optional<Eigen::MatrixXd> Cn;
    if (std::all_of(sa.C->begin(), sa.C->end(), isPureNumber)) Cn = numericC(sa, core::Values{}, n);
    if (Cn)
      rep.add(kSecA, Item{"/alpha_matrix", "C (alpha = lambda_max(C))", Value::numberMatrix(*Cn, true), true, ""});
    else
      rep.add(kSecA, Item{"/alpha_matrix", "C (alpha = lambda_max(C))", Value::exprMatrix(n, n, *sa.C, true), false, ""});
  }
  if (sa.at) rep.add(kSecA, Item{"/alpha_at", "alpha attained at q", Value::exprVector(*sa.at), false, absentVariablesNote(m, n)});
}

/// C of the structured case (alpha = lambda_max(C), structure.hpp) in numbers; nullopt without structure or
/// when an entry has no finite value.
std::optional<Eigen::MatrixXd> numericC(const SymbolicAlpha& sa, const core::Values& values, int n) {
  std::optional<Eigen::MatrixXd> Cn;
  if (sa.C) {
    Cn = Eigen::MatrixXd(n, n);
    for (int i = 0; i < n && Cn; ++i)
      for (int j = 0; j < n && Cn; ++j)
        if (auto x = io::number((*sa.C)[static_cast<size_t>(i * n + j)], values))
          (*Cn)(i, j) = *x;
        else
          Cn.reset();
  }
  if (Cn && !Cn->allFinite()) Cn.reset();
  return Cn;
}

/// max_q ||dg/dq|| with the case's numbers (over the limits of the prismatic joints in dg/dq): the certified
/// branch and bound, or lambda_max(C) where the search would be too large; a note when a value is missing.
NumericAlpha addNumericAlpha(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                             const AlphaOptions& opt) {
  const int n = c.dof();
  const core::Values& values = c.common.values;
  std::vector<std::string> missing;
  auto Hn = numericMatrix(m.H, values, missing);
  std::vector<std::optional<std::array<double, 2>>> ranges;
  const bool rangesOk = prismaticRanges(c, sa, ranges, missing);
  if (!Hn || !rangesOk) {
    if (missing.empty())  // every symbol has a value, yet a coefficient is not a finite number
      throw InputError(childPath(c.path, "robot"),
                       "the coefficients of dg/dq are not finite real numbers with the case's values (too large "
                       "or too small for floating point, or not real)");
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    rep.section(kSecA).notes.push_back("numeric alpha: needs a value for " + core::join(missing, ", "));
    return {};
  }
  const std::string numbersPath = childPath(c.path, sa.prismaticInH.empty() ? "robot" : "limits");
  if (n > kSearchCrossCheckJoints)
    if (auto Cn = numericC(sa, values, n)) {
      const NumericAlpha num = structuredAlpha(rep, *Cn);
      compareAlphas(rep, sa, values, num);
      return num;
    }
  TrigAlphaResult r;
  std::optional<std::string> tooLarge;  // more search coordinates than the branch and bound handles
  try {
    r = maximizeTrigNorm(*Hn, ranges, c.dh ? searchOptions(*Hn, opt) : opt);
  } catch (const TooManyCoordinatesError& e) {
    tooLarge = e.what();
  } catch (const std::invalid_argument& e) {  // curvature bounds that overflow: numbers too large
    throw InputError(numbersPath, std::string("the numeric search for alpha fails with these numbers: ") + e.what());
  }
  const NumericAlpha num = tooLarge ? lambdaMaxAlpha(rep, sa, values, n, *tooLarge) : addSearchResult(rep, r, sa, n, numbersPath);
  compareAlphas(rep, sa, values, num);
  return num;
}

/// K_P,min > kp_min = alpha (0 when dg/dq = 0); per joint K_P,i > alpha, or > 0 when row and column i of
/// dg/dq vanish (the closed-loop Hessian is then block diagonal with K_P,i alone in its block).
void addGainConditions(io::Report& rep, const SymbolicAlpha& sa, const NumericAlpha& num, int n) {
  const bool unbounded = sa.kind == AlphaKind::Unbounded;
  bool anySupport = false;
  for (bool s : sa.support) anySupport = anySupport || s;
  const ex alphaSym = unbounded ? ex(unboundedSymbol()) : sa.value;
  // numbers only: the exact form is in --steps; a DH robot's alpha has no symbolic form at all
  const bool pure = !unbounded && (sa.numericOnly || isPureNumber(sa.value));
  std::vector<ex> condSym;
  for (int i = 0; i < n; ++i) condSym.push_back(sa.support[i] ? alphaSym : ex(0));
  if (unbounded) {
    rep.add(kSecK, Item{"/kp_min", "kp_min", Value::text("unbounded"), false, "no constant K_P satisfies the condition"});
    // a script reading "numeric" finds every key; the text has said it once
    rep.add(kSecA, Item{"/alpha", "alpha", Value::text("unbounded"), true, "", /*jsonOnly=*/true});
    rep.add(kSecK, Item{"/kp_min", "kp_min", Value::text("unbounded"), true, "", /*jsonOnly=*/true});
    rep.add(kSecK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::exprVector(condSym), true, "", /*jsonOnly=*/true});
  } else {
    std::vector<std::string> relaxed;  // joints whose row and column of dg/dq vanish: K_P,i > 0 is enough
    for (int i = 0; i < n; ++i)
      if (!sa.support[i]) relaxed.push_back(std::to_string(i + 1));
    std::string note = "sufficient: K_P,min > kp_min (K_P,min the smallest diagonal element of K_P)";
    if (anySupport && !relaxed.empty())
      note += fmt::format("; by the per-joint conditions below, joint{} {} need{} only K_P,i > 0", relaxed.size() > 1 ? "s" : "",
                          core::join(relaxed, ", "), relaxed.size() > 1 ? "" : "s");
    // a closed-form bound of alpha is not the numeric kp_min below (the exact maximum): its own name, kp_bound
    const bool bound = sa.kind == AlphaKind::Bound && anySupport;
    if (pure) {
      rep.section(kSecK).notes.push_back("kp_min: " + note);
    } else if (bound) {
      rep.add(kSecK, Item{"/kp_bound", "kp_bound", Value::expr(alphaSym), false,
                          "sufficient: K_P,min > kp_bound, the closed-form upper bound of alpha (kp_min below is the maximum "
                          "itself, where computed)"});
      rep.add(kSecK, Item{"/kp_min", "kp_min", Value::expr(alphaSym), false, note, /*jsonOnly=*/true});  // kept for scripts
    } else {
      rep.add(kSecK, Item{"/kp_min", "kp_min", Value::expr(anySupport ? alphaSym : ex(0)), false, note});
    }
  }
  // per joint: said by the notes K_P,i > ... below
  if (!pure) rep.add(kSecK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::exprVector(condSym), false, "", /*jsonOnly=*/true});
  std::optional<double> alphaNum = num.value;
  // a search stopped at its budget has found alpha only to within its certified upper bound: the sufficient
  // condition must use the bound
  if (num.value && num.upper && *num.upper > *num.value * (1 + 1e-6) + 1e-12) {
    alphaNum = num.upper;
    rep.section(kSecK).notes.push_back(fmt::format("kp_min is the certified upper bound {} of alpha (the search stopped at "
                                                   "its evaluation budget with alpha >= {} attained)",
                                                   io::proseNumber(*num.upper), io::proseNumber(*num.value)));
  }
  if (!alphaNum && pure && !unbounded && !sa.numericOnly) alphaNum = io::number(sa.value, core::Values{});
  if (alphaNum) {
    Eigen::VectorXd condNum = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) condNum[i] = sa.support[i] ? *alphaNum : 0.0;
    rep.add(kSecK, Item{"/kp_min", "kp_min", Value::number(anySupport ? *alphaNum : 0.0), true, ""});
    rep.add(kSecK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::numberVector(condNum), true, ""});
  }
  for (int i = 0; i < n; ++i) {
    std::string what = sa.support[i] ? (unbounded ? ": no constant bound (alpha is unbounded)" : " > alpha")
                                     : fmt::format(" > 0: row and column {} of dg/dq vanish identically", i + 1);
    rep.section(kSecK).notes.push_back(fmt::format("K_P,{}{}", i + 1, what));
  }
  if (!sa.prismaticInH.empty() && !unbounded)
    rep.section(kSecK).notes.push_back("the conditions hold for q within the limits only");
}

/// The given K_P against the conditions: K_P,i > 0 off the support, else K_P,i > the certified upper bound
/// of alpha (or the symbolic alpha with the case's numbers). "undecided" where a number is missing.
void addKpCheck(io::Report& rep, const PdgainCase& c, const SymbolicAlpha& sa, const NumericAlpha& num) {
  const bool unbounded = sa.kind == AlphaKind::Unbounded;
  const core::Values& values = c.common.values;
  std::string verdict = "holds";
  std::vector<std::string> details;
  for (int i = 0; i < c.dof(); ++i) {
    auto k = io::number((*c.kp)[i], values);
    std::optional<double> bound;
    if (!sa.support[i])
      bound = 0.0;
    else if (num.upper)
      bound = *num.upper;  // the certified bound (alpha to within the search tolerance)
    else if (!unbounded && !sa.numericOnly)
      bound = io::number(sa.value, values);
    if (sa.support[i] && unbounded) {
      verdict = "fails";
      details.push_back(fmt::format("K_P,{}: no global bound exists", i + 1));
    } else if (!k || !bound) {
      if (verdict == "holds") verdict = "undecided";
      details.push_back(fmt::format("K_P,{}: {} (not a number)", i + 1, !k ? "the gain" : "the bound"));
    } else if (!(*k > 0)) {
      verdict = "fails";
      details.push_back(fmt::format("K_P,{} = {} is not positive (K_P must be positive definite: the closed loop is "
                                    "unstable otherwise)",
                                    i + 1, io::proseNumber(*k)));
    } else if (!(*k > *bound)) {
      verdict = "fails";
      details.push_back(fmt::format("K_P,{} = {} is not > {}", i + 1, io::proseNumber(*k), io::proseNumber(*bound)));
    }
  }
  auto kpv = io::numbers(*c.kp, values);
  if (kpv) rep.add(kSecK, Item{"/kp", "K_P (diagonal)", Value::numberVector(*kpv), true, ""});
  rep.add(kSecK, Item{"/checks/kp", "check K_P > alpha I", Value::text(verdict), false,
                      kpSentence(verdict, details, kpv,
                                 num.upper ? num.upper : (unbounded || sa.numericOnly ? std::nullopt : io::number(sa.value, values)),
                                 sa)});
}

/// K_D > 0 (positive definite diagonal): "undecided" where an entry is symbolic.
void addKdCheck(io::Report& rep, const PdgainCase& c) {
  std::string verdict = "holds";
  for (int i = 0; i < c.dof(); ++i) {
    auto k = io::number((*c.kd)[i], c.common.values);
    if (!k) {
      if (verdict == "holds") verdict = "undecided";
    } else if (!(*k > 0)) {
      verdict = "fails";
    }
  }
  rep.add(kSecK, Item{"/checks/kd", "K_D > 0", Value::text(verdict), false,
                      verdict == "fails" ? "K_D must be positive definite (every entry > 0)" : ""});
}

}  // namespace robosolve::pdgain
