#pragma once
// A trigonometric polynomial or matrix at numbers by GiNaC substitution (not robosolve's compiled evaluator),
// for tests that check symbolic results at random points.
#include <Eigen/Core>
#include <catch2/catch.hpp>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig.hpp"

namespace robosolve::testing {

inline double evaluate(const core::TrigPoly& p, const core::Values& values, const Eigen::VectorXd& q,
                       const Eigen::VectorXd* qdot) {
  int n = static_cast<int>(q.size());
  GiNaC::exmap m = values.map;
  for (int i = 0; i < n; ++i) m[core::q(i)] = q[i];
  if (qdot)
    for (int i = 0; i < n; ++i) m[core::dq(i)] = (*qdot)[i];
  double v;
  REQUIRE(core::toDouble(p.toEx(core::qSymbols(n)).subs(m), v));
  return v;
}

inline Eigen::MatrixXd evaluate(const core::TrigMatrix& A, const core::Values& values, const Eigen::VectorXd& q,
                                const Eigen::VectorXd* qdot = nullptr) {
  Eigen::MatrixXd out(A.rows, A.cols);
  for (int i = 0; i < A.rows; ++i)
    for (int j = 0; j < A.cols; ++j) out(i, j) = evaluate(A(i, j), values, q, qdot);
  return out;
}

}  // namespace robosolve::testing
