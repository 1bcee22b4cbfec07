#include "robosolve/core/compiled_trig.hpp"

#include <algorithm>
#include <cmath>

namespace robosolve::core {

namespace {

// One term of an expanded coefficient: a number times powers of joint variables q_j.
bool addMonomial(const core::ex& term, const CompiledTerm& base, int n, std::vector<CompiledTerm>& out,
                 std::vector<std::string>* missing) {
  CompiledTerm t = base;
  core::ex rest = 1;
  auto factor = [&](const core::ex& f) {
    core::ex b = GiNaC::is_a<GiNaC::power>(f) ? f.op(0) : f;
    for (int j = 0; j < n; ++j)
      if (b.is_equal(core::q(j))) {
        core::ex e = GiNaC::is_a<GiNaC::power>(f) ? f.op(1) : core::ex(1);
        if (!e.info(GiNaC::info_flags::posint)) return false;
        t.qPowers.emplace_back(j, GiNaC::ex_to<GiNaC::numeric>(e).to_int());
        return true;
      }
    rest *= f;
    return true;
  };
  if (GiNaC::is_a<GiNaC::mul>(term)) {
    for (size_t i = 0; i < term.nops(); ++i)
      if (!factor(term.op(i))) return false;
  } else if (!factor(term)) {
    return false;
  }
  double x;
  if (!core::toDouble(rest, x)) {
    if (missing)
      for (const auto& s : core::freeSymbols(rest))
        if (std::find(missing->begin(), missing->end(), s.get_name()) == missing->end()) missing->push_back(s.get_name());
    return false;
  }
  t.c = base.c * x;
  out.push_back(std::move(t));
  return true;
}

}  // namespace

std::optional<CompiledPoly> compile(const core::TrigPoly& p, const core::Values& values, std::vector<std::string>* missing) {
  const int n = p.angles();
  CompiledPoly out;
  bool failed = false;  // with `missing`: go on, to name every symbol without a value
  for (const auto& [k, c] : p.terms()) {
    CompiledTerm base;
    base.c = 1;
    for (int j = 0; j < static_cast<int>(k.angle.size()); ++j)
      if (k.angle[j] != 0) base.angle.emplace_back(j, k.angle[j]);
    base.wave = k.isConstant() ? 0 : (k.wave == core::Wave::Cos ? 1 : 2);
    for (int j = 0; j < static_cast<int>(k.rates.size()); ++j)
      if (k.rates[j]) base.rates.emplace_back(j, k.rates[j]);
    core::ex coeff = values.subs(c).expand();
    bool ok = true;
    if (GiNaC::is_a<GiNaC::add>(coeff)) {
      for (size_t i = 0; i < coeff.nops(); ++i) ok = addMonomial(coeff.op(i), base, n, out.terms, missing) && ok;
    } else {
      ok = addMonomial(coeff, base, n, out.terms, missing);
    }
    if (!ok && !missing) return std::nullopt;
    failed = failed || !ok;
  }
  if (failed) return std::nullopt;
  return out;
}

double CompiledPoly::operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const {
  double sum = 0;
  for (const CompiledTerm& t : terms) {
    double v = t.c;
    for (const auto& [j, e] : t.qPowers) v *= std::pow(q[j], e);
    for (const auto& [j, r] : t.rates) v *= r == 1 ? qdot[j] : std::pow(qdot[j], r);
    if (t.wave) {
      double arg = 0;
      for (const auto& [j, a] : t.angle) arg += a * q[j];
      v *= t.wave == 1 ? std::cos(arg) : std::sin(arg);
    }
    sum += v;
  }
  return sum;
}

std::optional<CompiledMatrix> compile(const core::TrigMatrix& m, const core::Values& values) {
  CompiledMatrix out;
  out.rows = m.rows;
  out.cols = m.cols;
  for (const auto& p : m.data) {
    auto c = compile(p, values);
    if (!c) return std::nullopt;
    out.data.push_back(std::move(*c));
  }
  return out;
}

std::optional<CompiledMatrix> compileColumn(const std::vector<core::TrigPoly>& v, const core::Values& values) {
  core::TrigMatrix m;
  m.rows = static_cast<int>(v.size());
  m.cols = 1;
  m.data = v;
  return compile(m, values);
}

void CompiledMatrix::evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::MatrixXd& out) const {
  out.resize(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) out(i, j) = data[static_cast<size_t>(i) * cols + j](q, qdot);
}

Eigen::MatrixXd CompiledMatrix::operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const {
  Eigen::MatrixXd out;
  evaluate(q, qdot, out);
  return out;
}

}  // namespace robosolve::core
