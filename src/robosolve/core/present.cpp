#include "robosolve/core/present.hpp"

#include <map>
#include <stdexcept>

namespace robosolve::core {
namespace {

// term = numeric * prod symbol^k * (other factors); returns false when the term has no such shape.
void splitTerm(const ex& term, GiNaC::numeric& coeff, std::map<symbol, int, GiNaC::ex_is_less>& powers) {
  coeff = 1;
  auto addFactor = [&](const ex& f) {
    if (GiNaC::is_a<GiNaC::numeric>(f)) {
      coeff *= GiNaC::ex_to<GiNaC::numeric>(f);
    } else if (GiNaC::is_a<symbol>(f)) {
      powers[GiNaC::ex_to<symbol>(f)] += 1;
    } else if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<symbol>(f.op(0)) &&
               f.op(1).info(GiNaC::info_flags::posint)) {
      powers[GiNaC::ex_to<symbol>(f.op(0))] += GiNaC::ex_to<GiNaC::numeric>(f.op(1)).to_int();
    }
  };
  if (GiNaC::is_a<GiNaC::mul>(term))
    for (size_t i = 0; i < term.nops(); ++i) addFactor(term.op(i));
  else
    addFactor(term);
}

}  // namespace

ex presentPolynomial(const ex& poly, const GiNaC::lst& groupBy) {
  if (!GiNaC::is_a<GiNaC::add>(poly)) return poly;
  // Common monomial: the smallest power of each symbol over all terms; an integer gcd and the sign
  // when every term shares them.
  std::map<symbol, int, GiNaC::ex_is_less> common;
  GiNaC::numeric g = 0;
  bool first = true, allNegative = true;
  for (size_t i = 0; i < poly.nops(); ++i) {
    GiNaC::numeric c;
    std::map<symbol, int, GiNaC::ex_is_less> pw;
    splitTerm(poly.op(i), c, pw);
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
      g = -1;  // rational coefficients: leave the numbers inside
    if (c.is_positive()) allNegative = false;
  }
  ex content = 1;
  for (const auto& [s, k] : common) content *= GiNaC::pow(s, k);
  if (g.is_integer() && g > 1) content *= g;
  if (allNegative) content *= -1;
  GiNaC::exvector rest;
  for (size_t i = 0; i < poly.nops(); ++i) rest.push_back(poly.op(i) / content);
  ex inner = GiNaC::add(rest);
  // A product of sums reads best factored: (m2 dc2 + mp)(2 dq1 + dq2); small polynomials only.
  if (inner.nops() <= 12) {
    ex f = GiNaC::factor(inner);
    if (GiNaC::is_a<GiNaC::mul>(f)) {
      GiNaC::exvector factors;
      for (size_t i = 0; i < f.nops(); ++i) factors.push_back(GiNaC::collect(f.op(i), groupBy));
      return content * GiNaC::mul(factors);
    }
  }
  return content * GiNaC::collect(inner, groupBy);
}

ex presentTrig(const TrigPoly& p, const std::vector<symbol>& vars, const GiNaC::lst& groupBy) {
  GiNaC::exvector parts;
  for (const auto& [k, c] : p.byWave()) {
    ex coeff = presentPolynomial(c, groupBy);
    if (k.isConstant()) {
      parts.push_back(coeff);
      continue;
    }
    GiNaC::exvector lin;
    for (size_t i = 0; i < k.angle.size(); ++i)
      if (k.angle[i] != 0) lin.push_back(k.angle[i] * vars[i]);
    ex arg = GiNaC::add(lin);
    parts.push_back(coeff * (k.wave == Wave::Cos ? GiNaC::cos(arg) : GiNaC::sin(arg)));
  }
  return GiNaC::add(parts);
}

ex simplifyTrig(const ex& e, const std::vector<symbol>& vars, const GiNaC::lst& groupBy) {
  try {
    return presentTrig(TrigPoly::fromEx(e, vars), vars, groupBy);
  } catch (const std::domain_error&) {
    return GiNaC::normal(e);
  }
}

}  // namespace robosolve::core
