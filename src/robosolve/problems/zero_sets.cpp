#include "robosolve/problems/zero_sets.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/core/trig_roots.hpp"
#include "robosolve/io/format.hpp"

namespace robosolve::problems {

using core::ex;
using io::Item;
using io::Relation;
using io::Value;

ex factoredForm(const core::TrigFactorization& f, const Presenter& pr) {
  ex out = f.constant;
  for (const auto& x : f.factors) out *= GiNaC::pow(pr.expr(x.poly), x.power);
  return out;
}

Relation isZero(const ex& lhs0) {
  ex lhs = lhs0;
  if (GiNaC::is_a<GiNaC::mul>(lhs)) {  // 981*c123/200 = 0 reads c123 = 0
    ex rest = 1;
    for (std::size_t i = 0; i < lhs.nops(); ++i)
      if (!GiNaC::is_a<GiNaC::numeric>(lhs.op(i))) rest *= lhs.op(i);
    lhs = rest;
  }
  const std::string s = io::formatText(lhs);
  return Relation{!s.empty() && s[0] == '-' ? ex(-lhs) : lhs, "=", 0};
}

namespace {

/// p and q within tol in every joint (tol (1 + |q_j|) when relative); NaN, a joint the conditions leave free, only
/// matches NaN.
bool samePoint(const Eigen::VectorXd& p, const Eigen::VectorXd& q, double tol, bool relative) {
  for (Eigen::Index j = 0; j < q.size(); ++j) {
    if (std::isnan(p[j]) != std::isnan(q[j])) return false;
    if (!std::isnan(p[j]) && std::abs(p[j] - q[j]) > (relative ? tol * (1 + std::abs(q[j])) : tol)) return false;
  }
  return true;
}

/// Terms of expanded coefficients the zero sets of one case may create.
constexpr double kZeroSetBudget = 100000;

std::string key(const std::vector<Relation>& rs) {
  std::string k;
  for (const auto& r : rs) k += io::formatText(r.lhs) + r.rel + io::formatText(r.rhs) + ";";
  return k;
}

bool numbersOnly(const std::vector<core::TrigPoly>& system, int n) {
  for (const auto& p : system)
    for (const auto& [k, c] : p.terms())
      for (const auto& s : core::freeSymbols(c)) {
        bool joint = false;
        for (int j = 0; j < n; ++j) joint = joint || s.is_equal(core::q(j));
        if (!joint) return false;
      }
  return true;
}


/// A branch's points in numbers: its fixed joints, and the joints of its conditions without a closed form solved by
/// the certified search (core/trig_roots) over (-pi, pi] (revolute) or the limits (prismatic).
struct BranchPoints {
  enum class Kind { Points, Curve, Unsearched, Undecided } kind = Kind::Points;
  std::vector<Eigen::VectorXd> points;     // NaN: a joint the system does not involve
  std::vector<Eigen::VectorXd> undecided;  // where the search could not decide (a multiple zero)
  bool searched = false;
  bool exhausted = false;                  // the search ran out of boxes (dependent conditions, a curve of zeros)
  std::string why;                         // Curve, Unsearched: why no points
};

constexpr double kPi = 3.14159265358979323846;

double wrapAngle(double x) {
  const double y = std::remainder(x, 2 * kPi);  // [-pi, pi]
  return y <= -kPi ? y + 2 * kPi : y;
}

/// The joints whose variable sits in a coefficient of a condition (prismatic positions; angles are in the waves).
std::set<int> prismaticJoints(const core::CommonZeros& z, int n) {
  std::set<int> out;
  for (const auto& b : z.branches)
    for (const auto* list : {&b.conditions, &b.unsolved})
      for (const auto& u : *list)
        for (const auto& [k, c] : u.terms())
          for (int j = 0; j < n; ++j)
            if (c.has(core::q(j))) out.insert(j);
  return out;
}

std::optional<Eigen::VectorXd> withFixed(Eigen::VectorXd q, const core::ZeroBranch& b, const std::set<int>& prismatic, int n);

/// Boxes per branch: isolated zeros take a few hundred; dependent conditions or a curve of zeros exhaust them
/// (about a second), and are said.
constexpr long kBranchBoxes = 20000;

BranchPoints branchPoints(const core::ZeroBranch& b, const std::set<int>& joints, const std::set<int>& prismatic,
                          const core::Values& values, const std::map<int, std::array<ex, 2>>& limits, int n) {
  BranchPoints out;
  const auto qs = core::qSymbols(n);
  std::set<int> R;  // the joints of the unsolved conditions
  for (const auto& u : b.unsolved)
    for (int j : core::jointsOf(u, qs)) R.insert(j);
  for (int j : joints)
    if (!R.count(j) && std::none_of(b.fixed.begin(), b.fixed.end(), [&](const auto& f) { return f.first == j; })) {
      out.kind = BranchPoints::Kind::Curve;
      out.why = fmt::format("q{} free", j + 1);
      return out;
    }
  std::vector<Eigen::VectorXd> roots{Eigen::VectorXd::Constant(n, std::nan(""))};
  if (!R.empty()) {
    if (b.unsolved.size() < R.size()) {
      out.kind = BranchPoints::Kind::Curve;
      out.why = "fewer conditions than joints";
      return out;
    }
    std::vector<core::CompiledPoly> f;
    for (const auto& u : b.unsolved)
      if (auto c = core::compile(u, values)) f.push_back(*c);
    if (f.size() != b.unsolved.size()) {
      out.kind = BranchPoints::Kind::Curve;
      out.why = "a condition is not numeric";
      return out;
    }
    const std::vector<int> vars(R.begin(), R.end());
    Eigen::VectorXd lo(static_cast<Eigen::Index>(vars.size())), hi(lo.size());
    constexpr double kShift = 0.0123456789;  // off the round numbers a zero is likely at (the box faces)
    for (std::size_t i = 0; i < vars.size(); ++i) {
      const int j = vars[i];
      if (!prismatic.count(j)) {
        lo[static_cast<Eigen::Index>(i)] = -kPi + kShift;
        hi[static_cast<Eigen::Index>(i)] = kPi + kShift;
        continue;
      }
      const auto it = limits.find(j);
      double a = 0, z = 0;
      if (it == limits.end() || !core::toDouble(values.subs(it->second[0]), a) || !core::toDouble(values.subs(it->second[1]), z)) {
        out.kind = BranchPoints::Kind::Unsearched;
        out.why = fmt::format("q{} is prismatic without numeric limits", j + 1);
        return out;
      }
      lo[static_cast<Eigen::Index>(i)] = a - 1e-7 * (1 + std::fabs(a)) - kShift * 1e-3;
      hi[static_cast<Eigen::Index>(i)] = z + 1e-7 * (1 + std::fabs(z));
    }
    core::RootSearchOptions opt;
    opt.maxBoxes = kBranchBoxes;
    const core::RootSearchResult r = core::isolateRoots(f, vars, Eigen::VectorXd::Zero(n), lo, hi, opt);
    out.searched = true;
    out.exhausted = !r.complete;
    roots.clear();
    for (auto q : r.roots) {
      for (int j = 0; j < n; ++j)
        if (!R.count(j)) q[j] = std::nan("");
      roots.push_back(q);
    }
    for (auto q : r.undecided) {
      for (int j = 0; j < n; ++j)
        if (!R.count(j)) q[j] = std::nan("");
      out.undecided.push_back(withFixed(q, b, prismatic, n).value_or(q));
    }
    if (!r.complete || !r.undecided.empty()) out.kind = BranchPoints::Kind::Undecided;
  }
  for (const Eigen::VectorXd& q : roots)
    if (auto p = withFixed(q, b, prismatic, n)) out.points.push_back(*p);
  return out;
}

/// q with the branch's fixed joints at the solved ones (q2 = pi/2 - q1), angles wrapped; nullopt where one is not real.
std::optional<Eigen::VectorXd> withFixed(Eigen::VectorXd q, const core::ZeroBranch& b, const std::set<int>& prismatic, int n) {
  GiNaC::exmap at;
  for (int j = 0; j < n; ++j)
    if (!std::isnan(q[j])) at[core::q(j)] = q[j];
  bool real = true;
  for (int pass = 0; pass < n && real; ++pass)
    for (const auto& [j, v] : b.fixed) {
      const ex x = v.subs(at).evalf();
      if (!GiNaC::is_a<GiNaC::numeric>(x)) continue;  // depends on a fixed joint not yet known
      if (!GiNaC::ex_to<GiNaC::numeric>(x).is_real()) {
        real = false;
        break;
      }
      q[j] = GiNaC::ex_to<GiNaC::numeric>(x).to_double();
      at[core::q(j)] = q[j];
    }
  if (!real) return std::nullopt;
  for (int j = 0; j < n; ++j)
    if (!std::isnan(q[j]) && !prismatic.count(j)) q[j] = wrapAngle(q[j]);
  return q;
}

}  // namespace

ZeroSet zeroSet(const std::vector<core::TrigPoly>& system, int n, const core::Values& values) {
  ZeroSet out;
  out.system = system;
  const auto qs = core::qSymbols(n);
  try {
    core::TermBudget scope(kZeroSetBudget);
    out.symbolic = core::commonZeros(system, qs);
    std::vector<core::TrigPoly> valued;
    for (const auto& p : system)
      valued.push_back(p.mapCoefficients([&](const ex& c) { return values.subs(c).expand(); }).withConstantPhasesReduced());
    if (numbersOnly(valued, n)) out.withValues = core::commonZeros(valued, qs);
  } catch (const core::TermBudgetExceeded&) {
    out.unsolvedReason = fmt::format("the conditions exceed {} terms", core::termCount(kZeroSetBudget));
  } catch (const std::length_error& e) {
    out.unsolvedReason = e.what();
  }
  return out;
}

void addZeroSet(io::Report& rep, const std::string& sec, const std::string& base, const std::string& numericBase,
                const ZeroSetWords& words, const ZeroSet& z, const Presenter& pr, const core::Values& values,
                const std::map<int, std::array<ex, 2>>& limits) {
  if (!z.unsolvedReason.empty()) {
    rep.section(sec).notes.push_back(fmt::format("{}: not solved ({})", words.what, z.unsolvedReason));
    return;
  }
  std::vector<std::vector<Relation>> conditions, solutions;
  std::set<std::string> seenC, seenS;
  for (const auto& b : z.symbolic.branches) {
    std::vector<Relation> c;
    for (const auto& p : b.conditions) c.push_back(isZero(pr.expr(p)));
    if (seenC.insert(key(c)).second) conditions.push_back(std::move(c));
    std::vector<Relation> s;
    auto fixed = b.fixed;
    std::sort(fixed.begin(), fixed.end(), [](const auto& x, const auto& y) { return x.first < y.first; });
    for (const auto& [j, v] : fixed) s.push_back(Relation{core::q(j), "=", v});
    for (const auto& u : b.unsolved) s.push_back(isZero(pr.expr(u)));
    for (const auto& d : b.domain) s.push_back(Relation{d.lhs, d.rel, d.rhs});
    if (seenS.insert(key(s)).second) solutions.push_back(std::move(s));
  }
  if (conditions.empty())
    rep.add(sec, Item{base + "/conditions", words.what, Value::relationList({}), false,
                      z.symbolic.assumedNonzero.empty() ? "never" : "never, for the parameter factors below nonzero"});
  for (std::size_t k = 0; k < conditions.size(); ++k)
    rep.add(sec, Item{fmt::format("{}/conditions/{}", base, k),
                      conditions.size() == 1 ? words.what + " where" : fmt::format("{} where (alternative {})", words.what, k + 1),
                      Value::relationList(conditions[k]), false, conditions[k].size() > 1 ? "all together" : ""});
  for (std::size_t k = 0; k < solutions.size(); ++k)
    rep.add(sec, Item{fmt::format("{}/solutions/{}", base, k), fmt::format("solution {}", k + 1),
                      Value::relationList(solutions[k]), false, ""});
  std::vector<std::string> zeroWithValues;
  if (!z.symbolic.assumedNonzero.empty()) {
    std::vector<Relation> assumed;
    for (const auto& a : z.symbolic.assumedNonzero) {
      assumed.push_back(Relation{isZero(a).lhs, "!=", 0});
      const ex v = values.subs(a).evalf();
      if (GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(v)) < 1e-12)
        zeroWithValues.push_back(io::formatText(isZero(a).lhs));
    }
    rep.add(sec, Item{base + "/assumed_nonzero", "assumed nonzero", Value::relationList(assumed), false,
                      "parameter factors; where one is zero the set can change"});
  }
  if (!z.withValues) return;
  if (!zeroWithValues.empty())
    rep.section(sec).notes.push_back(fmt::format("with the case's values {} = 0, taken as nonzero above: the {} in "
                                                 "numbers below are solved with the values",
                                                 core::join(zeroWithValues, ", "), words.many));
  // the isolated solutions in numbers: every joint of the system fixed, nothing left unsolved
  std::set<int> joints;
  for (const auto& b : z.withValues->branches) {
    for (const auto& [j, v] : b.fixed) {
      joints.insert(j);
      for (int k = 0; k < pr.dof(); ++k)  // q2 = pi/2 - q1 involves q1 too
        if (v.has(core::q(k))) joints.insert(k);
    }
    for (const auto& u : b.unsolved)
      for (int j : core::jointsOf(u, core::qSymbols(pr.dof()))) joints.insert(j);
  }
  std::vector<Eigen::VectorXd> points, undecidedAt;
  int partial = 0, outside = 0, undecided = 0, exhausted = 0;
  std::vector<std::string> unsearched;
  bool searched = false;
  const int n = pr.dof();
  const std::set<int> prismatic = prismaticJoints(*z.withValues, n);
  std::vector<std::pair<const core::ZeroBranch*, bool>> listed;  // curves (true) and undecided branches, as relations
  for (const auto& b : z.withValues->branches) {
    const BranchPoints bp = branchPoints(b, joints, prismatic, values, limits, n);
    searched = searched || bp.searched;
    if (bp.kind == BranchPoints::Kind::Curve) {
      ++partial;
      listed.emplace_back(&b, true);
      continue;
    }
    if (bp.kind == BranchPoints::Kind::Unsearched) {
      unsearched.push_back(bp.why);
      listed.emplace_back(&b, false);
      continue;
    }
    if (bp.kind == BranchPoints::Kind::Undecided) {
      ++undecided;
      exhausted += bp.exhausted;
      listed.emplace_back(&b, false);
      undecidedAt.insert(undecidedAt.end(), bp.undecided.begin(), bp.undecided.end());
    }
    for (const Eigen::VectorXd& q : bp.points) {
      bool inside = true;
      for (const auto& [j, range] : limits) {
        double lo = 0, hi = 0;
        if (!std::isnan(q[j]) && core::toDouble(values.subs(range[0]), lo) && core::toDouble(values.subs(range[1]), hi))
          inside = inside && q[j] >= lo - 1e-12 && q[j] <= hi + 1e-12;
      }
      if (!inside) {
        ++outside;
        continue;
      }
      if (std::none_of(points.begin(), points.end(), [&](const auto& p) { return samePoint(p, q, 1e-9, true); }))
        points.push_back(q);
    }
  }
  const bool everyJoint = static_cast<int>(joints.size()) == n;
  for (std::size_t k = 0; k < points.size(); ++k) {
    Eigen::VectorXd shown = points[k];
    for (int j = 0; j < n; ++j)
      if (std::isnan(shown[j])) shown[j] = 0;  // a joint the system does not involve: any value (noted)
    rep.add(sec, Item{fmt::format("{}/{}", numericBase, k), fmt::format("{} {} (with the values)", words.one, k + 1),
                      Value::numberVector(shown), true, ""});
  }
  if (points.empty() && partial == 0 && undecided == 0 && unsearched.empty())
    rep.section(sec).notes.push_back(fmt::format("with the case's values: no {}", words.one));
  if (!points.empty() && !everyJoint)
    rep.section(sec).notes.push_back(fmt::format("the {} in numbers leave the joints the conditions do not involve free "
                                                 "(shown as 0)",
                                                 words.many));
  // the undecided places: not a point already listed, clustered (a curve of zeros leaves many boxes)
  std::vector<Eigen::VectorXd> places;
  for (const auto& q : undecidedAt) {
    if (std::any_of(points.begin(), points.end(), [&](const auto& p) { return samePoint(p, q, 1e-5, false); })) continue;
    if (std::none_of(places.begin(), places.end(), [&](const auto& p) { return samePoint(p, q, exhausted ? 0.3 : 1e-4, false); }))
      places.push_back(q);
  }
  // boxes left in one small region are a multiple zero, spread ones dependent conditions or a curve of zeros
  double spread = 0;
  for (const auto& a : undecidedAt)
    for (const auto& b : undecidedAt)
      for (int j = 0; j < n; ++j)
        if (!std::isnan(a[j]) && !std::isnan(b[j])) spread = std::max(spread, std::abs(a[j] - b[j]));
  const bool curve = exhausted && spread > 1e-3;
  if (searched)
    rep.section(sec).notes.push_back(fmt::format(
        "conditions without a closed form are solved in numbers by a certified search (core/trig_roots: interval Krawczyk "
        "tests over (-pi, pi] and the limits){}",
        points.empty() ? "" : fmt::format(": each {} listed is proven isolated{}", words.one,
                                          places.empty() && unsearched.empty() ? ", and there is no other" : "")));
  if (outside > 0)
    rep.section(sec).notes.push_back(fmt::format("{} {} with a prismatic joint outside its limits left out", outside, outside == 1 ? words.one : words.many));
  if (!places.empty()) {
    std::vector<std::string> at;
    for (const auto& q : places) {
      std::vector<std::string> entries;
      for (int j = 0; j < n; ++j) entries.push_back(io::proseNumber(std::isnan(q[j]) ? 0.0 : q[j]));
      at.push_back("(" + core::join(entries, ", ") + ")");
      if (at.size() == 4) break;
    }
    rep.section(sec).notes.push_back(
        curve ? fmt::format("WARNING: the search ran out of its boxes on {} (dependent conditions, or a curve of "
                                "zeros), around q = {}{}: those solutions are given as relations (with_values)",
                                core::counted(exhausted, "solution"), core::join(at, ", "), places.size() > at.size() ? ", ..." : "")
                  : fmt::format("WARNING: the search left {} undecided (a multiple zero) near q = {}: the solutions there are "
                                "given as relations (with_values)",
                                core::counted(static_cast<long>(places.size()), "place"), core::join(at, ", ")));
  }
  if (!unsearched.empty())
    rep.section(sec).notes.push_back(fmt::format("{} not solved in numbers ({}: the search needs a bounded range; pdgain takes "
                                                 "\"limits\"), given as relations (with_values)",
                                                 core::counted(static_cast<long>(unsearched.size()), "solution"), unsearched.front()));
  if (partial > 0)
    rep.section(sec).notes.push_back(fmt::format("with the case's values, {} of the solutions leave a joint free or a "
                                                 "condition the search cannot take: curves of {} (with_values)",
                                                 partial, words.many));
  for (std::size_t k = 0; k < listed.size(); ++k) {
    const core::ZeroBranch& b = *listed[k].first;
    std::vector<Relation> s;
    for (const auto& [j, v] : b.fixed) s.push_back(Relation{core::q(j), "=", v});
    for (const auto& u : b.unsolved) s.push_back(isZero(pr.expr(u)));
    rep.add(sec, Item{fmt::format("{}/with_values/{}", base, k), fmt::format("with the values, solution {}", k + 1),
                      Value::relationList(s), false, listed[k].second ? "the other joints free" : "not decided in numbers"});
  }
}

void addZeroSetSteps(io::Report& rep, const std::string& base, const ZeroSetWords& words, const ZeroSet& z, const Presenter& pr) {
  const std::string sec = "Derivation";
  std::vector<Relation> factored;
  try {
    core::TermBudget scope(kZeroSetBudget);
    for (const auto& p : z.system) factored.push_back(isZero(factoredForm(core::factorTrig(p, core::qSymbols(pr.dof())), pr)));
  } catch (const core::TermBudgetExceeded&) {
    rep.section(sec).notes.push_back(fmt::format("{}: the factored members exceed {} terms", words.what, core::termCount(kZeroSetBudget)));
    return;
  }
  rep.add(sec, Item{"/steps" + base + "/factored", words.what + " where all of these vanish", Value::relationList(factored), false,
                    "each factored in cos q_i, sin q_i (c^2 + s^2 = 1) and the prismatic positions"});
  for (const auto& s : rep.sections)
    for (const auto& it : s.items)
      if (it.pointer == "/steps/zero_sets/method") return;  // said once per report
  rep.add(sec, Item{"/steps/zero_sets/method", "how the conditions are solved",
                    Value::textList({"a product vanishes where one of its factors does: each factor gives an alternative",
                                     "a factor in one joint, or in one angle combination (cos(q1 + q2) = 0), is solved for that "
                                     "joint in (-pi, pi] (a + b cos x + d sin x = 0: x = atan2(d, b) +- acos(-a / sqrt(b^2 + d^2)))",
                                     "the value found is put into the other members, which are solved in turn",
                                     "factors of the parameters alone are taken as nonzero (listed)",
                                     "with the values: conditions left without a closed form are solved by the certified search "
                                     "(interval Krawczyk tests)"}),
                    false, ""});
}

}  // namespace robosolve::problems
