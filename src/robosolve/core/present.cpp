#include "robosolve/core/present.hpp"

#include "robosolve/core/surd.hpp"

#include <functional>
#include <map>
#include <string>
#include <vector>
#include <optional>
#include <stdexcept>

namespace robosolve::core {
namespace {

// term = numeric * prod symbol^k * (other factors, left out of `powers`).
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

int exponentOf(const ex& t, const symbol& s) {
  auto of = [&](const ex& f) -> int {
    if (f.is_equal(s)) return 1;
    if (GiNaC::is_a<GiNaC::power>(f) && f.op(0).is_equal(s) && f.op(1).info(GiNaC::info_flags::posint))
      return GiNaC::ex_to<GiNaC::numeric>(f.op(1)).to_int();
    return 0;
  };
  if (!GiNaC::is_a<GiNaC::mul>(t)) return of(t);
  for (size_t i = 0; i < t.nops(); ++i)
    if (int k = of(t.op(i))) return k;
  return 0;
}

// t / s^k for a term t holding the factor s^k (exponentOf(t, s) >= k): the factor removed from t's
// factors, which costs far less than GiNaC's division (a new power, then the product re-evaluated).
ex withoutFactor(const ex& t, const symbol& s, int k) {
  auto reduced = [&](const ex& f, bool& done) -> ex {
    if (done) return f;
    if (f.is_equal(s)) {
      done = true;
      return k == 1 ? ex(1) : GiNaC::pow(s, 1 - k);
    }
    if (GiNaC::is_a<GiNaC::power>(f) && f.op(0).is_equal(s) && f.op(1).info(GiNaC::info_flags::posint)) {
      done = true;
      const int e = GiNaC::ex_to<GiNaC::numeric>(f.op(1)).to_int();
      return e == k ? ex(1) : GiNaC::pow(s, e - k);
    }
    return f;
  };
  bool done = false;
  if (!GiNaC::is_a<GiNaC::mul>(t)) {
    ex r = reduced(t, done);
    return done ? r : t / GiNaC::pow(s, k);
  }
  GiNaC::exvector factors;
  factors.reserve(t.nops());
  for (size_t i = 0; i < t.nops(); ++i) factors.push_back(reduced(t.op(i), done));
  return done ? ex(GiNaC::mul(factors)) : t / GiNaC::pow(s, k);
}

ex groupTerms(const GiNaC::exvector& terms, const std::vector<symbol>& by, size_t from);

using Powers = std::map<symbol, int, GiNaC::ex_is_less>;

// common := the symbols of both, each to the smaller power.
void keepShared(Powers& common, const Powers& pw) {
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

// The symbols every term shares, taken out: m2 dc2 (sqrt(2) + sqrt(6)) rather than (sqrt(2) m2 + sqrt(6) m2) dc2.
ex withCommonSymbolsOut(const GiNaC::exvector& terms, const std::vector<symbol>& by, size_t from) {
  std::map<symbol, int, GiNaC::ex_is_less> common;
  for (size_t t = 0; t < terms.size(); ++t) {
    GiNaC::numeric c;
    std::map<symbol, int, GiNaC::ex_is_less> pw;
    splitTerm(terms[t], c, pw);
    if (t == 0)
      common = pw;
    else
      keepShared(common, pw);
  }
  if (common.empty()) return groupTerms(terms, by, from);
  GiNaC::exvector rest = terms;
  ex monomial = 1;
  for (const auto& [s, k] : common) {
    for (auto& t : rest) t = withoutFactor(t, s, k);
    monomial *= GiNaC::pow(s, k);
  }
  return monomial * groupTerms(rest, by, from);
}

// Recursive collection of a flat sum on `by` (in order): terms sharing a power of by[i] are grouped,
// s^k (t1 + t2 + ...). One pass per level; GiNaC's collect() re-scans the sum once per power and symbol.
ex groupTerms(const GiNaC::exvector& terms, const std::vector<symbol>& by, size_t from) {
  if (terms.size() < 2) return terms.empty() ? ex(0) : terms.front();
  for (size_t i = from; i < by.size(); ++i) {
    std::map<int, GiNaC::exvector> byPower;
    size_t with = 0;
    for (const auto& t : terms) {
      int k = exponentOf(t, by[i]);
      with += k > 0;
      byPower[k].push_back(k ? withoutFactor(t, by[i], k) : t);
    }
    if (with < 2) continue;
    GiNaC::exvector out;
    for (auto& [k, group] : byPower) {
      ex inner = k && group.size() > 1 ? withCommonSymbolsOut(group, by, i + 1) : groupTerms(group, by, i + 1);
      out.push_back(k ? GiNaC::pow(by[i], k) * inner : inner);
    }
    return GiNaC::add(out);
  }
  return GiNaC::add(terms);
}

ex collectOn(const ex& poly, const GiNaC::lst& groupBy) {
  if (!GiNaC::is_a<GiNaC::add>(poly)) return poly;
  std::vector<symbol> by;
  for (const auto& s : groupBy)
    if (GiNaC::is_a<symbol>(s) && poly.has(s)) by.push_back(GiNaC::ex_to<symbol>(s));
  GiNaC::exvector terms(poly.begin(), poly.end());
  return groupTerms(terms, by, 0);
}

}  // namespace

ex presentPolynomial(const ex& input, const GiNaC::lst& groupBy) {
  const ex poly = combineSurds(input);  // sqrt(3)*sqrt(6) -> 3*sqrt(2) before the content is taken out
  if (!GiNaC::is_a<GiNaC::add>(poly)) return poly;
  // Common monomial: the smallest power of each symbol over all terms; an integer gcd and the sign
  // when every term shares them.
  std::map<symbol, int, GiNaC::ex_is_less> common;
  GiNaC::numeric g = 0;
  bool first = true, allNegative = true, allInteger = true;
  for (size_t i = 0; i < poly.nops(); ++i) {
    GiNaC::numeric c;
    std::map<symbol, int, GiNaC::ex_is_less> pw;
    splitTerm(poly.op(i), c, pw);
    if (first) {
      common = pw;
      first = false;
    } else {
      keepShared(common, pw);
    }
    if (c.is_integer())
      g = GiNaC::gcd(g, GiNaC::abs(c));
    else
      allInteger = false;  // rational coefficients: leave the numbers inside
    if (c.is_positive()) allNegative = false;
  }
  ex content = 1;
  for (const auto& [s, k] : common) content *= GiNaC::pow(s, k);
  if (allInteger && g > 1) content *= g;
  if (allNegative) content *= -1;
  if (content.is_equal(1)) return collectOn(poly, groupBy);  // nothing to divide out
  GiNaC::exvector rest;
  for (size_t i = 0; i < poly.nops(); ++i) rest.push_back(poly.op(i) / content);
  ex inner = GiNaC::add(rest);
  return content * collectOn(inner, groupBy);
}

ex ExamForm::polynomial(const ex& poly) const {
  auto it = memo_.find(poly);
  if (it != memo_.end()) return it->second;
  ex shown = presentPolynomial(poly, groupBy_);
  memo_.emplace(poly, shown);
  return shown;
}

namespace {

// The numeric factor of one term of an expanded sum (2*m2*dc2 -> 2, m2 -> 1).
GiNaC::numeric termCoefficient(const ex& t) {
  if (GiNaC::is_exactly_a<GiNaC::numeric>(t)) return GiNaC::ex_to<GiNaC::numeric>(t);
  if (GiNaC::is_exactly_a<GiNaC::mul>(t)) {
    const ex last = t.op(t.nops() - 1);  // a mul lists its numeric factor last
    if (GiNaC::is_exactly_a<GiNaC::numeric>(last)) return GiNaC::ex_to<GiNaC::numeric>(last);
  }
  return 1;
}

// k with c = k * P for a number k, or 0. Both are expanded: a sum's terms are ordered by their
// non-numeric part, so the first terms give k, and k * P (GiNaC distributes a number over a sum) is
// then equal to c term by term.
ex numericRatio(const ex& c, const ex& P) {
  const bool ca = GiNaC::is_exactly_a<GiNaC::add>(c), pa = GiNaC::is_exactly_a<GiNaC::add>(P);
  if (ca != pa || (ca && c.nops() != P.nops())) return 0;
  const ex ct = ca ? c.op(0) : c, pt = ca ? P.op(0) : P;
  const GiNaC::numeric pc = termCoefficient(pt);
  if (pc.is_zero()) return 0;
  const ex k = termCoefficient(ct) / pc;
  return !k.is_zero() && c.is_equal((k * P).expand()) ? k : ex(0);
}

}  // namespace

ex ExamForm::trig(const TrigPoly& p, const std::vector<symbol>& vars) const {
  // Terms sharing a trigonometric factor, each with its rate monomial: c cos(a.q) = sum_r c_r dq^r cos(a.q).
  std::map<TrigKey, std::vector<std::pair<const RateExponents*, const ex*>>> groups;
  for (const auto& [k, c] : p.terms()) groups[TrigKey{k.angle, k.wave, {}}].emplace_back(&k.rates, &c);
  GiNaC::exvector parts;
  for (const auto& [k, entries] : groups) {
    ex coeff;
    if (entries.size() == 1) {
      coeff = polynomial(*entries[0].second) * rateMonomial(*entries[0].first);
    } else {
      // (m2 dc2 + mp)(2 dq1 + dq2) dq2 when every c_r is a multiple of one parameter polynomial.
      const ex& P = *entries[0].second;
      GiNaC::exvector rates;
      for (const auto& [r, c] : entries) {
        ex k = numericRatio(*c, P);
        if (k.is_zero()) {
          rates.clear();
          break;
        }
        rates.push_back(k * rateMonomial(*r));
      }
      if (!rates.empty()) {
        coeff = polynomial(P) * presentPolynomial(GiNaC::add(rates), GiNaC::lst{});
      } else {
        GiNaC::exvector sum;
        for (const auto& [r, c] : entries) sum.push_back(polynomial(*c) * rateMonomial(*r));
        coeff = GiNaC::add(sum);
      }
    }
    parts.push_back(coeff * waveOf(k, vars));
  }
  return GiNaC::add(parts);
}

ex presentTrig(const TrigPoly& p, const std::vector<symbol>& vars, const GiNaC::lst& groupBy) {
  return ExamForm(groupBy).trig(p, vars);
}

ex simplifyTrig(const ex& e, const std::vector<symbol>& vars, const GiNaC::lst& groupBy) {
  try {
    return presentTrig(TrigPoly::fromEx(e, vars), vars, groupBy);
  } catch (const std::domain_error&) {
    return GiNaC::normal(e);
  }
}

namespace {

// The square root of a positive rational that is a square (9/4 -> 3/2), else 0.
GiNaC::numeric rationalSqrt(const GiNaC::numeric& a) {
  if (!a.is_rational() || !a.is_positive()) return 0;
  const GiNaC::numeric n = a.numer(), d = a.denom(), rn = GiNaC::isqrt(n), rd = GiNaC::isqrt(d);
  return rn * rn == n && rd * rd == d ? rn / rd : GiNaC::numeric(0);
}

// c x y or c x^2 (x, y symbols, c rational): the coefficient and the one or two symbols; false otherwise.
bool quadraticTerm(const ex& t, GiNaC::numeric& c, std::vector<ex>& xs) {
  c = 1;
  xs.clear();
  auto factor = [&](const ex& f) {
    if (GiNaC::is_a<GiNaC::numeric>(f) && GiNaC::ex_to<GiNaC::numeric>(f).is_rational()) {
      c *= GiNaC::ex_to<GiNaC::numeric>(f);
      return true;
    }
    if (GiNaC::is_a<GiNaC::symbol>(f)) {
      xs.push_back(f);
      return true;
    }
    if (GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::symbol>(f.op(0)) && f.op(1).is_equal(2)) {
      xs.push_back(f.op(0));
      xs.push_back(f.op(0));
      return true;
    }
    return false;
  };
  if (GiNaC::is_a<GiNaC::mul>(t)) {
    for (const auto& f : t)
      if (!factor(f)) return false;
  } else if (!factor(t)) {
    return false;
  }
  return xs.size() == 2;
}

std::optional<ex> squareOfLinear(const ex& sum) {
  if (sum.nops() < 3 || sum.nops() > 10) return std::nullopt;
  std::optional<ex> x;  // a variable with a square term, of coefficient s r^2
  GiNaC::numeric r = 0;
  int s = 0;
  for (const auto& t : sum) {
    GiNaC::numeric c;
    std::vector<ex> xs;
    if (!quadraticTerm(t, c, xs)) return std::nullopt;
    if (!x && xs[0].is_equal(xs[1])) {
      s = c.is_positive() ? 1 : -1;
      r = rationalSqrt(s * c);
      if (r.is_zero()) return std::nullopt;
      x = xs[0];
    }
  }
  if (!x) return std::nullopt;
  // L = r x + sum_y b_xy/(2 s r) y from the cross terms b_xy x y; then sum = s L^2 exactly, or no square
  ex L = r * *x;
  for (const auto& t : sum) {
    GiNaC::numeric c;
    std::vector<ex> xs;
    quadraticTerm(t, c, xs);
    if (xs[0].is_equal(xs[1])) continue;
    if (xs[0].is_equal(*x)) L += c / (2 * s * r) * xs[1];
    else if (xs[1].is_equal(*x)) L += c / (2 * s * r) * xs[0];
  }
  if (!(s * GiNaC::pow(L, 2) - sum).expand().is_zero()) return std::nullopt;
  return s * GiNaC::pow(L, 2);
}

struct SquaresOfSums : GiNaC::map_function {
  bool found = false;
  ex operator()(const ex& e) override {
    const ex inner = e.nops() ? e.map(*this) : e;
    if (GiNaC::is_a<GiNaC::add>(inner))
      if (auto sq = squareOfLinear(inner)) {
        found = true;
        return *sq;
      }
    return inner;
  }
};

// Nodes of e's tree, counted up to `limit`.
size_t nodesUpTo(const ex& e, size_t limit) {
  size_t n = 1;
  for (size_t i = 0; i < e.nops() && n < limit; ++i) n += nodesUpTo(e.op(i), limit - n);
  return n;
}

// A factor 1/d with d not a number: the term is a fraction worth a gcd.
bool hasSymbolicDenominator(const ex& term) {
  auto denominatorFactor = [](const ex& f) {
    return GiNaC::is_a<GiNaC::power>(f) && GiNaC::is_a<GiNaC::numeric>(f.op(1)) &&
           GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_negative() && !GiNaC::is_a<GiNaC::numeric>(f.op(0));
  };
  if (GiNaC::is_a<GiNaC::mul>(term)) {
    for (size_t i = 0; i < term.nops(); ++i)
      if (denominatorFactor(term.op(i))) return true;
    return false;
  }
  return denominatorFactor(term);
}

// term = num / den, read off its factors (negative powers make den), with num's one sum, if any, apart:
// num = k * sum.
struct Fraction {
  ex k = 1, sum = 1, den = 1;
  int sums = 0;
};

Fraction splitFraction(const ex& term) {
  Fraction f;
  auto factor = [&](const ex& x) {
    if (GiNaC::is_a<GiNaC::power>(x) && GiNaC::is_a<GiNaC::numeric>(x.op(1)) && GiNaC::ex_to<GiNaC::numeric>(x.op(1)).is_negative())
      f.den *= GiNaC::pow(x.op(0), -x.op(1));
    else if (GiNaC::is_a<GiNaC::add>(x) && f.sums++ == 0)
      f.sum = x;
    else
      f.k *= x;
  };
  if (GiNaC::is_a<GiNaC::mul>(term))
    for (size_t i = 0; i < term.nops(); ++i) factor(term.op(i));
  else
    factor(term);
  return f;
}

// No factor 1/x with x not a number anywhere at the top of x's product.
bool clean(const ex& x) { return !hasSymbolicDenominator(x); }

struct CancelFractions : GiNaC::map_function {
  const std::function<std::string(const ex&)>& printed;
  bool found = false;
  explicit CancelFractions(const std::function<std::string(const ex&)>& p) : printed(p) {}

  // The candidate that prints shortest, ties to the smaller text: the same choice in every run (GiNaC's
  // normal form picks the signs of numerator and denominator by its own storage order).
  ex shortest(const std::vector<ex>& candidates) const {
    ex best = candidates[0];
    std::string bestText = printed(best);
    for (size_t i = 1; i < candidates.size(); ++i) {
      std::string t = printed(candidates[i]);
      if (t.size() < bestText.size() || (t.size() == bestText.size() && t < bestText)) {
        best = candidates[i];
        bestText = std::move(t);
      }
    }
    return best;
  }

  ex operator()(const ex& e) override {
    const ex inner = e.nops() ? e.map(*this) : e;
    if (!hasSymbolicDenominator(inner) || nodesUpTo(inner, 401) > 400 || hasFloat(inner)) return inner;
    try {
      GiNaC::exmap repl;  // sin(q2), s12, sqrt(l1) -> variables of a rational function
      const ex nd = inner.to_rational(repl).numer_denom();  // normal form: the gcd divided out
      const ex num = nd.op(0).subs(repl), den = nd.op(1).subs(repl);
      const ex shorter = shortest({inner, num / den, (-num).expand() / (-den).expand(), monomialOut(inner), splitOff(inner)});
      if (shorter.is_equal(inner)) return inner;
      found = true;
      return shorter;
    } catch (const std::exception&) {  // a gcd GiNaC cannot take: the fraction as it is
      return inner;
    }
  }

  // Floats have no exact gcd: such a fraction is printed as computed.
  static bool hasFloat(const ex& e) {
    if (GiNaC::is_a<GiNaC::numeric>(e)) return !GiNaC::ex_to<GiNaC::numeric>(e).is_rational();
    for (size_t i = 0; i < e.nops(); ++i)
      if (hasFloat(e.op(i))) return true;
    return false;
  }

  // A common monomial of numerator and denominator divided out without expanding either, so that their
  // forms stay: ((dq1 + dq2)^2*l2^2 + l2*x)/(l1*l2*s2) -> ((dq1 + dq2)^2*l2 + x)/(l1*s2).
  static ex monomialOut(const ex& term) {
    const Fraction f = splitFraction(term);
    if (f.sums > 1) return term;
    GiNaC::exmap repl;
    const ex num = (f.k * f.sum).to_rational(repl).expand(), den = f.den.to_rational(repl).expand();
    if (!num.info(GiNaC::info_flags::rational_polynomial) || !den.info(GiNaC::info_flags::rational_polynomial))
      return term;  // a nested fraction: no polynomial gcd
    const ex g = GiNaC::gcd(num, den).subs(repl);
    if (GiNaC::is_a<GiNaC::numeric>(g) || GiNaC::is_a<GiNaC::add>(g)) return term;  // a sum: normal form's case
    ex top;
    if (clean(f.k / g)) {
      top = f.k / g * f.sum;
    } else {
      if (f.sums == 0) return term;
      ex spread = 0;
      for (size_t i = 0; i < f.sum.nops(); ++i) {
        const ex t = f.sum.op(i) / g;
        if (!clean(t)) return term;
        spread += t;
      }
      top = f.k * spread;
    }
    const ex bottom = f.den / g;
    return clean(bottom) ? top / bottom : term;
  }

  // K (t_1 + ... + t_k)/D with some t_i divisible by D: those quotients, plus the rest over D
  // ((2*vdot_d*(s2 - s12) + x)/(s2 - s12) -> 2*vdot_d + x/(s2 - s12)).
  static ex splitOff(const ex& term) {
    const Fraction f = splitFraction(term);
    if (f.sums != 1) return term;
    ex whole = 0, rest = 0;
    bool any = false;
    for (size_t i = 0; i < f.sum.nops(); ++i) {
      GiNaC::exmap repl;
      const ex nd = (f.sum.op(i) / f.den).to_rational(repl).numer_denom();
      if (GiNaC::is_a<GiNaC::numeric>(nd.op(1))) {
        whole += nd.op(0).subs(repl) / nd.op(1);
        any = true;
      } else {
        rest += f.sum.op(i);
      }
    }
    if (!any || rest.is_zero()) return term;  // nothing divides, or all of it (the gcd's case)
    return f.k * whole + f.k * rest / f.den;
  }
};

}  // namespace

ex cancelFractions(const ex& e, const std::function<std::string(const ex&)>& printed) {
  CancelFractions f(printed);
  const ex out = f(e);
  return f.found ? out : e;
}

ex squaresOfSums(const ex& e) {
  SquaresOfSums f;
  const ex out = f(e);
  return f.found ? out : e;  // rebuilt only where a square is: GiNaC may regroup a product it evaluates again
}

}  // namespace robosolve::core
