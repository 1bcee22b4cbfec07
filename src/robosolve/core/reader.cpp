#include "robosolve/core/reader.hpp"

#include <cctype>
#include <cmath>
#include <functional>
#include <sstream>
#include <stdexcept>
#include <vector>

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/names.hpp"
#include "robosolve/core/max.hpp"
#include "robosolve/core/sign.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::core {
namespace {

using GiNaC::numeric;

constexpr std::size_t kMaxLength = 20000;  // characters of one expression
constexpr int kMaxDepth = 100;             // open parentheses (the reader recurses once per level)
constexpr int kMaxSigns = 100;             // unary signs in a row
constexpr double kMaxDigits = 10000;       // digits of an exact number that a power may compute
constexpr long kMaxSymbolicExponent = 64;  // numerator and denominator of the exponent of a symbolic base

const char* const kAtan2AtOrigin = "atan2(0, 0) is not defined (SymPy reads nan, GiNaC 0)";
const char* const kAtan2OfComplex = "atan2 of a number that is not real is not defined";

// 0 to a constant power whose real part is negative (0^-1, 0^(-pi)): a division by zero.
bool zeroToNegativePower(const ex& base, const ex& exponent) {
  if (!base.is_zero() || !freeSymbols(exponent).empty()) return false;
  try {
    const ex v = exponent.evalf();
    return GiNaC::is_exactly_a<numeric>(v) && GiNaC::real(GiNaC::ex_to<numeric>(v)) < 0;
  } catch (const std::exception&) {
    return false;
  }
}

// A number for a message: exact when rational (-3, 1/2), else 6 digits (-3.14159), not GiNaC's "-Pi".
std::string shortNumber(const ex& e) {
  if (GiNaC::is_exactly_a<numeric>(e) && GiNaC::ex_to<numeric>(e).is_rational()) return toString(e);
  try {
    const ex v = e.evalf();
    if (GiNaC::is_exactly_a<numeric>(v) && GiNaC::ex_to<numeric>(v).is_real()) {
      const std::string shown = fmt::format("{:.6g}", GiNaC::ex_to<numeric>(v).to_double());
      // tanh(27), 1 - 7e-24, is no integer: shown as written where 6 digits would say 1
      if (shown.find_first_not_of("-0123456789") == std::string::npos) return toString(e);
      return shown;
    }
  } catch (const std::exception&) {
  }
  return toString(e);
}

struct Function {
  const char* name;
  int arity;
  ex (*apply)(const std::vector<ex>&);
};

// Python's names; SymPy reads each as the same function (abs as Abs).
const Function kFunctions[] = {
    {"sqrt", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::sqrt(a[0]); }},
    {"sin", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::sin(a[0]); }},
    {"cos", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::cos(a[0]); }},
    {"tan", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::tan(a[0]); }},
    {"asin", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::asin(a[0]); }},
    {"acos", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::acos(a[0]); }},
    {"atan", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::atan(a[0]); }},
    {"atan2", 2, [](const std::vector<ex>& a) -> ex { return GiNaC::atan2(a[0], a[1]); }},
    {"sinh", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::sinh(a[0]); }},
    {"cosh", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::cosh(a[0]); }},
    {"tanh", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::tanh(a[0]); }},
    {"asinh", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::asinh(a[0]); }},
    {"acosh", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::acosh(a[0]); }},
    {"atanh", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::atanh(a[0]); }},
    {"exp", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::exp(a[0]); }},
    {"log", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::log(a[0]); }},
    {"abs", 1, [](const std::vector<ex>& a) -> ex { return GiNaC::abs(a[0]); }},
    {"sign", 1, [](const std::vector<ex>& a) -> ex { return sign(a[0]); }},
    {"Max", 2, [](const std::vector<ex>& a) -> ex { return Max(a[0], a[1]); }},
};

const Function* findFunction(const std::string& name) {
  for (const auto& f : kFunctions)
    if (name == f.name) return &f;
  return nullptr;
}

std::string functionList() {
  std::string out;
  for (const auto& f : kFunctions) out += (out.empty() ? "" : ", ") + std::string(f.name);
  return out;
}

bool isDigit(char c) { return std::isdigit(static_cast<unsigned char>(c)) != 0; }

// The decimal literal starting at text[i] (a digit, or '.' before a digit): its exact value, and in `end` the
// byte after it. "2." and ".5" are literals; an 'e' without digits after it is not part of one (Python refuses
// "2e" as a whole, and so does the reader: the name e cannot follow a number).
ex lexNumber(const std::string& text, std::size_t i, std::size_t& end) {
  std::size_t j = i;
  std::string intPart, fracPart, expPart;
  while (j < text.size() && isDigit(text[j])) intPart += text[j++];
  bool decimal = false;
  if (j < text.size() && text[j] == '.') {
    decimal = true;
    ++j;
    while (j < text.size() && isDigit(text[j])) fracPart += text[j++];
  }
  if (j < text.size() && (text[j] == 'e' || text[j] == 'E')) {
    std::size_t k = j + 1;
    std::string sign;
    if (k < text.size() && (text[k] == '+' || text[k] == '-')) sign = text[k++];
    if (k < text.size() && isDigit(text[k])) {
      decimal = true;
      while (k < text.size() && isDigit(text[k])) expPart += text[k++];
      if (expPart.size() > 5) expPart = expPart.substr(0, 6);  // out of range below, whatever the rest
      expPart = sign + expPart;
      while (k < text.size() && isDigit(text[k])) ++k;
      j = k;
    }
  }
  end = j;
  if (intPart.empty() && fracPart.empty()) throw std::invalid_argument("not a number");
  if (intPart.size() + fracPart.size() > 60)
    throw std::range_error("the number " + text.substr(i, j - i) + " is too large to handle exactly");
  if (!decimal && intPart.size() > 1 && intPart[0] == '0' && intPart.find_first_not_of('0') != std::string::npos)
    throw std::range_error("the number " + intPart + " has a leading zero, which Python refuses: write " +
                           intPart.substr(intPart.find_first_not_of('0')));
  std::string digits = intPart + fracPart;
  const auto nonZero = digits.find_first_not_of('0');
  digits = nonZero == std::string::npos ? "0" : digits.substr(nonZero);
  const numeric mantissa(digits.c_str());
  if (!decimal) return mantissa;
  const long long e10 = -static_cast<long long>(fracPart.size()) + (expPart.empty() ? 0 : std::stoll(expPart));
  if (e10 > 400 || e10 < -400)
    throw std::range_error("the number " + text.substr(i, j - i) + " is out of range (exponents up to 400)");
  if (mantissa.is_zero()) return numeric(0);
  const numeric scale = GiNaC::pow(numeric(10), numeric(static_cast<long>(std::llabs(e10))));
  return e10 >= 0 ? mantissa * scale : mantissa / scale;
}

struct Token {
  enum Kind { Number, Name, Plus, Minus, Star, Slash, Power, LParen, RParen, Comma, End, Bad } kind = End;
  std::size_t at = 0, end = 0;  // its bytes in the text
  ex value;                     // a Number's value
};

// One expression read by recursive descent; the recursion is one level per parenthesis (bounded), and power
// chains and sign runs are loops, so no input can overflow the stack.
class Reader {
 public:
  Reader(const std::string& text, const std::string& where) : text_(text), where_(where) {}

  ex read() {
    next();
    ex e = sum();
    if (tok_.kind != Token::End) fail(tok_.at, "unexpected " + shown(tok_));
    return e;
  }

 private:
  const std::string& text_;
  const std::string& where_;
  Token tok_;
  std::size_t pos_ = 0;
  int depth_ = 0;

  [[noreturn]] void fail(std::size_t at, const std::string& problem) const {
    throw InputError(where_,
                     fmt::format("cannot parse expression '{}': {} at column {}", text_, problem, columnOf(text_, at)),
                     caretExcerpt(text_, at));
  }
  [[noreturn]] void failEvaluation(std::size_t at, const std::string& problem) const {
    throw InputError(where_,
                     fmt::format("cannot evaluate expression '{}': {} at column {}", text_, problem,
                                 columnOf(text_, at)),
                     caretExcerpt(text_, at));
  }

  // "'b'", "'0.5'", "'μ'", "the end of the expression"
  std::string shown(const Token& t) const {
    if (t.kind == Token::End) return "the end of the expression";
    if (t.kind == Token::Bad) {
      const std::size_t len = std::max<std::size_t>(utf8Length(text_, t.at), 1);
      return "'" + oneLine(text_.substr(t.at, len)) + "'";
    }
    return "'" + oneLine(text_.substr(t.at, t.end - t.at)) + "'";
  }

  void next() {
    while (pos_ < text_.size() && (text_[pos_] == ' ' || text_[pos_] == '\t' || text_[pos_] == '\n' ||
                                   text_[pos_] == '\r'))
      ++pos_;
    tok_ = Token{};
    tok_.at = pos_;
    if (pos_ >= text_.size()) {
      tok_.kind = Token::End;
      tok_.end = pos_;
      return;
    }
    const char c = text_[pos_];
    if (isIdentifierStart(c)) {
      std::size_t j = pos_;
      while (j < text_.size() && isIdentifierChar(text_[j])) ++j;
      tok_.kind = Token::Name;
      tok_.end = pos_ = j;
      return;
    }
    if (isDigit(c) || (c == '.' && pos_ + 1 < text_.size() && isDigit(text_[pos_ + 1]))) {
      std::size_t end = pos_;
      try {
        tok_.value = lexNumber(text_, pos_, end);
      } catch (const std::range_error& e) {
        throw InputError(where_, e.what(), caretExcerpt(text_, pos_));
      }
      if (degreesFollow(end)) fail(pos_, radiansHint(text_.substr(pos_, end - pos_), tok_.value));
      tok_.kind = Token::Number;
      tok_.end = pos_ = end;
      return;
    }
    std::size_t len = 1;
    switch (c) {
      case '+': tok_.kind = Token::Plus; break;
      case '-': tok_.kind = Token::Minus; break;
      case '/':
        if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '/')
          fail(pos_, "'//' (floor division) is not supported");
        tok_.kind = Token::Slash;
        break;
      case '^': tok_.kind = Token::Power; break;
      case '*':
        if (pos_ + 1 < text_.size() && text_[pos_ + 1] == '*') {
          tok_.kind = Token::Power;
          len = 2;
        } else {
          tok_.kind = Token::Star;
        }
        break;
      case '(': tok_.kind = Token::LParen; break;
      case ')': tok_.kind = Token::RParen; break;
      case ',': tok_.kind = Token::Comma; break;
      default: tok_.kind = Token::Bad; len = std::max<std::size_t>(utf8Length(text_, pos_), 1);
    }
    tok_.end = pos_ = pos_ + len;
  }

  // 45deg, 45 deg, 45°: an angle in degrees, where every angle is in radians
  bool degreesFollow(std::size_t i) const {
    while (i < text_.size() && text_[i] == ' ') ++i;
    if (text_.compare(i, 2, "\xC2\xB0") == 0) return true;  // the degree sign in UTF-8
    if (text_.compare(i, 3, "deg") != 0) return false;
    std::size_t j = i + 3;
    while (j < text_.size() && isIdentifierChar(text_[j])) ++j;
    const std::string word = text_.substr(i, j - i);
    return word == "deg" || word == "degree" || word == "degrees";
  }

  static std::string radiansHint(const std::string& number, const ex& value) {
    const GiNaC::numeric r = GiNaC::ex_to<GiNaC::numeric>(value) / 180;
    const auto str = [](const GiNaC::numeric& x) {
      std::ostringstream os;
      os << x;
      return os.str();
    };
    std::string pi = "pi";
    if (r.is_zero()) {
      pi = "0";
    } else if (r.is_rational()) {
      const GiNaC::numeric p = r.numer(), q = r.denom();
      pi = (p.is_equal(1) ? "" : str(p) + "*") + pi + (q.is_equal(1) ? "" : "/" + str(q));
    }
    return fmt::format("angles are in radians ({}deg: write {})", number, pi);
  }

  bool startsOperand() const {
    return tok_.kind == Token::Number || tok_.kind == Token::Name || tok_.kind == Token::LParen;
  }

  // GiNaC evaluates as it builds: 1/0, log(0), tan(pi/2) throw here.
  ex evaluated(std::size_t at, const std::function<ex()>& build, const std::string& what) const {
    try {
      return build();
    } catch (const Error&) {
      throw;
    } catch (const std::exception& e) {
      const std::string msg = e.what();
      if (msg.find("division by zero") != std::string::npos) failEvaluation(at, "division by zero");
      failEvaluation(at, what + " is not defined");
    }
  }

  ex sum() {
    ex e = term();
    while (tok_.kind == Token::Plus || tok_.kind == Token::Minus) {
      const bool plus = tok_.kind == Token::Plus;
      next();
      const ex r = term();
      e = plus ? e + r : e - r;
    }
    return e;
  }

  ex term() {
    ex e = unary();
    for (;;) {
      if (startsOperand())
        fail(tok_.at, "expected an operator, got " + shown(tok_) + " (a product is written with '*': 2*a)");
      if (tok_.kind != Token::Star && tok_.kind != Token::Slash) return e;
      const bool divide = tok_.kind == Token::Slash;
      const std::size_t at = tok_.at;
      next();
      const ex r = unary();
      if (divide && r.is_zero()) failEvaluation(at, "division by zero");
      e = divide ? evaluated(at, [&] { return e / r; }, "the quotient") : e * r;
    }
  }

  // The signs before an operand: true when they make it negative.
  bool signs() {
    bool negative = false;
    for (int n = 0; tok_.kind == Token::Plus || tok_.kind == Token::Minus; next()) {
      if (++n > kMaxSigns) fail(tok_.at, "too many signs in a row");
      if (tok_.kind == Token::Minus) negative = !negative;
    }
    return negative;
  }

  ex unary() {
    const bool negative = signs();
    const ex e = power();
    return negative ? -e : e;
  }

  // a0 ^ s1 a1 ^ s2 a2 ... = a0^(s1 (a1^(s2 a2 ...))): operands read in a loop, folded from the right.
  ex power() {
    std::vector<ex> operands{atom()};
    std::vector<bool> negative;
    std::vector<std::size_t> operatorAt, exponentAt;
    while (tok_.kind == Token::Power) {
      operatorAt.push_back(tok_.at);
      next();
      exponentAt.push_back(tok_.at);
      negative.push_back(signs());
      operands.push_back(atom());
    }
    const std::size_t k = operands.size() - 1;
    if (k == 0) return operands[0];
    ex r = negative[k - 1] ? -operands[k] : operands[k];
    for (std::size_t i = k; i-- > 0;) {
      r = raise(operands[i], r, operatorAt[i], exponentAt[i]);
      if (i > 0 && negative[i - 1]) r = -r;
    }
    return r;
  }

  // base^exponent, bounded by the size of what it evaluates to.
  ex raise(const ex& base, const ex& exponent, std::size_t at, std::size_t exponentAt) const {
    if (base.is_zero() && exponent.is_zero())
      failEvaluation(at, "0^0 is not defined (SymPy reads it as 1; write 1 or leave the power out)");
    if (zeroToNegativePower(base, exponent)) failEvaluation(at, "division by zero (0 to a negative power)");
    if (freeSymbols(base).empty() && freeSymbols(exponent).empty()) {
      if (std::string why = powerSizeProblem(base, exponent); !why.empty()) failEvaluation(at, why);
    }
    if (GiNaC::is_exactly_a<numeric>(exponent)) {
      const numeric& x = GiNaC::ex_to<numeric>(exponent);
      if (freeSymbols(base).empty()) {
      } else if (GiNaC::abs(x.numer()) > kMaxSymbolicExponent || x.denom() > kMaxSymbolicExponent) {
        throw InputError(where_,
                         fmt::format("exponents larger than {} are not supported: {} (column {})",
                                     kMaxSymbolicExponent, text_, columnOf(text_, exponentAt)),
                         caretExcerpt(text_, exponentAt));
      }
    }
    if (!freeSymbols(base).empty() || !freeSymbols(exponent).empty()) {
      try {
        return GiNaC::pow(base, exponent);
      } catch (const Error&) {
        throw;
      } catch (const std::exception&) {  // GiNaC gives up simplifying (abs(...)^(0^a)): held, as a call is
        return GiNaC::power(base, exponent).hold();
      }
    }
    return evaluated(at, [&] { return GiNaC::pow(base, exponent); }, "the power");
  }

  ex atom() {
    const Token t = tok_;
    switch (t.kind) {
      case Token::Number: next(); return t.value;
      case Token::Name: {
        const std::string name = text_.substr(t.at, t.end - t.at);
        next();
        if (tok_.kind == Token::LParen) return call(name, t.at);
        return nameValue(name, t.at);
      }
      case Token::LParen: {
        open();
        next();
        const ex e = sum();
        close("')'");
        return e;
      }
      case Token::End: fail(t.at, "the expression ends too early");
      default: fail(t.at, "unexpected " + shown(t));
    }
  }

  void open() {
    if (++depth_ > kMaxDepth)
      throw InputError(where_, fmt::format("expression nested too deeply (more than {} parentheses)", kMaxDepth),
                       caretExcerpt(text_, tok_.at));
  }
  void close(const std::string& expected) {
    if (tok_.kind != Token::RParen) fail(tok_.at, "expected " + expected + ", got " + shown(tok_));
    --depth_;
    next();
  }

  ex call(const std::string& name, std::size_t at) {
    const Function* f = findFunction(name);
    if (!f) fail(at, fmt::format("unknown function '{}' (the functions are {})", oneLine(name), functionList()));
    open();
    next();
    std::vector<ex> args{sum()};
    while (tok_.kind == Token::Comma) {
      next();
      if (tok_.kind == Token::RParen) break;  // f(x,): a trailing comma, as Python reads it
      args.push_back(sum());
    }
    close(static_cast<int>(args.size()) < f->arity ? "','" : "')'");
    if (static_cast<int>(args.size()) != f->arity)
      fail(at, fmt::format("{} takes {} argument{}, got {}", name, f->arity, f->arity == 1 ? "" : "s", args.size()));
    if (name == "atan2" && args[0].is_zero() && args[1].is_zero()) failEvaluation(at, kAtan2AtOrigin);
    // GiNaC combines powers as it builds ((x^-29)^29 = x^-841), and abs of such a power expands its real part
    // for seconds: the exponent limit holds for what the argument became
    for (const ex& a : args)
      if (hasLargeSymbolicPower(a))
        throw InputError(where_,
                         fmt::format("exponents larger than {} are not supported: {} (the argument of {} at column {} "
                                     "has one once its powers are combined)",
                                     kMaxSymbolicExponent, text_, name, columnOf(text_, at)),
                         caretExcerpt(text_, at));
    if (std::any_of(args.begin(), args.end(), [](const ex& a) { return !freeSymbols(a).empty(); })) {
      try {
        return f->apply(args);
      } catch (const Error&) {
        throw;
      } catch (const std::exception&) {
        // GiNaC's abs(3^(-0^c)) throws while it simplifies: held as written, evaluated once values are known
        try {
          return GiNaC::function(GiNaC::function::find_function(name, static_cast<unsigned>(args.size())),
                                 GiNaC::exvector(args.begin(), args.end()))
              .hold();
        } catch (const std::exception&) {  // no GiNaC function of that name (sqrt is a power)
        }
      }
    }
    return evaluated(at, [&] { return f->apply(args); }, name + " of this argument");
  }

  ex nameValue(const std::string& name, std::size_t at) const {
    if (name == "pi") return GiNaC::Pi;
    if (findFunction(name)) fail(at, fmt::format("'{}' is a function: write {}(x)", name, name));
    if (std::string why = symbolNameProblem(name); !why.empty())
      throw InputError(where_, fmt::format("{} (column {})", why, columnOf(text_, at)), caretExcerpt(text_, at));
    return sym(name);
  }
};

}  // namespace

ex substitute(const ex& e, const exmap& values) {
  // GiNaC's subs, but asking before each power and atan2 that the values turn into numbers
  struct Substitution : GiNaC::map_function {
    const exmap& values;
    explicit Substitution(const exmap& v) : values(v) {}
    ex operator()(const ex& e) override {
      if (GiNaC::is_exactly_a<GiNaC::symbol>(e)) {
        const auto it = values.find(e);
        return it == values.end() ? e : it->second;
      }
      if (GiNaC::is_exactly_a<numeric>(e) || GiNaC::is_exactly_a<GiNaC::constant>(e)) return e;
      if (GiNaC::is_exactly_a<GiNaC::power>(e)) {
        const ex base = (*this)(e.op(0)), exponent = (*this)(e.op(1));
        if (base.is_zero() && exponent.is_zero()) throw std::domain_error("0^0 is not defined (SymPy reads it as 1)");
        if (zeroToNegativePower(base, exponent)) throw std::domain_error("division by zero (0 to a negative power)");
        if (std::string why = powerSizeProblem(base, exponent); !why.empty()) throw std::range_error(why);
        if (isRootOfNegative(base, exponent))  // before GiNaC makes (-4)^(1/2) = 2*I
          throw std::domain_error(fmt::format("({})^({}) is not a real number", shortNumber(base), shortNumber(exponent)));
        return GiNaC::pow(base, exponent);
      }
      if (is_ex_the_function(e, GiNaC::atan2)) {
        const ex y = (*this)(e.op(0)), x = (*this)(e.op(1));
        if (y.is_zero() && x.is_zero()) throw std::domain_error(kAtan2AtOrigin);
        if (isNonRealConstant(y) || isNonRealConstant(x)) throw std::domain_error(kAtan2OfComplex);
        return GiNaC::atan2(y, x);
      }
      if (canLeaveTheReals(e) && e.nops() == 1) {
        // GiNaC evaluates as it builds: sign(acosh(-40)) = sign(I*pi - acosh(40)) would be a number already
        const ex arg = (*this)(e.op(0));
        const ex call = GiNaC::function(GiNaC::ex_to<GiNaC::function>(e).get_serial(), arg);
        if (isNonRealConstant(call))
          throw std::domain_error(
              fmt::format("{}({}) is not a real number", GiNaC::ex_to<GiNaC::function>(e).get_name(), shortNumber(arg)));
        return call;
      }
      return e.map(*this);
    }
  } substitution(values);
  return substitution(e);
}

namespace {

// Decimal digits of the exact number GiNaC makes of e: a rational's larger part (a complex rational's), a rational's root raised to a
// power (sqrt(2)^100 = 2^50), a product of such, a sum's numeric content (GiNaC raises it on its own:
// (sin(1) + 1/5)^n = (1/5)^n (5 sin(1) + 1)^n, bounded by the digits of all the coefficients); 0 for what GiNaC
// keeps as it is (pi^100, sinh(1000)).
double exactDigits(const ex& e) {
  if (GiNaC::is_exactly_a<numeric>(e) && GiNaC::ex_to<numeric>(e).is_rational()) {
    const numeric& b = GiNaC::ex_to<numeric>(e);
    return (std::max(GiNaC::abs(b.numer()).int_length(), b.denom().int_length()) - 1) * std::log10(2.0);
  }
  if (GiNaC::is_exactly_a<numeric>(e) && GiNaC::ex_to<numeric>(e).real().is_rational() &&
      GiNaC::ex_to<numeric>(e).imag().is_rational()) {  // a Gaussian rational: |z| <= sqrt(2) max(|re|, |im|)
    const numeric& z = GiNaC::ex_to<numeric>(e);
    return std::max(exactDigits(z.real()), exactDigits(z.imag())) + 0.5 * std::log10(2.0);
  }
  if (GiNaC::is_exactly_a<GiNaC::power>(e) && GiNaC::is_exactly_a<numeric>(e.op(1)))
    return std::fabs(GiNaC::ex_to<numeric>(e.op(1)).to_double()) * exactDigits(e.op(0));
  if (GiNaC::is_exactly_a<GiNaC::mul>(e) || GiNaC::is_exactly_a<GiNaC::add>(e)) {
    double sum = 0;
    for (std::size_t i = 0; i < e.nops(); ++i) sum += exactDigits(e.op(i));
    return sum;
  }
  return 0;
}

}  // namespace

bool hasLargeSymbolicPower(const ex& e) {
  if (GiNaC::is_exactly_a<GiNaC::power>(e) && GiNaC::is_exactly_a<numeric>(e.op(1))) {
    const numeric& x = GiNaC::ex_to<numeric>(e.op(1));
    if ((GiNaC::abs(x.numer()) > kMaxSymbolicExponent || x.denom() > kMaxSymbolicExponent) &&
        !freeSymbols(e.op(0)).empty())
      return true;
  }
  for (std::size_t i = 0; i < e.nops(); ++i)
    if (hasLargeSymbolicPower(e.op(i))) return true;
  return false;
}

std::string powerSizeProblem(const ex& base, const ex& exponent) {
  // (a^b)^c = a^(b c) as GiNaC combines it: ((8.8^9.3)^cos(5.2))^(8.8^19/cos(5.2)) is 8.8 to an exact exponent of
  // 19 digits, though neither exponent is a number
  if (GiNaC::is_exactly_a<GiNaC::power>(base) && freeSymbols(base.op(0)).empty() &&
      freeSymbols(base.op(1)).empty() && freeSymbols(exponent).empty()) {
    const ex combined = base.op(1) * exponent;
    if (GiNaC::is_exactly_a<numeric>(combined) && !GiNaC::is_exactly_a<numeric>(exponent))
      return powerSizeProblem(base.op(0), combined);
  }
  if (!GiNaC::is_exactly_a<numeric>(exponent)) return "";
  const double size = std::fabs(GiNaC::ex_to<numeric>(exponent).to_double()) * exactDigits(base);
  if (std::isfinite(size) && size <= kMaxDigits) return "";
  return fmt::format("the power is too large to compute exactly (about 10^{:.0f})", size);
}

std::vector<std::string> functionNames() {
  std::vector<std::string> out;
  for (const auto& f : kFunctions) out.emplace_back(f.name);
  return out;
}

int functionArity(const std::string& name) {
  const Function* f = findFunction(name);
  return f ? f->arity : 0;
}

ex exactDecimal(const std::string& literal) {
  std::size_t end = 0;
  ex value = lexNumber(literal, 0, end);
  if (end != literal.size()) throw std::invalid_argument("not a decimal literal: " + literal);
  return value;
}

ex parseExpression(const std::string& text, const std::string& where) {
  if (text.size() > kMaxLength)
    throw InputError(where, fmt::format("expression too long (more than {} characters)", kMaxLength));
  ex e = Reader(text, where).read();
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
}

}  // namespace robosolve::core
