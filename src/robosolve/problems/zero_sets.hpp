#pragma once
// Where trigonometric polynomials vanish (core/trig_zeros), as report items: a factored expression, and the
// branches of a zero set as condition objects {"lhs", "rel", "rhs"} that SymPy reads (sin(q2) = 0, q2 = pi).
// Singularities (tasks) and, later, equilibria print their zero sets this way.
#include <string>

#include "robosolve/core/trig_zeros.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/common.hpp"

namespace robosolve::problems {

/// constant * prod factor^power with each factor in exam form.
core::ex factoredForm(const core::TrigFactorization& f, const Presenter& pr);

/// lhs = 0, the sign chosen so that lhs does not read with a leading minus.
io::Relation isZero(const core::ex& lhs);

/// Items under `base` ("/singularities/e"): conditions/<k> (each alternative: a list of relations that hold
/// together), solutions/<k> (q_j = value, with any condition left without a closed form and the parameters'
/// domain) and assumed_nonzero (the parameter factors taken as nonzero). `what` names the set in labels
/// ("J_e loses rank"). With `values`, an assumed factor that the values make zero is a WARNING note.
void addZeroSet(io::Report& rep, const std::string& sec, const std::string& base, const std::string& what,
                const core::CommonZeros& z, const Presenter& pr, const core::Values* values);

}  // namespace robosolve::problems
