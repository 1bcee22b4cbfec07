// An expression in SymPy's syntax: GiNaC's Python notation (x**2, 1/2*x, cos(q2-q1)), with SymPy's
// spellings sqrt(3) for 3**(1/2) and pi for Pi. It walks sums and products over GiNaC's stored pairs
// and follows GiNaC's own rules of signs and parentheses (an operand is wrapped when its precedence is at
// most the level it is printed at: add 40, mul 50, power 60, numeric 30, function arguments at 10), so the
// text is GiNaC's print_python text; what it does not know (floats, complex numbers, other classes) it
// leaves to GiNaC's printer.
#include <cctype>
#include <limits>
#include <sstream>

#include <fmt/format.h>

#include "robosolve/core/names.hpp"
#include "robosolve/core/pairs.hpp"
#include "robosolve/io/report.hpp"

namespace robosolve::io {

namespace {

using GiNaC::numeric;

constexpr unsigned kAdd = 40, kMul = 50, kPower = 60, kNumeric = 30, kArgument = 10;

const numeric& one() {
  static const numeric* n = new numeric(1);  // never destroyed: printing may run at exit
  return *n;
}
const numeric& minusOne() {
  static const numeric* n = new numeric(-1);
  return *n;
}
const numeric& half() {
  static const numeric* n = new numeric(1, 2);
  return *n;
}
bool isUnit(const numeric& c) { return c.is_equal(one()) || c.is_equal(minusOne()); }
bool fitsLong(const numeric& n) {
  static const numeric* limit = new numeric(std::numeric_limits<long>::max());
  return n.is_integer() && n <= *limit && -n <= *limit;
}

void print(const ex& e, unsigned level, std::string& out);

// GiNaC's printer, for what is not printed here, with SymPy's spellings: 3**(1/2) -> sqrt(3), Pi -> pi.
void printByGiNaC(const ex& e, unsigned level, std::string& out) {
  std::ostringstream os;
  GiNaC::print_python c(os);
  e.print(c, level);
  const std::string s = os.str();
  for (size_t i = 0; i < s.size();) {
    const bool tokenStart = i == 0 || !core::isIdentifierChar(s[i - 1]);
    if (tokenStart && std::isdigit(static_cast<unsigned char>(s[i]))) {
      size_t j = i;
      while (j < s.size() && std::isdigit(static_cast<unsigned char>(s[j]))) ++j;
      if (s.compare(j, 7, "**(1/2)") == 0 && (i == 0 || s[i - 1] != '.')) {  // (-3)**(1/2): ")" follows
        out += "sqrt(" + s.substr(i, j - i) + ")";
        i = j + 7;
      } else {
        out.append(s, i, j - i);
        i = j;
      }
    } else if (tokenStart && s.compare(i, 2, "Pi") == 0 && (i + 2 >= s.size() || !core::isIdentifierChar(s[i + 2]))) {
      out += "pi";
      i += 2;
    } else {
      out += s[i++];
    }
  }
}

// An integer in decimal; CLN for the ones beyond a machine word.
void printInteger(const numeric& n, std::string& out) {
  if (fitsLong(n))
    fmt::format_to(std::back_inserter(out), "{}", n.to_long());
  else
    printByGiNaC(n, 0, out);
}

// A rational a/b (b > 1 printed), wrapped when printed at the level of a product or power unless it is a
// non-negative integer.
void printNumeric(const ex& e, unsigned level, std::string& out) {
  const numeric& n = GiNaC::ex_to<numeric>(e);
  if (!n.is_rational()) return printByGiNaC(e, level, out);
  const bool wrap = kNumeric <= level && !n.is_nonneg_integer();
  if (wrap) out += '(';
  if (n.is_integer()) {
    printInteger(n, out);
  } else {
    printInteger(n.numer(), out);
    out += '/';
    printInteger(n.denom(), out);
  }
  if (wrap) out += ')';
}

// A coefficient of a term or factor: its sign is printed by the caller, its magnitude here; a float or a
// complex number at the given level, as GiNaC does.
void printMagnitude(const numeric& c, unsigned level, std::string& out) {
  if (c.is_rational())
    printNumeric(c.is_negative() ? ex(-c) : ex(c), 0, out);
  else
    print(c.csgn() == -1 ? ex(-c) : ex(c), level, out);
}

void printAdd(const GiNaC::add& s, unsigned level, std::string& out) {
  if (kAdd <= level) out += '(';
  bool first = true;
  if (const ex& c = core::overallCoeffOf(s); !c.is_zero()) {
    print(c, 0, out);
    first = false;
  }
  for (const auto& p : core::pairsOf(s)) {
    const numeric& c = GiNaC::ex_to<numeric>(p.coeff);
    const bool negative = c.csgn() == -1;
    if (negative)
      out += '-';
    else if (!first)
      out += '+';
    first = false;
    if (!isUnit(c)) {
      printMagnitude(c, kAdd, out);
      out += '*';
    }
    print(p.rest, kAdd, out);
  }
  if (kAdd <= level) out += ')';
}

// basis**exponent; sqrt(n) for the square root of a non-negative integer.
void printPower(const ex& basis, const ex& exponent, unsigned level, std::string& out) {
  if (kPower <= level) out += '(';
  if (GiNaC::is_exactly_a<numeric>(basis) && GiNaC::ex_to<numeric>(basis).is_nonneg_integer() &&
      GiNaC::is_exactly_a<numeric>(exponent) && GiNaC::ex_to<numeric>(exponent).is_equal(half())) {
    out += "sqrt(";
    printInteger(GiNaC::ex_to<numeric>(basis), out);
    out += ')';
  } else {
    print(basis, kPower, out);
    out += "**";
    print(exponent, kPower, out);
  }
  if (kPower <= level) out += ')';
}

void printMul(const GiNaC::mul& s, unsigned level, std::string& out) {
  if (kMul <= level) out += '(';
  const numeric& c = GiNaC::ex_to<numeric>(core::overallCoeffOf(s));
  if (c.csgn() == -1) out += '-';
  if (!isUnit(c)) {
    printMagnitude(c, kMul, out);
    out += '*';
  }
  bool first = true;
  for (const auto& p : core::pairsOf(s)) {
    if (!first) out += '*';
    first = false;
    if (GiNaC::ex_to<numeric>(p.coeff).is_equal(one()))
      print(p.rest, kMul, out);
    else
      printPower(p.rest, p.coeff, kMul, out);
  }
  if (kMul <= level) out += ')';
}

// Functions GiNaC prints as name(arg, ...) in every context but LaTeX and C.
bool printedAsCall(const std::string& name) {
  for (const char* f : {"sin", "cos", "tan", "asin", "acos", "atan", "atan2", "sinh", "cosh", "tanh", "exp", "log", "abs"})
    if (name == f) return true;
  return false;
}

void print(const ex& e, unsigned level, std::string& out) {
  using namespace GiNaC;
  if (is_exactly_a<symbol>(e)) {
    out += ex_to<symbol>(e).get_name();
  } else if (is_exactly_a<numeric>(e)) {
    printNumeric(e, level, out);
  } else if (is_exactly_a<mul>(e)) {
    printMul(ex_to<mul>(e), level, out);
  } else if (is_exactly_a<add>(e)) {
    printAdd(ex_to<add>(e), level, out);
  } else if (is_exactly_a<power>(e)) {
    printPower(e.op(0), e.op(1), level, out);
  } else if (is_exactly_a<function>(e) && printedAsCall(ex_to<function>(e).get_name())) {
    out += ex_to<function>(e).get_name();
    out += '(';
    for (size_t i = 0; i < e.nops(); ++i) {
      if (i) out += ',';
      print(e.op(i), kArgument, out);
    }
    out += ')';
  } else if (is_exactly_a<constant>(e) && e.is_equal(Pi)) {
    out += "pi";
  } else {
    printByGiNaC(e, level, out);
  }
}

}  // namespace

std::string sympyString(const ex& e) {
  std::string out;
  print(e, 0, out);
  return out;
}

void addSymbolNames(const std::string& text, std::set<std::string>& names) {
  for (std::size_t i = 0; i < text.size();) {
    const char c = text[i];
    if (std::isdigit(static_cast<unsigned char>(c)) || c == '.') {  // a number: 2, 0.25, 1.5e-05
      while (i < text.size() && (std::isdigit(static_cast<unsigned char>(text[i])) || text[i] == '.')) ++i;
      if (i < text.size() && (text[i] == 'e' || text[i] == 'E')) {
        std::size_t k = i + 1;
        if (k < text.size() && (text[k] == '+' || text[k] == '-')) ++k;
        if (k < text.size() && std::isdigit(static_cast<unsigned char>(text[k]))) {
          i = k;
          while (i < text.size() && std::isdigit(static_cast<unsigned char>(text[i]))) ++i;
        }
      }
    } else if (core::isIdentifierStart(c)) {
      std::size_t j = i;
      while (j < text.size() && core::isIdentifierChar(text[j])) ++j;
      std::size_t k = j;
      while (k < text.size() && text[k] == ' ') ++k;
      if ((k >= text.size() || text[k] != '(') && text.compare(i, j - i, "pi") != 0) names.insert(text.substr(i, j - i));
      i = j;
    } else {
      ++i;
    }
  }
}

}  // namespace robosolve::io
