#include "robosolve/problems/solve.hpp"

#include <functional>
#include <map>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/problems/inertia/inertia.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "robosolve/problems/tasks/tasks.hpp"

namespace robosolve::problems {
namespace {

using Solver = std::function<io::Report(const io::Node&, const SolveOptions&)>;

const std::vector<std::pair<std::string, Solver>>& solvers() {
  static const std::vector<std::pair<std::string, Solver>> table = {
      {"inertia",
       [](const io::Node& root, const SolveOptions& o) {
         return inertia::solveInertia(inertia::readInertiaCase(root), {o.dynamics, o.steps, o.plot});
       }},
      {"tasks",
       [](const io::Node& root, const SolveOptions& o) {
         return tasks::solveTasks(tasks::readTasksCase(root), {o.steps, o.plot, o.plotScheme});
       }},
      {"pdgain",
       [](const io::Node& root, const SolveOptions& o) {
         return pdgain::solvePdgain(pdgain::readPdgainCase(root), {o.simulate, o.plot, o.csv, {}});
       }},
  };
  return table;
}

}  // namespace

std::vector<std::string> problemKinds() {
  std::vector<std::string> out;
  for (const auto& [k, s] : solvers()) out.push_back(k);
  return out;
}

io::Report solveCase(const io::Node& root, const std::string& expected, const SolveOptions& opt) {
  root.requireObject();
  std::string kind = root.at("problem").string();
  const std::string kinds = core::join(problemKinds(), ", ");
  for (const auto& [k, solve] : solvers()) {
    if (k != kind) continue;
    if (!expected.empty() && expected != kind)
      throw InputError(root.childPath("problem"), "this is a '" + kind + "' case: run `robosolve " + kind +
                                                      "` or `robosolve solve`");
    return solve(root, opt);
  }
  throw InputError(root.childPath("problem"), "unknown problem kind \"" + kind + "\" (expected one of: " + kinds + ")");
}

}  // namespace robosolve::problems
