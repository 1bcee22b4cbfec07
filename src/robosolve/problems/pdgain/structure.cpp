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

const char* alphaKindName(AlphaKind k) {
  switch (k) {
    case AlphaKind::Exact: return "exact";
    case AlphaKind::Bound: return "bound";
    case AlphaKind::Unbounded: return "unbounded";
  }
  return "";
}

namespace {

int factorSign(const ex& f, const core::Values* values) {
  if (GiNaC::is_a<GiNaC::numeric>(f)) {
    const auto& x = GiNaC::ex_to<GiNaC::numeric>(f);
    if (!x.is_real() || x.is_zero()) return 0;
    return x.is_positive() ? 1 : -1;
  }
  if (GiNaC::is_a<GiNaC::symbol>(f)) {
    double v;
    if (values && values->has(GiNaC::ex_to<GiNaC::symbol>(f)) && core::toDouble(values->subs(f), v)) return v < 0 ? -1 : 1;
    return 1;
  }
  if (GiNaC::is_a<GiNaC::power>(f)) {
    const ex& e = f.op(1);
    if (e.info(GiNaC::info_flags::even)) return 1;
    if (e.info(GiNaC::info_flags::integer)) return factorSign(f.op(0), values);
    if (e.info(GiNaC::info_flags::rational)) return factorSign(f.op(0), values) > 0 ? 1 : 0;
    return 0;
  }
  if (GiNaC::is_a<GiNaC::mul>(f)) {
    int s = 1;
    for (size_t i = 0; i < f.nops(); ++i) s *= factorSign(f.op(i), values);
    return s;
  }
  if (GiNaC::is_a<GiNaC::add>(f)) return definiteSign(f, values);
  double v;
  if (core::toDouble(f, v) && v != 0.0) return v > 0 ? 1 : -1;
  return 0;
}

}  // namespace

bool hasSymbols(const ex& e) { return !core::freeSymbols(e).empty(); }

ex present(const ex& e, const GiNaC::lst& groupBy) {
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::symbol>(e) || GiNaC::is_a<GiNaC::numeric>(e)) {
    bool polynomial = true;
    for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
      if (GiNaC::is_a<GiNaC::function>(*it) ||
          (GiNaC::is_a<GiNaC::power>(*it) && !it->op(1).info(GiNaC::info_flags::integer)))
        polynomial = false;
    if (polynomial) return core::presentPolynomial(e.expand(), groupBy);
    return e;
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    // A polynomial product is presented as a whole (its common factors come out); otherwise factorwise.
    bool polynomial = true;
    for (size_t i = 0; i < e.nops(); ++i) {
      const ex& f = e.op(i);
      if (GiNaC::is_a<GiNaC::function>(f) || (GiNaC::is_a<GiNaC::power>(f) && !f.op(1).info(GiNaC::info_flags::integer)))
        polynomial = false;
    }
    if (polynomial) return core::presentPolynomial(e.expand(), groupBy);
    ex out = 1, poly = 1;
    for (size_t i = 0; i < e.nops(); ++i) {
      const ex& f = e.op(i);
      if (GiNaC::is_a<GiNaC::function>(f) || (GiNaC::is_a<GiNaC::power>(f) && !f.op(1).info(GiNaC::info_flags::integer)))
        out *= present(f, groupBy);
      else
        poly *= f;
    }
    return present(poly, groupBy) * out;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) return GiNaC::pow(present(e.op(0), groupBy), e.op(1));
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
    if (GiNaC::is_the_function<GiNaC::abs_SERIAL>(e)) return GiNaC::abs(present(e.op(0), groupBy));
  }
  return e;
}

/// The rank of integer vectors (as doubles: small integers, exact enough).
int rankOf(const std::vector<core::AngleCoeffs>& rows, int n) {
  if (rows.empty()) return 0;
  Eigen::MatrixXd A(static_cast<Eigen::Index>(rows.size()), n);
  for (size_t t = 0; t < rows.size(); ++t)
    for (int j = 0; j < n; ++j) A(static_cast<Eigen::Index>(t), j) = rows[t][j];
  return static_cast<int>(Eigen::FullPivLU<Eigen::MatrixXd>(A).rank());
}

ex wrapPi(const ex& angle) {
  double v;
  if (!core::toDouble(angle, v)) return angle;
  const double k = std::floor((v + M_PI) / (2 * M_PI));
  ex out = angle - 2 * k * GiNaC::Pi;
  if (core::toDouble(out, v) && v <= -M_PI + 1e-12) out += 2 * GiNaC::Pi;
  return out;
}

/// sum over the terms of a polynomial coefficient of |term| with each prismatic |q_p| <= L_p.
ex absBound(const ex& c, const std::map<int, ex>& L, bool& assumed, const core::Values* values) {
  ex e = c.expand();
  GiNaC::exvector terms;
  auto addTerm = [&](const ex& t) {
    ex rest = t, scale = 1;
    for (const auto& [p, Lp] : L) {
      int d = rest.degree(core::q(p));
      if (d > 0) {
        rest = rest.coeff(core::q(p), d);
        scale *= GiNaC::pow(Lp, d);
      }
    }
    bool decided = false;
    terms.push_back(absNonneg(rest, &decided, values) * scale);
    assumed = assumed || (decided && hasSymbols(rest));
  };
  if (GiNaC::is_a<GiNaC::add>(e))
    for (size_t i = 0; i < e.nops(); ++i) addTerm(e.op(i));
  else if (!e.is_zero())
    addTerm(e);
  return GiNaC::add(terms);
}

/// sqrt(sum of the squares of `entries`) written as |g| sqrt(sum_k c_k P_k^2): g the common polynomial
/// factor, equal entries P_k (up to sign) counted c_k times.
ex frobenius(const std::vector<ex>& entries, const GiNaC::lst& groupBy, const core::Values* values) {
  std::vector<ex> e;
  for (const auto& x : entries) {
    ex y = x.expand();
    if (!y.is_zero()) e.push_back(y);
  }
  if (e.empty()) return 0;
  ex g = e[0];
  try {
    for (size_t i = 1; i < e.size(); ++i) g = GiNaC::gcd(g, e[i]);
    if (definiteSign(g, values) < 0) g = (-g).expand();
  } catch (const std::exception&) {
    g = 1;
  }
  std::vector<ex> quotients;
  for (const auto& y : e) {
    ex qt;
    if (g.is_equal(1) || !GiNaC::divide(y, g, qt)) {
      g = 1;
      quotients = e;
      break;
    }
    quotients.push_back(qt.expand());
  }
  std::vector<std::pair<ex, int>> uniq;
  for (const auto& qt : quotients) {
    auto it = std::find_if(uniq.begin(), uniq.end(), [&](const std::pair<ex, int>& u) {
      return (u.first - qt).expand().is_zero() || (u.first + qt).expand().is_zero();
    });
    if (it == uniq.end())
      uniq.emplace_back(qt, 1);
    else
      ++it->second;
  }
  if (uniq.size() == 1)
    return present((absNonneg(g, nullptr, values) * absNonneg(uniq[0].first, nullptr, values)).expand(), groupBy) *
           GiNaC::sqrt(ex(uniq[0].second));
  GiNaC::exvector parts;
  for (const auto& [qt, c] : uniq) parts.push_back(c * GiNaC::pow(present(qt, groupBy), 2));
  return present(absNonneg(g, nullptr, values), groupBy) * GiNaC::sqrt(GiNaC::add(parts));
}

int definiteSign(const ex& e0, const core::Values* values) {
  ex e = e0.expand();
  if (e.is_zero()) return 0;
  if (!GiNaC::is_a<GiNaC::add>(e)) return factorSign(e, values);
  int s = 0;
  bool mixed = false;
  for (size_t i = 0; i < e.nops(); ++i) {
    int t = factorSign(e.op(i), values);
    if (t == 0 || (s != 0 && t != s)) {
      mixed = true;
      break;
    }
    s = t;
  }
  if (!mixed) return s;
  // e = m r with m the common monomial of the terms: decided when r is a number (or has one with the values).
  ex m = 1;
  for (const auto& sy : core::freeSymbols(e)) {
    int d = e.ldegree(sy);
    if (d > 0) m *= GiNaC::pow(sy, d);
  }
  ex r = (e / m).expand();
  double v;
  if (core::toDouble(values ? values->subs(r) : r, v) && v != 0.0) {
    int sm = factorSign(m, values);
    return sm == 0 ? 0 : (v > 0 ? sm : -sm);
  }
  return 0;
}

ex absNonneg(const ex& e, bool* decided, const core::Values* values) {
  ex x = e.expand();
  int s = definiteSign(x, values);
  if (decided) *decided = s != 0 || x.is_zero();
  if (x.is_zero()) return 0;
  if (s > 0) return x;
  if (s < 0) return (-x).expand();
  return GiNaC::abs(x);
}

ex sqrtNonneg(const ex& e, const core::Values* values) {
  // sin(o)^2 = 1 - cos(o)^2 (constant offsets), so that c^2 + s^2 of a phase-shifted wave simplifies
  ex x = e.expand().subs(GiNaC::pow(GiNaC::sin(GiNaC::wild()), 2) == 1 - GiNaC::pow(GiNaC::cos(GiNaC::wild()), 2),
                         GiNaC::subs_options::algebraic).expand();
  if (x.is_zero()) return 0;
  ex f = GiNaC::factor(x);
  GiNaC::exvector factors;
  if (GiNaC::is_a<GiNaC::mul>(f))
    for (size_t i = 0; i < f.nops(); ++i) factors.push_back(f.op(i));
  else
    factors.push_back(f);
  ex outside = 1, inside = 1;
  for (const ex& g : factors) {
    if (GiNaC::is_a<GiNaC::power>(g) && g.op(1).info(GiNaC::info_flags::posint)) {
      long k = GiNaC::ex_to<GiNaC::numeric>(g.op(1)).to_long();
      outside *= GiNaC::pow(absNonneg(g.op(0), nullptr, values), k / 2);
      if (k % 2) inside *= g.op(0);
    } else if (GiNaC::is_a<GiNaC::numeric>(g)) {
      outside *= GiNaC::sqrt(g);
    } else {
      inside *= g;
    }
  }
  inside = inside.expand();
  return inside.is_equal(1) ? outside : outside * GiNaC::sqrt(inside);
}

}  // namespace robosolve::pdgain
