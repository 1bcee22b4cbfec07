#include "robosolve/problems/constrained/present.hpp"

#include <algorithm>
#include <map>
#include <string>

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

ex cancelledRatio(const ex& num, const ex& den, const core::ExamForm& form) {
  if (den.is_equal(1)) return productForm(num, form);
  // sines and cosines become symbols for the gcd, and back afterwards
  struct Atoms : GiNaC::map_function {
    GiNaC::exmap to, from;
    ex operator()(const ex& e) override {
      if (!GiNaC::is_the_function<GiNaC::sin_SERIAL>(e) && !GiNaC::is_the_function<GiNaC::cos_SERIAL>(e)) return e.map(*this);
      auto it = to.find(e);
      if (it != to.end()) return it->second;
      GiNaC::symbol s("trig_atom_" + std::to_string(to.size()));
      to[e] = s;
      from[s] = e;
      return s;
    }
  } atoms;
  const auto& fromAtom = atoms.from;
  const ex n = atoms(num.expand()).expand(), d = atoms(den.expand()).expand();
  // the common monomial (each symbol to its lowest power in both) and the integer content: deterministic and
  // cheap, unlike a full polynomial gcd (which took minutes on a spatial arm's multiplier)
  ex common = 1;
  try {
    common = GiNaC::gcd(n.integer_content(), d.integer_content());
    for (const auto& x : core::freeSymbols(n + d)) {
      const int k = std::min(n.ldegree(x), d.ldegree(x));
      if (k > 0) common *= GiNaC::pow(x, k);
    }
  } catch (const std::exception&) {
    common = 1;  // not polynomials (a root or an abs in a coefficient): left as it is
  }
  const ex nq = (n / common).expand(), dq = (d / common).expand();
  ex numShown = productForm(nq.subs(fromAtom), form), denShown = productForm(dq.subs(fromAtom), form);
  return ratio(numShown, denShown);
}

}  // namespace robosolve::constrained
