#include "robosolve/core/trig.hpp"

#include "robosolve/core/budget.hpp"

#include <algorithm>
#include <stdexcept>

#include <fmt/format.h>

namespace robosolve::core {
namespace {

bool isZeroAngle(const AngleCoeffs& a) {
  for (int k : a)
    if (k != 0) return false;
  return true;
}

// Makes the last non-zero entry positive; returns the sign applied to a sine coefficient.
int canonicalize(AngleCoeffs& a) {
  for (auto it = a.rbegin(); it != a.rend(); ++it) {
    if (*it == 0) continue;
    if (*it > 0) return 1;
    for (int& k : a) k = -k;
    return -1;
  }
  return 1;
}

AngleCoeffs combine(const AngleCoeffs& a, const AngleCoeffs& b, int sign) {
  AngleCoeffs out(a.size());
  for (size_t i = 0; i < a.size(); ++i) out[i] = a[i] + sign * b[i];
  return out;
}

}  // namespace

bool TrigKey::isConstant() const { return wave == Wave::Cos && isZeroAngle(angle); }

TrigKey TrigKey::timesRate(int k, int n) const {
  TrigKey out = *this;
  if (out.rates.empty()) out.rates.assign(n, 0);
  ++out.rates[k];
  return out;
}

namespace {
RateExponents addRates(const RateExponents& a, const RateExponents& b) {
  if (a.empty()) return b;
  if (b.empty()) return a;
  RateExponents out(a);
  for (size_t i = 0; i < b.size(); ++i) out[i] += b[i];
  return out;
}
}  // namespace

ex rateMonomial(const RateExponents& r) {
  // Memoized: the rate symbols are shared, and the products are built again for every entry shown.
  // Never destroyed, as the wave memo below.
  static auto* memo = new std::map<RateExponents, ex>;
  auto [it, inserted] = memo->try_emplace(r);
  if (inserted) {
    if (memo->size() > 4096) {
      memo->clear();
      it = memo->try_emplace(r).first;
    }
    GiNaC::exvector f;
    for (size_t i = 0; i < r.size(); ++i)
      if (r[i]) f.push_back(GiNaC::pow(dq(static_cast<int>(i)), r[i]));
    it->second = GiNaC::mul(f);
  }
  return it->second;
}

bool TrigKey::operator<(const TrigKey& o) const {
  // Plain lexicographic order: it only has to be a strict order (printers sort terms for people).
  if (rates != o.rates) return rates < o.rates;
  if (angle != o.angle) return angle < o.angle;
  return wave < o.wave;
}

void TrigPoly::Builder::add(const TrigKey& key, const ex& c) {
  if (!c.is_zero()) pieces_[key].push_back(c);
}

void TrigPoly::Builder::addWave(AngleCoeffs angle, Wave w, const ex& c) {
  if (c.is_zero()) return;
  int s = canonicalize(angle);
  if (isZeroAngle(angle)) {
    if (w == Wave::Sin) return;
  }
  if (w == Wave::Sin && s < 0)
    pieces_[TrigKey{std::move(angle), w, rates_}].push_back(-c);
  else
    pieces_[TrigKey{std::move(angle), w, rates_}].push_back(c);
}

void TrigPoly::Builder::addTimesRate(const TrigPoly& p, int k) {
  for (const auto& [key, c] : p.terms()) pieces_[key.timesRate(k, n_)].push_back(c);
}

void TrigPoly::Builder::add(const TrigPoly& p, const ex& factor) {
  bool unit = factor.is_equal(1);
  for (const auto& [k, c] : p.terms()) {
    if (!unit) TermBudget::chargeProduct(c, factor);
    add(k, unit ? c : (c * factor).expand());
  }
}

TrigPoly TrigPoly::Builder::build() {
  TrigPoly out(n_);
  for (auto& [k, v] : pieces_) {
    ex sum = v.size() == 1 ? v.front() : ex(GiNaC::add(v));
    if (!sum.is_zero()) out.terms_.emplace_hint(out.terms_.end(), k, sum);
  }
  pieces_.clear();
  return out;
}

TrigPoly TrigPoly::constant(int n, const ex& c) {
  TrigPoly out(n);
  TermBudget::charge(estimatedTerms(c));
  ex e = c.expand();
  if (!e.is_zero()) out.terms_.emplace(TrigKey{AngleCoeffs(n, 0), Wave::Cos, {}}, e);
  return out;
}

TrigPoly TrigPoly::rate(int n, int k) {
  TrigPoly out(n);
  out.terms_.emplace(TrigKey{AngleCoeffs(n, 0), Wave::Cos, {}}.timesRate(k, n), ex(1));
  return out;
}

TrigPoly TrigPoly::wave(const AngleCoeffs& angle, Wave w, const ex& c) {
  Builder b(static_cast<int>(angle.size()));
  TermBudget::charge(estimatedTerms(c));
  b.addWave(angle, w, c.expand());
  return b.build();
}

std::pair<ex, ex> constantPhase(const ex& offset) {
  // offset = k pi/2 + rest: turn the quarter turns into signs and swaps, so that cos(pi/2 - 2/5) and
  // sin(2/5) are the same number; then give rest the sign GiNaC orders first (cos(-a) -> cos(a)).
  ex off = offset.expand();
  ex c1 = off.coeff(GiNaC::Pi, 1), rest = (off - c1 * GiNaC::Pi).expand();
  int quarter = 0;
  if (GiNaC::is_a<GiNaC::numeric>(c1) && (2 * c1).info(GiNaC::info_flags::integer)) {
    long k = GiNaC::ex_to<GiNaC::numeric>(2 * c1).to_long();
    quarter = static_cast<int>(((k % 4) + 4) % 4);
  } else {
    rest = off;
  }
  int sign = 1;
  if (GiNaC::ex_is_less()(-rest, rest)) {
    rest = (-rest).expand();
    sign = -1;
  }
  ex cr = GiNaC::cos(rest), sr = sign * GiNaC::sin(rest);  // cos(rest), sin(rest) with the original sign
  switch (quarter) {
    case 1: return {-sr, cr};   // cos(x + pi/2) = -sin x, sin(x + pi/2) = cos x
    case 2: return {-cr, -sr};
    case 3: return {sr, -cr};
    default: return {cr, sr};
  }
}

TrigPoly TrigPoly::shiftedWave(const AngleCoeffs& angle, const ex& offset, Wave w, const ex& c) {
  if (offset.is_zero()) return wave(angle, w, c);
  auto [co, so] = constantPhase(offset);
  Builder b(static_cast<int>(angle.size()));
  ex ce = c.expand();
  if (w == Wave::Cos) {  // cos(a + o) = cos o cos a - sin o sin a
    b.addWave(angle, Wave::Cos, (ce * co).expand());
    b.addWave(angle, Wave::Sin, (-ce * so).expand());
  } else {  // sin(a + o) = cos o sin a + sin o cos a
    b.addWave(angle, Wave::Sin, (ce * co).expand());
    b.addWave(angle, Wave::Cos, (ce * so).expand());
  }
  return b.build();
}

TrigPoly& TrigPoly::operator+=(const TrigPoly& o) {
  if (n_ == 0) n_ = o.n_;
  for (const auto& [k, c] : o.terms_) {
    auto it = terms_.find(k);
    if (it == terms_.end()) {
      terms_.emplace(k, c);
    } else {
      ex s = it->second + c;
      if (s.is_zero())
        terms_.erase(it);
      else
        it->second = s;
    }
  }
  return *this;
}

TrigPoly& TrigPoly::operator-=(const TrigPoly& o) { return *this += -o; }
TrigPoly TrigPoly::operator+(const TrigPoly& o) const { return TrigPoly(*this) += o; }
TrigPoly TrigPoly::operator-(const TrigPoly& o) const { return TrigPoly(*this) += -o; }

TrigPoly TrigPoly::operator-() const {
  TrigPoly out(n_);
  for (const auto& [k, c] : terms_) out.terms_.emplace_hint(out.terms_.end(), k, -c);
  return out;
}

TrigPoly TrigPoly::scaled(const ex& factor) const {
  if (factor.is_zero()) return TrigPoly(n_);
  // A number times an expanded polynomial is expanded already (GiNaC distributes it over the sum).
  const bool number = GiNaC::is_exactly_a<GiNaC::numeric>(factor);
  return mapCoefficients([&](const ex& c) {
    TermBudget::chargeProduct(c, factor);
    return number ? c * factor : (c * factor).expand();
  });
}

TrigPoly TrigPoly::timesRate(int k) const {
  TrigPoly out(n_);
  for (const auto& [key, c] : terms_) out.terms_.emplace(key.timesRate(k, n_), c);
  return out;
}

TrigPoly TrigPoly::operator*(const TrigPoly& o) const {
  int n = n_ ? n_ : o.n_;
  Builder b(n);
  for (const auto& [ka, ca] : terms_) {
    for (const auto& [kb, cb] : o.terms_) {
      TermBudget::chargeProduct(ca, cb);
      ex c = (ca * cb).expand();
      RateExponents r = addRates(ka.rates, kb.rates);
      if (ka.isConstant()) {
        b.add(TrigKey{kb.angle, kb.wave, r}, c);
        continue;
      }
      if (kb.isConstant()) {
        b.add(TrigKey{ka.angle, ka.wave, r}, c);
        continue;
      }
      b.setRates(r);
      ex h = c / 2;
      AngleCoeffs diff = combine(ka.angle, kb.angle, -1), sum = combine(ka.angle, kb.angle, +1);
      if (ka.wave == Wave::Cos && kb.wave == Wave::Cos) {  // cos a cos b = (cos(a-b) + cos(a+b))/2
        b.addWave(diff, Wave::Cos, h);
        b.addWave(sum, Wave::Cos, h);
      } else if (ka.wave == Wave::Sin && kb.wave == Wave::Sin) {  // sin a sin b = (cos(a-b) - cos(a+b))/2
        b.addWave(diff, Wave::Cos, h);
        b.addWave(sum, Wave::Cos, -h);
      } else if (ka.wave == Wave::Sin) {  // sin a cos b = (sin(a+b) + sin(a-b))/2
        b.addWave(sum, Wave::Sin, h);
        b.addWave(diff, Wave::Sin, h);
      } else {  // cos a sin b = (sin(a+b) - sin(a-b))/2
        b.addWave(sum, Wave::Sin, h);
        b.addWave(diff, Wave::Sin, -h);
      }
    }
  }
  return b.build();
}

TrigPoly TrigPoly::diff(int j, const symbol& var, bool inCoefficients) const {
  return diff(j, var, inCoefficients, GiNaC::numeric(1));
}

TrigPoly TrigPoly::diff(int j, const symbol& var, bool inCoefficients, const GiNaC::numeric& factor) const {
  Builder b(n_);
  const auto times = [](const ex& c, const GiNaC::numeric& f) { return f.is_equal(GiNaC::numeric(1)) ? c : c * f; };
  for (const auto& [k, c] : terms_) {
    if (inCoefficients) {
      ex dc = c.diff(var);
      if (!dc.is_zero()) b.add(k, times(dc.expand(), factor));
    }
    int a = k.angle[j];
    if (a == 0) continue;
    // d/dx c cos(a x + ...) = -a c sin(...);  d/dx c sin(...) = a c cos(...)
    if (k.wave == Wave::Cos)
      b.add(TrigKey{k.angle, Wave::Sin, k.rates}, times(c, factor * (-a)));
    else
      b.add(TrigKey{k.angle, Wave::Cos, k.rates}, times(c, factor * a));
  }
  return b.build();
}

TrigPoly TrigPoly::changeAngles(const Eigen::MatrixXi& T) const {
  Builder b(static_cast<int>(T.cols()));
  for (const auto& [k, c] : terms_) {
    AngleCoeffs a(T.cols(), 0);
    for (int col = 0; col < T.cols(); ++col)
      for (int row = 0; row < T.rows(); ++row) a[col] += T(row, col) * k.angle[row];
    b.setRates(k.rates);
    b.addWave(std::move(a), k.wave, c);
  }
  return b.build();
}

ex TrigPoly::toEx(const std::vector<symbol>& vars) const {
  GiNaC::exvector parts;
  parts.reserve(terms_.size());
  for (const auto& [k, c] : terms_) parts.push_back(c * rateMonomial(k.rates) * waveOf(k, vars));
  return GiNaC::add(parts);
}

ex waveOf(const TrigKey& k, const std::vector<symbol>& vars) {
  if (k.isConstant()) return 1;
  // Building cos(a.q) evaluates the function (multiples of pi, parity, ...) every time: memoized per
  // variable list and angle (the joint symbols are shared, so across cases too). A symbol's hash is its
  // serial number, checked on a hit. Never destroyed: it holds GiNaC objects, which must not outlive the
  // library at exit. GiNaC is single-threaded here.
  struct Waves {
    std::vector<symbol> vars;
    std::map<std::pair<AngleCoeffs, Wave>, ex> byAngle;
  };
  static auto* memo = new std::map<std::vector<unsigned>, Waves>;
  std::vector<unsigned> id;
  id.reserve(vars.size());
  for (const auto& v : vars) id.push_back(v.gethash());
  auto list = memo->find(id);
  const auto same = [&](const Waves& w) {
    return std::equal(vars.begin(), vars.end(), w.vars.begin(), w.vars.end(),
                      [](const symbol& a, const symbol& b) { return a.is_equal(b); });
  };
  if (list == memo->end() || !same(list->second)) {
    if (memo->size() >= 16) memo->clear();
    list = memo->insert_or_assign(std::move(id), Waves{vars, {}}).first;
  } else if (list->second.byAngle.size() > 4096) {
    list->second.byAngle.clear();
  }
  auto [it, inserted] = list->second.byAngle.try_emplace({k.angle, k.wave});
  if (inserted) {
    GiNaC::exvector lin;
    for (size_t i = 0; i < k.angle.size(); ++i)
      if (k.angle[i] != 0) lin.push_back(k.angle[i] * vars[i]);
    ex arg = GiNaC::add(lin);
    it->second = k.wave == Wave::Cos ? GiNaC::cos(arg) : GiNaC::sin(arg);
  }
  return it->second;
}

ex TrigPoly::atAngles(const std::vector<ex>& values) const {
  GiNaC::exvector parts;
  for (const auto& [k, c] : terms_) {
    ex arg = 0;
    for (size_t i = 0; i < k.angle.size(); ++i)
      if (k.angle[i] != 0) arg += k.angle[i] * values[i];
    parts.push_back((c * rateMonomial(k.rates) * (k.wave == Wave::Cos ? GiNaC::cos(arg) : GiNaC::sin(arg))).expand());
  }
  return GiNaC::add(parts);
}


ex reduceConstantPhases(const ex& e) {
  static const ex anySine = GiNaC::sin(GiNaC::wild(0));
  if (!e.has(anySine)) return e;
  static const GiNaC::ex rule = GiNaC::pow(GiNaC::sin(GiNaC::wild(0)), 2) == 1 - GiNaC::pow(GiNaC::cos(GiNaC::wild(0)), 2);
  return e.subs(rule, GiNaC::subs_options::algebraic).expand();
}

TrigPoly TrigPoly::withConstantPhasesReduced() const {
  return mapCoefficients([](const ex& c) { return reduceConstantPhases(c); });
}

TrigPoly TrigPoly::fromEx(const ex& e, const std::vector<symbol>& vars) {
  int n = static_cast<int>(vars.size());
  auto hasVar = [&](const ex& x) {
    for (const auto& v : vars)
      if (x.has(v)) return true;
    return false;
  };
  if (!hasVar(e)) return constant(n, e);
  if (GiNaC::is_a<GiNaC::add>(e)) {
    Builder b(n);
    for (size_t i = 0; i < e.nops(); ++i) b.add(fromEx(e.op(i), vars));
    return b.build();
  }
  if (GiNaC::is_a<GiNaC::mul>(e)) {
    TrigPoly p = constant(n, 1);
    for (size_t i = 0; i < e.nops(); ++i) p = p * fromEx(e.op(i), vars);
    return p;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    ex expo = e.op(1);
    if (expo.info(GiNaC::info_flags::posint) && GiNaC::ex_to<GiNaC::numeric>(expo) <= 64) {
      TrigPoly base = fromEx(e.op(0), vars), p = constant(n, 1);
      long k = GiNaC::ex_to<GiNaC::numeric>(expo).to_long();
      for (long i = 0; i < k; ++i) p = p * base;
      return p;
    }
    if (expo.info(GiNaC::info_flags::posint))  // the real reason: the limit, not the form
      throw std::domain_error(toString(e) + ": exponents larger than 64 are not supported (the exponent is " +
                              toString(expo) + ")");
    throw std::domain_error(toString(e) + " is not a polynomial in sines and cosines");
  }
  bool isCos = GiNaC::is_the_function<GiNaC::cos_SERIAL>(e), isSin = GiNaC::is_the_function<GiNaC::sin_SERIAL>(e);
  if (isCos || isSin) {
    auto la = linearAngle(e.op(0), vars);
    if (!la)
      throw std::domain_error(toString(e) +
                              ": the angle must be an integer combination of the variables (|k| <= 1000) plus a constant");
    return shiftedWave(la->a, la->rest, isCos ? Wave::Cos : Wave::Sin, 1);
  }
  throw std::domain_error(toString(e) + " is not a polynomial in sines and cosines of the joint angles");
}

std::optional<LinearAngle> linearAngle(const ex& arg0, const std::vector<symbol>& vars, int maxCoeff) {
  const ex arg = arg0.expand();
  LinearAngle out{AngleCoeffs(vars.size(), 0), arg};
  for (size_t i = 0; i < vars.size(); ++i) {
    ex k = arg.coeff(vars[i], 1);
    if (k.is_zero()) continue;
    if (!GiNaC::is_a<GiNaC::numeric>(k) || !k.info(GiNaC::info_flags::integer) ||
        GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(k)) > maxCoeff)
      return std::nullopt;
    out.a[i] = static_cast<int>(GiNaC::ex_to<GiNaC::numeric>(k).to_int());
    out.rest -= k * vars[i];
  }
  out.rest = out.rest.expand();
  for (const auto& v : vars)
    if (out.rest.has(v)) return std::nullopt;
  return out;
}

std::string angleIndexLabel(const AngleCoeffs& a) {
  bool plain = true;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] != 0 && (std::abs(a[i]) != 1 || i >= 9)) plain = false;
  std::string pos, neg;
  if (plain) {
    for (size_t i = 0; i < a.size(); ++i) {
      if (a[i] > 0) pos += std::to_string(i + 1);
      if (a[i] < 0) neg += std::to_string(i + 1);
    }
    return neg.empty() ? pos : pos + "-" + neg;
  }
  std::string out;
  for (size_t i = 0; i < a.size(); ++i) {
    if (a[i] == 0) continue;
    if (!out.empty()) out += ",";
    if (a[i] == -1)
      out += "-";
    else if (a[i] != 1)
      out += std::to_string(a[i]) + "*";
    out += std::to_string(i + 1);
  }
  return out;
}

}  // namespace robosolve::core
