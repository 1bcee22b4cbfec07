#pragma once
// A whole solving command: load the paths, check the output file options, solve every case (one case in this
// process; several in worker processes, jobs of them), print in input order. The CLI's one library call.
#include <string>
#include <vector>

#include "robosolve/batch/outcome.hpp"
#include "robosolve/io/case.hpp"

namespace robosolve::batch {

struct RunOptions {
  Settings settings;
  bool directories = false;  // a directory names every *.json under it (`solve`)
  int jobs = 1;              // worker processes (1: solve here when there is one case)
  /// With several cases, each is solved in a worker process and stopped after this many seconds (0: no limit;
  /// the cases after a slow or crashing one are still solved).
  double caseSeconds = 0;
  std::size_t maxInputBytes = io::kMaxCaseBytes;  // of each case file and of standard input
  /// The kinds' file options as given ("--plot" -> "out/"), to check before solving: a single file
  /// name is refused when the batch has several cases.
  std::vector<std::pair<std::string, std::string>> fileOptions;
};

/// Runs the command; returns the exit status (0, 1 when any case failed, 2 for a bad command line such
/// as `--plot arm.svg` with several cases). Prints to stdout and stderr.
int run(const std::vector<std::string>& paths, const RunOptions& options);

/// The file options that are set among the kinds' flags (all kinds, or only `kind`): name and value.
std::vector<std::pair<std::string, std::string>> fileOptionsSet(const std::string& kind);

/// Refuses (CommandLineError) a single-file option when the batch has several cases, and per-case names
/// that two cases share (`a/x.json` and `b/x.json` would both write `out/x.svg`).
void checkFileOptions(const Batch& b, const std::vector<std::pair<std::string, std::string>>& fileOptions);

}  // namespace robosolve::batch
