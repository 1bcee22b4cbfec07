// The regressor's derivation (tau from M, c, g; base-parameter reduction; no presentation) for nR planar
// chains under gravity in DH coordinates, fully symbolic parameters.
#include <benchmark/benchmark.h>

#include "robosolve/problems/regressor/report.hpp"

using namespace robosolve;

static regressor::RegressorCase chainCase(int n) {
  regressor::RegressorCase c;
  c.common.problem = "regressor";
  c.robot = model::genericRevoluteChain(n, model::Coordinates::DH);
  c.robot.gravity = std::array<core::ex, 2>{core::ex(0), -core::sym("g0")};
  return c;
}

static void derive(benchmark::State& st) {
  regressor::RegressorCase c = chainCase(static_cast<int>(st.range(0)));
  int p = 0;
  for (auto _ : st) {
    regressor::Derived d = regressor::deriveRegressor(c);
    p = d.p.rank();
    benchmark::DoNotOptimize(d);
  }
  st.counters["p"] = p;
}

static void identityCheck(benchmark::State& st) {
  regressor::RegressorCase c = chainCase(static_cast<int>(st.range(0)));
  regressor::Derived d = regressor::deriveRegressor(c);
  for (auto _ : st) benchmark::DoNotOptimize(regressor::identityResidual(d.p, d.tau));
}

BENCHMARK(derive)->DenseRange(2, 8, 2)->Unit(benchmark::kMillisecond);
BENCHMARK(identityCheck)->DenseRange(2, 8, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
