#pragma once
// The symbolic alpha >= max_q ||dg/dq||_2 from the structure of U(q) and dg/dq.
//
// A planar chain's potential is U = sum_t (c_t cos theta_t + s_t sin theta_t) + (terms linear in prismatic
// positions), theta_t = a_t . q over the distinct link angles. When no c_t, s_t contains a prismatic position,
//   dg/dq = -sum_t a_t a_t^T R_t w_t(q),  R_t = sqrt(c_t^2 + s_t^2) >= 0,  w_t = sin(theta_t + phi_t) in [-1, 1],
// and when the a_t are linearly independent the w_t take every value of [-1, 1]^K together. Then
//   max_q ||dg/dq|| = lambda_max(C),  C = sum_t R_t a_t a_t^T
// (for x a unit vector, |x^T (sum w_t R_t a_t a_t^T) x| <= sum |w_t| R_t (a_t . x)^2 <= x^T C x, with
// equality at w = (1, ..., 1) and x the top eigenvector). lambda_max(C) is written in closed form when C has
// one angle (R |a|^2) or two joints in its support (the 2 x 2 formula): alpha_kind "exact". Otherwise the
// closed form given is ||C||_F >= lambda_max(C) ("bound"). Without that structure (dependent angles, or a
// prismatic position in dg/dq with limits) the bound is sqrt(sum_ij (sum_k |c_ijk|)^2) over the terms
// c_ijk {cos|sin}(...) of each entry, |q_p| <= max(|lo_p|, |hi_p|). A prismatic position in dg/dq without
// limits: "unbounded". Signs of symbolic coefficients are decided assuming every parameter is nonnegative.
#include <array>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig.hpp"

namespace robosolve::pdgain {

using core::ex;

enum class AlphaKind { Exact, Bound, Unbounded };
const char* alphaKindName(AlphaKind k);  // "exact" | "bound" | "unbounded"

struct SymbolicAlpha {
  AlphaKind kind = AlphaKind::Exact;
  ex value = 0;                         // alpha (exact) or an upper bound of it (bound); 0 when unbounded
  std::string method;                   // how it was obtained, for the report
  std::vector<bool> support;            // row and column i of dg/dq do not vanish identically
  std::vector<int> prismaticInH;        // joints (0-based) whose position enters dg/dq
  std::optional<std::vector<ex>> at;    // a maximising q (exact case, when it can be written)
  std::optional<std::vector<ex>> C;     // alpha = lambda_max(C) (row-major n x n) in the structured case
  bool assumesNonnegative = false;      // a sign was decided assuming nonnegative parameters
  bool numericOnly = false;             // no symbolic alpha (a DH robot): value, C and at are unset
};

/// `limits`: joint (0-based) -> [lo, hi] for prismatic joints. `groupBy`: symbols to collect results on.
/// `values` (optional): a symbol with a numeric value has the sign of its value in the sign decisions.
SymbolicAlpha symbolicAlpha(const core::TrigPoly& U, const core::TrigMatrix& H, const std::vector<bool>& inCoefficients,
                            const std::map<int, std::array<ex, 2>>& limits, const GiNaC::lst& groupBy,
                            const core::Values* values = nullptr);

/// +1 / -1 when e is positive / negative for every nonnegative value of its symbols (each term of the
/// expanded form has a numeric factor of that sign and otherwise nonnegative factors), 0 when unknown.
/// A symbol with a numeric value in `values` counts with the sign of that value.
int definiteSign(const ex& e, const core::Values* values = nullptr);
/// |e| assuming nonnegative symbols: e or -e when definiteSign decides, abs(e) otherwise.
ex absNonneg(const ex& e, bool* decided = nullptr, const core::Values* values = nullptr);
/// sqrt(e) with square factors taken out (assuming nonnegative symbols): sqrt(g0^2 m^2 (a^2 + b^2)) = g0 m sqrt(a^2 + b^2).
ex sqrtNonneg(const ex& e, const core::Values* values = nullptr);

}  // namespace robosolve::pdgain
