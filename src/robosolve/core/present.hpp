#pragma once
// Exam-style presentation of canonical results: the form an examiner writes, not a different value.
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"

namespace robosolve::core {

/// An expanded polynomial with its common monomial factor taken out and the rest collected on
/// `groupBy` (in order):  l1*m2*dc2 + l1*l2*m3 + l1*l2*m4  ->  l1*(m2*dc2 + (m3 + m4)*l2).
ex presentPolynomial(const ex& poly, const GiNaC::lst& groupBy);

/// sum over trigonometric factors of presentPolynomial(coefficient) * cos/sin(angle . vars).
ex presentTrig(const TrigPoly& p, const std::vector<symbol>& vars, const GiNaC::lst& groupBy);

/// presentPolynomial / presentTrig for many results of one problem: each distinct coefficient is worked
/// out once (the entries of M, M_dh, c and S share most of theirs).
class ExamForm {
 public:
  explicit ExamForm(GiNaC::lst groupBy) : groupBy_(std::move(groupBy)) {}
  ex polynomial(const ex& poly) const;
  ex trig(const TrigPoly& p, const std::vector<symbol>& vars) const;
  const GiNaC::lst& groupBy() const { return groupBy_; }

 private:
  GiNaC::lst groupBy_;
  mutable std::map<ex, ex, GiNaC::ex_is_less> memo_;
};

/// Any expression in the joint variables brought to canonical trigonometric form, then presented;
/// expressions that are not trigonometric polynomials are returned normalized.
ex simplifyTrig(const ex& e, const std::vector<symbol>& vars, const GiNaC::lst& groupBy);

/// Every sum in e that is the square of a linear form, as that square: 2*dq1*dq2 + dq1^2 + dq2^2 ->
/// (dq1 + dq2)^2, -(dq1^2 + 4*dq1*dq2 + 4*dq2^2) -> -(dq1 + 2*dq2)^2 (sums of up to 10 terms of degree 2 with
/// rational coefficients; any other sum is left as it is).
ex squaresOfSums(const ex& e);

/// Every fraction in e with its numerator and denominator's common factor divided out, both read as
/// polynomials in the functions and roots they contain (s2 and sin(q1 + q2) are variables):
/// (vdot_d*s2 - vdot_d*s12)/(s2 - s12) -> vdot_d. A fraction is rewritten only when the result prints shorter
/// by `printed` (the printer's own text, so that the choice is the same in every run; ties go to the smaller
/// text); terms of more than a few hundred nodes and terms with floats are left as they are.
ex cancelFractions(const ex& e, const std::function<std::string(const ex&)>& printed);

}  // namespace robosolve::core
