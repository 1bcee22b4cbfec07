#pragma once
// A GiNaC expression compiled once into a flat postfix program over numbered variables, so that sampled
// searches and simulations (trajectory: 2000 instants per segment, Brent refinement) evaluate it without the CAS.
// Supported: the reader's whole grammar - numbers and constants (evaluated once), + * ^, and sin cos tan exp
// log asin acos atan atan2 sinh cosh tanh asinh acosh atanh abs sign, and what GiNaC writes for real variables
// (conjugate(x) = real_part(x) = x, imag_part(x) = 0); anything else throws std::domain_error.
// Evaluation is IEEE double: outside a function's real domain the result is NaN (log(-1)), as std::log gives.
#include <string>
#include <vector>

#include "robosolve/core/expr.hpp"

namespace robosolve::core {

class CompiledExpr {
 public:
  CompiledExpr() = default;
  /// `vars[k]` is read from x[k] at evaluation. Throws std::domain_error on a free symbol not in vars,
  /// std::range_error on a number that no double holds (4.9e308).
  CompiledExpr(const ex& e, const std::vector<symbol>& vars);
  double operator()(const double* x) const;
  bool isConstant() const { return code_.size() == 1 && code_[0].op == Op::Const; }

 private:
  enum class Op : unsigned char {
    Const, Var, Add, Mul, Pow, PowInt, Atan2, Max,
    Sin, Cos, Tan, Exp, Log, Asin, Acos, Atan, Sinh, Cosh, Tanh, Asinh, Acosh, Atanh, Abs, Sign
  };
  struct Instr {
    Op op;
    int arg = 0;       // variable index, operand count or integer exponent
    double value = 0;  // constant
  };
  void emit(const ex& e, const std::vector<symbol>& vars);
  std::vector<Instr> code_;
  int depth_ = 0;
};

}  // namespace robosolve::core
