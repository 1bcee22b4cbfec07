#pragma once
// `inertia` for a DH robot (docs/spatial.md section 4): moving frames, T_i, M, and with dynamics c, S, U, g,
// and tau = M qddot + c + g at a state.
#include <string>
#include <vector>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/inertia/inertia.hpp"

namespace robosolve::inertia {

/// T_i per link (symbolic, and numbers only when every link has them); `lastNote` remarks on T_n.
void addLinkEnergies(io::Report& rep, const problems::Evaluator& ev, const std::vector<core::TrigMatrix>& Mi,
                     const std::vector<io::Value>& Tshown, const std::string& lastNote);

/// tau = M qddot + c + g at the case's q, qdot, qddot (entries may keep free symbols, e.g. t along a motion).
void addTorque(io::Report& rep, const InertiaCase& c, const core::TrigMatrix& M, const model::DynamicTerms& d,
               const problems::Evaluator& ev);

io::Report solveDHRobot(const InertiaCase& c, const InertiaOptions& opt);

}  // namespace robosolve::inertia
