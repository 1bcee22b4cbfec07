#pragma once
// One input of the expression fuzzer (fuzz/expression_fuzzer.cpp), as the fuzzer and the test suite
// (tests/fuzz/expression_corpus_test.cpp) run it. The first byte chooses what the rest is:
//  - even: an expression's text, read as a case field is (InputError is the expected answer to bad text; a crash,
//    a hang, a sanitizer report or another exception is a finding);
//  - odd: the choices of a random expression tree. The tree is printed with the fewest parentheses the grammar
//    allows and read back; it must equal the tree built with GiNaC's operators (the tree evaluator), or be refused
//    for what the tree itself is (0^0, a division by zero, a number too large, not real). A disagreement is a
//    finding: ExpressionDisagreement.
#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/reader.hpp"

namespace robosolve::fuzz {

using core::ex;

struct Tree {
  std::string text;
  ex value;
  int precedence;  // 1 sum, 2 term, 3 unary, 4 power, 5 atom
};

class Choices {
 public:
  Choices(const uint8_t* data, size_t size) : data_(data), size_(size) {}
  unsigned next(unsigned n) { return pos_ < size_ ? data_[pos_++] % n : 0; }
  bool empty() const { return pos_ >= size_; }

 private:
  const uint8_t* data_;
  size_t size_, pos_ = 0;
};

// A power the tree evaluator cannot compute (an exact number of more than 10,000 digits): its text must be refused.
struct HugePower {
  std::string text;
};

inline std::string wrap(const Tree& t, int atLeast) { return t.precedence >= atLeast ? t.text : "(" + t.text + ")"; }

inline Tree make(Choices& c, int depth) {
  const unsigned k = depth <= 0 || c.empty() ? c.next(3) : c.next(10);
  switch (k) {
    case 0: {
      const int n = static_cast<int>(c.next(30));
      return {std::to_string(n), ex(n), 5};
    }
    case 1: {
      const int n = static_cast<int>(c.next(100));
      return {std::to_string(n / 10) + "." + std::to_string(n % 10), GiNaC::numeric(n, 10), 5};
    }
    case 2: {
      static const char* names[] = {"a", "b", "I", "beta", "m1", "q1"};
      const char* n = names[c.next(6)];
      return {n, robosolve::core::sym(n), 5};
    }
    case 3: case 4: case 5: case 6: {
      static const char* ops[] = {"+", "-", "*", "/"};
      const std::string op = ops[k - 3];
      const int p = k <= 4 ? 1 : 2;
      const Tree l = make(c, depth - 1), r = make(c, depth - 1);
      const ex v = op == "+" ? l.value + r.value : op == "-" ? l.value - r.value : op == "*" ? l.value * r.value
                                                                               : l.value / r.value;
      return {wrap(l, p) + op + wrap(r, p + 1), v, p};
    }
    case 7: {
      const Tree x = make(c, depth - 1);
      const bool minus = c.next(2);
      return {(minus ? "-" : "+") + wrap(x, 3), minus ? -x.value : x.value, 3};
    }
    case 8: {  // a right-associative chain: b ^ (signed exponent), the exponent itself a power or an atom
      const Tree b = make(c, depth - 1), e = make(c, depth - 1);
      const bool minus = c.next(2);
      const std::string op = c.next(2) ? "^" : "**";
      const std::string text = wrap(b, 5) + op + (minus ? "-" : "") + wrap(e, 4);
      const ex exponent = minus ? -e.value : e.value;
      // what the reader refuses, as it decides it (GiNaC might not finish it): a constant's power too large to
      // compute exactly, a symbolic base's exponent beyond 64
      const bool constant = core::freeSymbols(b.value).empty();
      if (constant ? !core::powerSizeProblem(b.value, exponent).empty()
                   : GiNaC::is_exactly_a<GiNaC::numeric>(exponent) &&
                         GiNaC::abs(GiNaC::ex_to<GiNaC::numeric>(exponent)) > 64)
        throw HugePower{text};
      return {text, GiNaC::pow(b.value, exponent), 4};
    }
    default: {
      static const char* fs[] = {"sin", "cos", "exp", "sqrt", "atan", "abs"};
      const unsigned f = c.next(6);
      const Tree x = make(c, depth - 1);
      // the reader refuses a function of a power GiNaC combined beyond the limit (abs of x^-841 takes seconds)
      if (core::hasLargeSymbolicPower(x.value)) throw HugePower{std::string(fs[f]) + "(" + x.text + ")"};
      const ex v = f == 0 ? GiNaC::sin(x.value) : f == 1 ? GiNaC::cos(x.value) : f == 2 ? GiNaC::exp(x.value)
                 : f == 3 ? GiNaC::sqrt(x.value) : f == 4 ? GiNaC::atan(x.value) : GiNaC::abs(x.value);
      return {std::string(fs[f]) + "(" + x.text + ")", v, 5};
    }
  }
}

inline bool refusedForWhatItIs(const std::string& message) {
  for (const char* k : {"0^0", "division by zero", "too large", "exponents larger", "not a real", "terms",
                        "not defined", "too long", "nested too deeply", "too many signs"})
    if (message.find(k) != std::string::npos) return true;
  return false;
}


/// The reader and the tree disagree (or the reader refused a tree for a reason the tree does not have).
struct ExpressionDisagreement : std::logic_error {
  using std::logic_error::logic_error;
};

/// Runs one input; throws ExpressionDisagreement on a finding, lets anything but robosolve::Error escape.
inline void replayExpression(const uint8_t* data, size_t size) {
  if (size == 0) return;
  if (data[0] % 2 == 0) {
    try {
      const ex e = core::parseExpression(std::string(reinterpret_cast<const char*>(data + 1), size - 1), "x");
      (void)core::numberProblem(e);
    } catch (const Error&) {
    }
    return;
  }
  Choices choices(data + 1, size - 1);
  Tree t;
  try {
    t = make(choices, 5);
  } catch (const HugePower& huge) {
    try {
      (void)core::parseExpression(huge.text, "x");
    } catch (const InputError& e) {
      if (refusedForWhatItIs(e.message())) return;
      throw ExpressionDisagreement("refused " + huge.text + ": " + e.message());
    }
    throw ExpressionDisagreement("read " + huge.text + ", a power of more than 10,000 digits");
  } catch (const std::exception&) {
    return;  // the tree itself cannot be built (1/0, 0^-1): nothing to compare
  }
  try {
    const ex read = core::parseExpression(t.text, "x");
    if (!(read - t.value).is_zero()) throw ExpressionDisagreement("read " + t.text + " otherwise than the tree");
  } catch (const InputError& e) {
    if (!refusedForWhatItIs(e.message()))
      throw ExpressionDisagreement("refused " + t.text + ": " + e.message());
  }
}

}  // namespace robosolve::fuzz
