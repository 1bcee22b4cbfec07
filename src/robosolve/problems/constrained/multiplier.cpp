#include "robosolve/problems/constrained/multiplier.hpp"

#include <string>

#include "robosolve/core/trig_algebra.hpp"

namespace robosolve::constrained {

using core::ex;

std::vector<core::symbol> inputSymbols(int n) {
  std::vector<core::symbol> out;
  for (int i = 0; i < n; ++i) out.push_back(core::sym("u" + std::to_string(i + 1)));
  return out;
}

namespace {

// u - c - g as polynomials (u's entries are constants of the trigonometric form).
std::vector<TrigPoly> netForce(const ConstrainedModel& m, const std::vector<ex>& u) {
  std::vector<TrigPoly> out;
  for (int i = 0; i < m.n; ++i) out.push_back(TrigPoly::constant(m.n, u[i]) - m.c[i] - m.g[i]);
  return out;
}

}  // namespace

Multiplier constraintMultiplier(const ConstrainedModel& m, const std::vector<ex>& u) {
  const TrigMatrix adjM = core::adjugate(m.M);
  const TrigPoly detM = core::determinant(m.M);
  const TrigMatrix AadjM = core::multiply(m.A, adjM);
  const TrigMatrix W = core::multiply(AadjM, core::transpose(m.A));
  const std::vector<TrigPoly> force = core::columnOf(core::multiply(AadjM, core::columnMatrix(netForce(m, u))), 0);
  const std::vector<TrigPoly> drift = core::timesRates(m.Adot);  // A_dot qdot
  std::vector<TrigPoly> r(m.k, TrigPoly(m.n));
  for (int i = 0; i < m.k; ++i) r[i] = force[i] + detM * drift[i];
  Multiplier out;
  out.denominator = core::determinant(W);
  const TrigMatrix adjW = core::adjugate(W);  // [1] when k = 1
  for (int i = 0; i < m.k; ++i) {
    TrigPoly::Builder b(m.n);
    for (int j = 0; j < m.k; ++j) b.add(adjW(i, j) * r[j], -1);
    out.numerator.push_back(b.build());
  }
  return out;
}

std::vector<TrigPoly> reducedDynamicsRhs(const ConstrainedModel& m, const std::vector<ex>& u) {
  const TrigMatrix adjFt = core::transpose(m.adjF);
  const auto applied = core::columnOf(core::multiply(adjFt, core::columnMatrix(netForce(m, u))), 0);
  const auto inertial = core::columnOf(core::multiply(adjFt, core::multiply(m.M, core::columnMatrix(m.drift))), 0);
  std::vector<TrigPoly> out;
  for (int i = 0; i < m.n - m.k; ++i) out.push_back(m.det * applied[i] + inertial[i]);
  return out;
}

}  // namespace robosolve::constrained
