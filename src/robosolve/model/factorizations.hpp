#pragma once
// Factorizations of the velocity terms c(q, qdot) = S(q, qdot) qdot of any inertia matrix M(q). S is not
// unique (S + N with N qdot = 0 factors c as well); exams ask for more than one and whether Mdot - 2S is
// skew-symmetric, which holds exactly when S + S^T = Mdot.
//   Christoffel:   S_ij = sum_k Gamma_ijk qdot_k,  Gamma_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)
//   gradient:      S = Mdot - 1/2 (d(M qdot)/dq)^T, from c = Mdot qdot - 1/2 (d(qdot^T M qdot)/dq)^T
//   ordered pairs: S_ij = Gamma_ijj qdot_j + sum_{k > j} 2 Gamma_ijk qdot_k (each product qdot_j qdot_k once)
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"

namespace robosolve::model {

struct CoriolisFactorization {
  std::string name;     // "christoffel", "gradient", "ordered_pairs"
  std::string formula;  // the rule, in the notation above
  core::TrigMatrix S;
  core::TrigMatrix N;   // Mdot - 2S
  bool skew = false;    // N^T = -N
};

/// The three factorizations above, Christoffel first. `inCoefficients[j]`: q_j may appear in coefficients.
std::vector<CoriolisFactorization> coriolisFactorizations(const core::TrigMatrix& M, const std::vector<bool>& inCoefficients);

}  // namespace robosolve::model
