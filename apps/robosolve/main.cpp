// robosolve: the command line. It only parses arguments, calls the library and prints.
// One subcommand per registered problem kind, plus `solve` (any kind, batch).
#include <algorithm>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "robosolve/check/check.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/latex.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/problems/schema.hpp"

#include "cli_docs.hpp"

namespace {

using namespace robosolve;

struct Output {
  bool json = false, latex = false;
  bool latexDocument = false;  // one complete document of every case
  io::PrintOptions print;
};

// Solves every case of every file; prints results to stdout and one line per error to stderr.
int run(const std::vector<std::string>& files, const std::string& kind, const problems::CommonOptions& common,
        const Output& out) {
  int status = 0;
  nlohmann::json all = nlohmann::json::array();
  std::vector<io::Report> reports;  // --latex-document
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
          } else if (out.latexDocument) {
            reports.push_back(std::move(s.report));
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
  if (out.latexDocument && !reports.empty()) std::cout << io::toLatexDocument(reports, out.print);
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
    sub->add_flag("--latex", out.latex, "LaTeX output, ready to paste into a report (needs amsmath)");
    sub->add_flag("--latex-document", out.latexDocument, "LaTeX output as a complete document (pdflatex)");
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
  // `check`: validates cases (the kinds' readers only); a case with "expect" is solved and compared.
  check::CheckOptions checkOpt;
  CLI::App* checkCmd = app.add_subcommand("check", "validate case files without solving; compare a case's \"expect\" "
                                                   "with robosolve's answer (docs/check.md)");
  checkCmd->add_option("cases", files, "case files (JSON: one case or an array of cases)")->required();
  checkCmd->add_flag("--json", out.json, "JSON output: one object per case (an array for several)");
  checkCmd->add_option("--rtol", checkOpt.rtol, "relative tolerance of numbers and of expressions at random points")
      ->check(CLI::Range(0.0, 1.0))
      ->capture_default_str();
  checkCmd->add_flag("--steps", common.steps, "solve with the derivation (to compare \"steps\")");
  addBatchFlags(checkCmd);
  checkCmd->footer("Exit status: 0 every case valid and every expected entry matches; 1 otherwise (one line\n"
                   "FILE: json.path: message on stderr per problem); 2 bad command line.");
  std::string schemaKind;
  std::vector<std::string> kindNames;
  for (const problems::Kind* k : problems::kinds()) kindNames.push_back(k->name());
  CLI::App* schema = app.add_subcommand("schema", "print the JSON Schema (draft 2020-12) of the case files (docs/schema.md)");
  schema->add_option("kind", schemaKind, "only this problem kind's cases")->check(CLI::IsMember(kindNames));
  CLI::App* generate = cli_docs::addGenerateCommand(app);  // hidden: completion script, man page

  try {
    app.parse(argc, argv);
  } catch (const CLI::CallForHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForAllHelp& e) {
    return app.exit(e);
  } catch (const CLI::CallForVersion& e) {
    return app.exit(e);
  } catch (const CLI::ParseError& e) {
    app.exit(e);
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  if (app.got_subcommand(schema)) {
    std::cout << problems::caseSchema(schemaKind).dump(2) << "\n";
    return 0;
  }
  if (app.got_subcommand(generate)) return cli_docs::runGenerate(app, *generate, std::cout);
  if (static_cast<int>(out.json) + static_cast<int>(out.latex) + static_cast<int>(out.latexDocument) > 1) {
    std::cerr << "robosolve: choose one of --json, --latex and --latex-document\n";
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  out.print.fullNotation = notation == "full";
  if (app.got_subcommand(checkCmd)) return check::checkFiles(files, common, checkOpt, out.json, std::cout, std::cerr);
  std::string kind = app.got_subcommand(solve) ? "" : app.get_subcommands().front()->get_name();
  return run(files, kind, common, out);
}
