#include "robosolve/problems/constrained/present.hpp"

#include <map>

namespace robosolve::constrained {

using core::ex;

namespace {

bool isTrigFactor(const ex& f) {
  ex b = GiNaC::is_a<GiNaC::power>(f) ? f.op(0) : f;
  return GiNaC::is_the_function<GiNaC::sin_SERIAL>(b) || GiNaC::is_the_function<GiNaC::cos_SERIAL>(b);
}

}  // namespace

ex productForm(const ex& e, const core::ExamForm& form, int* terms) {
  ex x = e.expand();
  std::map<ex, GiNaC::exvector, GiNaC::ex_is_less> groups;
  auto addTerm = [&](const ex& t) {
    ex trig = 1, rest = 1;
    if (GiNaC::is_a<GiNaC::mul>(t)) {
      for (size_t i = 0; i < t.nops(); ++i) (isTrigFactor(t.op(i)) ? trig : rest) *= t.op(i);
    } else {
      (isTrigFactor(t) ? trig : rest) = t;
    }
    groups[trig].push_back(rest);
  };
  if (GiNaC::is_a<GiNaC::add>(x))
    for (size_t i = 0; i < x.nops(); ++i) addTerm(x.op(i));
  else if (!x.is_zero())
    addTerm(x);
  GiNaC::exvector parts;
  for (const auto& [trig, rest] : groups) {
    ex c = ex(GiNaC::add(rest)).expand();
    if (!c.is_zero()) parts.push_back(form.polynomial(c) * trig);
  }
  if (terms) *terms = static_cast<int>(parts.size());
  return GiNaC::add(parts);
}

ex shorterForm(const core::TrigPoly& p, const ex& product, const core::ExamForm& form, const std::vector<core::symbol>& vars) {
  int productTerms = 0;
  ex shown = productForm(product, form, &productTerms);
  std::map<core::TrigKey, int> waves;
  for (const auto& [k, c] : p.terms()) waves[core::TrigKey{k.angle, k.wave, {}}] = 1;
  if (productTerms < static_cast<int>(waves.size())) return shown;
  return form.trig(p, vars);
}

ex ratio(const ex& num, const ex& den) { return den.is_equal(1) ? num : num / den; }

}  // namespace robosolve::constrained
