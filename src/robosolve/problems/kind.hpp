#pragma once
// A problem kind, described once in its own folder: its name, one-line help, docs page, its own options
// (as plain flags the command line binds), its case reader and its solver. The library knows no CLI.
#include <functional>
#include <string>
#include <variant>
#include <vector>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"

namespace robosolve::problems {

/// A file a solver produced (an SVG plot, CSV samples). Solvers return files; they are written in one
/// place after solving (writeFiles), which also notes "<what> written to <path>".
struct OutputFile {
  std::string path;
  std::string content;
  std::string what;  // "plot", "simulated q(t) (2001 samples)"
};

/// What a solver returns: its results, and the files its options asked for.
struct Solution {
  io::Report report;
  std::vector<OutputFile> files;
  std::vector<std::string> filesLeftOut = {};  // fileErrorsAsNotes: why a file is not written ("robot: --plot: ...")
};

/// Options every kind has (its own options struct has a `steps` field too, set from here).
struct CommonOptions {
  bool steps = false;  // the derivation, step by step
  std::string caseName;  // names this case's output files (outputPath): "ex1-inertia", "arr-2" ("" = "case")
  bool fileErrorsAsNotes = false;  // a batch: a case that cannot give a --plot/--csv file is solved without it
  bool withoutFiles = false;       // the file options left out (how such a case is solved again)
};

/// A command-line flag of a kind, as data: `target` is a field of the kind's own options struct.
struct Flag {
  Flag(std::string name, std::string help, std::variant<bool*, std::string*> target, std::string needs = "",
       std::string file = "")
      : name(std::move(name)), help(std::move(help)), target(target), needs(std::move(needs)), file(std::move(file)) {}
  std::string name;  // "--plot"
  std::string help;
  std::variant<bool*, std::string*> target;
  std::string needs;  // another flag of the same kind this one needs ("--plot"), or ""
  std::string file;   // the extension of the file this option names (".svg", ".csv"), "" if none: see outputPath
};

/// The file a file option (`--plot VALUE`) names for the case `caseName`: a VALUE with "{}" gets the name
/// in its place (`out/{}-arm.svg`); a directory (`out/`, or an existing one) gets `<name><extension>` in
/// it; any other VALUE is the file itself.
std::string outputPath(const std::string& value, const std::string& caseName, const std::string& extension);
/// Whether VALUE names one file per case (a "{}" pattern or a directory) rather than one file.
bool namesFilePerCase(const std::string& value);

class Kind {
 public:
  virtual ~Kind() = default;
  virtual const std::string& name() const = 0;  // the subcommand and the case's "problem"
  virtual const std::string& help() const = 0;  // one line for --help
  virtual const std::string& docs() const = 0;  // the docs page, relative to the repository root
  /// The kind's own flags, bound to its options (one instance per process, set by the command line).
  virtual std::vector<Flag> flags() = 0;
  /// Reads, validates and solves one case whose root is `root` (paths relative to the case).
  virtual Solution solve(const io::Node& root, const CommonOptions& common) const = 0;
  /// Reads and validates one case without solving it (the reader only): throws what solve would on bad input.
  virtual void validate(const io::Node& root) const = 0;
  /// The fields of the kind's case root (its reader checks them; `robosolve schema` is generated from them).
  virtual const io::Table* caseTable() const { return nullptr; }
};

/// A kind from its case reader, its options struct (with a `bool steps`) and its solver.
template <class Case, class Options>
class KindOf final : public Kind {
 public:
  using Reader = Case (*)(const io::Node&);
  using Solver = Solution (*)(const Case&, const Options&);
  using Flags = std::vector<Flag> (*)(Options&);
  KindOf(std::string name, std::string help, std::string docs, Reader read, Solver solve, Flags flags,
         const io::Table* table = nullptr)
      : name_(std::move(name)), help_(std::move(help)), docs_(std::move(docs)), read_(read), solve_(solve),
        flags_(flags), table_(table) {}
  const std::string& name() const override { return name_; }
  const std::string& help() const override { return help_; }
  const std::string& docs() const override { return docs_; }
  std::vector<Flag> flags() override { return flags_(options_); }
  Solution solve(const io::Node& root, const CommonOptions& common) const override {
    Options o = options_;
    o.steps = o.steps || common.steps;
    for (const Flag& f : flags_(o))  // the same flags bound to this case's copy: per-case file names
      if (auto* s = std::get_if<std::string*>(&f.target); s && !f.file.empty() && !(*s)->empty())
        **s = common.withoutFiles ? "" : outputPath(**s, common.caseName, f.file);
    return solve_(read_(root), o);
  }
  void validate(const io::Node& root) const override { (void)read_(root); }
  Options& options() { return options_; }
  const io::Table* caseTable() const override { return table_; }

 private:
  std::string name_, help_, docs_;
  Reader read_;
  Solver solve_;
  Flags flags_;
  const io::Table* table_;
  Options options_;
};

/// A kind's simulation: run when `simulate`, or when --plot or --csv ask for its files (then an error of the
/// simulation is FileOptionError::simulationCannotRun: the answer holds without the files).
template <class Run>
void runSimulation(bool simulate, const std::string& plot, const std::string& csv, Run run) {
  if (simulate) {
    run();
    return;
  }
  if (plot.empty() && csv.empty()) return;
  try {
    run();
  } catch (const Error& e) {
    throw FileOptionError::simulationCannotRun(plot.empty() ? "--csv" : "--plot", e);
  }
}

}  // namespace robosolve::problems
