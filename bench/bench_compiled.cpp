// The compiled numeric evaluator (core/compiled) on M(q) of planar nR chains (n = 2, 4, 6), numeric parameters,
// side by side with the other routes to the same numbers: GiNaC's subs + evalf per entry (what it replaces),
// constrained's compiled trigonometric polynomials, and the Eigen fast path (model/numeric_dynamics).
// Target: >= 50x faster than GiNaC's evalf (measured in docs/benchmarks.md, with the ratios to the other routes).
#include <benchmark/benchmark.h>

#include "robosolve/core/compiled.hpp"
#include "robosolve/core/names.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/core/compiled_trig.hpp"

namespace {

using namespace robosolve;

model::NumericRobot numericChain(int n) {
  model::NumericRobot robot;
  robot.coordinates = model::Coordinates::DH;
  robot.gravity = {0.0, -9.81};
  for (int i = 0; i < n; ++i) {
    model::NumericJoint joint;
    joint.l = 0.5 + 0.05 * i;
    joint.m = 2.0 - 0.1 * i;
    joint.dc = 0.25 + 0.02 * i;
    joint.I = 0.05 + 0.01 * i;
    robot.joints.push_back(joint);
  }
  return robot;
}

model::Robot symbolicChain(int n) {  // the same numbers, as expressions
  model::Robot robot = model::genericRevoluteChain(n, model::Coordinates::DH);
  const model::NumericRobot numbers = numericChain(n);
  for (int i = 0; i < n; ++i) {
    const auto& v = numbers.joints[static_cast<std::size_t>(i)];
    robot.joints[static_cast<std::size_t>(i)].l = v.l;
    robot.joints[static_cast<std::size_t>(i)].m = core::ex(v.m);
    robot.joints[static_cast<std::size_t>(i)].dc = v.dc;
    robot.joints[static_cast<std::size_t>(i)].I = v.I;
  }
  return robot;
}

core::TrigMatrix inertia(int n) { return model::sumMatrices(model::linkInertiaMatrices(symbolicChain(n))); }

Eigen::VectorXd configuration(int n) { return Eigen::VectorXd::LinSpaced(n, 0.3, 0.3 + 0.17 * (n - 1)); }

void BM_CompiledExpr_M(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const core::TrigMatrix M = inertia(n);
  const std::vector<core::symbol> q = core::qSymbols(n);
  std::vector<core::CompiledExpr> entries;
  for (const auto& p : M.data) entries.emplace_back(p.toEx(q), q);
  const Eigen::VectorXd x = configuration(n);
  Eigen::MatrixXd out(n, n);
  for (auto _ : state) {
    for (int k = 0; k < n * n; ++k) out(k / n, k % n) = entries[static_cast<std::size_t>(k)](x.data());
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_CompiledExpr_M)->Arg(2)->Arg(4)->Arg(6);

void BM_CompiledTrigPoly_M(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const auto M = core::compile(inertia(n), core::Values{});
  const Eigen::VectorXd x = configuration(n), rates = Eigen::VectorXd::Zero(n);
  Eigen::MatrixXd out(n, n);
  for (auto _ : state) {
    M->evaluate(x, rates, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_CompiledTrigPoly_M)->Arg(2)->Arg(4)->Arg(6);

void BM_GinacEvalf_M(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const core::TrigMatrix M = inertia(n);
  const std::vector<core::symbol> q = core::qSymbols(n);
  std::vector<core::ex> entries;
  for (const auto& p : M.data) entries.push_back(p.toEx(q));
  const Eigen::VectorXd x = configuration(n);
  GiNaC::exmap at;
  for (int i = 0; i < n; ++i) at[q[static_cast<std::size_t>(i)]] = x[i];
  Eigen::MatrixXd out(n, n);
  for (auto _ : state) {
    for (int k = 0; k < n * n; ++k)
      out(k / n, k % n) = GiNaC::ex_to<GiNaC::numeric>(entries[static_cast<std::size_t>(k)].subs(at).evalf()).to_double();
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_GinacEvalf_M)->Arg(2)->Arg(4)->Arg(6);

void BM_FastPath_M(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const model::NumericRobot robot = numericChain(n);
  model::NumericWorkspace ws(robot);
  const Eigen::VectorXd x = configuration(n);
  Eigen::MatrixXd out(n, n);
  for (auto _ : state) {
    model::inertiaMatrix(robot, x, ws, out);
    benchmark::DoNotOptimize(out.data());
  }
}
BENCHMARK(BM_FastPath_M)->Arg(2)->Arg(4)->Arg(6);

}  // namespace

BENCHMARK_MAIN();
