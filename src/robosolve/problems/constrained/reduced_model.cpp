#include "robosolve/problems/constrained/reduced_model.hpp"

#include <stdexcept>

#include <fmt/format.h>

#include "robosolve/core/trig_algebra.hpp"

namespace robosolve::constrained {

TrigMatrix constraintJacobian(const std::vector<TrigPoly>& h, const std::vector<bool>& inCoefficients) {
  // a constraint linear in the angles (q1 + q2 + q3 - beta) has revolute q_j in its coefficients
  std::vector<bool> inConstraint = inCoefficients;
  for (std::size_t j = 0; j < inConstraint.size(); ++j)
    for (const auto& hi : h)
      for (const auto& [key, coeff] : hi.terms()) inConstraint[j] = inConstraint[j] || coeff.has(core::q(static_cast<int>(j)));
  return jacobian(h, inConstraint);
}

ConstrainedModel constrainedModel(const TrigMatrix& M, const std::vector<TrigPoly>& c, const std::vector<TrigPoly>& g,
                                  const std::vector<TrigPoly>& h, const TrigMatrix& D,
                                  const std::vector<bool>& inCoefficients) {
  ConstrainedModel m;
  m.n = M.rows;
  m.k = static_cast<int>(h.size());
  if (m.k < 1 || m.k >= m.n) throw std::invalid_argument("constrainedModel: 1 <= k < n constraints");
  if (D.rows != m.n - m.k || D.cols != m.n) throw std::invalid_argument("constrainedModel: D is not (n-k) x n");
  m.inCoefficients = inCoefficients;
  m.M = M;
  m.c = c;
  m.g = g;
  m.h = h;
  m.D = D;
  m.A = constraintJacobian(h, inCoefficients);
  m.Adot = timeDerivative(m.A, inCoefficients);
  m.Ddot = timeDerivative(D, inCoefficients);
  const TrigMatrix AD = stackRows(m.A, D);
  m.det = determinant(AD);
  m.adj = adjugate(AD);
  m.adjE = columns(m.adj, 0, m.k);
  m.adjF = columns(m.adj, m.k, m.n - m.k);
  m.v = timesRates(D);
  const auto adotq = timesRates(m.Adot), ddotq = timesRates(m.Ddot);
  m.drift = columnOf(multiply(m.adjE, columnMatrix(adotq)) + multiply(m.adjF, columnMatrix(ddotq)), 0);
  m.reducedNumerator = multiply(transpose(m.adjF), multiply(M, m.adjF));
  return m;
}

std::vector<core::symbol> indexedSymbols(const std::string& stem, int count) {
  std::vector<core::symbol> out;
  if (count == 1) return {core::sym(stem)};
  for (int i = 0; i < count; ++i) out.push_back(core::sym(fmt::format("{}{}", stem, i + 1)));
  return out;
}

std::vector<core::symbol> pseudoAccelerationSymbols(int count) { return indexedSymbols("vdot_d", count); }

std::vector<TrigPoly> scaledDesiredAcceleration(const ConstrainedModel& m, const std::vector<core::ex>& vdot) {
  std::vector<TrigPoly> a;
  for (const auto& e : vdot) a.push_back(TrigPoly::constant(m.n, e));
  return scaledDesiredAcceleration(m, a);
}

std::vector<TrigPoly> scaledDesiredAcceleration(const ConstrainedModel& m, const std::vector<TrigPoly>& a) {
  std::vector<TrigPoly> out;
  for (int i = 0; i < m.n; ++i) {
    TrigPoly::Builder b(m.n);
    for (int j = 0; j < m.n - m.k; ++j) b.add(m.adjF(i, j) * a[static_cast<std::size_t>(j)]);
    b.add(m.drift[i], -1);
    out.push_back(b.build());
  }
  return out;
}

ControlLaw controlLaw(const ConstrainedModel& m, const std::vector<core::ex>& vdot, const std::vector<core::ex>& lambda) {
  std::vector<TrigPoly> a;
  for (const auto& e : vdot) a.push_back(TrigPoly::constant(m.n, e));
  return controlLaw(m, a, lambda);
}

ControlLaw controlLaw(const ConstrainedModel& m, const std::vector<TrigPoly>& a, const std::vector<core::ex>& lambda) {
  ControlLaw law;
  law.inertial = columnOf(multiply(m.M, columnMatrix(scaledDesiredAcceleration(m, a))), 0);
  for (int i = 0; i < m.n; ++i) {
    TrigPoly::Builder b(m.n);
    b.add(m.c[i]);
    b.add(m.g[i]);
    for (int r = 0; r < m.k; ++r) b.add(m.A(r, i), -lambda[r]);
    law.rest.push_back(b.build());
  }
  return law;
}

}  // namespace robosolve::constrained
