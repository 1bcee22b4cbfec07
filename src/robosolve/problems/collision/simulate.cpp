#include "robosolve/problems/collision/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "robosolve/io/svg.hpp"

namespace robosolve::collision {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

ResidualSimulation simulateResidual(model::NumericModel& plant, const ResidualObserver& observer,
                                    const ResidualSimulationSpec& spec) {
  const int n = plant.dof();
  ResidualSimulation sim;
  Eigen::VectorXd q(n), qdot(n), I(n), tau(n), g(n), qddot(n), r(n), tauExt(n);
  Eigen::MatrixXd M(n, n), beta(n, 1), J(observer.Jk.rows, n);
  bool contact = false;
  // x = (q, qdot, I), I = int (tau - beta + r) ds;  r = K (M qdot - p(0) - I)
  observer.M.evaluate(spec.q0, spec.qdot0, M);
  const Eigen::VectorXd p0 = M * spec.qdot0;
  const auto unpack = [&](const State& x) {
    for (int i = 0; i < n; ++i) {
      q[i] = x[static_cast<size_t>(i)];
      qdot[i] = x[static_cast<size_t>(n + i)];
      I[i] = x[static_cast<size_t>(2 * n + i)];
    }
    observer.M.evaluate(q, qdot, M);
    r = spec.K.cwiseProduct(M * qdot - p0 - I);
    observer.Jk.evaluate(q, qdot, J);
    tauExt = contact ? Eigen::VectorXd(J.transpose() * spec.F) : Eigen::VectorXd::Zero(n);
  };
  auto system = [&](const State& x, State& dxdt, double) {
    if (++sim.rhsEvaluations > spec.maxEvaluations)
      throw std::length_error(fmt::format("the simulation needs more than {} evaluations", spec.maxEvaluations));
    unpack(x);
    plant.gravityVector(q, g);
    tau = g + spec.kp.cwiseProduct(spec.q0 - q) - spec.kd.cwiseProduct(qdot);
    plant.forwardDynamics(q, qdot, tau + tauExt, qddot);
    observer.beta.evaluate(q, qdot, beta);
    for (int i = 0; i < n; ++i) {
      dxdt[static_cast<size_t>(i)] = qdot[i];
      dxdt[static_cast<size_t>(n + i)] = qddot[i];
      dxdt[static_cast<size_t>(2 * n + i)] = tau[i] - beta(i, 0) + r[i];
    }
  };
  auto record = [&](const State& x, double t) {
    unpack(x);
    if (!q.allFinite() || !qdot.allFinite() || !r.allFinite())
      throw std::domain_error(fmt::format("the state is not finite at t = {:.6g} s", t));
    if (!sim.t.empty() && t <= sim.t.back()) return;  // the phase boundary is recorded once
    sim.t.push_back(t);
    sim.q.push_back(q);
    sim.r.push_back(r);
    sim.tauExt.push_back(tauExt);
  };
  State x(3 * static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) {
    x[static_cast<size_t>(i)] = spec.q0[i];
    x[static_cast<size_t>(n + i)] = spec.qdot0[i];
  }
  const double dt = spec.duration / (spec.samples - 1);
  // two phases: the force switches on at t_c (a step the integrator must not smooth over)
  std::vector<double> before, after;
  for (int k = 0; k < spec.samples; ++k) {
    const double t = k * dt;
    (t < spec.tc ? before : after).push_back(t);
  }
  if (spec.tc > 0) before.push_back(spec.tc);
  if (before.size() > 1) {
    auto stepper = odeint::make_dense_output(spec.absTol, spec.relTol, odeint::runge_kutta_dopri5<State>());
    odeint::integrate_times(stepper, system, x, before.begin(), before.end(), std::min(dt, spec.tc), record);
  }
  contact = true;
  std::vector<double> times{spec.tc};  // from t_c on, the samples after it (t_c itself is recorded once, before)
  for (double t : after)
    if (t > spec.tc) times.push_back(t);
  if (times.size() > 1) {
    auto stepper = odeint::make_dense_output(spec.absTol, spec.relTol, odeint::runge_kutta_dopri5<State>());
    odeint::integrate_times(stepper, system, x, times.begin(), times.end(), dt, record);
  }
  return sim;
}

std::string residualCsv(const ResidualSimulation& sim) {
  const int n = sim.q.empty() ? 0 : static_cast<int>(sim.q.front().size());
  std::string out = "t";
  for (int i = 0; i < n; ++i) out += fmt::format(",q{}", i + 1);
  for (int i = 0; i < n; ++i) out += fmt::format(",r{}", i + 1);
  for (int i = 0; i < n; ++i) out += fmt::format(",tau_ext{}", i + 1);
  out += "\n";
  for (size_t k = 0; k < sim.t.size(); ++k) {
    out += fmt::format("{:.17g}", sim.t[k]);
    for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", sim.q[k][i]);
    for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", sim.r[k][i]);
    for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", sim.tauExt[k][i]);
    out += "\n";
  }
  return out;
}

std::string residualPlotSvg(const ResidualSimulation& sim, double tc, const std::string& jacobian, const std::string& units,
                            const std::string& title) {
  const int n = sim.r.empty() ? 0 : static_cast<int>(sim.r.front().size());
  double lo = 0, hi = 0;
  for (size_t k = 0; k < sim.t.size(); ++k) {
    lo = std::min({lo, sim.r[k].minCoeff(), sim.tauExt[k].minCoeff()});
    hi = std::max({hi, sim.r[k].maxCoeff(), sim.tauExt[k].maxCoeff()});
  }
  const double pad = 0.06 * std::max(hi - lo, 1e-3);
  io::svg::Canvas canvas(820, 480);
  io::svg::Margins m;
  m.right = 30;
  canvas.setView(0.0, sim.t.empty() ? 1.0 : sim.t.back(), lo - pad,
                 io::svg::withLegendRoom(lo - pad, hi + pad, 480 - m.top - m.bottom, 2 * n + 1), m);
  canvas.axes({"t [s]", "r(t), tau_ext(t) [" + units + "]", title, 8, 6, true});
  canvas.setDocumentTitle(title);
  std::vector<std::pair<io::svg::Style, std::string>> legend;
  const io::svg::Style contact{"#555555", 1.0, "none", "2 3", 1.0};
  canvas.line(tc, canvas.ymin(), tc, canvas.ymax(), contact);
  for (int i = 0; i < n; ++i) {
    const std::string& colour = io::svg::seriesColour(static_cast<size_t>(i));
    const io::svg::Style solid{colour, 2.0, "none", "", 1.0}, dashed{colour, 1.2, "none", "6 4", 1.0};
    std::vector<Eigen::Vector2d> r, ext;
    for (size_t k = 0; k < sim.t.size(); ++k) {
      r.emplace_back(sim.t[k], sim.r[k][i]);
      ext.emplace_back(sim.t[k], sim.tauExt[k][i]);
    }
    canvas.polyline(ext, dashed);
    canvas.polyline(r, solid);
    legend.push_back({solid, fmt::format("r{}", i + 1)});
    legend.push_back({dashed, fmt::format("tau_ext,{} = ({}^T F)_{}", i + 1, jacobian, i + 1)});
  }
  legend.push_back({contact, fmt::format("contact from t_c = {:.4g} s", tc)});
  canvas.legend(legend, 11.0);
  return canvas.str();
}

}  // namespace robosolve::collision
