#include "robosolve/batch/run.hpp"

#include <cstdio>
#include <filesystem>
#include <map>
#include <set>

#include <unistd.h>

#include "robosolve/batch/printer.hpp"
#include "robosolve/batch/workers.hpp"
#include "robosolve/problems/registry.hpp"

namespace robosolve::batch {

std::vector<std::pair<std::string, std::string>> fileOptionsSet(const std::string& kind) {
  std::vector<std::pair<std::string, std::string>> out;
  for (problems::Kind* k : problems::kinds()) {
    if (!kind.empty() && k->name() != kind) continue;
    for (const problems::Flag& f : k->flags())
      if (auto* s = std::get_if<std::string*>(&f.target); s && !f.file.empty() && !(*s)->empty())
        if (std::find(out.begin(), out.end(), std::make_pair(f.name, **s)) == out.end()) out.emplace_back(f.name, **s);
  }
  return out;
}

namespace {

// The extension a file option adds to a directory (".svg" for --plot), from the kinds' flags.
std::string extensionOf(const std::string& option) {
  for (problems::Kind* k : problems::kinds())
    for (const problems::Flag& f : k->flags())
      if (f.name == option && !f.file.empty()) return f.file;
  return "";
}

}  // namespace

void checkFileOptions(const Batch& b, const std::vector<std::pair<std::string, std::string>>& fileOptions) {
  // never two outputs to one file, never an output over an input case: each case's files, as it will name them
  namespace fs = std::filesystem;
  const auto canonical = [](const std::string& path) {
    std::error_code ec;
    const fs::path p = fs::weakly_canonical(path, ec);
    return ec ? fs::path(path).lexically_normal() : p;
  };
  std::set<fs::path> inputs;
  for (const CaseItem& it : b.items)
    if (it.file != kStdinName) inputs.insert(canonical(it.file));
  for (const CaseItem& it : b.items) {
    std::map<fs::path, std::string> written;  // this case's output files -> the option naming it
    for (const auto& [name, value] : fileOptions) {
      const fs::path path = canonical(problems::outputPath(value, it.name, extensionOf(name)));
      if (inputs.count(path))
        throw CommandLineError(name + " " + value + " would write over the case file " + path.string());
      if (auto [at, fresh] = written.emplace(path, name); !fresh)
        throw CommandLineError(at->second + " and " + name + " name the same file " + path.string());
    }
  }
  bool perCase = false;
  for (const auto& [name, value] : fileOptions) {
    perCase = perCase || problems::namesFilePerCase(value);
    if (!problems::namesFilePerCase(value) && b.items.size() > 1)
      throw CommandLineError(name + " " + value + " names one file, but there are " + std::to_string(b.items.size()) +
                             " cases: give a directory (" + name + " out/) or a pattern with {} for the case name");
  }
  if (!perCase) return;
  std::map<std::string, std::string> seen;  // case name -> source
  for (const CaseItem& it : b.items) {
    if (!it.root) continue;
    auto [at, fresh] = seen.emplace(it.name, it.source);
    if (!fresh)
      throw CommandLineError("the cases " + at->second + " and " + it.source + " would write the same output files (" +
                             it.name + "): use a {} pattern in separate runs, or rename one");
  }
}

int run(const std::vector<std::string>& paths, const RunOptions& options) {
  const Batch b = loadBatch(expandPaths(paths, options.directories), stdin, options.maxInputBytes);
  try {
    checkFileOptions(b, options.fileOptions);
  } catch (const Error& e) {
    std::fprintf(stderr, "robosolve: %s\n", e.what());
    return static_cast<int>(e.exitCode());
  }
  const size_t n = b.items.size();
  const Format format = options.settings.format;
  PrinterSetup setup;
  setup.cases = n;
  setup.format = format;
  setup.singleObject = b.singleObject;
  setup.progress = n > 50 && ::isatty(STDERR_FILENO);
  setup.summary = format == Format::Jsonl || setup.progress;
  Printer printer(setup);
  Settings settings = options.settings;
  settings.common.fileErrorsAsNotes = n > 1;  // one case that cannot be drawn does not fail a batch
  auto solve = [&](size_t k) { return solveItem(b.items[k], settings); };
  const int jobs = static_cast<int>(std::min<size_t>(static_cast<size_t>(std::max(options.jobs, 1)), n));
  // several cases: in workers, so that a case that stalls or aborts (GMP out of memory) takes no other with it
  const bool inWorkers = jobs > 1 || (n > 1 && options.caseSeconds > 0);
  if (!inWorkers) {
    for (size_t k = 0; k < n; ++k) printer.deliver(k, solve(k));
  } else {
    CaseWork work;
    work.solve = solve;
    work.fail = [&](size_t k, const Failure& f) {
      CaseItem failed = b.items[k];
      failed.root.reset();
      failed.failure = f;
      return solveItem(failed, settings);
    };
    work.deliver = [&](size_t k, Outcome o) { printer.deliver(k, std::move(o)); };
    work.caseSeconds = options.caseSeconds;
    work.stop = [] { return std::ferror(stdout) != 0; };  // a closed pipe (| head): no case is worth solving
    solveInWorkers(n, jobs, work);
  }
  return printer.finish();
}

}  // namespace robosolve::batch
