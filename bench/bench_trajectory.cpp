// Uniform time scaling of a 2R motion to relative 1e-9 (grid 2000 per segment + Brent refinement),
// and the whole solve of a bundled case (symbolic tau per segment included).
#include <benchmark/benchmark.h>

#include <string>

#include <nlohmann/json.hpp>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/trajectory/scaling.hpp"
#include "robosolve/problems/trajectory/trajectory.hpp"

using namespace robosolve;
using namespace robosolve::trajectory;

namespace {

// cases/trajectory/cubic-2r-gravity.json
const char* kCubic2R = R"({"problem": "trajectory",
 "values": {"g0": 9.81, "l1": 1, "l2": 0.8, "m1": 10, "m2": 6},
 "robot": {"joints": [{"l": "l1", "dc": "l1/2", "m": "m1", "I": "m1*l1^2/12"},
                      {"l": "l2", "dc": "l2/2", "m": "m2", "I": "m2*l2^2/12"}],
           "gravity": [0, "-g0"]},
 "trajectory": {"T": 1, "joints": [{"profile": "cubic", "q_i": 0, "q_f": "pi/2"},
                                   {"profile": "cubic", "q_i": "pi/2", "q_f": 0}]},
 "at": [0, "1/2", 1],
 "bounds": {"tau_max": [200, 60]}})";

nlohmann::json caseJson(const std::string&) { return nlohmann::json::parse(kCubic2R); }

void BM_UniformScaling2R(benchmark::State& state) {
  auto j = caseJson("cubic-2r-gravity.json");
  TrajectoryCase c = readTrajectoryCase(io::Node(j, ""));
  auto ev = MotionEvaluator::make(*c.trajectory, symbolicModel(c), c.friction, c.common.values);
  Bounds b{{200.0, 60.0}, {-200.0, -60.0}, {std::nullopt, std::nullopt}, {std::nullopt, std::nullopt}};
  for (auto _ : state) benchmark::DoNotOptimize(uniformScaling(*ev, b).k);
}
BENCHMARK(BM_UniformScaling2R)->Unit(benchmark::kMillisecond);

void BM_SolveCubic2R(benchmark::State& state) {
  auto j = caseJson("cubic-2r-gravity.json");
  TrajectoryCase c = readTrajectoryCase(io::Node(j, ""));
  for (auto _ : state) benchmark::DoNotOptimize(solveTrajectory(c, TrajectoryOptions{}).report.sections.size());
}
BENCHMARK(BM_SolveCubic2R)->Unit(benchmark::kMillisecond);

}  // namespace

BENCHMARK_MAIN();
