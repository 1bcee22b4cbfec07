#pragma once
// The regressor's report: tau, Y and a in exam notation, the checks (Y a - tau = 0 symbolically, the
// rank of Y stacked at random states), numbers at the case's state, the motion, and the derivation.
#include <vector>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/regressor/parametrization.hpp"
#include "robosolve/problems/regressor/regressor.hpp"

namespace robosolve::regressor {

/// What the solver derived for one case.
struct Derived {
  core::TrigMatrix M;
  std::vector<bool> prismatic;
  model::DynamicTerms terms;
  std::vector<TrigPoly> tau;
  std::vector<core::symbol> known;  // the known symbols that appear in tau
  std::vector<Unknown> unknowns;
  Parametrization p;
};

/// tau of the case and its reduction (what solveRegressor reports).
Derived deriveRegressor(const RegressorCase& c);

io::Report regressorReport(const RegressorCase& c, const Derived& d, const RegressorOptions& opt);

}  // namespace robosolve::regressor
