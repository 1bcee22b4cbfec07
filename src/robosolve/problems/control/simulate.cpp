#include "robosolve/problems/control/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "robosolve/io/svg.hpp"
#include "robosolve/problems/trajectory/motion.hpp"

namespace robosolve::control {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

LawSimulation simulateLaw(model::NumericModel& plant, LawController& ctl, const LawSimulationSpec& spec) {
  const int n = plant.dof();
  const bool adaptive = ctl.law == Law::Adaptive, withModel = ctl.law == Law::Fbl;
  const int p = adaptive ? static_cast<int>(ctl.Y.size()) : 0;
  LawSimulation sim;
  Eigen::VectorXd q(n), dq(n), qd(n), dqd(n), ddqd(n), tau(n), qdd(n), aHat(p), em(n), dem(n);
  Eigen::MatrixXd M(n, n), S(n, n), c(n, 1), g(n, 1), Y(n, p), known(n, 1);
  const ex t = trajectory::timeSymbol();
  const auto desiredAt = [&](double time) {
    ctl.point[t] = time;
    for (int i = 0; i < n; ++i) {
      qd[i] = regressor::evaluate(ctl.qd[static_cast<size_t>(i)], ctl.point);
      dqd[i] = regressor::evaluate(ctl.dqd[static_cast<size_t>(i)], ctl.point);
      ddqd[i] = regressor::evaluate(ctl.ddqd[static_cast<size_t>(i)], ctl.point);
    }
  };
  // x = (q, dq, [a_hat], [e_model, de_model])
  const size_t size = static_cast<size_t>(2 * n + p + (withModel ? 2 * n : 0));
  const auto unpack = [&](const State& x) {
    for (int i = 0; i < n; ++i) {
      q[i] = x[static_cast<size_t>(i)];
      dq[i] = x[static_cast<size_t>(n + i)];
    }
    for (int b = 0; b < p; ++b) aHat[b] = x[static_cast<size_t>(2 * n + b)];
    if (withModel)
      for (int i = 0; i < n; ++i) {
        em[i] = x[static_cast<size_t>(2 * n + p + i)];
        dem[i] = x[static_cast<size_t>(3 * n + p + i)];
      }
  };
  auto system = [&](const State& x, State& dxdt, double time) {
    if (++sim.rhsEvaluations > spec.maxEvaluations)
      throw std::length_error(fmt::format("the simulation needs more than {} evaluations", spec.maxEvaluations));
    unpack(x);
    desiredAt(time);
    const Eigen::VectorXd e = qd - q, de = dqd - dq;
    ctl.M.evaluate(q, dq, M);
    ctl.g.evaluate(q, dq, g);
    Eigen::VectorXd s;
    switch (ctl.law) {
      case Law::Fbl:
        ctl.c.evaluate(q, dq, c);
        tau = M * (ddqd + spec.Kd * de + spec.Kp * e) + c.col(0) + g.col(0) + spec.fv.cwiseProduct(dq);
        break;
      case Law::Lyapunov:
        ctl.S.evaluate(q, dq, S);
        tau = M * ddqd + S * dqd + g.col(0) + spec.fv.cwiseProduct(dqd) + spec.Kp * e + spec.Kd * de;
        break;
      default: {  // slotine_li, adaptive
        const Eigen::VectorXd dqr = dqd + spec.Lambda * e, ddqr = ddqd + spec.Lambda * de;
        s = dqr - dq;
        if (adaptive) {
          for (int i = 0; i < n; ++i) {
            ctl.point[core::q(i)] = q[i];
            ctl.point[core::dq(i)] = dq[i];
            ctl.point[core::dqr(i)] = dqr[i];
            ctl.point[core::ddqr(i)] = ddqr[i];
          }
          for (int i = 0; i < n; ++i) {
            for (int b = 0; b < p; ++b) Y(i, b) = regressor::evaluate(ctl.Y[static_cast<size_t>(b)][static_cast<size_t>(i)], ctl.point);
            known(i, 0) = regressor::evaluate(ctl.known[static_cast<size_t>(i)], ctl.point);
          }
          tau = Y * aHat + known.col(0) + spec.Kd * s;
        } else {
          ctl.S.evaluate(q, dq, S);
          tau = M * ddqr + S * dqr + g.col(0) + spec.fv.cwiseProduct(dqr) + spec.Kd * s;
        }
      }
    }
    plant.forwardDynamics(q, dq, tau - spec.plantFv.cwiseProduct(dq), qdd);
    for (int i = 0; i < n; ++i) {
      dxdt[static_cast<size_t>(i)] = dq[i];
      dxdt[static_cast<size_t>(n + i)] = qdd[i];
    }
    if (adaptive) {
      const Eigen::VectorXd rate = spec.Gamma * (Y.transpose() * s);
      for (int b = 0; b < p; ++b) dxdt[static_cast<size_t>(2 * n + b)] = rate[b];
    }
    if (withModel) {
      const Eigen::VectorXd ddem = -spec.Kd * dem - spec.Kp * em;
      for (int i = 0; i < n; ++i) {
        dxdt[static_cast<size_t>(2 * n + p + i)] = dem[i];
        dxdt[static_cast<size_t>(3 * n + p + i)] = ddem[i];
      }
    }
  };
  auto record = [&](const State& x, double time) {
    unpack(x);
    if (!q.allFinite() || !dq.allFinite() || !aHat.allFinite())
      throw std::domain_error(fmt::format("the state is not finite at t = {:.6g} s", time));
    desiredAt(time);
    sim.t.push_back(time);
    sim.q.push_back(q);
    sim.qd.push_back(qd);
    sim.e.push_back(qd - q);
    if (withModel) sim.eModel.push_back(em);
    if (adaptive) sim.aHat.push_back(aHat);
  };
  State x(size, 0.0);
  for (int i = 0; i < n; ++i) {
    x[static_cast<size_t>(i)] = spec.q0[i];
    x[static_cast<size_t>(n + i)] = spec.qdot0[i];
  }
  for (int b = 0; b < p; ++b) x[static_cast<size_t>(2 * n + b)] = spec.aHat0[b];
  if (withModel) {  // the prescribed error dynamics from the robot's own e(0), de(0)
    desiredAt(0);
    for (int i = 0; i < n; ++i) {
      x[static_cast<size_t>(2 * n + p + i)] = qd[i] - spec.q0[i];
      x[static_cast<size_t>(3 * n + p + i)] = dqd[i] - spec.qdot0[i];
    }
  }
  std::vector<double> times;
  const double dt = spec.duration / (spec.samples - 1);
  for (int k = 0; k < spec.samples; ++k) times.push_back(k * dt);
  auto stepper = odeint::make_dense_output(spec.absTol, spec.relTol, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_times(stepper, system, x, times.begin(), times.end(), dt, record);
  return sim;
}

std::string lawCsv(const LawSimulation& sim, bool adaptive, bool model) {
  const int n = sim.q.empty() ? 0 : static_cast<int>(sim.q.front().size());
  const int p = adaptive && !sim.aHat.empty() ? static_cast<int>(sim.aHat.front().size()) : 0;
  std::string out = "t";
  for (int i = 0; i < n; ++i) out += fmt::format(",q{}", i + 1);
  for (int i = 0; i < n; ++i) out += fmt::format(",qd{}", i + 1);
  for (int i = 0; i < n; ++i) out += fmt::format(",e{}", i + 1);
  if (model)
    for (int i = 0; i < n; ++i) out += fmt::format(",e_model{}", i + 1);
  for (int b = 0; b < p; ++b) out += fmt::format(",a_hat{}", b + 1);
  out += "\n";
  for (size_t k = 0; k < sim.t.size(); ++k) {
    out += fmt::format("{:.17g}", sim.t[k]);
    for (const auto* v : {&sim.q[k], &sim.qd[k], &sim.e[k]})
      for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", (*v)[i]);
    if (model)
      for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", sim.eModel[k][i]);
    for (int b = 0; b < p; ++b) out += fmt::format(",{:.17g}", sim.aHat[k][b]);
    out += "\n";
  }
  return out;
}

std::string lawPlotSvg(const LawSimulation& sim, bool model, const std::string& units, const std::string& title) {
  const int n = sim.e.empty() ? 0 : static_cast<int>(sim.e.front().size());
  double lo = 0, hi = 0;
  for (size_t k = 0; k < sim.t.size(); ++k) {
    lo = std::min(lo, sim.e[k].minCoeff());
    hi = std::max(hi, sim.e[k].maxCoeff());
    if (model) {
      lo = std::min(lo, sim.eModel[k].minCoeff());
      hi = std::max(hi, sim.eModel[k].maxCoeff());
    }
  }
  const double pad = 0.06 * std::max(hi - lo, 1e-3);
  io::svg::Canvas canvas(820, 480);
  io::svg::Margins m;
  m.right = 30;
  canvas.setView(0.0, sim.t.empty() ? 1.0 : sim.t.back(), lo - pad,
                 io::svg::withLegendRoom(lo - pad, hi + pad, 480 - m.top - m.bottom, model ? 2 * n : n), m);
  canvas.axes({"t [s]", "e(t) = qd(t) - q(t) [" + units + "]", title, 8, 6, true});
  canvas.setDocumentTitle(title);
  std::vector<std::pair<io::svg::Style, std::string>> legend;
  canvas.line(0, 0, sim.t.empty() ? 1.0 : sim.t.back(), 0, io::svg::Style{"#555555", 1.0, "none", "", 1.0});
  for (int i = 0; i < n; ++i) {
    const std::string& colour = io::svg::seriesColour(static_cast<size_t>(i));
    const io::svg::Style solid{colour, 2.0, "none", "", 1.0}, dashed{colour, 1.4, "none", "6 4", 1.0};
    std::vector<Eigen::Vector2d> e, em;
    for (size_t k = 0; k < sim.t.size(); ++k) {
      e.emplace_back(sim.t[k], sim.e[k][i]);
      if (model) em.emplace_back(sim.t[k], sim.eModel[k][i]);
    }
    canvas.polyline(e, solid);
    legend.push_back({solid, fmt::format("e{} (robot)", i + 1)});
    if (model) {
      canvas.polyline(em, dashed);
      legend.push_back({dashed, fmt::format("e{} prescribed: dde + kd{} de + kp{} e = 0", i + 1, i + 1, i + 1)});
    }
  }
  canvas.legend(legend, 11.0);
  return canvas.str();
}

}  // namespace robosolve::control
