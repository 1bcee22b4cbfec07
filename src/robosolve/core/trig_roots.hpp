#pragma once
// Every zero of a system of trigonometric polynomials with numeric coefficients in a box, certified: interval
// branch and bound with the Krawczyk operator. On a box X with midpoint y, Y ~ F'(y)^-1 (a point matrix),
//
//   K(X) = y - Y F(y) + (I - Y F'(X)) (X - y)     (F(y), F'(X) interval enclosures),
//
// every zero of F in X lies in K(X) (mean value theorem); K(X) in the interior of X proves exactly one zero in X,
// K(X) disjoint from X (or 0 outside F(X)) proves none. Other boxes are bisected. Each zero found is then refined
// by Newton's method inside its box. Boxes still undecided at the smallest width (a multiple zero, a zero on a
// curve) are returned as such: never a zero guessed, never one missed.
//
// An overdetermined system (more equations than variables) is verified on the square subsystem best conditioned
// at the box's midpoint; the other equations exclude boxes and must vanish at the zero found.
//
// The enclosures use floating point with every term widened by a relative 1e-13: enough for the few dozen
// operations a term takes (no directed rounding).
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/compiled_trig.hpp"

namespace robosolve::core {

struct RootSearchOptions {
  long maxBoxes = 200000;     // boxes examined (then `complete` is false)
  double minWidth = 1e-10;    // a box narrower than this in every variable is left undecided
};

struct RootSearchResult {
  std::vector<Eigen::VectorXd> roots;      // the zeros, one per certified box (full n-vectors; other entries as given)
  std::vector<Eigen::VectorXd> undecided;  // midpoints of the boxes left undecided (clustered)
  long boxes = 0;
  bool complete = true;                    // false: the box budget ran out (the remaining boxes are undecided)
};

/// A zero on the face of the box may be found in none of its boxes' interiors: give the caller's ranges with a margin
/// (a period as [-pi + s, pi + s] for a small s, limits widened a little) and keep the zeros within the true ranges.
/// The zeros of every f_i (each in the joint variables q1..qn) over q_v in [lo_v, hi_v] for the variables `vars`
/// (indices into q), the other entries of q held at `base`. Needs f.size() >= vars.size() >= 1.
RootSearchResult isolateRoots(const std::vector<CompiledPoly>& f, const std::vector<int>& vars, const Eigen::VectorXd& base,
                              const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const RootSearchOptions& opt = {});

}  // namespace robosolve::core
