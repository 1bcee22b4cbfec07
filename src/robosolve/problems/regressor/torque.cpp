#include "robosolve/problems/regressor/torque.hpp"

#include "robosolve/core/sign.hpp"

namespace robosolve::regressor {

using core::TrigPoly;

std::vector<TrigPoly> jointTorques(const core::TrigMatrix& M, const model::DynamicTerms& d,
                                   const Friction& friction, bool reference, Terms terms) {
  const int n = M.rows;
  std::vector<TrigPoly> tau;
  for (int i = 0; i < n; ++i) {
    TrigPoly::Builder b(n);
    if (terms == Terms::Inertia || terms == Terms::Gravity) {
      if (terms == Terms::Inertia)
        for (int j = 0; j < n; ++j) b.add(M(i, j), core::ddq(j));
      else if (!d.g.empty())
        b.add(d.g[i]);
      tau.push_back(b.build());
      continue;
    }
    for (int j = 0; j < n; ++j) {
      b.add(M(i, j), reference ? core::ddqr(j) : core::ddq(j));
      if (reference) b.add(d.S(i, j), core::dqr(j));
    }
    if (!reference) b.add(d.c[i]);
    if (!d.g.empty()) b.add(d.g[i]);
    if (!friction.viscous.empty() && !friction.viscous[i].is_zero()) {
      if (reference)
        b.add(TrigPoly::constant(n, friction.viscous[i] * core::dqr(i)));
      else
        b.add(TrigPoly::rate(n, i), friction.viscous[i]);
    }
    if (!friction.coulomb.empty() && !friction.coulomb[i].is_zero())
      b.add(TrigPoly::constant(n, friction.coulomb[i] * core::sign(core::dq(i))));
    tau.push_back(b.build());
  }
  return tau;
}

}  // namespace robosolve::regressor
