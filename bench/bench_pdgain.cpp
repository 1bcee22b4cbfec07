// alpha = max_q ||dg/dq||_2 for nR vertical arms in DH coordinates (n = 2..6), with offsets and lateral CoM
// offsets so that no angle is special: the certified branch and bound over the n independent link angles.
// Counters: evals = evaluations of dg/dq per maximisation, boxes = boxes bounded, gap = certified upper
// bound / alpha - 1. BM_PdgainCase: the whole `pdgain` solve (symbolic U, g, dg/dq, alpha) for the same arms.
#include <benchmark/benchmark.h>

#include <cmath>
#include <string>

#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/pdgain/alpha.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"

namespace {

using namespace robosolve;

/// dg/dq of the vertical nR arm with link parameters as in bench_numeric's chainR, built by hand:
/// U = sum_k (A_k sin phi_k + B_k cos phi_k), phi_k = q_1 + ... + q_k + o_k, so
/// dg/dq = -sum_k (A_k sin phi_k + B_k cos phi_k) 1_k 1_k^T.
pdgain::NumericTrigMatrix arm(int n) {
  pdgain::NumericTrigMatrix H;
  H.variables = H.rows = H.cols = n;
  const double g0 = 9.81;
  for (int k = 0; k < n; ++k) {
    const double l = 0.5 + 0.05 * k, m = 2.0 - 0.1 * k, dc = 0.25 + 0.02 * k, dcy = 0.01 * k;
    double beyond = 0;
    for (int j = k + 1; j < n; ++j) beyond += 2.0 - 0.1 * j;
    double offset = 0;
    for (int j = 0; j <= k; ++j) offset += 0.1 * j;
    const double A = g0 * (m * dc + beyond * l), B = g0 * m * dcy;
    // A sin(x + o) + B cos(x + o) = (A cos o - B sin o) sin x + (A sin o + B cos o) cos x
    const double s = A * std::cos(offset) - B * std::sin(offset), c = A * std::sin(offset) + B * std::cos(offset);
    Eigen::MatrixXd ones = Eigen::MatrixXd::Zero(n, n);
    ones.topLeftCorner(k + 1, k + 1).setOnes();
    std::vector<int> angle(n, 0), powers(n, 0);
    for (int j = 0; j <= k; ++j) angle[j] = 1;
    H.terms.push_back({angle, true, powers, -s * ones});
    H.terms.push_back({angle, false, powers, -c * ones});
  }
  return H;
}

void BM_Alpha(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  const pdgain::NumericTrigMatrix H = arm(n);
  const std::vector<std::optional<std::array<double, 2>>> ranges(n);
  pdgain::TrigAlphaResult r;
  for (auto _ : state) {
    r = pdgain::maximizeTrigNorm(H, ranges);
    benchmark::DoNotOptimize(r.search.alpha);
  }
  state.counters["evals"] = static_cast<double>(r.search.evaluations);
  state.counters["boxes"] = static_cast<double>(r.search.boxes);
  state.counters["gap"] = r.search.upperBound / r.search.alpha - 1.0;
  state.counters["alpha"] = r.search.alpha;
}
BENCHMARK(BM_Alpha)->DenseRange(2, 6)->Unit(benchmark::kMillisecond);

void BM_PdgainCase(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0));
  nlohmann::json joints = nlohmann::json::array();
  for (int k = 0; k < n; ++k)
    joints.push_back({{"type", "R"}, {"l", 0.5 + 0.05 * k}, {"offset", 0.1 * k}, {"m", 2.0 - 0.1 * k},
                      {"dc", 0.25 + 0.02 * k}, {"dcy", 0.01 * k}, {"I", 0.05 + 0.01 * k}});
  nlohmann::json c = {{"problem", "pdgain"}, {"robot", {{"gravity", {0, -9.81}}, {"joints", joints}}}};
  for (auto _ : state) {
    io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(c, "")), {}).report;
    benchmark::DoNotOptimize(r.sections.size());
  }
}
BENCHMARK(BM_PdgainCase)->DenseRange(2, 6)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
