#include "robosolve/core/trig_zeros.hpp"

#include <algorithm>
#include <cmath>
#include <functional>
#include <stdexcept>
#include <tuple>

namespace robosolve::core {

namespace {

/// c_i = cos(q_i), s_i = sin(q_i) as plain symbols: the polynomial ring the factorization works in.
struct CosSin {
  std::vector<symbol> c, s;
  explicit CosSin(std::size_t n) {
    for (std::size_t i = 0; i < n; ++i) {
      c.emplace_back("c" + std::to_string(i + 1));
      s.emplace_back("s" + std::to_string(i + 1));
    }
  }
};

/// (re, im) of prod_j (c_j + i s_j)^a_j = cos(a.q) + i sin(a.q).
std::pair<ex, ex> unitPower(const AngleCoeffs& a, const CosSin& cs) {
  ex re = 1, im = 0;
  for (std::size_t j = 0; j < a.size(); ++j) {
    const int k = a[j];
    const ex sj = k < 0 ? ex(-cs.s[j]) : ex(cs.s[j]);
    for (int r = 0; r < std::abs(k); ++r) {
      ex nre = re * cs.c[j] - im * sj, nim = re * sj + im * cs.c[j];
      re = nre.expand();
      im = nim.expand();
    }
  }
  return {re, im};
}

/// p as a polynomial in c_i, s_i (multiple angles expanded).
ex toCosSin(const TrigPoly& p, const CosSin& cs) {
  ex out = 0;
  for (const auto& [k, coeff] : p.terms()) {
    if (!k.rates.empty()) throw std::domain_error("a polynomial with joint rates has no zeros in q alone");
    auto [re, im] = unitPower(k.angle, cs);
    out += coeff * (k.wave == Wave::Cos ? re : im);
  }
  return out.expand();
}

/// x^2 -> 1 - y^2 everywhere (x, y = c_i, s_i or s_i, c_i): the normal form modulo c_i^2 + s_i^2 = 1.
ex reduceSquares(const ex& e, const symbol& x, const symbol& y) {
  ex p = e.expand();
  const int deg = p.degree(x);
  if (deg < 2) return p;
  ex out = 0;
  for (int k = 0; k <= deg; ++k) out += p.coeff(x, k) * GiNaC::pow(x, k % 2) * GiNaC::pow(1 - y * y, k / 2);
  return out.expand();
}

ex normalForm(const ex& e, const CosSin& cs, bool cosineSquares) {
  ex p = e;
  for (std::size_t i = 0; i < cs.c.size(); ++i)
    p = cosineSquares ? reduceSquares(p, cs.c[i], cs.s[i]) : reduceSquares(p, cs.s[i], cs.c[i]);
  return p;
}

/// vars with the prismatic positions of p (symbols in its coefficients, never in an angle) replaced by
/// placeholders, so that TrigPoly::fromEx reads them as coefficients.
std::vector<symbol> angleVariables(const TrigPoly& p, const std::vector<symbol>& vars) {
  std::vector<symbol> out = vars;
  for (std::size_t j = 0; j < vars.size(); ++j)
    for (const auto& [k, coeff] : p.terms())
      if (coeff.has(vars[j])) {
        out[j] = symbol("position" + std::to_string(j + 1));
        break;
      }
  return out;
}

TrigPoly fromCosSin(const ex& e, const CosSin& cs, const std::vector<symbol>& angles) {
  GiNaC::exmap m;
  for (std::size_t i = 0; i < angles.size(); ++i) {
    m[cs.c[i]] = GiNaC::cos(angles[i]);
    m[cs.s[i]] = GiNaC::sin(angles[i]);
  }
  return TrigPoly::fromEx(e.subs(m), angles);
}

bool hasJointVariable(const ex& e, const CosSin& cs, const std::vector<symbol>& vars) {
  for (std::size_t i = 0; i < vars.size(); ++i)
    if (e.has(cs.c[i]) || e.has(cs.s[i]) || e.has(vars[i])) return true;
  return false;
}

/// GiNaC's factorization of the normal form, split into a constant and joint-dependent factors;
/// nullopt when factor fails or the product does not give p back.
/// The common monomial of an expanded polynomial (each symbol to its lowest power) times the rest: the cheap
/// part of a factorization, for polynomials too large for GiNaC's factor.
ex monomialContent(const ex& e) {
  ex common = 1;
  try {
    for (const auto& x : freeSymbols(e)) {
      const int k = e.ldegree(x);
      if (k > 0) common *= GiNaC::pow(x, k);
    }
  } catch (const std::exception&) {
    return e;
  }
  return common.is_equal(1) ? e : common * (e / common).expand();
}

std::optional<TrigFactorization> factorIn(const TrigPoly& p, const ex& normal, const CosSin& cs,
                                          const std::vector<symbol>& vars) {
  ex f;
  // GiNaC's multivariate factorization takes minutes on a 6R's minors (many symbols): beyond these sizes only the
  // common monomial is taken out
  const bool large = (GiNaC::is_a<GiNaC::add>(normal) && normal.nops() > kMaxFactoredTerms) ||
                     freeSymbols(normal).size() > kMaxFactoredSymbols;
  try {
    f = large ? monomialContent(normal) : GiNaC::factor(normal);
  } catch (const std::exception&) {
    return std::nullopt;
  }
  TrigFactorization out;
  const std::vector<symbol> angles = angleVariables(p, vars);
  const GiNaC::exvector parts = GiNaC::is_a<GiNaC::mul>(f) ? GiNaC::exvector(f.begin(), f.end()) : GiNaC::exvector{f};
  for (const ex& part : parts) {
    ex base = part;
    int power = 1;
    if (GiNaC::is_a<GiNaC::power>(part) && part.op(1).info(GiNaC::info_flags::posint)) {
      base = part.op(0);
      power = static_cast<int>(GiNaC::ex_to<GiNaC::numeric>(part.op(1)).to_int());
    }
    if (!hasJointVariable(base, cs, vars)) {
      out.constant *= part;
      continue;
    }
    try {
      out.factors.push_back({fromCosSin(base, cs, angles), power});
    } catch (const std::domain_error&) {
      return std::nullopt;
    }
  }
  const int n = p.angles();
  TrigPoly product = TrigPoly::constant(n, out.constant);
  for (const auto& fk : out.factors)
    for (int r = 0; r < fk.power; ++r) product = product * fk.poly;
  if (!(product - p).isZero()) return std::nullopt;
  return out;
}

/// A value of e with every free symbol set to a number drawn from its name: the same for equal
/// expressions, whatever order GiNaC keeps their terms in (which follows the order symbols were made).
double fingerprint(const ex& e) {
  GiNaC::exmap at;
  for (const auto& s : freeSymbols(e)) {
    std::size_t h = std::hash<std::string>{}(s.get_name());
    at[s] = 1.0 + static_cast<double>(h % 9973) / 9973.0;
  }
  const ex v = e.subs(at).evalf();
  return GiNaC::is_a<GiNaC::numeric>(v) ? GiNaC::ex_to<GiNaC::numeric>(v).real().to_double() : 0.0;
}

/// Factors in an order that is a function of the factors alone: by their angles and waves, then by value.
void sortFactors(std::vector<TrigFactor>& factors, const std::vector<symbol>& vars) {
  auto key = [&](const TrigFactor& f) {
    std::vector<std::pair<AngleCoeffs, int>> keys;
    for (const auto& [k, coeff] : f.poly.terms()) keys.emplace_back(k.angle, static_cast<int>(k.wave));
    return std::make_tuple(keys, fingerprint(f.poly.toEx(vars)), f.power);
  };
  std::stable_sort(factors.begin(), factors.end(), [&](const TrigFactor& a, const TrigFactor& b) { return key(a) < key(b); });
}

int multiplicity(const TrigFactorization& f) {
  int k = 0;
  for (const auto& x : f.factors) k += x.power;
  return k;
}

}  // namespace

std::vector<int> jointsOf(const TrigPoly& p, const std::vector<symbol>& vars) {
  std::vector<bool> seen(vars.size(), false);
  for (const auto& [k, coeff] : p.terms())
    for (std::size_t j = 0; j < vars.size(); ++j)
      if ((j < k.angle.size() && k.angle[j] != 0) || coeff.has(vars[j])) seen[j] = true;
  std::vector<int> out;
  for (std::size_t j = 0; j < vars.size(); ++j)
    if (seen[j]) out.push_back(static_cast<int>(j));
  return out;
}

TrigFactorization factorTrig(const TrigPoly& p0, const std::vector<symbol>& vars) {
  const TrigPoly p = p0.withConstantPhasesReduced();  // cos(3/10)^2 + sin(3/10)^2 -> 1 first
  TrigFactorization whole;
  if (p.isZero()) {
    whole.constant = 0;
    return whole;
  }
  const CosSin cs(vars.size());
  const ex poly = toCosSin(p, cs);
  if (!hasJointVariable(poly, cs, vars)) {
    whole.constant = p.toEx(vars);
    return whole;
  }
  whole.factors.push_back({p, 1});
  std::optional<TrigFactorization> best;
  for (bool cosineSquares : {true, false}) {
    auto f = factorIn(p, normalForm(poly, cs, cosineSquares), cs, vars);
    if (!f) continue;
    // more factors first (s2^2 over 1 - c2^2 = (1 - c2)(1 + c2) only when the count is equal: fewer distinct ones)
    if (!best || multiplicity(*f) > multiplicity(*best) ||
        (multiplicity(*f) == multiplicity(*best) && f->factors.size() < best->factors.size()))
      best = std::move(f);
  }
  if (!best) return whole;
  sortFactors(best->factors, vars);
  return *best;
}

namespace {

bool isNumber(const ex& e, double& x) {
  const ex v = e.evalf();
  if (!GiNaC::is_a<GiNaC::numeric>(v) || !GiNaC::ex_to<GiNaC::numeric>(v).is_real()) return false;
  x = GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  return true;
}

/// A constant angle moved into (-pi, pi] when it is a number.
ex wrapped(const ex& angle) {
  double x = 0;
  if (!isNumber(angle, x)) return angle;
  ex a = angle;
  while (x > 3.14159265358979323846 + 1e-12) {
    a = (a - 2 * GiNaC::Pi).expand();
    x -= 2 * 3.14159265358979323846;
  }
  while (x <= -3.14159265358979323846 + 1e-12) {
    a = (a + 2 * GiNaC::Pi).expand();
    x += 2 * 3.14159265358979323846;
  }
  return a;
}

/// A number that is a simple rational multiple of pi (to 1e-13) written as one: asin(sqrt(3)/2) -> pi/3.
ex recognizedAngle(const ex& v) {
  double x = 0;
  if (!isNumber(v, x)) return v;
  const double turns = x / 3.14159265358979323846;
  for (int den = 1; den <= 24; ++den) {
    const double num = std::round(turns * den);
    if (std::abs(turns * den - num) < 1e-12 * den) return GiNaC::numeric(static_cast<long>(num), den) * GiNaC::Pi;
  }
  return v;
}

void addUnique(std::vector<ex>& values, const ex& v) {
  const ex w = recognizedAngle(wrapped(v));
  for (const ex& u : values)
    if ((u - w).expand().is_zero()) return;
    else {
      double du = 0, dw = 0;
      if (isNumber(u, du) && isNumber(w, dw) && std::abs(du - dw) < 1e-14) return;
    }
  values.push_back(w);
}

}  // namespace

namespace {

/// Zeros in (-pi, pi] of a + b cos x + d sin x with one of a, b, d zero (x one angle); nullopt otherwise.
std::optional<FactorZeros> singleAngleZeros(const TrigPoly& f, int j, const CosSin& cs) {
  FactorZeros out;
  out.joint = j;
  const ex P = normalForm(toCosSin(f, cs), cs, true);
  const symbol &c = cs.c[static_cast<std::size_t>(j)], &s = cs.s[static_cast<std::size_t>(j)];
  if (P.degree(c) > 1 || P.degree(s) > 1) return std::nullopt;
  const ex a = P.coeff(c, 0).coeff(s, 0), b = P.coeff(c, 1).coeff(s, 0), d = P.coeff(c, 0).coeff(s, 1);
  if (!P.coeff(c, 1).coeff(s, 1).is_zero()) return std::nullopt;
  const ex pi = GiNaC::Pi;
  auto unsigned_ = [](const ex& e) {  // abs(-a) reads abs(a)
    const ex m = (-e).expand();
    return toString(m).size() < toString(e).size() ? m : e;
  };
  auto ratio = [&](const ex& num, const ex& den, ex& x) {  // x = num/den; false when it is a number outside [-1, 1]
    x = (num / den).normal();
    double v = 0;
    if (isNumber(x, v)) {
      if (std::abs(v) > 1 + 1e-12) return false;
    } else {
      out.domain.push_back({GiNaC::abs(unsigned_(num)), "<=", GiNaC::abs(unsigned_(den))});
    }
    return true;
  };
  if (b.is_zero() && !d.is_zero()) {  // a + d sin x = 0
    if (a.is_zero()) {
      out.values = {0, pi};
      return out;
    }
    ex x;
    if (!ratio(-a, d, x)) {
      out.never = true;
      return out;
    }
    addUnique(out.values, GiNaC::asin(x));
    addUnique(out.values, pi - GiNaC::asin(x));
    return out;
  }
  if (d.is_zero() && !b.is_zero()) {  // a + b cos x = 0
    if (a.is_zero()) {
      out.values = {-pi / 2, pi / 2};
      return out;
    }
    ex x;
    if (!ratio(-a, b, x)) {
      out.never = true;
      return out;
    }
    addUnique(out.values, GiNaC::acos(x));
    addUnique(out.values, -GiNaC::acos(x));
    return out;
  }
  if (a.is_zero() && !b.is_zero() && !d.is_zero()) {  // b cos x + d sin x = 0: tan x = -b/d
    addUnique(out.values, GiNaC::atan2(-b, d));
    addUnique(out.values, GiNaC::atan2(b, -d));
    return out;
  }
  if (!a.is_zero() && !b.is_zero() && !d.is_zero()) {  // a + R cos(x - phi) = 0, R = sqrt(b^2 + d^2), phi = atan2(d, b)
    const ex R = GiNaC::sqrt(b * b + d * d), phi = GiNaC::atan2(d, b);
    ex x;
    if (!ratio(-a, R, x)) {
      out.never = true;
      return out;
    }
    addUnique(out.values, phi + GiNaC::acos(x));
    addUnique(out.values, phi - GiNaC::acos(x));
    return out;
  }
  return std::nullopt;
}

/// The one angle combination a.q of every non-constant term of f (its keys' angles all equal), if any.
std::optional<AngleCoeffs> singleCombination(const TrigPoly& f) {
  std::optional<AngleCoeffs> a;
  for (const auto& [k, coeff] : f.terms()) {
    if (k.isConstant()) continue;
    if (a && *a != k.angle) return std::nullopt;
    a = k.angle;
  }
  return a;
}

}  // namespace

std::optional<FactorZeros> closedFormZeros(const TrigPoly& f, const std::vector<symbol>& vars) {
  const std::vector<int> joints = jointsOf(f, vars);
  if (joints.empty()) return std::nullopt;
  const CosSin cs(vars.size());
  bool inCoefficients = false;
  for (const auto& [k, coeff] : f.terms())
    for (int j : joints) inCoefficients = inCoefficients || coeff.has(vars[static_cast<std::size_t>(j)]);
  if (inCoefficients) {  // a prismatic position: a + b q_j, or b q_j^k, in one joint
    if (joints.size() != 1) return std::nullopt;
    const int j = joints[0];
    FactorZeros out;
    out.joint = j;
    const ex e = f.toEx(vars).expand();
    const symbol& x = vars[static_cast<std::size_t>(j)];
    const int deg = e.degree(x);
    if (deg == 1) {
      out.values.push_back((-e.coeff(x, 0) / e.coeff(x, 1)).normal());
      return out;
    }
    if (deg > 1 && (e - e.coeff(x, deg) * GiNaC::pow(x, deg)).expand().is_zero()) {
      out.values.push_back(0);
      return out;
    }
    return std::nullopt;
  }
  if (joints.size() == 1) return singleAngleZeros(f, joints[0], cs);
  // one combination phi = a.q (cos(q1 + q2) = 0): solved for phi, then for the last joint with a_j = +-1,
  // q_j = (phi - sum_{k != j} a_k q_k) / a_j in the other joints
  const auto a = singleCombination(f);
  if (!a) return std::nullopt;
  int j = -1;
  for (std::size_t k = 0; k < a->size(); ++k)
    if (std::abs((*a)[k]) == 1) j = static_cast<int>(k);
  if (j < 0) return std::nullopt;
  AngleCoeffs unit(a->size(), 0);
  unit[0] = 1;
  TrigPoly g(f.angles());  // f with phi written as the first angle
  for (const auto& [k, coeff] : f.terms()) g += k.isConstant() ? TrigPoly::constant(f.angles(), coeff) : TrigPoly::wave(unit, k.wave, coeff);
  auto z = singleAngleZeros(g, 0, cs);
  if (!z || z->never) return z;
  ex rest = 0;
  for (std::size_t k = 0; k < a->size(); ++k)
    if (static_cast<int>(k) != j) rest += (*a)[k] * vars[k];
  const int aj = (*a)[static_cast<std::size_t>(j)];
  for (ex& v : z->values) v = ((v - rest) / aj).expand();
  z->joint = j;
  return z;
}

namespace {

/// sin(acos x) = sqrt(1 - x^2), cos(asin x) = sqrt(1 - x^2), sin/cos(atan2(y, x)) = y/r, x/r: what a joint set to a
/// closed form leaves in the coefficients, written without the inverse function.
struct InverseTrig : GiNaC::map_function {
  ex operator()(const ex& e0) override {
    const ex e = e0.map(*this);
    const bool isSin = GiNaC::is_the_function<GiNaC::sin_SERIAL>(e), isCos = GiNaC::is_the_function<GiNaC::cos_SERIAL>(e);
    if (!isSin && !isCos) return e;
    ex arg = e.op(0), sign = 1;
    if (GiNaC::is_a<GiNaC::mul>(arg) && arg.nops() == 2 && arg.op(1).is_equal(-1)) arg = arg.op(0), sign = -1;
    if (GiNaC::is_a<GiNaC::mul>(arg) && arg.nops() == 2 && arg.op(0).is_equal(-1)) arg = arg.op(1), sign = -1;
    if (GiNaC::is_the_function<GiNaC::acos_SERIAL>(arg)) {
      const ex x = arg.op(0);
      return isSin ? sign * GiNaC::sqrt(1 - x * x) : x;
    }
    if (GiNaC::is_the_function<GiNaC::asin_SERIAL>(arg)) {
      const ex x = arg.op(0);
      return isSin ? sign * x : GiNaC::sqrt(1 - x * x);
    }
    if (GiNaC::is_the_function<GiNaC::atan2_SERIAL>(arg)) {
      const ex y = arg.op(0), x = arg.op(1), r = GiNaC::sqrt(x * x + y * y);
      return isSin ? sign * y / r : x / r;
    }
    return e;
  }
};

}  // namespace

TrigPoly substituteJoint(const TrigPoly& p, int j, const ex& value, const std::vector<symbol>& vars) {
  TrigPoly out(p.angles());
  const std::size_t ju = static_cast<std::size_t>(j);
  // value = b.q + constant (b integer, b_j = 0): cos(a.q) at q_j = value is cos((a + a_j b).q + a_j constant)
  const auto lin = linearAngle(value, vars);
  if (!lin) throw std::domain_error("a joint set to " + toString(value) + ", not an integer combination of the others");
  for (const auto& [k, coeff] : p.terms()) {
    const ex c = coeff.subs(vars[ju] == value).expand();
    if (c.is_zero()) continue;
    if (ju >= k.angle.size() || k.angle[ju] == 0) {
      TrigPoly::Builder b(p.angles());
      b.add(k, c);
      out += b.build();
      continue;
    }
    AngleCoeffs rest = k.angle;
    const int aj = rest[ju];
    rest[ju] = 0;
    for (std::size_t i = 0; i < rest.size(); ++i) rest[i] += aj * lin->a[i];
    out += TrigPoly::shiftedWave(rest, aj * lin->rest, k.wave, c);
  }
  InverseTrig inverse;
  return out.mapCoefficients([&](const ex& x) { return inverse(x).expand(); }).withConstantPhasesReduced();
}

namespace {

struct Search {
  const std::vector<symbol>& vars;
  int maxBranches;
  CommonZeros out;

  bool sameFixed(const ZeroBranch& x, const ZeroBranch& y) const {
    if (x.fixed.size() != y.fixed.size()) return false;
    for (const auto& [joint, v] : x.fixed) {
      const int j = joint;  // a structured binding cannot be captured before C++20
      auto it = std::find_if(y.fixed.begin(), y.fixed.end(), [&](const auto& f) { return f.first == j; });
      if (it == y.fixed.end() || !(it->second - v).expand().is_zero()) return false;
    }
    return true;
  }

  void assume(const ex& constant) {
    for (const ex& a : out.assumedNonzero)
      if ((a - constant).expand().is_zero() || (a + constant).expand().is_zero()) return;
    out.assumedNonzero.push_back(constant);
  }

  void finish(ZeroBranch br, std::vector<TrigPoly> unsolved) {
    br.unsolved = std::move(unsolved);
    for (const auto& b : out.branches)  // the same joints at the same values, nothing left open: said already
      if (br.unsolved.empty() && b.unsolved.empty() && sameFixed(b, br)) return;
    if (static_cast<int>(out.branches.size()) >= maxBranches)
      throw std::length_error("more than " + std::to_string(maxBranches) + " branches of common zeros");
    out.branches.push_back(std::move(br));
  }

  /// Splits the first member worth splitting on its factors, then recurses on the rest (see commonZeros).
  void solve(std::vector<TrigPoly> system, ZeroBranch br, std::vector<TrigPoly> unsolved) {
    for (auto& p : system) p = p.withConstantPhasesReduced();
    system.erase(std::remove_if(system.begin(), system.end(), [](const TrigPoly& p) { return p.isZero(); }), system.end());
    if (system.empty()) return finish(std::move(br), std::move(unsolved));
    std::vector<TrigFactorization> fs;
    for (const auto& m : system) {
      fs.push_back(factorTrig(m, vars));
      if (fs.back().factors.empty()) {  // a nonzero constant: this branch has no zero (the constant taken as nonzero)
        if (!GiNaC::is_a<GiNaC::numeric>(fs.back().constant)) assume(fs.back().constant);
        return;
      }
    }
    // split on the member whose factors all have closed forms, fewest factors first
    std::size_t pick = 0;
    int bestScore = -1;
    for (std::size_t i = 0; i < fs.size(); ++i) {
      int closed = 0;
      for (const auto& f : fs[i].factors) closed += closedFormZeros(f.poly, vars) ? 1 : 0;
      const int total = static_cast<int>(fs[i].factors.size());
      const int score = (closed == total ? 1000 : 0) + closed * 10 - total;
      if (score > bestScore) {
        bestScore = score;
        pick = i;
      }
    }
    const ex constant = fs[pick].constant;
    if (!GiNaC::is_a<GiNaC::numeric>(constant)) assume(constant);
    std::vector<TrigPoly> others;
    for (std::size_t i = 0; i < system.size(); ++i)
      if (i != pick) others.push_back(system[i]);
    for (const auto& f : fs[pick].factors) {
      const auto z = closedFormZeros(f.poly, vars);
      if (z && z->never) continue;
      if (!z) {
        ZeroBranch nb = br;
        nb.conditions.push_back(f.poly);
        std::vector<TrigPoly> nu = unsolved;
        nu.push_back(f.poly);
        // the members left are conditions too (kept as they are when nothing more can be solved)
        solve(others, std::move(nb), std::move(nu));
        continue;
      }
      for (const ex& v : z->values) {
        ZeroBranch nb = br;
        nb.conditions.push_back(f.poly);
        // joints fixed earlier as functions of this one (q2 = pi/2 - q1, then q1 = pi/2) take its value
        for (auto& [k, w] : nb.fixed) w = wrapped(w.subs(vars[static_cast<std::size_t>(z->joint)] == v).expand());
        nb.fixed.emplace_back(z->joint, v);
        for (const auto& d : z->domain) nb.domain.push_back(d);
        std::vector<TrigPoly> next, nu;
        for (const auto& o : others) next.push_back(substituteJoint(o, z->joint, v, vars));
        bool possible = true;
        for (const auto& u : unsolved) {
          TrigPoly us = substituteJoint(u, z->joint, v, vars);
          if (us.isZero()) continue;
          if (jointsOf(us, vars).empty()) possible = false;
          nu.push_back(us);
        }
        if (!possible) continue;
        solve(std::move(next), std::move(nb), std::move(nu));
      }
    }
  }
};

}  // namespace

namespace {

/// Every q_j = v of `small` is also in `large`: large's solutions are among small's.
bool fixesSubset(const ZeroBranch& small, const ZeroBranch& large) {
  for (const auto& [joint, v] : small.fixed) {
    const int j = joint;  // a structured binding cannot be captured before C++20
    auto it = std::find_if(large.fixed.begin(), large.fixed.end(), [&](const auto& f) { return f.first == j; });
    if (it == large.fixed.end() || !(it->second - v).expand().is_zero()) return false;
  }
  return small.fixed.size() < large.fixed.size();
}

}  // namespace

CommonZeros commonZeros(const std::vector<TrigPoly>& system, const std::vector<symbol>& vars, int maxBranches) {
  Search s{vars, maxBranches, {}};
  s.solve(system, {}, {});
  // a branch inside another (q1 = pi/2, q2 = pi/2 inside q1 = pi/2) says nothing more
  std::vector<ZeroBranch> kept;
  for (const auto& b : s.out.branches) {
    bool inside = false;
    for (const auto& o : s.out.branches)
      inside = inside || (&o != &b && b.unsolved.empty() && o.unsolved.empty() && o.domain.empty() && fixesSubset(o, b));
    if (!inside) kept.push_back(b);
  }
  s.out.branches = std::move(kept);
  return s.out;
}

}  // namespace robosolve::core
