#include "robosolve/core/expr.hpp"

#include "robosolve/core/budget.hpp"

#include <algorithm>
#include <cctype>
#include <cfloat>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/pairs.hpp"
#include "robosolve/core/reader.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::core {
namespace {

// TeX as exams write parameters: m1 -> m_{1}, dc2 -> d_{c2}, Ic1 -> I_{c1}, mp -> m_{p}, alpha2 -> \alpha_{2}.
std::string defaultTexName(const std::string& name) {
  static const std::set<std::string> greek = {"alpha", "beta",  "gamma", "delta", "epsilon", "zeta",
                                              "eta",   "theta", "iota",  "kappa", "lambda",  "mu",
                                              "nu",    "xi",    "rho",   "sigma", "tau",     "phi",
                                              "chi",   "psi",   "omega"};
  size_t cut = name.size();
  while (cut > 0 && std::isdigit(static_cast<unsigned char>(name[cut - 1]))) --cut;
  std::string stem = name.substr(0, cut), digits = name.substr(cut);
  if (greek.count(stem)) return "\\" + stem + (digits.empty() ? "" : "_{" + digits + "}");
  if (name.find('_') != std::string::npos || stem.empty() || name.size() == 1) return name;
  return name.substr(0, 1) + "_{" + name.substr(1) + "}";
}

std::unordered_map<std::string, symbol>& registry() {
  static std::unordered_map<std::string, symbol> table;
  return table;
}

const symbol& indexed(const char* stem, const char* texPattern, int i) {
  std::string name = fmt::format("{}{}", stem, i + 1);
  auto& table = registry();
  auto it = table.find(name);
  if (it != table.end()) return it->second;
  return table.emplace(name, symbol(name, fmt::format(fmt::runtime(texPattern), i + 1))).first->second;
}


}  // namespace

const symbol& sym(const std::string& name) {
  auto& table = registry();
  auto it = table.find(name);
  if (it != table.end()) return it->second;
  // q3, dq1, th2, qd4 read from a case are the symbols q(i), dq(i), th(i), qd(i), with their TeX names
  const IndexedName n = splitIndexed(name);
  const bool joint = n.stem == "q" || n.stem == "dq" || n.stem == "th" || n.stem == "qd";
  if (joint && n.digits[0] != '0' && n.digits.size() <= 9) {
    const int i = std::stoi(std::string(n.digits)) - 1;
    return n.stem == "q" ? q(i) : n.stem == "dq" ? dq(i) : n.stem == "th" ? th(i) : qd(i);
  }
  // the word results print where no bound exists (pdgain): the same symbol when a JSON output is read back
  if (name == "unbounded") return table.emplace(name, symbol(name, "\\text{unbounded}")).first->second;
  return table.emplace(name, symbol(name, defaultTexName(name))).first->second;
}

const symbol& q(int i) { return indexed("q", "q_{{{}}}", i); }
const symbol& dq(int i) { return indexed("dq", "\\dot{{q}}_{{{}}}", i); }
const symbol& th(int i) { return indexed("th", "\\theta_{{{}}}", i); }
const symbol& qd(int i) { return indexed("qd", "q_{{d,{}}}", i); }
const symbol& ddq(int i) { return indexed("ddq", "\\ddot{{q}}_{{{}}}", i); }
const symbol& dqr(int i) { return indexed("dqr", "\\dot{{q}}_{{r,{}}}", i); }
const symbol& ddqr(int i) { return indexed("ddqr", "\\ddot{{q}}_{{r,{}}}", i); }

static std::vector<symbol> symbols(int n, const symbol& (*f)(int)) {
  std::vector<symbol> out;
  out.reserve(n);
  for (int i = 0; i < n; ++i) out.push_back(f(i));
  return out;
}
std::vector<symbol> qSymbols(int n) { return symbols(n, q); }
std::vector<symbol> dqSymbols(int n) { return symbols(n, dq); }
std::vector<symbol> thSymbols(int n) { return symbols(n, th); }

std::size_t columnOf(const std::string& text, std::size_t at) {
  std::size_t column = 1;
  for (std::size_t i = 0; i < std::min(at, text.size()); ++column) i += std::max<std::size_t>(utf8Length(text, i), 1);
  return column;
}

std::string caretExcerpt(const std::string& text, std::size_t at) {
  // A window of about 60 characters around `at` in a long expression.
  at = std::min(at, text.size());
  std::size_t begin = 0, end = text.size();
  if (text.size() > 100) {
    begin = at > 50 ? at - 50 : 0;
    end = std::min(text.size(), at + 50);
    while (begin > 0 && (static_cast<unsigned char>(text[begin]) >> 6) == 0x2) --begin;
    while (end < text.size() && (static_cast<unsigned char>(text[end]) >> 6) == 0x2) ++end;
  }
  const std::string before = (begin > 0 ? "..." : "") + oneLine(text.substr(begin, at - begin));
  const std::string shown = before + oneLine(text.substr(at, end - at)) + (end < text.size() ? "..." : "");
  return "  " + shown + "\n  " + std::string(columnOf(before, before.size()) - 1, ' ') + "^";
}

std::string evaluationFailure(const std::exception& err) {
  std::string msg = err.what();
  msg = msg.substr(0, msg.find('\n'));
  if (msg.find("division by zero") != std::string::npos) return "division by zero";
  if (msg.find("floating point underflow") != std::string::npos)
    return "an intermediate value underflows floating point (below 1e-600000000)";
  if (msg.find("floating point overflow") != std::string::npos) return "an intermediate value overflows floating point";
  if (const auto p = msg.find("(): "); p != std::string::npos) msg = msg.substr(p + 4);  // power::eval(): ...
  return msg;
}

namespace {
bool hasFunction(const ex& e);
constexpr const char* kPrecisionDependent =
    "its value depends on the floating-point precision (an argument too large for sin, cos, tan or tanh, or a "
    "cancellation of too many digits)";
// Computed in the reals, as Python's math module does, also inside: a complex intermediate that abs or a power
// brings back to the reals is no physical quantity, and acosh(-40) has one value in GiNaC, another in mpmath.
constexpr const char* kNotReal =
    "it holds a number that is not real (the root of a negative number, an arcsine of more than 1, acosh of less "
    "than 1, the log of a negative number)";
}  // namespace

std::string numberProblem(const ex& e) {
  if (!freeSymbols(e).empty())  // sqrt(a)*l with a = -3: (-3)^(1/2)*l, no complex number yet
    return hasNonRealNumber(e) ? kNotReal : "";
  // before evalf: CLN reduces sin(17.6^(13^8.8)) with pi to 10^10 digits (gigabytes)
  if (std::string why = hugeArgumentProblem(e); !why.empty()) return why;
  ex v;
  try {
    v = floatValue(e);
  } catch (const std::exception& err) {
    return "it cannot be evaluated: " + evaluationFailure(err);
  }
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return "";
  if (precisionDependent(e, v)) v = stableValue(e);
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return kPrecisionDependent;
  const auto& n = GiNaC::ex_to<GiNaC::numeric>(v);
  if (!n.is_real()) {
    const double re = GiNaC::real(n).to_double(), im = GiNaC::imag(n).to_double();
    return fmt::format("it is the complex number {:.6g}{:+.6g}*I, not a real number", re, im);
  }
  const double x = n.to_double();
  if (!std::isfinite(x) || (!n.is_zero() && std::fabs(x) < DBL_MIN)) {
    const double digits = GiNaC::ex_to<GiNaC::numeric>(GiNaC::log(GiNaC::abs(n)).evalf()).to_double() / std::log(10.0);
    return fmt::format("it is too {} for floating point (about 1e{:.0f})", std::isfinite(x) ? "small" : "large", std::floor(digits));
  }
  return "";
}

ex exactNumber(long long value) { return GiNaC::numeric(static_cast<long>(value)); }

ex exactNumber(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("non-finite number");
  if (value == std::floor(value) && std::fabs(value) < 9e15) return GiNaC::numeric(static_cast<long>(value));
  const ex magnitude = exactDecimal(fmt::format("{}", std::fabs(value)));  // the shortest decimal that reads back
  return value < 0 ? -magnitude : magnitude;
}

ex Values::subs(const ex& e) const { return map.empty() ? e : substitute(e, map); }

Values resolveValues(const std::vector<std::pair<std::string, ex>>& raw, const std::string& where) {
  std::map<std::string, ex> byName(raw.begin(), raw.end());
  std::map<std::string, ex> done;
  std::map<std::string, std::size_t> onStack;  // name -> its place in `stack`
  // Depth-first with an explicit stack (a chain of 30 000 values must not overflow the call stack):
  // a value's symbols are resolved before it; a name met again on the stack is a cycle.
  struct Frame {
    std::string name;
    std::vector<std::string> deps;  // its symbols that have values
    std::size_t next = 0;
  };
  std::vector<Frame> stack;
  auto push = [&](const std::string& name) {
    Frame f{name, {}, 0};
    for (const auto& s : freeSymbols(byName.at(name)))
      if (byName.count(s.get_name())) f.deps.push_back(s.get_name());
    onStack[name] = stack.size();
    stack.push_back(std::move(f));
  };
  auto finish = [&](const Frame& f) {
    ex value = byName.at(f.name);
    exmap inner;
    for (const auto& d : f.deps) inner[sym(d)] = done.at(d);
    if (!inner.empty()) {
      try {
        value = substitute(value, inner);
      } catch (const std::exception& e) {
        throw InputError(where + "." + f.name, "cannot be evaluated with the other values: " + evaluationFailure(e));
      }
    }
    // checked as each value is finished, so that a chain grows no further than one step past the limits:
    // a1 = a2*a2 + a2, a2 = a3*a3 + a3, ... doubles at each step; a_i = a_{i+1}^2 squares the exponent
    if (hasLargeSymbolicPower(value))
      throw InputError(where + "." + f.name, "with the other values it holds a power of a symbol beyond the "
                                             "exponent limit (64)");
    if (const double t = estimatedTerms(value); t > kTermBudget)
      throw InputError(where + "." + f.name,
                       fmt::format("with the other values it would have about {} terms (more than {}): give numbers "
                                   "in values, or fewer nested values",
                                   termCount(t), termCount(kTermBudget)));
    done[f.name] = value;
  };
  for (const auto& [root, unused] : raw) {
    if (done.count(root)) continue;
    push(root);
    while (!stack.empty()) {
      Frame& top = stack.back();
      if (top.next == top.deps.size()) {
        Frame f = std::move(top);
        stack.pop_back();
        onStack.erase(f.name);
        finish(f);
        continue;
      }
      const std::string dep = top.deps[top.next++];
      if (done.count(dep)) continue;
      if (auto it = onStack.find(dep); it != onStack.end()) {
        std::string cycle;
        for (std::size_t k = it->second; k < stack.size(); ++k) cycle += stack[k].name + " -> ";
        throw InputError(where + "." + dep, "values form a cycle: " + cycle + dep);
      }
      push(dep);
    }
  }
  Values out;
  for (const auto& [name, value] : raw) out.map[sym(name)] = done.at(name);
  return out;
}

namespace {

// True when e holds a function (sin, exp, ...): its floating-point value may depend on the precision.
bool hasFunction(const ex& e) {
  if (GiNaC::is_a<GiNaC::function>(e)) return true;
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (hasFunction(e.op(i))) return true;
  return false;
}

}  // namespace

namespace {

// |log|x|| beyond which CLN's floats are wrong: their binary exponent wraps near 2^62, so that exp(1e30) evaluates
// to 2.9e1631971461401004736 and pi^(1e100) to 1. Far beyond anything a double holds (1e308 = e^709).
constexpr double kMaxLogMagnitude = 1e15;

// |x| of a real or complex number as a double (inf beyond double precision), or -1 when e is no number.
double magnitudeOf(const ex& e) {
  try {
    const ex v = GiNaC::abs(e).evalf();
    if (GiNaC::is_exactly_a<GiNaC::numeric>(v) && GiNaC::ex_to<GiNaC::numeric>(v).is_real())
      return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
  } catch (const std::exception&) {
  }
  return -1;
}

}  // namespace

std::string hugeArgumentProblem(const ex& e) {
  // inner functions first: evaluating an outer argument evaluates them (sin(sin(10^(10^9))))
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (std::string why = hugeArgumentProblem(e.op(i)); !why.empty()) return why;
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    // sin, cos, tan: no digit is known beyond 1e15 (CLN reduces the float argument, not the number it stands
    // for); tanh: CLN's value of tanh(1e800) is 0
    const bool periodic = name == "sin" || name == "cos" || name == "tan" || name == "tanh";
    const bool growing = name == "exp" || name == "sinh" || name == "cosh";
    const double limit = name == "tanh" ? 1e4 : periodic ? 1e15 : kMaxLogMagnitude;
    if (periodic || growing) {
      const double size = magnitudeOf(e.op(0));
      if (size >= 0 && !(size <= limit))
        return periodic ? kPrecisionDependent
                        : fmt::format("an intermediate value is beyond floating point ({} of a number of size {:.2g})",
                                      name, size);
    }
  } else if (GiNaC::is_exactly_a<GiNaC::power>(e)) {
    // b^x = exp(x log b); an integer power up to 64 of a checked base stays within CLN's range
    const ex& x = e.op(1);
    if (GiNaC::is_exactly_a<GiNaC::numeric>(x) && GiNaC::ex_to<GiNaC::numeric>(x).is_integer() &&
        GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(x)) <= 64)
      return "";
    const double exponent = magnitudeOf(x), base = magnitudeOf(e.op(0));
    if (exponent < 0 || base <= 0) return "";
    const double logSize = exponent * std::fabs(std::isfinite(base) ? std::log(base) : magnitudeOf(GiNaC::log(GiNaC::abs(e.op(0)))));
    if (!(logSize <= kMaxLogMagnitude))
      return fmt::format("an intermediate value is beyond floating point (a power whose logarithm is about {:.2g})",
                         logSize);
  }
  return "";
}

namespace {

// CLN evaluates b^(p/q) wrongly when q is a power of two from 2^31 on: 2^(-1/2^37) gives 0.99999998688, not
// 0.999999999995 (found by the long differential run); such roots are evaluated as exp((p/q) log b).
struct HugeRootsAsExp : GiNaC::map_function {
  ex operator()(const ex& e) override {
    if (GiNaC::is_exactly_a<GiNaC::power>(e) && GiNaC::is_exactly_a<GiNaC::numeric>(e.op(1))) {
      const GiNaC::numeric& x = GiNaC::ex_to<GiNaC::numeric>(e.op(1));
      if (x.is_rational() && x.denom() > GiNaC::numeric(1L << 30)) return GiNaC::exp(x * GiNaC::log((*this)(e.op(0))));
    }
    return e.map(*this);
  }
};

}  // namespace

ex floatValue(const ex& e) {
  HugeRootsAsExp rewrite;
  return rewrite(e).evalf();
}

namespace {

// e evaluated at `digits` digits (GiNaC's Digits restored after), or no number.
ex evalfAt(const ex& e, long digits) {
  const long saved = GiNaC::Digits;
  GiNaC::Digits = digits;
  try {
    ex v = floatValue(e);
    GiNaC::Digits = saved;
    return v;
  } catch (const std::exception&) {
    GiNaC::Digits = saved;
    return GiNaC::symbol();  // no number
  }
}

bool sameNumber(const ex& a, const ex& b, double rtol) {
  if (!GiNaC::is_exactly_a<GiNaC::numeric>(a) || !GiNaC::is_exactly_a<GiNaC::numeric>(b)) return false;
  const auto& x = GiNaC::ex_to<GiNaC::numeric>(a);
  const auto& y = GiNaC::ex_to<GiNaC::numeric>(b);
  const double gap = GiNaC::abs(x - y).to_double(), size = GiNaC::abs(y).to_double();
  return gap <= rtol * size || gap <= 1e-300;
}

}  // namespace

bool precisionDependent(const ex& e, const ex& value) {
  if (!GiNaC::is_exactly_a<GiNaC::numeric>(value) || !hasFunction(e)) return false;
  if (!hugeArgumentProblem(e).empty()) return true;
  // sin(1e20) has no correct digit at 17 digits of precision: the value at 40 digits tells
  return !sameNumber(value, evalfAt(e, 40), 1e-12);
}

ex stableValue(const ex& e) {
  // precisionDependent, with its 40-digit value kept for what follows
  const ex v = floatValue(e);
  if (!GiNaC::is_exactly_a<GiNaC::numeric>(v) || !hasFunction(e)) return v;
  if (!hugeArgumentProblem(e).empty()) return GiNaC::symbol();
  const ex precise = evalfAt(e, 40);
  if (sameNumber(v, precise, 1e-12)) return v;
  // a cancellation that 17 digits lose (1 - cos(10^-9)): the value at 40 digits, when 60 digits confirm it
  const ex finer = evalfAt(e, 60);
  if (sameNumber(precise, finer, 1e-15)) return precise;
  // an exact zero GiNaC does not see (g1 = 0 at an inverse-kinematics q): 1e-17, 1e-40, 1e-60 as the digits grow
  const auto tiny = [](const ex& x, double below) {
    return GiNaC::is_exactly_a<GiNaC::numeric>(x) && GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(x)).to_double() <= below;
  };
  if (tiny(v, 1e-12) && tiny(precise, 1e-30) && tiny(finer, 1e-50)) return ex(0);
  return GiNaC::symbol();
}

bool toDouble(const ex& e, double& out) {
  if (!hugeArgumentProblem(e).empty()) return false;  // before evalf: see numberProblem
  const ex v = stableValue(e);
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return false;
  const auto& n = GiNaC::ex_to<GiNaC::numeric>(v);
  if (!n.is_real()) return false;
  out = n.to_double();
  return std::isfinite(out) && (n.is_zero() || std::fabs(out) >= DBL_MIN);  // no overflow, no underflow (to 0 or subnormal)
}

std::string toString(const ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

ex shorterPrinted(const ex& a, const ex& b) { return toString(b).size() < toString(a).size() ? b : a; }

// The grammar's functions that can be non-real at a real argument (the others are real there: sin, exp, atan2, ...).
bool canLeaveTheReals(const ex& e) {
  static const std::set<std::string> names = {"asin", "acos", "acosh", "atanh", "log"};
  return GiNaC::is_a<GiNaC::function>(e) && names.count(GiNaC::ex_to<GiNaC::function>(e).get_name()) > 0;
}

namespace {

// A number that GiNaC keeps unevaluated and that is not real: asin(2), acos(3).
bool evaluatesNonReal(const ex& e) {
  if (!hugeArgumentProblem(e).empty()) return false;  // not evaluated: numberProblem refuses it
  try {
    const ex v = e.evalf();
    return GiNaC::is_exactly_a<GiNaC::numeric>(v) && !GiNaC::ex_to<GiNaC::numeric>(v).is_real();
  } catch (const std::exception&) {
    return false;
  }
}

// basis^exponent with a negative number basis and a non-integer exponent: (-3)^(1/2), (-pi)^(1/2), (-2)^sqrt(3).
bool isNegativeRootOf(const ex& basis, const ex& exponent, bool basisHasSymbols) {
  using namespace GiNaC;
  if (basisHasSymbols) return false;
  try {
    if (is_exactly_a<numeric>(exponent)) {
      if (ex_to<numeric>(exponent).is_integer()) return false;
    } else {  // a constant exponent (pi, (3/2)^(1/2)): no integer unless its value is one, at 40 digits
      if (!freeSymbols(exponent).empty() || !hugeArgumentProblem(exponent).empty()) return false;
      const ex x = evalfAt(exponent, 40);  // tanh(27) is 1 at 17 digits, 1 - 7e-24 at 40
      if (!is_exactly_a<numeric>(x) || !ex_to<numeric>(x).is_real()) return false;
      const numeric& n = ex_to<numeric>(x);
      const double d = n.to_double();
      if (!(std::fabs(d) < 1e15)) return false;  // beyond, every double is an integer: taken as one
      const numeric nearest(static_cast<long>(std::llround(d)));
      if (GiNaC::abs(n - nearest).to_double() <= 1e-30 * std::max(1.0, std::fabs(d))) return false;
    }
    if (!is_exactly_a<numeric>(basis) && !hugeArgumentProblem(basis).empty()) return false;
    const ex v = is_exactly_a<numeric>(basis) ? basis : basis.evalf();
    return is_exactly_a<numeric>(v) && ex_to<numeric>(v).is_real() && ex_to<numeric>(v).is_negative();
  } catch (const std::exception&) {
    return false;
  }
}

// One pass for hasNonRealNumber; `symbols` is set when e holds a symbol (its numbers then stay unevaluated).
bool scanNonReal(const ex& e, bool& symbols) {
  using namespace GiNaC;
  if (is_exactly_a<symbol>(e)) {
    symbols = true;
    return false;
  }
  if (is_exactly_a<numeric>(e)) return !ex_to<numeric>(e).is_real();
  const bool isMul = is_exactly_a<mul>(e);
  if (isMul || is_exactly_a<add>(e)) {  // the stored pairs: no term is rebuilt
    const auto& seq = ex_to<expairseq>(e);
    if (scanNonReal(overallCoeffOf(seq), symbols)) return true;
    for (const auto& p : pairsOf(seq)) {
      bool restSymbols = false;
      if (scanNonReal(p.rest, restSymbols) || scanNonReal(p.coeff, symbols)) return true;
      if (isMul && isNegativeRootOf(p.rest, p.coeff, restSymbols)) return true;
      symbols = symbols || restSymbols;
    }
    return false;
  }
  bool inner = false;
  for (size_t i = 0; i < e.nops(); ++i)
    if (scanNonReal(e.op(i), inner)) return true;
  if (is_exactly_a<power>(e)) {
    bool basisSymbols = false;
    scanNonReal(e.op(0), basisSymbols);  // already known real
    if (isNegativeRootOf(e.op(0), e.op(1), basisSymbols)) return true;
  } else if (!inner && canLeaveTheReals(e) && evaluatesNonReal(e)) {
    return true;
  }
  symbols = symbols || inner;
  return false;
}

}  // namespace

bool isNonRealConstant(const ex& e) { return freeSymbols(e).empty() && evaluatesNonReal(e); }

bool isRootOfNegative(const ex& base, const ex& exponent) {
  return isNegativeRootOf(base, exponent, !freeSymbols(base).empty());
}



bool hasNonRealNumber(const ex& e) {
  bool symbols = false;
  return scanNonReal(e, symbols);
}

std::vector<symbol> freeSymbols(const ex& e) {
  std::vector<symbol> out;
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it) {
    if (GiNaC::is_a<symbol>(*it)) {
      const auto& s = GiNaC::ex_to<symbol>(*it);
      if (std::none_of(out.begin(), out.end(), [&](const symbol& t) { return t.is_equal(s); })) out.push_back(s);
    }
  }
  std::sort(out.begin(), out.end(), [](const symbol& a, const symbol& b) { return a.get_name() < b.get_name(); });
  return out;
}

}  // namespace robosolve::core
