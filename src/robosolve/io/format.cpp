#include "robosolve/io/format.hpp"

#include "robosolve/core/present.hpp"
#include "robosolve/core/surd.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/latex.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>
#include <cctype>
#include <cstdlib>
#include <sstream>
#include <vector>

namespace robosolve::io {
namespace {

using GiNaC::ex;
using GiNaC::is_a;

struct Style {
  bool latex = false;
  int decimals = 4;  // of floating-point numbers
  mutable bool rootsCombined = false;  // a product of roots of numbers was printed combined
  mutable bool roundedExact = false;   // an exact number of more than 15 digits was printed rounded
  mutable bool angle = false;          // the sum being printed is the argument of cos, sin or tan
};

std::string print(const ex& e, const Style& st, bool inProduct = false);


bool isTrigSymbol(const std::string& n) {
  // display symbols of the exam notation: c1, s12, c_{2-1}
  if (n.size() < 2 || (n[0] != 'c' && n[0] != 's')) return false;
  return std::isdigit(static_cast<unsigned char>(n[1])) || n[1] == '_';
}

// Rank of a factor inside a product.
int factorRank(const ex& f) {
  ex base = is_a<GiNaC::power>(f) ? f.op(0) : f;
  if (is_a<GiNaC::numeric>(f)) return 0;
  if (is_a<GiNaC::add>(base)) return 1;
  if (is_a<GiNaC::symbol>(base)) {
    const std::string& n = GiNaC::ex_to<GiNaC::symbol>(base).get_name();
    if (isTrigSymbol(n)) return 6;
    if (n.rfind("dq", 0) == 0) return 5;
    if (n[0] == 'm' || n[0] == 'I' || n[0] == 'M') return 2;
    if (n[0] == 'q' || n.rfind("th", 0) == 0) return 4;
    return 3;
  }
  if (is_a<GiNaC::function>(base)) return 7;
  if (is_a<GiNaC::numeric>(base)) return 0;  // sqrt(2) with the numbers
  return 8;
}

// The key of a factor: its name, or for a sum or function its own printed form (GiNaC's term order
// depends on the build, so its printing is no key for a deterministic output).
std::string sortName(const ex& f) {
  ex base = is_a<GiNaC::power>(f) ? f.op(0) : f;
  if (is_a<GiNaC::symbol>(base)) return GiNaC::ex_to<GiNaC::symbol>(base).get_name();
  return print(base, Style{});
}

int degree(const ex& t) {
  if (is_a<GiNaC::numeric>(t)) return 0;
  if (is_a<GiNaC::symbol>(t)) return 1;
  if (is_a<GiNaC::power>(t)) {
    ex k = t.op(1);
    return is_a<GiNaC::numeric>(k) ? std::max(1, static_cast<int>(GiNaC::ex_to<GiNaC::numeric>(k).to_double())) * degree(t.op(0)) : 1;
  }
  if (is_a<GiNaC::mul>(t)) {
    int d = 0;
    for (size_t i = 0; i < t.nops(); ++i) d += degree(t.op(i));
    return d;
  }
  if (is_a<GiNaC::add>(t)) {
    int d = 0;
    for (size_t i = 0; i < t.nops(); ++i) d = std::max(d, degree(t.op(i)));
    return d;
  }
  return 1;
}

// Trig factors of a term, for ordering the terms of a sum (constants before c1 before c12 ...).
// The factors' keys are sorted: GiNaC stores a product's factors in a build-dependent order.
std::string trigKey(const ex& t) {
  std::vector<std::string> parts;
  auto visit = [&](const ex& f) {
    ex b = is_a<GiNaC::power>(f) ? f.op(0) : f;
    if (is_a<GiNaC::symbol>(b) && isTrigSymbol(GiNaC::ex_to<GiNaC::symbol>(b).get_name()))
      parts.push_back(GiNaC::ex_to<GiNaC::symbol>(b).get_name().substr(1) + GiNaC::ex_to<GiNaC::symbol>(b).get_name().substr(0, 1));
    if (is_a<GiNaC::function>(b)) parts.push_back("~" + sortName(b));
  };
  if (is_a<GiNaC::mul>(t))
    for (size_t i = 0; i < t.nops(); ++i) visit(t.op(i));
  else
    visit(t);
  std::sort(parts.begin(), parts.end());
  std::string key;
  for (const auto& p : parts) key += p;
  return key;
}

std::string str(const GiNaC::numeric& n) {
  std::ostringstream os;
  os << n;
  return os.str();
}

// An exact number too long to read (a JSON 1e308 is an exact 309-digit integer): printed as a float.
bool hugeExact(const GiNaC::numeric& n) {
  static const GiNaC::numeric limit("1000000000000000");  // 10^15
  return n.is_rational() && (GiNaC::abs(n.numer()) >= limit || n.denom() >= limit);
}

// 1.2346e+08 in LaTeX: 1.2346 \cdot 10^{8}.
std::string withExponent(const std::string& s, const Style& st) {
  size_t e = s.find('e');
  if (!st.latex || e == std::string::npos) return s;
  return s.substr(0, e) + " \\cdot 10^{" + std::to_string(std::atoi(s.c_str() + e + 1)) + "}";
}

std::string floatText(double x, const Style& st) { return withExponent(formatFloat(x, st.decimals), st); }

// A GiNaC float, also beyond the range of a double (1.0E616 from exact 10^616 + 0.8): mantissa and exponent
// from its own printing.
std::string floatText(const GiNaC::numeric& n, const Style& st) {
  double x = n.to_double();
  if (std::isfinite(x)) return floatText(x, st);
  std::string s = str(n);
  size_t e = s.find_first_of("Ee");
  if (e == std::string::npos) return s;
  std::string mant = formatFloat(std::strtod(s.substr(0, e).c_str(), nullptr), std::min(st.decimals, 16));
  int k = std::atoi(s.c_str() + e + 1);
  return withExponent(mant + fmt::format("e{}{:02d}", k < 0 ? '-' : '+', std::abs(k)), st);
}

// A huge (or tiny) exact number in scientific notation, also beyond the range of a double (1e616):
// n = m 10^k with the mantissa m from the exact quotient.
std::string hugeText(const GiNaC::numeric& n, const Style& st) {
  st.roundedExact = true;
  int k = static_cast<int>(str(GiNaC::abs(n.numer())).size()) - static_cast<int>(str(n.denom()).size());
  double m = (n / GiNaC::pow(GiNaC::numeric(10), GiNaC::numeric(k))).to_double();  // 0.1 < |m| < 10
  if (std::fabs(m) < 1) {
    m *= 10;
    --k;
  }
  std::string mant = formatFloat(m, std::min(st.decimals, 16));
  if (mant.find("10") == (m < 0 ? 1u : 0u)) {  // 9.99999 rounded up
    mant = formatFloat(m / 10, std::min(st.decimals, 16));
    ++k;
  }
  return withExponent(mant + fmt::format("e{}{:02d}", k < 0 ? '-' : '+', std::abs(k)), st);
}

std::string numberText(const GiNaC::numeric& n, const Style& st) {
  if (hugeExact(n)) return hugeText(n, st);
  if (n.is_real() && !n.is_rational()) return floatText(n, st);
  if (n.is_integer()) return str(n);
  if (n.is_rational()) {
    std::string p = str(n.numer()), q = str(n.denom());
    return st.latex ? "\\frac{" + p + "}{" + q + "}" : p + "/" + q;
  }
  std::ostringstream os;
  os << ex(n);
  return os.str();
}

std::string symbolText(const GiNaC::symbol& s, const Style& st) {
  if (!st.latex) return s.get_name();
  std::ostringstream os;
  os << GiNaC::latex << ex(s) << GiNaC::dflt;
  // a name without a TeX name of its own, such as vdot_d1: \dot{v}_{d1}; a rate such as vdot, vdot2: \dot{v}_{2}
  const std::string& name = s.get_name();
  const size_t digits = name.find_last_not_of("0123456789") + 1;
  const bool rate = digits >= 4 && name.compare(digits - 3, 3, "dot") == 0 && digits - 3 <= 2;
  if ((os.str() == name && name.find('_') != std::string::npos) || rate) return latexMath(name);
  return os.str();
}

// (a + b)^k for an integer k, with the sign of a sum that opens with a minus taken out: (-a - b)^2 = (a + b)^2,
// (-a - b)^3 = -(a + b)^3 (GiNaC keeps either, by its build-dependent term order). -1 or 1 when it applies.
int negatedSumPower(const ex& f, ex& positive) {
  if (!is_a<GiNaC::power>(f) || !is_a<GiNaC::add>(f.op(0)) || !f.op(1).info(GiNaC::info_flags::integer)) return 0;
  if (print(f.op(0), Style{}).rfind('-', 0) != 0) return 0;
  // held: GiNaC would give the sign back to the base ((a + b)^2 and (-a - b)^2 are one canonical form)
  positive = GiNaC::power(-f.op(0), f.op(1)).hold();
  if (print(positive.op(0), Style{}).rfind('-', 0) == 0) return 0;
  return f.op(1).info(GiNaC::info_flags::even) ? 1 : -1;
}

std::string powerText(const ex& e, const Style& st) {
  if (core::isNumberRoot(e) && !core::isTidyRoot(e)) {  // sqrt(12) = 2*sqrt(3)
    st.rootsCombined = true;
    return print(core::combineSurds(e), st);
  }
  ex positive;
  if (int sign = negatedSumPower(e, positive)) return (sign < 0 ? "-" : "") + powerText(positive, st);
  ex b = e.op(0), k = e.op(1);
  bool simpleBase = is_a<GiNaC::symbol>(b) || (is_a<GiNaC::numeric>(b) && GiNaC::ex_to<GiNaC::numeric>(b).is_pos_integer()) ||
                    is_a<GiNaC::constant>(b);  // pi^2 and \pi^{2}, not (pi)^2
  if (k.is_equal(GiNaC::numeric(1, 2))) return st.latex ? "\\sqrt{" + print(b, st) + "}" : "sqrt(" + print(b, st) + ")";
  std::string base = simpleBase || is_a<GiNaC::function>(b) ? print(b, st) : "(" + print(b, st) + ")";
  std::string expo = print(k, st);
  bool simpleExpo = is_a<GiNaC::numeric>(k) && GiNaC::ex_to<GiNaC::numeric>(k).is_pos_integer();
  if (st.latex) return base + "^{" + expo + "}";
  return base + "^" + (simpleExpo ? expo : "(" + expo + ")");
}

// A product, or a single power with a negative exponent (1/(a + b) whether GiNaC stores -(-a - b)^(-1) or
// (a + b)^(-1)).
std::string productText(const ex& e, const Style& st) {
  GiNaC::numeric coeff = 1;
  std::vector<ex> num, den;
  int roots = 0;
  const bool single = !is_a<GiNaC::mul>(e);
  for (size_t i = 0, n = single ? 1 : e.nops(); i < n; ++i) {
    ex f = single ? e : e.op(i);
    if (core::isNumberRoot(f) && (++roots > 1 || !core::isTidyRoot(f))) {
      // sqrt(3)*sqrt(6) = 3*sqrt(2): GiNaC keeps the roots apart
      st.rootsCombined = true;
      return print(core::combineSurds(e), st);
    }
    if (is_a<GiNaC::numeric>(f)) {
      coeff *= GiNaC::ex_to<GiNaC::numeric>(f);
    } else if (is_a<GiNaC::power>(f) && is_a<GiNaC::numeric>(f.op(1)) && GiNaC::ex_to<GiNaC::numeric>(f.op(1)).is_negative()) {
      den.push_back(GiNaC::pow(f.op(0), -f.op(1)));
    } else {
      num.push_back(f);
    }
  }
  // A sum factor is written with a positive first term, its sign moved to the coefficient: (a1 - a3), never
  // -(-a1 + a3) (GiNaC keeps either, depending on the build, so this is also what makes the output stable).
  for (auto* fs : {&num, &den})
    for (auto& f : *fs) {
      ex positive;
      if (is_a<GiNaC::add>(f) && print(f, Style{}).rfind('-', 0) == 0) {
        f = -f;
        coeff = -coeff;
      } else if (int sign = negatedSumPower(f, positive)) {
        f = positive;
        if (sign < 0) coeff = -coeff;
      }
    }
  auto order = [](const ex& a, const ex& b) {
    int ra = factorRank(a), rb = factorRank(b);
    if (ra != rb) return ra < rb;
    return core::naturalLess(sortName(a), sortName(b));
  };
  std::sort(num.begin(), num.end(), order);
  std::sort(den.begin(), den.end(), order);
  // `alone`: the factors are all of a \frac's numerator or denominator (no number joins them), so that a
  // single sum needs no parentheses there: \frac{1}{a + b}, but \frac{1}{2 (a + b)}
  auto join = [&](const std::vector<ex>& fs, bool alone = false) {
    std::string s;
    for (const auto& f : fs) {
      const bool bare = st.latex && alone && fs.size() == 1;
      std::string t = is_a<GiNaC::add>(f) && !bare ? "(" + print(f, st) + ")" : print(f, st, true);
      s += (s.empty() ? "" : (st.latex ? " " : "*")) + t;
    }
    return s;
  };
  std::string sign = coeff.is_negative() ? "-" : "";
  GiNaC::numeric a = GiNaC::abs(coeff);
  std::string top = join(num);
  if (a.is_real() && (!a.is_rational() || hugeExact(a))) {
    // a float in front (0.7648*m2*l1, 1.0000e+308*m1/l2): no fraction of it
    std::string c = hugeExact(a) ? hugeText(a, st) : floatText(a, st);
    if (top.empty() && den.empty()) return sign + c;
    std::string body = top.empty() ? "1" : den.empty() || !st.latex ? top : join(num, true);  // c \frac{a + b}{d}
    if (!den.empty()) {
      std::string d = join(den, true);
      body = st.latex ? "\\frac{" + body + "}{" + d + "}" : body + "/" + (den.size() > 1 ? "(" + d + ")" : d);
    }
    return sign + c + (st.latex ? " " : "*") + body;
  }
  if (!den.empty()) {
    GiNaC::numeric p = a.numer(), q = a.denom();
    std::string n = top.empty() ? str(p) : (p.is_equal(1) ? top : str(p) + (st.latex ? " " : "*") + top);
    std::string d = join(den, q.is_equal(1));
    if (!q.is_equal(1)) d = str(q) + (st.latex ? " " : "*") + d;
    if (st.latex && num.size() == 1 && is_a<GiNaC::add>(num[0]) && p.is_equal(1)) n = print(num[0], st);  // \frac{a + b}{c}
    if (st.latex) return sign + "\\frac{" + n + "}{" + d + "}";
    bool multiDen = den.size() > 1 || !q.is_equal(1);
    return sign + n + "/" + (multiDen ? "(" + d + ")" : d);  // a*b/(c*d) is (a*b)/(c*d), as SymPy prints it
  }
  if (a.is_equal(1)) return sign + (top.empty() ? "1" : top);
  if (num.size() == 1 && a.is_rational() && !a.is_integer() && !is_a<GiNaC::add>(num[0])) {
    // pi/6, 3*pi/4: a single factor reads better over the denominator than behind 1/6*
    std::string p = a.numer().is_equal(1) ? top : str(a.numer()) + (st.latex ? " " : "*") + top;
    return sign + (st.latex ? "\\frac{" + p + "}{" + str(a.denom()) + "}" : p + "/" + str(a.denom()));
  }
  std::string c = numberText(a, st);
  if (top.empty()) return sign + c;
  return sign + c + (st.latex ? " " : "*") + top;
}

std::string sumText(const ex& e, const Style& st) {
  struct Term {
    std::string trig, text;
    int degree;
  };
  std::vector<Term> terms;
  const bool angle = st.angle;
  st.angle = false;
  const bool outer = st.rootsCombined;
  st.rootsCombined = false;
  for (const auto& t : e) terms.push_back({trigKey(t), print(t, st), degree(t)});
  if (st.rootsCombined) return print(core::combineSurds(e), st);  // like terms add up: sqrt(2)*sqrt(3) + sqrt(6)
  st.rootsCombined = outer;
  std::stable_sort(terms.begin(), terms.end(), [](const Term& a, const Term& b) {
    if (a.trig != b.trig) return a.trig.size() != b.trig.size() ? a.trig.size() < b.trig.size() : a.trig < b.trig;
    if (a.degree != b.degree) return a.degree < b.degree;
    // by the symbols, not the sign or the number in front: m1 + 3*m2
    auto bare = [](const std::string& t) {
      size_t i = 0;
      while (i < t.size() && (t[i] == '-' || t[i] == '/' || t[i] == '*' || t[i] == '.' || std::isdigit(static_cast<unsigned char>(t[i])))) ++i;
      return t.substr(i);
    };
    const std::string ba = bare(a.text), bb = bare(b.text);
    return ba != bb ? core::naturalLess(ba, bb) : a.text < b.text;
  });
  // an angle opens with a positive term, as one writes it: cos(q2 - q1), sin(t*pi - pi/4)
  if (angle) {
    auto positive = std::find_if(terms.begin(), terms.end(), [](const Term& t) { return !t.text.empty() && t.text[0] != '-'; });
    if (positive != terms.end()) std::rotate(terms.begin(), positive, positive + 1);
  }
  std::string out;
  for (const auto& t : terms) {
    const std::string& s = t.text;
    bool neg = !s.empty() && s[0] == '-';
    if (out.empty())
      out = s;
    else
      out += neg ? " - " + s.substr(1) : " + " + s;
  }
  return out;
}

std::string functionText(const ex& e, const Style& st) {
  const auto& f = GiNaC::ex_to<GiNaC::function>(e);
  std::string name = f.get_name();
  std::string args;
  const bool trig = name == "cos" || name == "sin" || name == "tan";
  for (size_t i = 0; i < e.nops(); ++i) {
    st.angle = trig && is_a<GiNaC::add>(e.op(i));
    args += (i ? ", " : "") + print(e.op(i), st);
    st.angle = false;
  }
  if (st.latex) {
    if (name == "cos" || name == "sin" || name == "tan" || name == "exp" || name == "log")
      return "\\" + name + "\\left(" + args + "\\right)";
    if (name == "abs") return "\\left|" + args + "\\right|";
    if (name == "Max" || name == "Min") return "\\" + std::string(name == "Max" ? "max" : "min") + "\\left(" + args + "\\right)";
    return "\\operatorname{" + name + "}\\left(" + args + "\\right)";
  }
  return name + "(" + args + ")";
}

std::string print(const ex& e, const Style& st, bool) {
  if (is_a<GiNaC::numeric>(e)) return numberText(GiNaC::ex_to<GiNaC::numeric>(e), st);
  if (is_a<GiNaC::symbol>(e)) return symbolText(GiNaC::ex_to<GiNaC::symbol>(e), st);
  if (is_a<GiNaC::constant>(e)) {
    std::ostringstream os;
    if (st.latex)
      os << GiNaC::latex << e << GiNaC::dflt;
    else
      os << e;
    std::string s = os.str();
    return s == "Pi" ? "pi" : s;
  }
  if (is_a<GiNaC::add>(e)) return sumText(e, st);
  if (is_a<GiNaC::mul>(e)) return productText(e, st);
  if (is_a<GiNaC::power>(e) && is_a<GiNaC::numeric>(e.op(1)) && GiNaC::ex_to<GiNaC::numeric>(e.op(1)).is_negative() &&
      !core::isNumberRoot(e))
    return productText(e, st);
  if (is_a<GiNaC::power>(e)) return powerText(e, st);
  if (is_a<GiNaC::function>(e)) return functionText(e, st);
  std::ostringstream os;
  if (st.latex)
    os << GiNaC::latex << e << GiNaC::dflt;
  else
    os << e;
  return os.str();
}

}  // namespace

// e with its fractions cancelled where that prints shorter in this style
static core::ex cancelled(const core::ex& e, const Style& st) {
  return core::cancelFractions(e, [&](const core::ex& x) {
    Style copy = st;
    return print(core::squaresOfSums(x), copy);
  });
}

std::string formatText(const core::ex& e, int decimals, bool* roundedExact) {
  Style st{false, decimals};
  std::string out = print(core::squaresOfSums(cancelled(e, st)), st);
  if (roundedExact) *roundedExact = *roundedExact || st.roundedExact;
  return out;
}
std::string formatLatex(const core::ex& e, int decimals, bool* roundedExact) {
  Style st{true, decimals};
  std::string out = print(core::squaresOfSums(cancelled(e, st)), st);
  if (roundedExact) *roundedExact = *roundedExact || st.roundedExact;
  return out;
}

namespace {
// The fewest decimals d < maxDecimals with which x printed reads back as the same double, else maxDecimals.
int roundTripDecimals(double x, int maxDecimals, bool scientific) {
  for (int d = 0; d < maxDecimals; ++d) {
    std::string s = scientific ? fmt::format("{:.{}e}", x, d) : fmt::format("{:.{}f}", x, d);
    if (std::strtod(s.c_str(), nullptr) == x) return d;
  }
  return maxDecimals;
}
}  // namespace

namespace {
constexpr char kNumberOpen = '\x02', kNumberClose = '\x03';  // never in a printed sentence (oneLine escapes them)
}  // namespace

std::string proseNumber(double x) { return kNumberOpen + fmt::format("{:.17g}", x) + kNumberClose; }

std::string withNumbers(const std::string& s, int decimals) {
  if (s.find(kNumberOpen) == std::string::npos) return s;
  std::string out;
  size_t at = 0;
  while (at < s.size()) {
    const size_t open = s.find(kNumberOpen, at), close = open == std::string::npos ? open : s.find(kNumberClose, open);
    if (close == std::string::npos) break;
    const std::string digits = s.substr(open + 1, close - open - 1);
    char* end = nullptr;
    const double x = std::strtod(digits.c_str(), &end);
    out += s.substr(at, open - at);
    if (end && *end == '\0' && !digits.empty())
      out += decimals < 0 ? fmt::format("{:.6g}", x) : formatFloat(x, decimals);
    else
      out += s.substr(open, close + 1 - open);  // not one of ours: left for oneLine to escape
    at = close + 1;
  }
  return out + s.substr(std::min(at, s.size()));
}

double noiseScale(const double* entries, long count) {
  double scale = 0;
  if (count > 1)
    for (long k = 0; k < count; ++k)
      if (std::isfinite(entries[k])) scale = std::max(scale, std::fabs(entries[k]));
  return scale;
}

std::string formatNumber(double x, int decimals, double scale) {
  if (std::isnan(x)) return "none";  // the reports' "no value" (JSON null): no bound, a torque not measured
  if (std::isinf(x)) return x > 0 ? "inf" : "-inf";
  decimals = std::max(0, decimals);
  if (std::fabs(x) <= 1e-12 * scale || x == 0.0) x = 0.0;  // and -0.0 prints as 0
  // 1.2346e+308, not a 309-digit integer; 5.0000e-05, not 0.0001
  // (and below what `decimals` shows: --precision 2 prints 3.9e-03, not -0.00)
  const bool scientific =
      std::fabs(x) >= 1e6 || (x != 0.0 && std::fabs(x) < std::max(1e-4, 0.5 * std::pow(10.0, -decimals)));
  // from 15 decimals on, the printed digits would show the binary representation: 0.32, not 0.32000000000000001
  const int d = decimals >= 15 ? roundTripDecimals(x, decimals, scientific) : decimals;
  return scientific ? fmt::format("{:.{}e}", x, d) : fmt::format("{:.{}f}", x, d);
}

std::string formatFloat(double x, int decimals) {
  // a factor 1e-17 in an expression is no 0*m2
  const bool tiny = x != 0.0 && std::fabs(x) < 0.5 * std::pow(10.0, -std::max(0, decimals));
  std::string s = tiny ? fmt::format("{:.{}e}", x, std::max(0, std::min(decimals, 16))) : formatNumber(x, decimals);
  size_t end = std::min(s.find('e'), s.size());
  if (s.find('.') >= end) return s;
  size_t cut = end;
  while (s[cut - 1] == '0') --cut;
  if (s[cut - 1] == '.') --cut;
  return s.substr(0, cut) + s.substr(end);
}

}  // namespace robosolve::io
