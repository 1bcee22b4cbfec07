#pragma once
// A budget on the size of symbolic results, so that no case runs for minutes or takes gigabytes:
//  - estimatedTerms(e): the number of terms of e.expand(), estimated without expanding (sums add, products
//    multiply, (t terms)^k has at most C(t + k - 1, k) terms: the monomials of degree k in t unknowns);
//  - TermBudget: while one is alive, TrigPoly products, scalings and constants charge the terms they are
//    about to create (terms(a) * terms(b) for a product, before it is expanded); beyond the limit they
//    throw TermBudgetExceeded, so a blow-up stops within a fraction of a second of reaching the limit.
#include <stdexcept>
#include <string>

#include "robosolve/core/expr.hpp"

namespace robosolve::core {

/// Terms of expanded coefficients a case may create (all TrigPoly operations of one solve together), and
/// the largest expanded size of one input expression.
constexpr double kTermBudget = 200000;

/// Symbolic results (M, c, g, Jacobians as formulas) are built for chains of at most this many joints.
/// Longer chains whose parameters are all numbers get numeric results only (the Eigen path); longer
/// chains with symbolic parameters are an error naming robot.joints.
constexpr int kSymbolicJoints = 10;

/// The kinds whose model stays symbolic in q whatever the values (trajectory, regressor, constrained) take at
/// most this many joints: the term budget stops longer chains anyway, but 1,000 numeric joints reached 940 MB
/// before it did.
constexpr int kSymbolicModelJoints = 16;

/// Any case has at most this many joints: numeric results cost n^2 memory and up to n^3 time (a 3,500-joint
/// chain took 10 s and 1 GB; 1,000 take half a second and about 100 MB).
constexpr int kMaxJoints = 1000;

/// Number of terms of e.expand() (an upper estimate; 1 for atoms), saturating at 1e18. Function arguments
/// count too (expand expands them): the result is the largest of e's own estimate and its arguments'.
double estimatedTerms(const ex& e);

/// The budget was exceeded: `terms` is what the failing operation would have reached.
class TermBudgetExceeded : public std::runtime_error {
 public:
  TermBudgetExceeded(double terms, double limit);
  double terms, limit;
};

/// Scope of a budget (nested scopes: the innermost counts). Not thread-safe across threads sharing one
/// scope (each thread has its own current scope).
class TermBudget {
 public:
  explicit TermBudget(double limit = kTermBudget);
  ~TermBudget();
  TermBudget(const TermBudget&) = delete;
  TermBudget& operator=(const TermBudget&) = delete;
  double used() const { return used_; }
  double limit() const { return limit_; }
  /// Adds `terms` to the current scope's count (none: nothing); throws TermBudgetExceeded beyond its limit.
  static void charge(double terms);
  /// charge(estimatedTerms(a) * estimatedTerms(b)): the cost of expanding a * b.
  static void chargeProduct(const ex& a, const ex& b);

 private:
  double limit_, used_ = 0;
  TermBudget* outer_;
};

/// "1.2e+09" / "3400": a term count for messages.
std::string termCount(double terms);

}  // namespace robosolve::core
