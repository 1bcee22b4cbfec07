#include "robosolve/problems/pdgain/simulate.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "robosolve/io/svg.hpp"
#include "robosolve/model/numeric_model.hpp"

namespace robosolve::pdgain {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;

namespace {

/// Rejects, before integrating, a simulation that cannot fit the evaluation budget: an explicit method needs
/// steps h <= ~3.3 / r, r = max(sqrt(lambda_max(M^-1 K_P)), lambda_max(M^-1 K_D)) the fastest rate of the
/// linearised loop at q0, and dopri5 spends 6 evaluations a step; so at least 6 r T / 3.3 evaluations.
void checkLength(model::NumericModel& robot, const SimulationSpec& spec, const Eigen::VectorXd& q0) {
  Eigen::MatrixXd M;
  robot.inertiaMatrix(q0, M);
  Eigen::LLT<Eigen::MatrixXd> llt(M);
  if (llt.info() != Eigen::Success) return;  // forwardDynamics reports a singular M
  const auto rate = [&](const Eigen::VectorXd& k) {  // lambda_max(L^-1 K L^-T), K diagonal
    Eigen::MatrixXd A = llt.matrixL().solve(Eigen::MatrixXd(k.asDiagonal()));
    A = llt.matrixL().solve(A.transpose()).eval();
    return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (A + A.transpose()), Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
  };
  const double r = std::max(std::sqrt(std::max(0.0, rate(spec.kp))), rate(spec.kd));
  const double needed = 6.0 * r * spec.duration / 3.3;
  if (std::isfinite(needed) && needed <= static_cast<double>(spec.maxEvaluations)) return;
  throw SimulationBudgetError(fmt::format(
      "the simulation is too long: {:g} s at these gains needs at least {:.2g} forward-dynamics evaluations (steps of "
      "at most {:.3g} s), above the limit of {}; simulate at most about {:.3g} s (or lower the gains)",
      spec.duration, needed, 3.3 / r, spec.maxEvaluations, static_cast<double>(spec.maxEvaluations) * 3.3 / (6.0 * r)));
}

}  // namespace

Simulation simulatePdGravity(const model::NumericRobot& robot, const SimulationSpec& spec) {
  model::PlanarNumericModel m(robot);
  return simulatePdGravity(m, spec);
}

Simulation simulatePdGravity(model::NumericModel& robot, const SimulationSpec& spec) {
  const int n = robot.dof();
  auto check = [&](const Eigen::VectorXd& v, const char* name) {
    if (v.size() != n)
      throw std::invalid_argument(fmt::format("simulatePdGravity: {} has {} entries, the robot {} joints", name, v.size(), n));
    if (!v.allFinite()) throw std::invalid_argument(fmt::format("simulatePdGravity: {} has non-finite entries", name));
  };
  check(spec.qd, "qd");
  check(spec.kp, "kp");
  check(spec.kd, "kd");
  check(spec.q0, "q0");
  Eigen::VectorXd qdot0 = spec.qdot0.size() ? spec.qdot0 : Eigen::VectorXd::Zero(n);
  check(qdot0, "qdot0");
  if (!(spec.duration > 0) || !std::isfinite(spec.duration))
    throw std::invalid_argument("simulatePdGravity: the duration must be positive");
  if (spec.samples < 2) throw std::invalid_argument("simulatePdGravity: at least 2 samples");
  if (spec.maxEvaluations < 1) throw std::invalid_argument("simulatePdGravity: the evaluation budget must be positive");

  Simulation sim;
  sim.gqd.resize(n);
  robot.gravityVector(spec.qd, sim.gqd);
  Eigen::VectorXd q(n), qdot(n), tau(n), qddot(n);
  if (!sim.gqd.allFinite()) throw std::domain_error("the feedforward g(qd) is not finite (overflow)");
  checkLength(robot, spec, spec.q0);
  auto system = [&](const State& x, State& dxdt, double t) {
    if (sim.rhsEvaluations >= spec.maxEvaluations)
      throw SimulationBudgetError(fmt::format("the closed loop needs more than {} forward-dynamics evaluations to reach "
                                              "t = {:g} s (stopped at t = {:.6g} s): shorten the duration or lower the gains",
                                              spec.maxEvaluations, spec.duration, t));
    for (int i = 0; i < n; ++i) {
      q[i] = x[i];
      qdot[i] = x[n + i];
    }
    tau = spec.kp.cwiseProduct(spec.qd - q) - spec.kd.cwiseProduct(qdot) + sim.gqd;
    robot.forwardDynamics(q, qdot, tau, qddot);
    ++sim.rhsEvaluations;
    for (int i = 0; i < n; ++i) {
      dxdt[i] = qdot[i];
      dxdt[n + i] = qddot[i];
    }
  };
  // Trial stages of a step may overflow (the error control then rejects the step and shrinks it), so only
  // the accepted, sampled states are checked: a non-finite one means the closed loop blew up numerically.
  auto observer = [&](const State& x, double t) {
    sim.t.push_back(t);
    Eigen::VectorXd qs(n), vs(n);
    for (int i = 0; i < n; ++i) {
      qs[i] = x[i];
      vs[i] = x[n + i];
    }
    if (!qs.allFinite() || !vs.allFinite())
      throw std::domain_error(fmt::format("the state is not finite at t = {:.6g} s (overflow: the gains, qd, q0 or "
                                          "the duration are too large)",
                                          t));
    sim.maxError = std::max(sim.maxError, (qs - spec.qd).stableNorm());
    sim.q.push_back(std::move(qs));
    sim.qdot.push_back(std::move(vs));
  };
  State x(2 * static_cast<size_t>(n));
  for (int i = 0; i < n; ++i) {
    x[i] = spec.q0[i];
    x[n + i] = qdot0[i];
  }
  const double dt = spec.duration / (spec.samples - 1);
  auto stepper = odeint::make_dense_output(spec.absTol, spec.relTol, odeint::runge_kutta_dopri5<State>());
  odeint::integrate_const(stepper, system, x, 0.0, spec.duration + 0.5 * dt, dt, observer);
  while (sim.t.size() > static_cast<size_t>(spec.samples)) {  // guard against an extra sample from rounding
    sim.t.pop_back();
    sim.q.pop_back();
    sim.qdot.pop_back();
  }
  sim.finalError = (sim.q.back() - spec.qd).stableNorm();
  sim.finalSpeed = sim.qdot.back().stableNorm();
  return sim;
}

std::string trajectoryCsv(const Simulation& sim) {
  std::string out = "t";
  const int n = sim.q.empty() ? 0 : static_cast<int>(sim.q.front().size());
  for (int i = 0; i < n; ++i) out += fmt::format(",q{}", i + 1);
  for (int i = 0; i < n; ++i) out += fmt::format(",dq{}", i + 1);
  out += "\n";
  for (size_t k = 0; k < sim.t.size(); ++k) {
    out += fmt::format("{:.17g}", sim.t[k]);
    for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", sim.q[k][i]);
    for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", sim.qdot[k][i]);
    out += "\n";
  }
  return out;
}

std::string trajectoryPlotSvg(const Simulation& sim, const Eigen::VectorXd& qd, const std::vector<std::string>& units,
                              const std::string& title) {
  const int n = static_cast<int>(qd.size());
  double lo = qd.minCoeff(), hi = qd.maxCoeff();
  for (const auto& q : sim.q) {
    lo = std::min(lo, q.minCoeff());
    hi = std::max(hi, q.maxCoeff());
  }
  const double pad = 0.06 * std::max(hi - lo, 1e-3);
  io::svg::Canvas canvas(820, 480);
  io::svg::Margins m;
  m.right = 30;
  canvas.setView(0.0, sim.t.empty() ? 1.0 : sim.t.back(), lo - pad,
                 io::svg::withLegendRoom(lo - pad, hi + pad, 480 - m.top - m.bottom, 2 * n), m);
  // The y unit: the joints' one, or each kind once ("rad, m") for a mixed robot.
  std::vector<std::string> kinds;
  for (const auto& u : units)
    if (std::find(kinds.begin(), kinds.end(), u) == kinds.end()) kinds.push_back(u);
  std::string yUnits;
  for (const auto& u : kinds) yUnits += (yUnits.empty() ? "" : ", ") + u;
  canvas.axes({"t [s]", yUnits.empty() ? "q(t)" : "q(t) [" + yUnits + "]", title, 8, 6, true});
  canvas.setDocumentTitle(title);
  std::vector<std::pair<io::svg::Style, std::string>> legend;
  for (int i = 0; i < n; ++i) {
    const std::string& colour = io::svg::seriesColour(static_cast<size_t>(i));
    io::svg::Style solid{colour, 2.0, "none", "", 1.0}, dashed{colour, 1.2, "none", "6 4", 1.0};
    std::vector<Eigen::Vector2d> pts;
    pts.reserve(sim.t.size());
    for (size_t k = 0; k < sim.t.size(); ++k) pts.emplace_back(sim.t[k], sim.q[k][i]);
    canvas.line(canvas.xmin(), qd[i], canvas.xmax(), qd[i], dashed);
    canvas.polyline(pts, solid);
    const std::string unit = static_cast<size_t>(i) < units.size() ? " [" + units[i] + "]" : "";
    legend.push_back({solid, fmt::format("q{}{}", i + 1, unit)});
    legend.push_back({dashed, fmt::format("qd{} = {:.4g}{}", i + 1, qd[i], unit)});
  }
  canvas.legend(legend, 11.0);
  return canvas.str();
}

}  // namespace robosolve::pdgain
