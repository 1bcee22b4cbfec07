#include "robosolve/problems/zero_sets.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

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

Relation isZero(const ex& lhs) {
  const std::string s = io::formatText(lhs);
  return Relation{!s.empty() && s[0] == '-' ? ex(-lhs) : lhs, "=", 0};
}

namespace {

std::string key(const std::vector<Relation>& rs) {
  std::string k;
  for (const auto& r : rs) k += io::formatText(r.lhs) + r.rel + io::formatText(r.rhs) + ";";
  return k;
}

}  // namespace

void addZeroSet(io::Report& rep, const std::string& sec, const std::string& base, const std::string& what,
                const core::CommonZeros& z, const Presenter& pr, const core::Values* values) {
  if (z.branches.empty()) {
    rep.add(sec, Item{base + "/conditions", what, Value::relationList({}), false, "never (for parameters as assumed)"});
    return;
  }
  std::vector<std::vector<Relation>> conditions, solutions;
  std::set<std::string> seenC, seenS;
  for (const auto& b : z.branches) {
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
  for (std::size_t k = 0; k < conditions.size(); ++k)
    rep.add(sec, Item{fmt::format("{}/conditions/{}", base, k),
                      conditions.size() == 1 ? what + " where" : fmt::format("{} where ({})", what, k + 1),
                      Value::relationList(conditions[k]), false, conditions[k].size() > 1 ? "all together" : ""});
  for (std::size_t k = 0; k < solutions.size(); ++k)
    rep.add(sec, Item{fmt::format("{}/solutions/{}", base, k), fmt::format("solution {}", k + 1),
                      Value::relationList(solutions[k]), false, ""});
  if (z.assumedNonzero.empty()) return;
  std::vector<Relation> assumed;
  std::vector<std::string> zeroWithValues;
  for (const auto& a : z.assumedNonzero) {
    assumed.push_back(Relation{isZero(a).lhs, "!=", 0});
    if (values) {
      const ex v = values->subs(a).evalf();
      if (GiNaC::is_a<GiNaC::numeric>(v) && GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(v)) < 1e-12)
        zeroWithValues.push_back(io::formatText(a));
    }
  }
  rep.add(sec, Item{base + "/assumed_nonzero", "assumed nonzero", Value::relationList(assumed), false,
                    "parameter factors; where one is zero the set is larger"});
  if (!zeroWithValues.empty())
    rep.section(sec).notes.push_back(fmt::format("WARNING: with the case's values {} = 0, which the analysis of {} "
                                                 "assumed nonzero: more configurations lose rank there",
                                                 core::join(zeroWithValues, ", "), what));
}

}  // namespace robosolve::problems
