#pragma once
// One entry point for every problem kind: a case's JSON -> its Report.
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"

namespace robosolve::problems {

/// Options that the command line may set on top of the case file.
struct SolveOptions {
  bool dynamics = false;   // inertia: also c, S, g
  bool steps = false;      // every kind: the intermediate quantities of the derivation
  std::string plot;        // an SVG file to draw into, where the kind has a picture
  std::string plotScheme;  // tasks: the scheme whose resulting velocities are drawn
  bool simulate = false;   // pdgain: closed-loop simulation
  std::string csv;         // pdgain: a CSV file for the simulated q(t)
};

/// The problem kinds robosolve solves, in the order `--help` lists them.
std::vector<std::string> problemKinds();

/// Solves one case. `expected` is the subcommand's kind ("" accepts any kind).
io::Report solveCase(const io::Node& root, const std::string& expected, const SolveOptions& opt);

}  // namespace robosolve::problems
