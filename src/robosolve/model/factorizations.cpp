#include "robosolve/model/factorizations.hpp"

#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/model/dynamics.hpp"

namespace robosolve::model {

using core::TrigMatrix;
using core::TrigPoly;

namespace {

// S_ij = sum_k w(j, k) Gamma_ijk qdot_k from the derivatives dM[k] = dM/dq_k.
template <class Weight>
TrigMatrix christoffelSum(const std::vector<TrigMatrix>& dM, int n, Weight weight) {
  const GiNaC::numeric half(1, 2);
  TrigMatrix S(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      TrigPoly::Builder b(n);
      for (int k = 0; k < n; ++k) {
        const int w = weight(j, k);
        if (w == 0) continue;
        const TrigPoly gamma = (dM[k](i, j) + dM[j](i, k) - dM[i](j, k)).scaled(half * w);
        b.addTimesRate(gamma, k);
      }
      S(i, j) = b.build();
    }
  return S;
}

CoriolisFactorization withSkewCheck(std::string name, std::string formula, TrigMatrix S, const TrigMatrix& Mdot) {
  TrigMatrix N = Mdot - core::scaled(S, 2);
  const bool skew = core::isZero(N + core::transpose(N));
  return {std::move(name), std::move(formula), std::move(S), std::move(N), skew};
}

}  // namespace

std::vector<CoriolisFactorization> coriolisFactorizations(const TrigMatrix& M, const std::vector<bool>& inCoefficients) {
  const int n = M.rows;
  std::vector<TrigMatrix> dM(n, TrigMatrix(n, n, n));  // dM/dq_k
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j) dM[k](i, j) = M(i, j).diff(k, core::q(k), inCoefficients[k]);
  const TrigMatrix Mdot = core::timeDerivative(M, inCoefficients);
  std::vector<CoriolisFactorization> out;
  out.push_back(withSkewCheck("christoffel", "S_ij = sum_k Gamma_ijk qdot_k",
                              coriolisTerms(M, inCoefficients).S, Mdot));
  const TrigMatrix dMqdot = core::jacobian(core::timesRates(M), inCoefficients);  // d(M qdot)/dq
  out.push_back(withSkewCheck("gradient", "S = Mdot - 1/2 (d(M qdot)/dq)^T",
                              Mdot - core::scaled(core::transpose(dMqdot), GiNaC::numeric(1, 2)), Mdot));
  out.push_back(withSkewCheck("ordered_pairs", "S_ij = Gamma_ijj qdot_j + 2 sum_k Gamma_ijk qdot_k over k > j",
                              christoffelSum(dM, n, [](int j, int k) { return k == j ? 1 : k > j ? 2 : 0; }), Mdot));
  return out;
}

}  // namespace robosolve::model
