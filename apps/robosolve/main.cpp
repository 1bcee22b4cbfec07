// robosolve: the command line. It only parses arguments, calls the library and prints.
// One subcommand per registered problem kind, plus `solve` (any kind, batch).
#include <algorithm>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"

namespace {

using namespace robosolve;

struct Output {
  bool json = false, latex = false;
  io::PrintOptions print;
};

// Solves every case of every file; prints results to stdout and one line per error to stderr.
int run(const std::vector<std::string>& files, const std::string& kind, const problems::CommonOptions& common,
        const Output& out) {
  int status = 0;
  nlohmann::json all = nlohmann::json::array();
  bool single = files.size() == 1, first = true;
  auto fail = [&](const std::string& source, const std::string& file, const Error& e) {
    std::cerr << file << ": " << e.what() << "\n";
    if (out.json) all.push_back({{"source", source}, {"error", {{"path", e.where()}, {"message", e.message()}}}});
    status = std::max(status, static_cast<int>(e.exitCode()));
  };
  for (const auto& path : files) {
    try {
      io::CaseFile file = io::loadCaseFile(path);
      single = single && file.json.is_object();
      for (const io::Node& root : io::casesOf(file)) {
        const std::string source = path + root.path();
        try {
          problems::Solution s = problems::solveCase(root, kind, common);
          problems::writeFiles(s);
          s.report.source = source;
          if (out.json) {
            all.push_back(io::toJson(s.report));
          } else {
            if (!first) std::cout << "\n";
            std::cout << (out.latex ? io::toLatex(s.report, out.print) : io::toText(s.report, out.print));
          }
          first = false;
        } catch (const Error& e) {
          fail(source, path, e);
        }
      }
    } catch (const Error& e) {
      single = false;
      fail(path, path, e);
    }
  }
  if (out.json) std::cout << (single && all.size() == 1 ? all[0] : all).dump(2) << "\n";
  return status;
}

// Binds a kind's flags (plain data from the library) to CLI11 options of its subcommand.
void addKindFlags(CLI::App* sub, const std::vector<problems::Flag>& flags) {
  std::map<std::string, CLI::Option*> added;
  for (const auto& f : flags) {
    CLI::Option* opt = std::visit(
        [&](auto* target) -> CLI::Option* {
          if constexpr (std::is_same_v<decltype(target), bool*>)
            return sub->add_flag(f.name, *target, f.help);
          else
            return sub->add_option(f.name, *target, f.help);
        },
        f.target);
    added[f.name] = opt;
  }
  for (const auto& f : flags)
    if (!f.needs.empty() && added.count(f.needs)) added[f.name]->needs(added[f.needs]);
}

// `solve` passes every kind's on/off flags through (--dynamics, --simulate, ...).
void addBatchFlags(CLI::App* sub) {
  std::map<std::string, std::pair<std::string, std::vector<bool*>>> byName;
  for (problems::Kind* k : problems::kinds())
    for (const auto& f : k->flags())
      if (auto* b = std::get_if<bool*>(&f.target); b && f.name != "--steps") {
        auto& [help, targets] = byName[f.name];
        if (help.empty()) help = k->name() + " cases: " + f.help;
        targets.push_back(*b);
      }
  for (auto& [name, entry] : byName) {
    std::vector<bool*> targets = entry.second;
    sub->add_flag_callback(name, [targets] { for (bool* t : targets) *t = true; }, entry.first);
  }
}

}  // namespace

const char* const kExitCodes =
    "Exit status: 0 solved; 1 bad input or unsolvable case (one line FILE: json.path: message on stderr per\n"
    "error, the other cases are still solved); 2 bad command line.";

int main(int argc, char** argv) {
  CLI::App app{"robosolve: Robotics 2 exam problems (robot dynamics and control) from JSON case files"};
  app.footer(kExitCodes);
  app.set_version_flag("--version", std::string("robosolve ") + ROBOSOLVE_VERSION);
  app.require_subcommand(1);

  std::vector<std::string> files;
  problems::CommonOptions common;
  Output out;
  std::string notation = "exam";
  auto addCommon = [&](CLI::App* sub) {
    sub->add_option("cases", files, "case files (JSON: one case or an array of cases)")->required();
    sub->add_flag("--json", out.json, "JSON output: one object per case (an array for several)");
    sub->add_flag("--latex", out.latex, "LaTeX output, ready to paste into a report");
    sub->add_option("--precision", out.print.precision, "decimals of printed numbers")
        ->check(CLI::Range(0, 17))
        ->capture_default_str();
    sub->add_option("--notation", notation, "exam (c1, s12, c_{2-1}) or full (cos(q1), ...)")
        ->check(CLI::IsMember({"exam", "full"}))
        ->capture_default_str();
    sub->footer(kExitCodes);
  };

  for (problems::Kind* k : problems::kinds()) {
    CLI::App* sub = app.add_subcommand(k->name(), k->help());
    addCommon(sub);
    addKindFlags(sub, k->flags());
  }
  CLI::App* solve = app.add_subcommand("solve", "solve case files of any problem kind (batch)");
  addCommon(solve);
  solve->add_flag("--steps", common.steps, "show the derivation, step by step");
  addBatchFlags(solve);

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    // `robosolve inertiaa x.json`: CLI11 says "A subcommand is required"; name the word it did not know
    std::vector<std::string> names;
    for (const problems::Kind* k : problems::kinds()) names.push_back(k->name());
    if (argc > 1 && argv[1][0] != '-' && argv[1] != std::string("solve") &&
        std::find(names.begin(), names.end(), argv[1]) == names.end()) {
      std::cerr << "robosolve: unknown subcommand '" << core::oneLine(argv[1]) << "' (kinds: " << core::join(names, ", ")
                << "; or solve, for any kind)\nRun with --help for more information.\n";
      return static_cast<int>(ExitCode::BadCommandLine);
    }
    app.exit(e);
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  if (out.json && out.latex) {
    std::cerr << "robosolve: choose one of --json and --latex\n";
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  out.print.fullNotation = notation == "full";
  std::string kind = app.got_subcommand(solve) ? "" : app.get_subcommands().front()->get_name();
  return run(files, kind, common, out);
}
