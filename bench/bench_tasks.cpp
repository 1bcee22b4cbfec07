// taskPrioritySolve on random tasks of 2 rows each, one task per priority level ("t0>t1>...>tk").
// Arguments: number of joints n, number of tasks.
#include <benchmark/benchmark.h>

#include <random>
#include <string>
#include <vector>

#include "robosolve/problems/task_space/priority.hpp"

namespace {

using robosolve::tasks::Scheme;
using robosolve::tasks::Task;

std::vector<Task> randomTasks(int n, int count, unsigned seed) {
  std::mt19937 gen(seed);
  std::normal_distribution<double> d;
  std::vector<Task> tasks;
  for (int k = 0; k < count; ++k) {
    Task t{"t" + std::to_string(k), Eigen::MatrixXd(2, n), Eigen::VectorXd(2)};
    for (Eigen::Index j = 0; j < n; ++j)
      for (Eigen::Index i = 0; i < 2; ++i) t.J(i, j) = d(gen);
    for (Eigen::Index i = 0; i < 2; ++i) t.v(i) = d(gen);
    tasks.push_back(std::move(t));
  }
  return tasks;
}

void BM_TaskPrioritySolve(benchmark::State& state) {
  const int n = static_cast<int>(state.range(0)), count = static_cast<int>(state.range(1));
  const auto tasks = randomTasks(n, count, 42);
  std::vector<std::string> names;
  for (const Task& t : tasks) names.push_back(t.name);
  Scheme scheme;
  for (const auto& name : names) {
    scheme.text += (scheme.text.empty() ? "" : ">") + name;
    scheme.levels.push_back({name});
  }
  for (auto _ : state) {
    auto sol = robosolve::tasks::taskPrioritySolve(tasks, scheme, {});
    benchmark::DoNotOptimize(sol.qdot.data());
  }
  state.SetLabel("n=" + std::to_string(n) + " tasks=" + std::to_string(count));
}

}  // namespace

BENCHMARK(BM_TaskPrioritySolve)
    ->ArgsProduct({{4, 10, 25, 50, 100}, {2, 5, 10}})
    ->ArgNames({"n", "tasks"})
    ->Unit(benchmark::kMicrosecond);

BENCHMARK_MAIN();
