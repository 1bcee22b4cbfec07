#pragma once
// Exam forms of the constrained model's results that canonical trigonometric form does not give:
//   - products kept as products: sum_i x_i y_i with sines and cosines as atoms, expanded and collected by
//     trigonometric monomial (F^T M F = (a3 s1^2 + (a1 - a3) s12^2 - 2 a2 s1 s12 c2) / s2^2), chosen when it
//     has fewer terms than the canonical (product-to-sum) form;
//   - a ratio num / det with the determinant left as a factor.
#include <vector>

#include "robosolve/core/present.hpp"
#include "robosolve/core/trig.hpp"

namespace robosolve::constrained {

/// e expanded with sin/cos as atoms, grouped by their monomials, each coefficient in exam form. `terms`
/// receives the number of groups.
core::ex productForm(const core::ex& e, const core::ExamForm& form, int* terms = nullptr);

/// The shorter of the canonical polynomial `p` (exam form) and `product` (an expression equal to it, in
/// product form); ties go to the canonical form.
core::ex shorterForm(const core::TrigPoly& p, const core::ex& product, const core::ExamForm& form,
                     const std::vector<core::symbol>& vars);

/// num / den, as the plain num when den is 1.
core::ex ratio(const core::ex& num, const core::ex& den);

/// num / den with their common monomial factor and integer content cancelled (sines and cosines count as
/// atoms: a factor s2 of every term goes too), both sides in product form.
core::ex cancelledRatio(const core::ex& num, const core::ex& den, const core::ExamForm& form);

}  // namespace robosolve::constrained
