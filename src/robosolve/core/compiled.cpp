#include "robosolve/core/compiled.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

namespace robosolve::core {


CompiledExpr::CompiledExpr(const ex& e, const std::vector<symbol>& vars) {
  emit(e, vars);
  int top = 0;
  for (const Instr& in : code_) {
    if (in.op == Op::Const || in.op == Op::Var) ++top;
    else if (in.op == Op::Add || in.op == Op::Mul) top -= in.arg - 1;
    else if (in.op == Op::Pow || in.op == Op::Atan2 || in.op == Op::Max) --top;
    depth_ = std::max(depth_, top);
  }
}

void CompiledExpr::emit(const ex& e, const std::vector<symbol>& vars) {
  if (freeSymbols(e).empty()) {
    double v;
    if (!toDouble(e, v)) {  // 4.9e308: no double holds it (a refusal of its own, not a missing value)
      const std::string why = numberProblem(e);
      throw std::range_error("a number in it is no finite double: " + (why.empty() ? toString(e) : why));
    }
    code_.push_back({Op::Const, 0, v});
    return;
  }
  if (GiNaC::is_a<GiNaC::symbol>(e)) {
    for (size_t k = 0; k < vars.size(); ++k)
      if (e.is_equal(vars[k])) {
        code_.push_back({Op::Var, static_cast<int>(k), 0});
        return;
      }
    throw std::domain_error("the symbol " + toString(e) + " has no value");
  }
  if (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e)) {
    for (size_t k = 0; k < e.nops(); ++k) emit(e.op(k), vars);
    code_.push_back({GiNaC::is_a<GiNaC::add>(e) ? Op::Add : Op::Mul, static_cast<int>(e.nops()), 0});
    return;
  }
  if (GiNaC::is_a<GiNaC::power>(e)) {
    emit(e.op(0), vars);
    const ex& p = e.op(1);
    if (GiNaC::is_a<GiNaC::numeric>(p) && GiNaC::ex_to<GiNaC::numeric>(p).is_integer() &&
        std::abs(GiNaC::ex_to<GiNaC::numeric>(p).to_double()) < 64) {
      code_.push_back({Op::PowInt, GiNaC::ex_to<GiNaC::numeric>(p).to_int(), 0});
      return;
    }
    emit(p, vars);
    code_.push_back({Op::Pow, 0, 0});
    return;
  }
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 2 && GiNaC::ex_to<GiNaC::function>(e).get_name() == "atan2") {
    emit(e.op(0), vars);
    emit(e.op(1), vars);
    code_.push_back({Op::Atan2, 0, 0});
    return;
  }
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 2 && GiNaC::ex_to<GiNaC::function>(e).get_name() == "Max") {
    emit(e.op(0), vars);
    emit(e.op(1), vars);
    code_.push_back({Op::Max, 0, 0});
    return;
  }
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
    // the variables are real: GiNaC writes these in derivatives of abs and in powers of abs
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    if (name == "conjugate" || name == "real_part") {
      emit(e.op(0), vars);
      return;
    }
    if (name == "imag_part") {
      code_.push_back({Op::Const, 0, 0.0});
      return;
    }
  }
  if (GiNaC::is_a<GiNaC::function>(e) && e.nops() == 1) {
    static const std::vector<std::pair<std::string, Op>> table = {
        {"sin", Op::Sin},     {"cos", Op::Cos},     {"tan", Op::Tan},     {"exp", Op::Exp},   {"log", Op::Log},
        {"asin", Op::Asin},   {"acos", Op::Acos},   {"atan", Op::Atan},   {"sinh", Op::Sinh}, {"cosh", Op::Cosh},
        {"tanh", Op::Tanh},   {"asinh", Op::Asinh}, {"acosh", Op::Acosh}, {"atanh", Op::Atanh},
        {"abs", Op::Abs},     {"sign", Op::Sign}};
    const std::string name = GiNaC::ex_to<GiNaC::function>(e).get_name();
    for (const auto& [n, op] : table)
      if (n == name) {
        emit(e.op(0), vars);
        code_.push_back({op, 0, 0});
        return;
      }
  }
  throw std::domain_error("cannot evaluate numerically: " + toString(e));
}

double CompiledExpr::operator()(const double* x) const {
  double stackBuf[64] = {};
  std::vector<double> heap;
  double* st = stackBuf;
  if (depth_ > 64) {
    heap.resize(depth_);
    st = heap.data();
  }
  int top = 0;
  for (const Instr& in : code_) {
    switch (in.op) {
      case Op::Const: st[top++] = in.value; break;
      case Op::Var: st[top++] = x[in.arg]; break;
      case Op::Add: {
        double s = 0;
        for (int k = 0; k < in.arg; ++k) s += st[--top];
        st[top++] = s;
        break;
      }
      case Op::Mul: {
        double p = 1;
        for (int k = 0; k < in.arg; ++k) p *= st[--top];
        st[top++] = p;
        break;
      }
      case Op::PowInt: {
        double b = st[top - 1], r = 1;
        int n = in.arg < 0 ? -in.arg : in.arg;
        for (int k = 0; k < n; ++k) r *= b;
        st[top - 1] = in.arg < 0 ? 1.0 / r : r;
        break;
      }
      case Op::Pow: {
        double p = st[--top];
        st[top - 1] = std::pow(st[top - 1], p);
        break;
      }
      case Op::Atan2: {
        double x = st[--top];
        st[top - 1] = std::atan2(st[top - 1], x);
        break;
      }
      case Op::Max: {  // NaN propagates, as everywhere else
        double b = st[--top], a = st[top - 1];
        st[top - 1] = std::isnan(a) || std::isnan(b) ? std::nan("") : std::max(a, b);
        break;
      }
      case Op::Sin: st[top - 1] = std::sin(st[top - 1]); break;
      case Op::Cos: st[top - 1] = std::cos(st[top - 1]); break;
      case Op::Tan: st[top - 1] = std::tan(st[top - 1]); break;
      case Op::Exp: st[top - 1] = std::exp(st[top - 1]); break;
      case Op::Log: st[top - 1] = std::log(st[top - 1]); break;
      case Op::Asin: st[top - 1] = std::asin(st[top - 1]); break;
      case Op::Acos: st[top - 1] = std::acos(st[top - 1]); break;
      case Op::Atan: st[top - 1] = std::atan(st[top - 1]); break;
      case Op::Sinh: st[top - 1] = std::sinh(st[top - 1]); break;
      case Op::Cosh: st[top - 1] = std::cosh(st[top - 1]); break;
      case Op::Tanh: st[top - 1] = std::tanh(st[top - 1]); break;
      case Op::Asinh: st[top - 1] = std::asinh(st[top - 1]); break;
      case Op::Acosh: st[top - 1] = std::acosh(st[top - 1]); break;
      case Op::Atanh: st[top - 1] = std::atanh(st[top - 1]); break;
      case Op::Abs: st[top - 1] = std::fabs(st[top - 1]); break;
      case Op::Sign: {
        const double v = st[top - 1];
        st[top - 1] = std::isnan(v) ? v : static_cast<double>((v > 0) - (v < 0));
        break;
      }
    }
  }
  return st[0];
}

}  // namespace robosolve::core
