#pragma once
// The symbolic helpers of pdgain's alpha (structure.cpp) that symbolic_alpha.cpp builds on; private to the kind.
#include <map>
#include <vector>

#include <ginac/ginac.h>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/max.hpp"
#include "robosolve/core/trig.hpp"

namespace robosolve::pdgain {

using core::ex;

using core::Max;

/// e has a free symbol.
bool hasSymbols(const ex& e);
/// e collected on `groupBy` and factored for printing.
ex present(const ex& e, const GiNaC::lst& groupBy);
/// The rank of integer vectors (as doubles: small integers, exact enough).
int rankOf(const std::vector<core::AngleCoeffs>& rows, int n);
/// A constant angle wrapped into (-pi, pi].
ex wrapPi(const ex& angle);
/// sum over the terms of a polynomial coefficient of |term| with each prismatic |q_p| <= L_p.
ex absBound(const ex& c, const std::map<int, ex>& L, bool& assumed, const core::Values* values);
/// sqrt(sum of the squares of `entries`) written as |g| sqrt(sum_k c_k P_k^2).
ex frobenius(const std::vector<ex>& entries, const GiNaC::lst& groupBy, const core::Values* values);

}  // namespace robosolve::pdgain
