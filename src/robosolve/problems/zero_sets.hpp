#pragma once
// Where trigonometric polynomials vanish (core/trig_zeros), as report items: a factored expression, and the
// branches of a zero set as condition objects {"lhs", "rel", "rhs"} that SymPy reads (sin(q2) = 0, q2 = pi).
// Singularities (tasks) and equilibria (inertia, pdgain) print their zero sets this way.
#include <array>
#include <map>
#include <string>

#include "robosolve/core/trig_zeros.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/common.hpp"

namespace robosolve::problems {

/// constant * prod factor^power with each factor in exam form.
core::ex factoredForm(const core::TrigFactorization& f, const Presenter& pr);

/// lhs = 0, the sign chosen so that lhs does not read with a leading minus, a numeric factor dropped.
io::Relation isZero(const core::ex& lhs);

/// The common zeros of `system` (each member = 0) in the joint variables q1..qn, the symbolic ones (parameters
/// as symbols) and, where the case's values give every parameter a number, the same solved again with the
/// numbers (so a factor the values make zero, or a closed form the values put out of its domain, is right there).
struct ZeroSet {
  std::vector<core::TrigPoly> system;  // the members, as given
  core::CommonZeros symbolic;
  std::optional<core::CommonZeros> withValues;
  std::string unsolvedReason;  // nonempty: too large to solve (the budget or the branch count)
};
ZeroSet zeroSet(const std::vector<core::TrigPoly>& system, int n, const core::Values& values);

/// How addZeroSet names things: `what` in labels ("J_e loses rank", "g(q) = 0"); `one` and `many` a solution
/// ("equilibrium", "equilibria").
struct ZeroSetWords {
  std::string what, one, many;
};

/// Items under `base` ("/singularities/e"): conditions/<k> (each alternative: a list of relations that hold
/// together), solutions/<k> (q_j = value, with any condition left without a closed form and the parameters'
/// domain), assumed_nonzero (the parameter factors taken as nonzero); and numeric under `numericBase`/<k> the
/// isolated solutions with the values (q in (-pi, pi], prismatic ones within `limits`), with notes for curves,
/// for solutions left out by the limits and for assumed factors that the values make zero.
void addZeroSet(io::Report& rep, const std::string& sec, const std::string& base, const std::string& numericBase,
                const ZeroSetWords& words, const ZeroSet& z, const Presenter& pr, const core::Values& values,
                const std::map<int, std::array<core::ex, 2>>& limits = {});

/// --steps: under /steps<base> the members factored (`factored`: relations factor product = 0), and once per report how
/// they are solved (/steps/zero_sets/method), in the section "Derivation".
void addZeroSetSteps(io::Report& rep, const std::string& base, const ZeroSetWords& words, const ZeroSet& z, const Presenter& pr);

}  // namespace robosolve::problems
