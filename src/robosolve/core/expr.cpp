#include "robosolve/core/expr.hpp"

#include "robosolve/core/budget.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <functional>
#include <set>
#include <sstream>
#include <unordered_map>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/pairs.hpp"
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


// Rewrites decimal literals as exact fractions ("0.95" -> "(95/100)") and collects the identifiers
// that are not followed by '(' (those are symbols or constants, the rest are function names).
// `origin`, when given, receives for each output byte the text byte it comes from (error columns).
std::string rewriteLiterals(const std::string& text, std::vector<std::string>& names,
                            std::vector<size_t>* origin = nullptr) {
  std::string out;
  out.reserve(text.size() + 16);
  const auto from = [&](size_t i) {
    if (origin) origin->resize(out.size(), i);
  };
  for (size_t i = 0; i < text.size();) {
    const size_t start = i;
    char c = text[i];
    if (isIdentifierStart(c)) {
      size_t j = i;
      while (j < text.size() && isIdentifierChar(text[j])) ++j;
      size_t k = j;
      while (k < text.size() && std::isspace(static_cast<unsigned char>(text[k]))) ++k;
      if (k >= text.size() || text[k] != '(') names.push_back(text.substr(i, j - i));
      out.append(text, i, j - i);
      i = j;
    } else if (std::isdigit(static_cast<unsigned char>(c)) || (c == '.' && i + 1 < text.size() &&
                                                               std::isdigit(static_cast<unsigned char>(text[i + 1])))) {
      size_t j = i;
      std::string intPart, fracPart, expPart;
      while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) intPart += text[j++];
      bool decimal = false;
      if (j < text.size() && text[j] == '.') {
        decimal = true;
        ++j;
        while (j < text.size() && std::isdigit(static_cast<unsigned char>(text[j]))) fracPart += text[j++];
      }
      if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
        size_t k = j + 1;
        std::string sign;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) sign = text[k++];
        if (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) {
          decimal = true;
          while (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) expPart += text[k++];
          expPart = sign + expPart;
          j = k;
        }
      }
      if (intPart.size() + fracPart.size() > 60 || expPart.size() > 5)
        throw std::range_error("the number " + text.substr(i, j - i) + " is too large to handle exactly");
      if (!decimal) {
        out += intPart;
      } else {
        std::string digits = (intPart.empty() ? "0" : intPart) + fracPart;
        long long e10 = -static_cast<long long>(fracPart.size()) + (expPart.empty() ? 0 : std::stoll(expPart));
        if (e10 > 400 || e10 < -400)
          throw std::range_error("the number " + text.substr(i, j - i) + " is out of range (exponents up to 400)");
        if (e10 >= 0)
          out += fmt::format("({}*10^{})", digits, e10);
        else
          out += fmt::format("({}/10^{})", digits, -e10);
      }
      i = j;
    } else {
      out += c;
      ++i;
    }
    from(start);
  }
  return out;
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

// Guards against inputs that would crash or hang the CAS: deep nesting (the parser recurses) and
// powers whose exponent is large or itself a power (2^(10^10), (a+b)^300 to expand).
void checkShape(const std::string& text, const std::string& where) {
  if (text.size() > 20000) throw InputError(where, "expression too long (more than 20000 characters)");
  int depth = 0, maxDepth = 0;
  for (char c : text) {
    if (c == '(') maxDepth = std::max(maxDepth, ++depth);
    if (c == ')') --depth;
  }
  if (maxDepth > 100) throw InputError(where, "expression nested too deeply (more than 100 parentheses)");
  size_t unary = 0;
  for (size_t i = 0; i + 1 < text.size(); ++i) unary = (text[i] == '-' || text[i] == '+') ? unary + 1 : 0;
  if (unary > 100) throw InputError(where, "too many signs in a row");
  for (size_t i = 0; i < text.size(); ++i) {
    if (text[i] != '^') continue;
    size_t j = i + 1;
    while (j < text.size() && text[j] == ' ') ++j;
    std::string expo;
    const size_t expoStart = j;
    if (j < text.size() && text[j] == '(') {
      int d = 0;
      size_t k = j;
      for (; k < text.size(); ++k) {
        if (text[k] == '(') ++d;
        if (text[k] == ')' && --d == 0) break;
      }
      expo = text.substr(j, k - j + 1);
      if (auto p = expo.find('^'); p != std::string::npos)
        throw InputError(where, fmt::format("a power of a power is not supported: {} (column {})", text,
                                            columnOf(text, expoStart + p)),
                         caretExcerpt(text, expoStart + p));
    } else {
      // a sign only leads the exponent (x^-2); in t^3-8125*t the minus starts the next term
      while (j < text.size() && (std::isalnum(static_cast<unsigned char>(text[j])) || text[j] == '.' ||
                                 (text[j] == '-' && expo.empty()) || text[j] == '_'))
        expo += text[j++];
    }
    for (size_t k = 0; k < expo.size();) {  // every integer in the exponent is at most 64
      size_t e = k;
      while (e < expo.size() && std::isdigit(static_cast<unsigned char>(expo[e]))) ++e;
      if (e > k && (e - k > 2 || std::stoi(expo.substr(k, e - k)) > 64))
        throw InputError(where, fmt::format("exponents larger than 64 are not supported: {} (column {})", text,
                                            columnOf(text, expoStart + k)),
                         caretExcerpt(text, expoStart + k));
      k = e > k ? e : k + 1;
    }
  }
}

namespace {

// GiNaC's parse_error says "GiNaC: parse error at line 0, column 0: unexpected token, got: "*"\n[...]":
// the position is always 0, the token a single byte. What the parser expected, and the token it got.
struct ParseFailure {
  std::string expected;  // "unexpected token", "expected ')'", "no function "foo" with 1 arguments"
  std::string token;     // the token's text; empty at the end of the expression
  bool atEnd = false;
};

ParseFailure splitParseError(const std::string& what) {
  std::string msg = what.substr(0, what.find('\n'));
  if (auto p = msg.find("column "); p != std::string::npos)
    if (auto colon = msg.find(": ", p); colon != std::string::npos) msg = msg.substr(colon + 2);
  ParseFailure f;
  const auto got = msg.rfind(", got: ");
  if (got == std::string::npos) {
    f.expected = msg;
    return f;
  }
  f.expected = msg.substr(0, got);
  std::string tok = msg.substr(got + 7);
  if (tok == "EOF") {
    f.atEnd = true;
  } else if (tok.size() >= 2 && tok.front() == '"' && tok.back() == '"') {
    f.token = tok.substr(1, tok.size() - 2);
  } else {
    f.token = tok;
  }
  return f;
}

// The text byte of a syntax error. The parser read the bad token and one character after it (the text
// is parsed with a trailing space, so there always is one): it ends one byte before `consumed`.
size_t syntaxErrorByte(const std::string& text, const std::string& rewritten, const std::vector<size_t>& origin,
                       const ParseFailure& f, long long consumed) {
  if (f.atEnd || consumed < 0) return text.size();
  const auto endRw = static_cast<size_t>(consumed) - 1;
  const size_t len = std::max<size_t>(f.token.size(), 1);
  size_t startRw = endRw >= len ? endRw - len : 0;
  if (!f.token.empty() && rewritten.compare(startRw, f.token.size(), f.token) != 0) {
    const auto p = rewritten.rfind(f.token, endRw);  // the token where it is, if the arithmetic is off
    startRw = p == std::string::npos ? startRw : p;
  }
  if (startRw >= origin.size()) return text.size();
  size_t at = origin[startRw];
  while (at > 0 && at < text.size() && (static_cast<unsigned char>(text[at]) >> 6) == 0x2) --at;  // UTF-8 start
  return at;
}

// "'μ'" (the whole UTF-8 character at `at`), "'*'", or "the end of the expression".
std::string characterAt(const std::string& text, size_t at) {
  if (at >= text.size()) return "the end of the expression";
  const size_t len = std::max<size_t>(utf8Length(text, at), 1);
  return "'" + oneLine(text.substr(at, len)) + "'";
}

[[noreturn]] void throwSyntaxError(const std::string& text, const std::string& where, const std::string& rewritten,
                                   const std::vector<size_t>& origin, const std::string& what, long long consumed) {
  const ParseFailure f = splitParseError(what);
  size_t at;
  std::string problem;
  if (f.expected.rfind("no function", 0) == 0) {  // no function "foo" with 2 arguments: at its name
    const auto q1 = f.expected.find('"'), q2 = f.expected.rfind('"');
    const std::string name = q2 > q1 + 1 ? f.expected.substr(q1 + 1, q2 - q1 - 1) : "";
    const auto p = name.empty() ? std::string::npos : text.find(name);
    at = p == std::string::npos ? 0 : p;
    problem = "unknown function " + f.expected.substr(std::string("no function ").size());
  } else {
    at = syntaxErrorByte(text, rewritten, origin, f, consumed);
    std::string expected = f.expected == "unexpected token" ? "" : f.expected;
    if (auto p = expected.find("EOF"); p != std::string::npos) expected.replace(p, 3, "the end");
    problem = at >= text.size() ? "the expression ends too early" : "unexpected " + characterAt(text, at);
    if (!expected.empty()) problem = expected + ", got " + characterAt(text, at);
  }
  throw InputError(where,
                   fmt::format("cannot parse expression '{}': {} at column {}", text, problem, columnOf(text, at)),
                   caretExcerpt(text, at));
}

}  // namespace

ex parseExpression(const std::string& text, const std::string& where) {
  checkShape(text, where);
  std::vector<std::string> names;
  std::vector<size_t> origin;
  std::string rewritten;
  try {
    rewritten = rewriteLiterals(text, names, &origin);
  } catch (const std::range_error& e) {
    throw InputError(where, e.what());
  }
  GiNaC::symtab table;
  for (const auto& name : names) {
    if (name == "pi" || name == "Pi")
      table[name] = GiNaC::Pi;
    else if (std::string why = symbolNameProblem(name); !why.empty())
      throw InputError(where, why);
    else
      table[name] = sym(name);
  }
  GiNaC::parser reader(table, /*strict=*/true);
  std::istringstream in(rewritten + " ");  // the space: the parser's look-ahead after the last token
  try {
    ex e = reader(in);
    if (e.info(GiNaC::info_flags::has_indices)) throw InputError(where, "indexed expressions are not supported");
    // a plain number is left to numberProblem, which names its value (asin(2) = 1.5708-1.317*I)
    if (freeSymbols(e).empty() ? GiNaC::has(e, GiNaC::I) : hasNonRealNumber(e))
      throw InputError(where, fmt::format("'{}' is not a real expression (it holds a complex number, the root of a "
                                          "negative number, an arcsine of more than 1, ...)",
                                          text));
    if (const double t = estimatedTerms(e); t > kTermBudget)  // checked before anything expands it
      throw InputError(where, fmt::format("the symbolic model would exceed {} terms (expression too large: expanded it "
                                          "has about {} terms); give numbers in values, or a smaller expression",
                                          termCount(kTermBudget), termCount(t)));
    return e;
  } catch (const InputError&) {
    throw;
  } catch (const GiNaC::parse_error& err) {
    in.clear();
    throwSyntaxError(text, where, rewritten, origin, err.what(), static_cast<long long>(in.tellg()));
  } catch (const std::exception& err) {  // the parser evaluates as it reads: 1/0 fails here
    std::string msg = err.what();
    if (auto nl = msg.find('\n'); nl != std::string::npos) msg.resize(nl);
    if (msg.find("division by zero") != std::string::npos) {
      in.clear();
      const long long consumed = static_cast<long long>(in.tellg());
      size_t at = consumed > 0 && static_cast<size_t>(consumed) - 1 < origin.size()
                      ? origin[static_cast<size_t>(consumed) - 1] : text.size();
      if (auto slash = text.rfind('/', at); slash != std::string::npos) at = slash;
      throw InputError(where, fmt::format("cannot evaluate expression '{}': division by zero at column {}", text,
                                          columnOf(text, at)),
                       caretExcerpt(text, at));
    }
    throw InputError(where, fmt::format("cannot parse expression '{}': {}", text, msg));
  }
}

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

std::string numberProblem(const ex& e) {
  if (!freeSymbols(e).empty())  // sqrt(a)*l with a = -3: (-3)^(1/2)*l, no complex number yet
    return hasNonRealNumber(e) ? "it holds a number that is not real (the root of a negative number, an arcsine of more "
                                 "than 1, ...)"
                               : "";
  ex v;
  try {
    v = e.evalf();
  } catch (const std::exception& err) {
    std::string msg = err.what();
    return "it cannot be evaluated (" + msg.substr(0, msg.find('\n')) + ")";
  }
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return "";
  const auto& n = GiNaC::ex_to<GiNaC::numeric>(v);
  if (!n.is_real()) {
    const double re = GiNaC::real(n).to_double(), im = GiNaC::imag(n).to_double();
    return fmt::format("it is the complex number {:.6g}{:+.6g}*I, not a real number", re, im);
  }
  if (!std::isfinite(n.to_double())) {
    const double digits = GiNaC::ex_to<GiNaC::numeric>(GiNaC::log(GiNaC::abs(n)).evalf()).to_double() / std::log(10.0);
    return fmt::format("it is too large for floating point (about 1e{:.0f})", std::floor(digits));
  }
  return "";
}

ex exactNumber(long long value) { return GiNaC::numeric(static_cast<long>(value)); }

ex exactNumber(double value) {
  if (!std::isfinite(value)) throw std::invalid_argument("non-finite number");
  if (value == std::floor(value) && std::fabs(value) < 9e15) return GiNaC::numeric(static_cast<long>(value));
  std::vector<std::string> ignored;
  std::string text = rewriteLiterals(fmt::format("{}", value), ignored);
  GiNaC::symtab table;
  return GiNaC::parser(table, true)(text);
}

ex Values::subs(const ex& e) const { return map.empty() ? e : e.subs(map, GiNaC::subs_options::no_pattern); }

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
        value = value.subs(inner, GiNaC::subs_options::no_pattern);
      } catch (const std::exception& e) {
        throw InputError(where + "." + f.name, std::string("cannot be evaluated: ") + e.what());
      }
    }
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

bool toDouble(const ex& e, double& out) {
  ex v = e.evalf();
  if (!GiNaC::is_a<GiNaC::numeric>(v)) return false;
  const auto& n = GiNaC::ex_to<GiNaC::numeric>(v);
  if (!n.is_real()) return false;
  out = n.to_double();
  return std::isfinite(out);
}

std::string toString(const ex& e) {
  std::ostringstream os;
  os << e;
  return os.str();
}

namespace {

// A number that GiNaC keeps unevaluated and that is not real: asin(2), acos(3).
bool evaluatesNonReal(const ex& e) {
  try {
    const ex v = e.evalf();
    return GiNaC::is_exactly_a<GiNaC::numeric>(v) && !GiNaC::ex_to<GiNaC::numeric>(v).is_real();
  } catch (const std::exception&) {
    return false;
  }
}

// basis^exponent with a negative number basis and a non-integer exponent: (-3)^(1/2), (-pi)^(1/2).
bool isNegativeRootOf(const ex& basis, const ex& exponent, bool basisHasSymbols) {
  using namespace GiNaC;
  if (basisHasSymbols || !is_exactly_a<numeric>(exponent) || ex_to<numeric>(exponent).is_integer()) return false;
  try {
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
  } else if (!inner && is_a<function>(e) && evaluatesNonReal(e)) {
    return true;
  }
  symbols = symbols || inner;
  return false;
}

}  // namespace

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
