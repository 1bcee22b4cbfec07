// Numeric dynamics of nR planar DH chains: M(q) for n = 2..12, c(q, qdot) and g(q) for n = 4, 8,
// and the forward dynamics. Target: M(q) within ~2x a recursive rigid-body algorithm
// (about 500 ns at n = 4, 1.1 us at n = 8).
#include <benchmark/benchmark.h>

#include "robosolve/model/dh_numeric.hpp"
#include "robosolve/model/numeric_dynamics.hpp"

namespace {

using namespace robosolve::model;

NumericRobot chainR(int n) {
  NumericRobot robot;
  robot.coordinates = Coordinates::DH;
  robot.gravity = {0.0, -9.81};
  for (int i = 0; i < n; ++i) {
    NumericJoint joint;
    joint.l = 0.5 + 0.05 * i;
    joint.offset = 0.1 * i;
    joint.m = 2.0 - 0.1 * i;
    joint.dc = 0.25 + 0.02 * i;
    joint.dcy = 0.01 * i;
    joint.I = 0.05 + 0.01 * i;
    robot.joints.push_back(joint);
  }
  return robot;
}

Eigen::VectorXd ramp(int n, double start, double step) {
  return Eigen::VectorXd::LinSpaced(n, start, start + step * (n - 1));
}

void BM_InertiaMatrix(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const NumericRobot robot = chainR(n);
  NumericWorkspace ws(robot);
  const Eigen::VectorXd q = ramp(n, 0.3, 0.17);
  Eigen::MatrixXd M(n, n);
  for (auto _ : state) {
    inertiaMatrix(robot, q, ws, M);
    benchmark::DoNotOptimize(M.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_InertiaMatrix)->Arg(2)->Arg(4)->Arg(6)->Arg(8)->Arg(12);

void BM_CoriolisVector(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const NumericRobot robot = chainR(n);
  NumericWorkspace ws(robot);
  const Eigen::VectorXd q = ramp(n, 0.3, 0.17), qdot = ramp(n, -0.8, 0.3);
  Eigen::VectorXd c(n);
  for (auto _ : state) {
    coriolisVector(robot, q, qdot, ws, c);
    benchmark::DoNotOptimize(c.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_CoriolisVector)->Arg(4)->Arg(8);

void BM_GravityVector(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const NumericRobot robot = chainR(n);
  NumericWorkspace ws(robot);
  const Eigen::VectorXd q = ramp(n, 0.3, 0.17);
  Eigen::VectorXd g(n);
  for (auto _ : state) {
    gravityVector(robot, q, ws, g);
    benchmark::DoNotOptimize(g.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_GravityVector)->Arg(4)->Arg(8);

void BM_ForwardDynamics(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const NumericRobot robot = chainR(n);
  NumericWorkspace ws(robot);
  const Eigen::VectorXd q = ramp(n, 0.3, 0.17), qdot = ramp(n, -0.8, 0.3), tau = ramp(n, 1.0, -0.2);
  Eigen::VectorXd qddot(n);
  for (auto _ : state) {
    forwardDynamics(robot, q, qdot, tau, ws, qddot);
    benchmark::DoNotOptimize(qddot.data());
    benchmark::ClobberMemory();
  }
}
BENCHMARK(BM_ForwardDynamics)->Arg(4)->Arg(8);

}  // namespace

// A spatial DH chain (spherical-wrist 6R table repeated for longer chains), full inertia tensors:
// M(q) by n Newton-Euler passes on the frames computed once (model/dh_numeric), beside the planar path above.
NumericDHRobot chainDH(int n) {
  NumericDHRobot robot;
  robot.gravity = Eigen::Vector3d(0, 0, -9.81);
  const double alpha[6] = {1.5707963267948966, 0, 1.5707963267948966, -1.5707963267948966, 1.5707963267948966, 0};
  for (int i = 0; i < n; ++i) {
    NumericDHRow r;
    r.alpha = alpha[i % 6];
    r.a = (i % 6 == 1) ? 0.45 : (i % 6 == 2 ? 0.05 : 0.0);
    r.d = (i % 6 == 0) ? 0.4 : (i % 6 == 3 ? 0.42 : 0.0);
    r.m = 5.0 - 0.5 * (i % 6);
    r.com = Eigen::Vector3d(0.02 * i, -0.05, 0.03);
    r.inertia << 0.1, 0.01, 0.0, 0.01, 0.12, 0.005, 0.0, 0.005, 0.08;
    robot.rows.push_back(r);
  }
  return robot;
}

void BM_InertiaMatrixDH(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const NumericDHRobot robot = chainDH(n);
  DHWorkspace ws(n);
  const Eigen::VectorXd q = ramp(n, 0.3, 0.17);
  Eigen::MatrixXd M(n, n);
  for (auto _ : state) {
    inertiaMatrix(robot, q, ws, M);
    benchmark::DoNotOptimize(M.data());
  }
}
BENCHMARK(BM_InertiaMatrixDH)->Arg(2)->Arg(4)->Arg(6)->Arg(8)->Arg(12);

void BM_GravityVectorDH(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const NumericDHRobot robot = chainDH(n);
  DHWorkspace ws(n);
  const Eigen::VectorXd q = ramp(n, 0.3, 0.17), zero = Eigen::VectorXd::Zero(n);
  Eigen::VectorXd g(n);
  for (auto _ : state) {
    frames(robot, q, ws);
    recursion(robot, ws, zero, zero, -robot.gravity, ws, g);
    benchmark::DoNotOptimize(g.data());
  }
}
BENCHMARK(BM_GravityVectorDH)->Arg(6);

BENCHMARK_MAIN();
