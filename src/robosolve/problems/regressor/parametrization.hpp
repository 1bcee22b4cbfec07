#pragma once
// Linear parametrization tau = Y(q, qdot, qddot) a with a minimal set of dynamic coefficients a, by the
// base-parameter reduction of a model that is polynomial in its unknown parameters.
//
//   tau = sum_j C_j mu_j        mu_j: the monomials of the unknowns (I1, m1*dc1^2, m2, ...), C_j their columns
//   C_j = k_j N_j               k_j: the content of C_j in the known symbols (l1 in l1*(2 c2 ddq1 + ...))
//   N_j = sum_b R_bj N_b        for every column that is not a base column (b in B, chosen greedily in the
//                               order of the candidates), R_bj exact in the known symbols
//   Y = [N_b],  a_b = k_b mu_b + sum_j R_bj k_j mu_j
//
// Columns are compared as functions of the joint variables with the known symbols fixed: a column is a
// vector of coordinates over the independent functions dq^r cos/sin(a.q) x (monomial in ddq, dqr, ddqr,
// prismatic q, sign(dq)), each coordinate a polynomial in the known symbols. B is found numerically
// (rank-revealing QR of the coordinates at random values of the known symbols), each R_bj exactly
// (a small symbolic solve on the numerically found support, verified on every coordinate).
#include <map>
#include <random>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"

namespace robosolve::regressor {

using core::ex;
using core::symbol;
using core::TrigPoly;

/// An unknown parameter and where it sorts: its group (the link it belongs to; the payload and friction
/// after the links) and its position in the case (m, dc, dcy, I of each link in turn).
struct Unknown {
  symbol s;
  int group = 0;
  int order = 0;
  bool inertia = false;  // an inertia about the plane normal (I_i, I_p): preferred as a group's base
};

/// One monomial of unknowns that tau depends on.
struct Candidate {
  ex monomial;
  ex content = 1;                   // k_j
  std::vector<TrigPoly> column;     // N_j, one entry per joint
  int coefficient = -1;             // index of the first a_b it is merged into
  ex factor = 1;                    // R_bj k_j: its contribution to that a_b is factor * monomial
  std::vector<std::pair<int, ex>> contributions;  // every (b, R_bj k_j)
};

struct Parametrization {
  std::vector<Candidate> candidates;        // in the order of the greedy choice
  std::vector<int> base;                    // candidate index of each a_b
  std::vector<ex> a;                        // a_b
  std::vector<std::vector<TrigPoly>> Y;     // columns N_b (Y[b][i] = Y_ib)
  std::vector<symbol> parameters;           // the unknowns that appear in tau
  std::vector<TrigPoly> known;              // the part of tau free of unknowns (tau = Y a + known)
  int rank() const { return static_cast<int>(a.size()); }
};

/// Joint-side symbols: they stay in Y (accelerations, reference rates, prismatic positions, sign(dq)).
bool isJointSide(const ex& factor);

/// The reduction of tau (n entries, coefficients polynomial in `unknowns`). Throws std::domain_error
/// naming the symbol when tau is not polynomial in an unknown.
Parametrization parametrize(const std::vector<TrigPoly>& tau, const std::vector<Unknown>& unknowns);

/// sum_b Y_b a_b - tau, entry by entry, with every coefficient brought to normal form.
std::vector<TrigPoly> identityResidual(const Parametrization& p, const std::vector<TrigPoly>& tau);

/// Values of symbols for fast numeric evaluation (no CAS substitution).
using NumericPoint = std::map<ex, double, GiNaC::ex_is_less>;
/// e at the point (numbers, symbols, +, *, powers, cos, sin, sign; other functions through evalf).
/// A symbol without a value gets a random one in [0.6, 1.6] from `draw`, or throws std::domain_error
/// when `draw` is null.
double evaluate(const ex& e, NumericPoint& at, std::mt19937* draw = nullptr);
/// A trigonometric polynomial at the point (angles q_i, rates dq_i taken from it).
double evaluate(const TrigPoly& p, NumericPoint& at, std::mt19937* draw = nullptr);

/// Rank of Y stacked at `states` random points (q, dq, ddq, dqr, ddqr in [-2, 2], the other symbols of Y
/// in [0.6, 1.6]); rows and the relative threshold used are returned through the pointers.
int stackedRank(const Parametrization& p, int states, std::mt19937& rng, int* rows = nullptr);

}  // namespace robosolve::regressor
