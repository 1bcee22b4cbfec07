#include "robosolve/problems/model_sections.hpp"

#include <fmt/format.h>

#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/factorizations.hpp"
#include "robosolve/core/budget.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/core/trig_zeros.hpp"
#include "robosolve/problems/zero_sets.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::problems {

using io::Item;
using io::Value;

void addRobotNotes(io::Report& rep, const model::Robot& robot) {
  const int n = robot.dof();
  const bool absolute = robot.coordinates == model::Coordinates::Absolute;
  addJointsNote(rep, n, prismaticJoints(robot),
                absolute ? "coordinates q (absolute link angles)" : "coordinates q (DH joint variables)");
  if (robot.payload)
    rep.notes.push_back(fmt::format("the payload is rigidly attached at the tip of link {0}: its kinetic energy is part of T_{0}", n));
}

void addJointsNote(io::Report& rep, int n, const std::vector<bool>& prismatic, const std::string& description) {
  rep.notes.push_back(prismatic.empty() ? fmt::format("{}, {}", core::counted(n, "joint"), description)
                                        : fmt::format("{} ({}), {}", core::counted(n, "joint"), jointTypes(prismatic), description));
  rep.prismatic = prismatic;
}

Value addInertiaMatrix(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M) {
  const std::string sec = "Inertia matrix";
  Value shown = pr.matrix(M, true);
  rep.add(sec, Item{"/M", "M(q)", shown, false, ""});
  if (ev.qGiven()) {
    if (auto num = ev.hasQ() ? ev.matrix(M) : std::nullopt)
      rep.add(sec, Item{"/M", "M(q) at q", Value::numberMatrix(*num, true), true, ev.qNote()});
    else
      rep.add(sec, Item{"/M_at_q", "M at q", pr.matrixAt(M, ev, true), false, ev.qNote()});
  }
  return shown;
}

void addTotalKineticEnergy(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M,
                           const Value& Mshown) {
  const std::string sec = "Kinetic energy";
  rep.add(sec, Item{"/kinetic_energy/total", "T", pr.quadratic(M, &Mshown), false, "T = 1/2 qdot^T M(q) qdot"});
  if (ev.hasQ() && ev.hasQdot())
    if (auto v = ev.scalar(model::quadraticForm(M)))
      rep.add(sec, Item{"/kinetic_energy/total", "T at (q, qdot)", Value::number(*v), true, ""});
}

void addDynamicModel(io::Report& rep, const Presenter& pr, const Evaluator& ev, const model::DynamicTerms& d) {
  const std::string sec = "Dynamic model";
  rep.add(sec, Item{"/c", "c(q, qdot)", pr.vector(d.c), false, "from the Christoffel symbols of M(q)"});
  rep.add(sec, Item{"/S", "S(q, qdot)", pr.matrix(d.S, false), false, "c = S qdot, Mdot - 2S skew-symmetric"});
  if (d.U) rep.add(sec, Item{"/U", "U(q)", pr.scalar(*d.U), false, ""});
  rep.add(sec, Item{"/g", "g(q)", pr.vector(d.g), false, d.gNote});
  if (ev.hasQ() && ev.hasQdot()) {
    if (auto v = ev.vector(d.c)) rep.add(sec, Item{"/c", "c at (q, qdot)", Value::numberVector(*v), true, ""});
    if (auto v = ev.matrix(d.S)) rep.add(sec, Item{"/S", "S at (q, qdot)", Value::numberMatrix(*v), true, ""});
  }
  if (ev.hasQ())
    if (auto v = ev.vector(d.g)) rep.add(sec, Item{"/g", "g at q", Value::numberVector(*v), true, ""});
}

void addFactorizations(io::Report& rep, const Presenter& pr, const Evaluator& ev, const core::TrigMatrix& M,
                       const std::vector<bool>& inCoefficients) {
  const std::string sec = "Factorizations of c = S qdot";
  const auto all = model::coriolisFactorizations(M, inCoefficients);
  for (size_t i = 0; i < all.size(); ++i) {
    const auto& f = all[i];
    const std::string base = fmt::format("/factorizations/{}", i), S = fmt::format("S_{}", i + 1);
    std::string same;
    for (size_t j = 0; j < i && same.empty(); ++j)
      if (core::isZero(f.S - all[j].S)) same = fmt::format(" (here equal to S_{})", j + 1);
    rep.add(sec, Item{base + "/S", S, pr.matrix(f.S, false), false, f.formula + same});
    rep.add(sec, Item{base + "/N", "Mdot - 2 " + S, pr.matrix(f.N, false), false,
                      f.skew ? "skew-symmetric" : "not skew-symmetric"});
    rep.add(sec, Item{base + "/skew", "skew-symmetric", Value::boolean(f.skew), false, "", /*jsonOnly=*/true});
  }
  if (ev.hasQ() && ev.hasQdot())
    for (size_t i = 0; i < all.size(); ++i)
      if (auto v = ev.matrix(all[i].S))
        rep.add(sec, Item{fmt::format("/factorizations/{}/S", i), fmt::format("S_{} at (q, qdot)", i + 1),
                          Value::numberMatrix(*v), true, ""});
}

void addEquilibria(io::Report& rep, const Presenter& pr, const core::Values& values, const std::vector<core::TrigPoly>& g,
                   const std::map<int, std::array<core::ex, 2>>& limits, bool steps) {
  const std::string sec = "Equilibria";
  std::vector<core::TrigPoly> system;
  for (const auto& gi : g)
    if (!gi.isZero()) system.push_back(gi);
  if (system.empty()) {
    rep.add(sec, Item{"/equilibria/always", "g(q) = 0", Value::text("for every q"), false,
                      "no gravity torque: every configuration is an equilibrium"});
    return;
  }
  const ZeroSet z = zeroSet(system, static_cast<int>(g.size()), values);
  const ZeroSetWords words{"g(q) = 0", "equilibrium", "equilibria"};
  if (steps) addZeroSetSteps(rep, "/equilibria", words, z, pr);
  addZeroSet(rep, sec, "/equilibria", "/equilibria", words, z, pr, values, limits);
}

}  // namespace robosolve::problems
