// An expression in SymPy's syntax: GiNaC's Python notation (x**2, 1/2*x, cos(q2-q1)), with SymPy's
// spellings sqrt(3) for 3**(1/2) and pi for Pi. It walks sums and products over GiNaC's stored pairs
// and follows GiNaC's rules of parentheses (an operand is wrapped when its precedence is at most the level
// it is printed at: add 40, mul 50, power 60, numeric 30, function arguments at 10), but not GiNaC's order:
// terms are sorted by their text after the sign and the number in front, factors by their text (sums
// last), and a sum inside a product or an integer power opens with a plus sign - so the text is a function
// of the expression alone, not of the symbols' serial numbers or the build. What it does not know (floats,
// complex numbers, other classes) it leaves to GiNaC's printer.
#include <cctype>
#include <limits>
#include <sstream>
#include <vector>

#include <fmt/format.h>

#include "robosolve/core/names.hpp"
#include "robosolve/core/pairs.hpp"
#include "robosolve/core/text.hpp"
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

// A term or factor with its sign apart: "-" + text, or text.
struct Signed {
  bool negative = false;
  std::string text;
};

Signed signedText(const ex& e, unsigned level);

// The terms of a sum in a canonical order: by the text after the sign and the number in front (then by that
// number), so that equal sums print alike whatever order GiNaC stores them in (it orders by hash values
// that depend on the order symbols were made in and on the build).
std::vector<Signed> sumTerms(const GiNaC::add& s) {
  struct Keyed {
    Signed term;
    std::string body, magnitude;
  };
  std::vector<Keyed> terms;
  if (const ex& c = core::overallCoeffOf(s); !c.is_zero()) {
    std::string text;
    const numeric& n = GiNaC::ex_to<numeric>(c);
    const bool negative = n.is_real() && n.is_negative();
    if (n.is_real())
      printMagnitude(n, 0, text);
    else
      print(c, kAdd, text);  // (1+2*I), its own signs inside
    terms.push_back({{negative, text}, "", text});
  }
  for (const auto& p : core::pairsOf(s)) {
    const numeric& c = GiNaC::ex_to<numeric>(p.coeff);
    Signed rest = signedText(p.rest, kAdd);
    std::string magnitude;
    if (!isUnit(c)) printMagnitude(c, kAdd, magnitude);
    Signed term{(c.csgn() == -1) != rest.negative, magnitude.empty() ? rest.text : magnitude + "*" + rest.text};
    terms.push_back({term, std::move(rest.text), std::move(magnitude)});
  }
  std::sort(terms.begin(), terms.end(), [](const Keyed& a, const Keyed& b) {
    if (a.body != b.body) return core::naturalLess(a.body, b.body);
    if (a.magnitude != b.magnitude) return core::naturalLess(a.magnitude, b.magnitude);
    return a.term.negative < b.term.negative;
  });
  std::vector<Signed> out;
  out.reserve(terms.size());
  for (auto& t : terms) out.push_back(std::move(t.term));
  return out;
}

// t1+t2-t3, every sign flipped when asked (a sum factor is printed with a positive first term).
std::string joinedSum(const std::vector<Signed>& terms, bool flip) {
  std::string out;
  for (const auto& t : terms) {
    if (t.negative != flip)
      out += '-';
    else if (!out.empty())
      out += '+';
    out += t.text;
  }
  return out;
}

void printAdd(const GiNaC::add& s, unsigned level, std::string& out) {
  if (kAdd <= level) out += '(';
  out += joinedSum(sumTerms(s), false);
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

// (a+b)**k for an integer k, its base written with a positive first term: (-a+b)**2 = (a-b)**2 and
// (-a+b)**3 = -(a-b)**3 (GiNaC keeps either sign, by its term order).
bool isSumToInteger(const ex& basis, const ex& exponent) {
  return GiNaC::is_exactly_a<GiNaC::add>(basis) && GiNaC::is_exactly_a<numeric>(exponent) &&
         GiNaC::ex_to<numeric>(exponent).is_integer();
}

Signed sumToInteger(const GiNaC::add& basis, const numeric& exponent) {
  const std::vector<Signed> terms = sumTerms(basis);
  const bool flip = !terms.empty() && terms.front().negative;
  Signed s{flip && exponent.is_odd(), "(" + joinedSum(terms, flip) + ")"};
  if (!exponent.is_equal(one())) {
    s.text += "**";
    print(exponent, kPower, s.text);
  }
  return s;
}

// A product: the number in front, then the factors in the order of their texts; the sign apart.
Signed productText(const GiNaC::mul& s) {
  const numeric& c = GiNaC::ex_to<numeric>(core::overallCoeffOf(s));
  Signed out{c.csgn() == -1, ""};
  std::vector<std::string> factors;
  for (const auto& p : core::pairsOf(s)) {
    std::string f;
    const numeric& k = GiNaC::ex_to<numeric>(p.coeff);
    if (isSumToInteger(p.rest, k)) {
      Signed b = sumToInteger(GiNaC::ex_to<GiNaC::add>(p.rest), k);
      out.negative = out.negative != b.negative;
      f = std::move(b.text);
    } else if (k.is_equal(one())) {
      print(p.rest, kMul, f);
    } else {
      printPower(p.rest, p.coeff, kMul, f);
    }
    factors.push_back(std::move(f));
  }
  // names and functions first, then the parenthesized sums
  std::sort(factors.begin(), factors.end(), [](const std::string& a, const std::string& b) {
    const bool sa = a.front() == '(', sb = b.front() == '(';
    return sa != sb ? sb : core::naturalLess(a, b);
  });
  if (!isUnit(c)) {
    printMagnitude(c, kMul, out.text);
    out.text += '*';
  }
  for (size_t i = 0; i < factors.size(); ++i) {
    if (i) out.text += '*';
    out.text += factors[i];
  }
  return out;
}

Signed signedText(const ex& e, unsigned level) {
  if (GiNaC::is_exactly_a<GiNaC::mul>(e)) return productText(GiNaC::ex_to<GiNaC::mul>(e));
  if (GiNaC::is_exactly_a<GiNaC::power>(e) && isSumToInteger(e.op(0), e.op(1)))
    return sumToInteger(GiNaC::ex_to<GiNaC::add>(e.op(0)), GiNaC::ex_to<numeric>(e.op(1)));
  Signed s;
  print(e, level, s.text);
  return s;
}

void printMul(const GiNaC::mul& s, unsigned level, std::string& out) {
  if (kMul <= level) out += '(';
  const Signed p = productText(s);
  if (p.negative) out += '-';
  out += p.text;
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
  } else if (is_exactly_a<power>(e) && isSumToInteger(e.op(0), e.op(1))) {
    const Signed p = sumToInteger(ex_to<add>(e.op(0)), ex_to<numeric>(e.op(1)));
    const bool wrap = p.negative && kMul <= level;  // -(a-b)**3 is a product
    if (wrap) out += '(';
    if (p.negative) out += '-';
    out += p.text;
    if (wrap) out += ')';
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
