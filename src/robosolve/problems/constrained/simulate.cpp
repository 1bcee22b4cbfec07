#include "robosolve/problems/constrained/simulate.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>

#include "robosolve/core/linalg.hpp"
#include "robosolve/model/numeric_dynamics.hpp"

namespace robosolve::constrained {

namespace odeint = boost::numeric::odeint;
using State = std::vector<double>;
using Eigen::MatrixXd;
using Eigen::VectorXd;

double NumericSystem::trackedY(const VectorXd& q) const {
  return trackedJoint >= 0 ? q[trackedJoint] : y(q, VectorXd::Zero(n))(0, 0);
}

namespace {

// J_y and J_y_dot (rows): of the tracked point, or the unit row of the tracked joint.
void trackedJacobians(const NumericSystem& s, const VectorXd& q, const VectorXd& qdot, MatrixXd& Jy, MatrixXd& Jydot) {
  if (s.trackedJoint >= 0) {
    Jy = MatrixXd::Zero(1, s.n);
    Jy(0, s.trackedJoint) = 1;
    Jydot = MatrixXd::Zero(1, s.n);
    return;
  }
  s.Jy.evaluate(q, qdot, Jy);
  s.Jydot.evaluate(q, qdot, Jydot);
}

}  // namespace

void dynamicTerms(const NumericSystem& s, const VectorXd& q, const VectorXd& qdot, MatrixXd& M, VectorXd& c, VectorXd& g) {
  if (s.robot) {
    s.robot->inertiaMatrix(q, M);
    s.robot->coriolisVector(q, qdot, c);
    s.robot->gravityVector(q, g);
    return;
  }
  MatrixXd cm, gm;
  s.M.evaluate(q, qdot, M);
  s.c.evaluate(q, qdot, cm);
  s.g.evaluate(q, qdot, gm);
  c = cm.col(0);
  g = gm.col(0);
}

std::optional<VectorXd> degenerateConstraintPoint(const NumericSystem& s, const VectorXd& guess) {
  const VectorXd zero = VectorXd::Zero(s.n);
  const double scaleA = std::max(1e-300, s.A(guess, zero).cwiseAbs().maxCoeff());
  VectorXd q = guess;
  double mu = 1e-3;
  for (int it = 0; it < 400; ++it) {
    const VectorXd r = s.h(q, zero).col(0);
    const MatrixXd A = s.A(q, zero);
    if (!r.allFinite() || !A.allFinite()) return std::nullopt;
    if (r.lpNorm<Eigen::Infinity>() < 1e-9) {
      if (A.cwiseAbs().maxCoeff() < 1e-3 * scaleA) return q;
      return std::nullopt;  // a regular point: Newton's failure has another cause
    }
    const MatrixXd H = A.transpose() * A + mu * MatrixXd::Identity(s.n, s.n);
    const VectorXd step = H.ldlt().solve(A.transpose() * r);
    const VectorXd next = q - step;
    const VectorXd rn = s.h(next, zero).col(0);
    if (rn.allFinite() && rn.squaredNorm() < r.squaredNorm()) {
      q = next;
      mu = std::max(1e-12, mu / 3);
    } else {
      mu *= 4;
      if (mu > 1e12) return std::nullopt;
    }
  }
  return std::nullopt;
}

std::optional<VectorXd> solveConfiguration(const NumericSystem& s, double yd, const VectorXd& guess) {
  VectorXd q = guess, zero = VectorXd::Zero(s.n);
  for (int it = 0; it < 60; ++it) {
    VectorXd r(s.k + 1);
    r.head(s.k) = s.h(q, zero).col(0);
    r[s.k] = s.trackedY(q) - yd;
    MatrixXd J(s.k + 1, s.n), Jy, Jydot;
    trackedJacobians(s, q, zero, Jy, Jydot);
    J.topRows(s.k) = s.A(q, zero);
    J.bottomRows(1) = Jy;
    if (!J.allFinite() || !r.allFinite()) return std::nullopt;
    core::Pinv pi = core::pseudoInverse(J, core::defaultRankTolerance(core::largestSingularValue(J)) * 1e3);
    if (pi.rank < s.k + 1) return std::nullopt;
    if (r.lpNorm<Eigen::Infinity>() < 1e-13) return q;
    VectorXd step = pi.pinv * r;
    double scale = std::min(1.0, 0.5 / std::max(1e-300, step.lpNorm<Eigen::Infinity>()));  // at most 0.5 per step
    q -= scale * step;
  }
  VectorXd r(s.k + 1);
  r.head(s.k) = s.h(q, zero).col(0);
  r[s.k] = s.trackedY(q) - yd;
  if (r.lpNorm<Eigen::Infinity>() < 1e-10) return q;
  return std::nullopt;
}

MotionScan scanMotion(const NumericSystem& s, const QuinticProfile& p, double duration, const VectorXd& q0, int samples) {
  MotionScan scan;
  scan.minAbsDet = INFINITY;
  VectorXd q = q0, zero = VectorXd::Zero(s.n);
  for (int i = 0; i < samples; ++i) {
    const double t = duration * i / (samples - 1);
    auto next = solveConfiguration(s, p.at(t).y, q);
    if (!next) {
      scan.leaves = true;
      scan.tFail = t;
      scan.qFail = q;
      return scan;
    }
    q = *next;
    MatrixXd AD(s.n, s.n);
    AD.topRows(s.k) = s.A(q, zero);
    AD.bottomRows(s.n - s.k) = s.D(q, zero);
    const double signedDet = AD.determinant(), d = std::fabs(signedDet);
    if (i > 0 && signedDet * scan.lastDet < 0) {  // det crossed zero between two samples: singular in between
      scan.minAbsDet = 0;
      scan.tMin = t;
      scan.qMin = q;
    }
    scan.lastDet = signedDet;
    if (d < scan.minAbsDet) {
      scan.minAbsDet = d;
      scan.tMin = t;
      scan.qMin = q;
    }
    ++scan.samples;
  }
  return scan;
}

namespace {

// The law and the plant at one state (workspace reused between evaluations).
class ClosedLoop {
 public:
  ClosedLoop(const NumericSystem& s, const QuinticProfile& p, const SimulationSpec& spec) : s_(s), p_(p), spec_(spec) {}

  struct Out {
    VectorXd qdd, tau, lambda, vdotD;
    double det = 0;
  };

  void evaluate(double t, int segment, const VectorXd& q, const VectorXd& qdot, Out& o) {
    const int n = s_.n, k = s_.k;
    dynamicTerms(s_, q, qdot, M_, c_, g_);
    s_.A.evaluate(q, qdot, A_);
    s_.D.evaluate(q, qdot, D_);
    s_.Adot.evaluate(q, qdot, Adot_);
    s_.Ddot.evaluate(q, qdot, Ddot_);
    trackedJacobians(s_, q, qdot, Jy_, Jydot_);
    AD_.resize(n, n);
    AD_.topRows(k) = A_;
    AD_.bottomRows(n - k) = D_;
    lu_.compute(AD_);
    o.det = lu_.determinant();
    if (!q.allFinite() || !qdot.allFinite())
      throw SimulationError(fmt::format("the state left double precision at t = {:.6g} s (a value overflowed: the case's "
                                        "numbers are too large)", t));
    if (!(std::fabs(o.det) > 1e-9))
      throw SimulationError(fmt::format("[A; D] is singular at t = {:.6g} s (det = {:.3g})", t, o.det));
    EF_ = lu_.inverse();
    const auto E = EF_.leftCols(k), F = EF_.rightCols(n - k);
    requirePositiveReducedInertia(F, t);
    drift_ = E * (Adot_ * qdot) + F * (Ddot_ * qdot);
    const QuinticProfile::Sample yd = p_.at(t, segment);
    MatrixXd JyF = Jy_ * F;
    core::Pinv pi = core::pseudoInverse(JyF, core::defaultRankTolerance(core::largestSingularValue(JyF)));
    if (pi.rank < 1) throw SimulationError(fmt::format("J_y F = 0 at t = {:.6g} s: v does not move the tracked coordinate", t));
    o.vdotD = pi.pinv * VectorXd::Constant(1, yd.ydd - (Jydot_ * qdot)(0) + (Jy_ * drift_)(0));
    qddD_ = F * o.vdotD - drift_;
    o.tau = M_ * qddD_ + c_ + g_ - A_.transpose() * s_.lambdaD;
    // plant: [M -A^T; A 0] [qdd; lambda] = [tau - c - g; -Adot qdot - 2 zeta w A qdot - w^2 h]
    s_.h.evaluate(q, qdot, h_);
    K_.setZero(n + k, n + k);
    K_.topLeftCorner(n, n) = M_;
    K_.topRightCorner(n, k) = -A_.transpose();
    K_.bottomLeftCorner(k, n) = A_;
    rhs_.resize(n + k);
    rhs_.head(n) = o.tau - c_ - g_;
    rhs_.tail(k) = -Adot_ * qdot - 2 * spec_.zeta * spec_.omega * (A_ * qdot) - spec_.omega * spec_.omega * h_.col(0);
    kkt_.compute(K_);
    sol_ = kkt_.solve(rhs_);
    o.qdd = sol_.head(n);
    o.lambda = sol_.tail(k);
    ++evaluations;
  }

  long evaluations = 0;

 private:
  // [M -A^T; A 0] is invertible iff N^T M N > 0 for a basis N of the null space of A (the inertia the constrained
  // motion sees): a massless robot has none, and PartialPivLU would return numbers for a singular system.
  void requirePositiveReducedInertia(const Eigen::Ref<const MatrixXd>& F, double t) {
    qr_.compute(F);  // an orthonormal basis N of the motions A allows (the columns of F span them)
    basis_ = qr_.householderQ() * MatrixXd::Identity(F.rows(), F.cols());
    reduced_ = basis_.transpose() * M_ * basis_;
    eig_.compute(reduced_, Eigen::EigenvaluesOnly);
    const double scale = M_.cwiseAbs().maxCoeff();
    if (!(scale > 0) || !(eig_.eigenvalues().minCoeff() > 1e-12 * scale))
      throw SimulationError(fmt::format("M is not positive definite on the motions the constraint allows at t = {:.6g} s "
                                        "(N^T M N has the eigenvalue {:.3g}): a massless robot cannot be simulated",
                                        t, eig_.eigenvalues().minCoeff()));
  }

  const NumericSystem& s_;
  const QuinticProfile& p_;
  const SimulationSpec& spec_;
  MatrixXd M_, A_, D_, Adot_, Ddot_, Jy_, Jydot_, AD_, EF_, K_, h_, reduced_, basis_;
  Eigen::HouseholderQR<MatrixXd> qr_;
  Eigen::SelfAdjointEigenSolver<MatrixXd> eig_;
  VectorXd c_, g_, drift_, qddD_, rhs_, sol_;
  Eigen::PartialPivLU<MatrixXd> lu_, kkt_;
};

// One sample of the closed loop and the running maxima of the checks.
template <class Out>
void addSample(ConstrainedSimulation& sim, const NumericSystem& s, const QuinticProfile::Sample& yd, double t,
               const VectorXd& q, const VectorXd& qdot, const Out& out) {
  const double y = s.trackedY(q);
  const MatrixXd h = s.h(q, qdot);
  const VectorXd vdot = s.D(q, qdot) * out.qdd + s.Ddot(q, qdot) * qdot;
  sim.t.push_back(t);
  sim.q.push_back(q);
  sim.qdot.push_back(qdot);
  sim.qdd.push_back(out.qdd);
  sim.tau.push_back(out.tau);
  sim.lambda.push_back(out.lambda);
  sim.vdotD.push_back(out.vdotD);
  sim.yd.push_back(yd.y);
  sim.y.push_back(y);
  sim.hmax.push_back(h.cwiseAbs().maxCoeff());
  sim.maxAbsLambda = std::max(sim.maxAbsLambda, out.lambda.cwiseAbs().maxCoeff());
  sim.maxLambdaError = std::max(sim.maxLambdaError, (out.lambda - s.lambdaD).cwiseAbs().maxCoeff());
  sim.maxTrackingError = std::max(sim.maxTrackingError, std::fabs(y - yd.y));
  sim.maxConstraintViolation = std::max(sim.maxConstraintViolation, sim.hmax.back());
  sim.maxVdotError = std::max(sim.maxVdotError, (vdot - out.vdotD).cwiseAbs().maxCoeff());
}

void split(const State& x, int n, VectorXd& q, VectorXd& qdot) {
  for (int i = 0; i < n; ++i) {
    q[i] = x[i];
    qdot[i] = x[n + i];
  }
}

}  // namespace

ConstrainedSimulation simulate(const NumericSystem& s, const QuinticProfile& p, const VectorXd& q0, const SimulationSpec& spec) {
  const int n = s.n;
  if (!(spec.duration > 0) || !(spec.dt > 0) || spec.duration / spec.dt > 1e7)
    throw std::invalid_argument("simulate: the duration and dt must be positive (at most 1e7 samples)");
  ClosedLoop loop(s, p, spec);
  ConstrainedSimulation sim;
  sim.switching = p.switchingTimes(spec.duration);
  VectorXd q(n), qdot(n);
  ClosedLoop::Out out;
  auto system = [&](const State& x, State& dxdt, double t, int segment) {
    if (loop.evaluations >= spec.maxEvaluations)
      throw SimulationError(fmt::format("more than {} evaluations of the closed loop (stopped at t = {:.6g} s)",
                                        spec.maxEvaluations, t));
    split(x, n, q, qdot);
    loop.evaluate(t, segment, q, qdot, out);
    for (int i = 0; i < n; ++i) {
      dxdt[i] = qdot[i];
      dxdt[n + i] = out.qdd[i];
    }
  };
  auto record = [&](const State& x, double t, int segment) {
    split(x, n, q, qdot);
    if (!q.allFinite() || !qdot.allFinite()) throw SimulationError(fmt::format("the state is not finite at t = {:.6g} s", t));
    loop.evaluate(t, segment, q, qdot, out);
    addSample(sim, s, p.at(t, segment), t, q, qdot, out);
  };
  State x(2 * static_cast<size_t>(n), 0.0);
  for (int i = 0; i < n; ++i) x[i] = q0[i];
  std::vector<double> bounds = {0.0};
  bounds.insert(bounds.end(), sim.switching.begin(), sim.switching.end());
  bounds.push_back(spec.duration);
  const long lastSample = static_cast<long>(std::floor(spec.duration / spec.dt + 1e-9));
  auto onGrid = [&](double t) {
    double k = std::round(t / spec.dt);
    return std::fabs(t - k * spec.dt) <= 1e-9 * std::max(1.0, t);
  };
  for (size_t seg = 0; seg + 1 < bounds.size(); ++seg) {
    const double ta = bounds[seg], tb = bounds[seg + 1];
    const int segment = p.segmentAt(ta);
    if (seg > 0) {  // the acceleration just before and just after the switch, at the same state
      split(x, n, q, qdot);
      ClosedLoop::Out before, after;
      loop.evaluate(ta, std::max(0, segment - 1), q, qdot, before);
      loop.evaluate(ta, segment, q, qdot, after);
      sim.maxQddJump = std::max(sim.maxQddJump, (after.qdd - before.qdd).cwiseAbs().maxCoeff());
    }
    std::vector<double> times = {ta};
    for (long i = static_cast<long>(std::floor(ta / spec.dt)) + 1; i <= lastSample; ++i) {
      const double ti = i * spec.dt;
      if (ti >= tb - 1e-12 * std::max(1.0, tb)) break;
      times.push_back(ti);
    }
    times.push_back(tb);
    const bool last = seg + 2 == bounds.size();
    auto rhs = [&](const State& xs, State& dx, double t) { system(xs, dx, t, segment); };
    auto observer = [&](const State& xs, double t) {
      const bool isStart = t == ta, isEnd = t == tb;
      if (isStart && !(seg == 0 || onGrid(t))) return;
      if (isEnd && !(last && onGrid(t))) return;
      record(xs, t, segment);
    };
    auto stepper = odeint::make_dense_output(spec.absTol, spec.relTol, odeint::runge_kutta_dopri5<State>());
    odeint::integrate_times(stepper, rhs, x, times.begin(), times.end(), std::min(spec.dt, tb - ta), observer);
  }
  sim.evaluations = loop.evaluations;
  return sim;
}

std::string simulationCsv(const ConstrainedSimulation& sim) {
  const int n = sim.q.empty() ? 0 : static_cast<int>(sim.q.front().size());
  const int k = sim.lambda.empty() ? 0 : static_cast<int>(sim.lambda.front().size());
  std::string out = "t";
  for (const char* v : {"q", "dq", "ddq", "tau"})
    for (int i = 0; i < n; ++i) out += fmt::format(",{}{}", v, i + 1);
  for (int i = 0; i < k; ++i) out += fmt::format(",lambda{}", i + 1);
  out += ",y_d,y\n";
  for (size_t s = 0; s < sim.t.size(); ++s) {
    out += fmt::format("{:.17g}", sim.t[s]);
    for (const auto* v : {&sim.q, &sim.qdot, &sim.qdd, &sim.tau})
      for (int i = 0; i < n; ++i) out += fmt::format(",{:.17g}", (*v)[s][i]);
    for (int i = 0; i < k; ++i) out += fmt::format(",{:.17g}", sim.lambda[s][i]);
    out += fmt::format(",{:.17g},{:.17g}\n", sim.yd[s], sim.y[s]);
  }
  return out;
}

}  // namespace robosolve::constrained
