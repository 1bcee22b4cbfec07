#pragma once
// Canonical trigonometric polynomials compiled to plain numbers once, for simulation loops and searches (no
// CAS call per evaluation; the evaluator of TrigPoly as core/compiled is of any expression):  p(q, qdot) = sum_k c_k prod_j q_j^e_kj prod_j qdot_j^r_kj {1 | cos | sin}(a_k . q),
// the powers of q_j for prismatic positions that live in the coefficients.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig.hpp"

namespace robosolve::core {

struct CompiledTerm {
  double c = 0;
  std::vector<std::pair<int, double>> angle;  // (j, a_j) with a_j != 0
  int wave = 0;                               // 0 constant, 1 cos, 2 sin
  std::vector<std::pair<int, int>> qPowers;   // (j, e_j): q_j^e_j
  std::vector<std::pair<int, int>> rates;     // (j, r_j): qdot_j^r_j
};

class CompiledPoly {
 public:
  double operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const;
  std::vector<CompiledTerm> terms;
};

struct CompiledMatrix {
  int rows = 0, cols = 0;
  std::vector<CompiledPoly> data;  // row-major
  Eigen::MatrixXd operator()(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) const;
  void evaluate(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::MatrixXd& out) const;
};

/// The polynomial with the values substituted; nullopt when a coefficient keeps a symbol other than the
/// joint variables q1..qn (a parameter without a value: its names are added to `missing` when given).
std::optional<CompiledPoly> compile(const core::TrigPoly& p, const core::Values& values,
                                    std::vector<std::string>* missing = nullptr);
std::optional<CompiledMatrix> compile(const core::TrigMatrix& m, const core::Values& values);
std::optional<CompiledMatrix> compileColumn(const std::vector<core::TrigPoly>& v, const core::Values& values);

}  // namespace robosolve::core
