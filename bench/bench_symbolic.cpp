// Symbolic derivation of M(q) and c(q, qdot) (with S) for nR planar chains, fully symbolic parameters.
#include <benchmark/benchmark.h>

#include "robosolve/model/dynamics.hpp"

using namespace robosolve;

static model::Robot chain(int n, model::Coordinates coords) { return model::genericRevoluteChain(n, coords); }

static void inertiaMatrix(benchmark::State& st, model::Coordinates coords) {
  model::Robot r = chain(static_cast<int>(st.range(0)), coords);
  for (auto _ : st) benchmark::DoNotOptimize(model::sumMatrices(model::linkInertiaMatrices(r)));
}

static void inertiaAndCoriolis(benchmark::State& st, model::Coordinates coords) {
  model::Robot r = chain(static_cast<int>(st.range(0)), coords);
  auto inCoef = model::coefficientVariables(r);
  for (auto _ : st) {
    auto M = model::sumMatrices(model::linkInertiaMatrices(r));
    benchmark::DoNotOptimize(model::coriolisTerms(M, inCoef));
  }
}

BENCHMARK_CAPTURE(inertiaMatrix, dh, model::Coordinates::DH)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(inertiaMatrix, absolute, model::Coordinates::Absolute)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(inertiaAndCoriolis, dh, model::Coordinates::DH)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_CAPTURE(inertiaAndCoriolis, absolute, model::Coordinates::Absolute)->DenseRange(2, 12, 2)->Unit(benchmark::kMillisecond);
BENCHMARK_MAIN();
