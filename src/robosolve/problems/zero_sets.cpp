#include "robosolve/problems/zero_sets.hpp"

#include <algorithm>
#include <cmath>
#include <set>

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/text.hpp"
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

}  // namespace

ZeroSet zeroSet(const std::vector<core::TrigPoly>& system, int n, const core::Values& values) {
  ZeroSet out;
  const auto qs = core::qSymbols(n);
  try {
    core::TermBudget scope(kZeroSetBudget);
    out.symbolic = core::commonZeros(system, qs);
    std::vector<core::TrigPoly> valued;
    for (const auto& p : system)
      valued.push_back(p.mapCoefficients([&](const ex& c) { return values.subs(c).expand(); }).withConstantPhasesReduced());
    if (!values.map.empty() && numbersOnly(valued, n)) out.withValues = core::commonZeros(valued, qs);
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
  std::vector<Eigen::VectorXd> points;
  int partial = 0, outside = 0;
  const int n = pr.dof();
  for (const auto& b : z.withValues->branches) {
    bool all = b.unsolved.empty();
    for (int j : joints)
      all = all && std::any_of(b.fixed.begin(), b.fixed.end(), [&](const auto& f) { return f.first == j; });
    if (!all) {
      ++partial;
      continue;
    }
    Eigen::VectorXd q = Eigen::VectorXd::Constant(n, std::nan(""));
    bool real = true;
    for (const auto& [j, v] : b.fixed) {
      const ex x = v.evalf();
      real = real && GiNaC::is_a<GiNaC::numeric>(x) && GiNaC::ex_to<GiNaC::numeric>(x).is_real();
      if (real) q[j] = GiNaC::ex_to<GiNaC::numeric>(x).to_double();
    }
    if (!real) continue;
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
    auto same = [&](const Eigen::VectorXd& p) {  // NaN: a joint the conditions leave free, in both
      for (int j = 0; j < n; ++j)
        if (std::isnan(p[j]) != std::isnan(q[j]) || (!std::isnan(p[j]) && std::abs(p[j] - q[j]) > 1e-12)) return false;
      return true;
    };
    bool seen = false;
    for (const auto& p : points) seen = seen || same(p);
    if (!seen) points.push_back(q);
  }
  const bool everyJoint = static_cast<int>(joints.size()) == n;
  for (std::size_t k = 0; k < points.size(); ++k) {
    Eigen::VectorXd shown = points[k];
    for (int j = 0; j < n; ++j)
      if (std::isnan(shown[j])) shown[j] = 0;  // a joint the system does not involve: any value (noted)
    rep.add(sec, Item{fmt::format("{}/{}", numericBase, k), fmt::format("{} {} (with the values)", words.one, k + 1),
                      Value::numberVector(shown), true, ""});
  }
  if (points.empty() && partial == 0)
    rep.section(sec).notes.push_back(fmt::format("with the case's values: no {}", words.one));
  if (!points.empty() && !everyJoint)
    rep.section(sec).notes.push_back(fmt::format("the {} in numbers leave the joints the conditions do not involve free "
                                                 "(shown as 0)",
                                                 words.many));
  if (outside > 0)
    rep.section(sec).notes.push_back(fmt::format("{} {} with a prismatic joint outside its limits left out", outside, outside == 1 ? words.one : words.many));
  if (partial == 0) return;
  rep.section(sec).notes.push_back(fmt::format("with the case's values, {} of the solutions leave a joint free or a "
                                               "condition without a closed form: curves of {} (with_values)",
                                               partial, words.many));
  std::size_t k = 0;
  for (const auto& b : z.withValues->branches) {
    bool all = b.unsolved.empty();
    for (int j : joints)
      all = all && std::any_of(b.fixed.begin(), b.fixed.end(), [&](const auto& f) { return f.first == j; });
    if (all) continue;
    std::vector<Relation> s;
    for (const auto& [j, v] : b.fixed) s.push_back(Relation{core::q(j), "=", v});
    for (const auto& u : b.unsolved) s.push_back(isZero(pr.expr(u)));
    rep.add(sec, Item{fmt::format("{}/with_values/{}", base, k), fmt::format("with the values, solution {}", k + 1),
                      Value::relationList(s), false, "the other joints free"});
    ++k;
  }
}

}  // namespace robosolve::problems
