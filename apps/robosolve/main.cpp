// robosolve: the command line. It only parses arguments, calls the library and prints.
// One subcommand per registered problem kind, plus `solve` (any kind, batch).
#include <algorithm>
#include <cerrno>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <iostream>
#include <map>

#include <CLI/CLI.hpp>

#include "robosolve/check/check.hpp"
#include "robosolve/batch/run.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/latex.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/problems/schema.hpp"

#include "cli_docs.hpp"
#include "sanitized.hpp"

namespace {

using namespace robosolve;

struct Output {
  bool json = false, latex = false, jsonl = false;
  bool latexDocument = false;  // one complete document of every case
  int jobs = 1;
  double caseTimeout = 60;
  std::size_t maxInputMb = io::kMaxCaseBytes >> 20;
  io::PrintOptions print;
};

// Solves every case of every path (the library's batch runner: order, --jsonl streaming, --jobs workers).
int run(const std::vector<std::string>& files, const std::string& kind, const problems::CommonOptions& common,
        const Output& out) {
  batch::RunOptions run;
  run.settings = {kind, common, batch::Format::Text, out.print};
  if (out.json) run.settings.format = batch::Format::Json;
  if (out.latex) run.settings.format = batch::Format::Latex;
  if (out.jsonl) run.settings.format = batch::Format::Jsonl;
  if (out.latexDocument) run.settings.format = batch::Format::LatexDocument;
  run.directories = kind.empty();
  run.jobs = out.jobs;
  run.caseSeconds = out.caseTimeout;
  run.maxInputBytes = out.maxInputMb << 20;
  run.fileOptions = batch::fileOptionsSet(kind);
  return batch::run(files, run);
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
            return sub->add_option(f.name, *target, f.help + (f.file.empty() ? "" : " (several cases: DIR/ or a pattern with {})"));
        },
        f.target);
    added[f.name] = opt;
  }
  for (const auto& f : flags)
    if (!f.needs.empty() && added.count(f.needs)) added[f.name]->needs(added[f.needs]);
}

// `solve` passes every kind's options through: flags (--dynamics, --simulate) and values (--plot DIR/,
// --csv DIR/, --plot-scheme S), each set in every kind that has it.
void addBatchFlags(CLI::App* sub) {
  struct Shared {
    std::string help, kinds, needs;
    std::vector<bool*> flags;
    std::vector<std::string*> values;
  };
  std::map<std::string, Shared> byName;
  for (problems::Kind* k : problems::kinds())
    for (const auto& f : k->flags()) {
      if (f.name == "--steps") continue;
      Shared& s = byName[f.name];
      if (s.help.empty()) s.help = f.help + (f.file.empty() ? "" : " (several cases: DIR/ or a pattern with {})");
      s.kinds += (s.kinds.empty() ? "" : ", ") + k->name();
      s.needs = f.needs;
      if (auto* b = std::get_if<bool*>(&f.target)) s.flags.push_back(*b);
      if (auto* v = std::get_if<std::string*>(&f.target)) s.values.push_back(*v);
    }
  std::map<std::string, CLI::Option*> added;
  for (auto& [name, s] : byName) {
    const std::string help = s.kinds + " cases: " + s.help;
    if (!s.flags.empty())
      added[name] = sub->add_flag_callback(name, [t = s.flags] { for (bool* b : t) *b = true; }, help);
    else
      added[name] = sub->add_option_function<std::string>(
          name, [t = s.values](const std::string& v) { for (std::string* x : t) *x = v; }, help);
  }
  for (auto& [name, s] : byName)
    if (!s.needs.empty() && added.count(s.needs)) added[name]->needs(added[s.needs]);
}

}  // namespace

const char* const kExitCodes =
    "Exit status: 0 solved; 1 bad input or unsolvable case (one line FILE: json.path: message on stderr per\n"
    "error, the other cases are still solved); 2 bad command line.";

namespace {

int runCommand(int argc, char** argv) {
  CLI::App app{"robosolve: Robotics 2 exam problems (robot dynamics and control) from JSON case files"};
  app.footer(kExitCodes);
  app.set_version_flag("--version", std::string("robosolve ") + ROBOSOLVE_VERSION);
  app.require_subcommand(1);

  std::vector<std::string> files;
  problems::CommonOptions common;
  Output out;
  std::string notation = "exam";
  const auto addMaxInput = [&](CLI::App* sub) {
    sub->add_option("--max-input-mb", out.maxInputMb, "the largest case file or standard input read, in MB")
        ->check(CLI::Range(1, 4096))
        ->capture_default_str();
  };
  auto addCommon = [&](CLI::App* sub) {
    sub->add_option("cases", files, "case files (JSON: one case or an array of cases; - reads standard input)")->required();
    sub->add_flag("--json", out.json, "JSON output: one object per case (an array for several)");
    sub->add_flag("--latex", out.latex, "LaTeX output, ready to paste into a report (needs amsmath)");
    sub->add_flag("--latex-document", out.latexDocument, "LaTeX output as a complete document (pdflatex)");
    sub->add_flag("--jsonl", out.jsonl, "JSON Lines: one compact object per case, printed as it is solved");
    sub->add_option("--jobs", out.jobs, "solve in N worker processes (output order kept)")
        ->check(CLI::Range(1, 256))
        ->capture_default_str();
    sub->add_option("--case-timeout", out.caseTimeout,
                    "with several cases: stop a case after S seconds, the others go on (0: no limit)")
        ->check(CLI::Range(0.0, 86400.0))
        ->capture_default_str();
    addMaxInput(sub);
    sub->add_option("--precision", out.print.precision, "decimals of printed numbers")
        ->check(CLI::Range(0, 17))
        ->capture_default_str();
    sub->add_option("--notation", notation, "exam (c1, s12, c_{2-1}) or full (cos(q1), ...)")
        ->check(CLI::IsMember({"exam", "full"}))
        ->capture_default_str();
    sub->footer(kExitCodes);
  };

  // Only the subcommand named first gets its options: building every kind's is a third of the start-up of
  // a small case. --help, a mistyped name and the generator (completion, man page) get them all.
  std::vector<std::string> commands{"solve", "check", "schema"};
  for (const problems::Kind* k : problems::kinds()) commands.push_back(k->name());
  const std::string named = argc > 1 ? argv[1] : "";
  const bool onlyNamed = std::find(commands.begin(), commands.end(), named) != commands.end();
  const auto built = [&](const std::string& name) { return !onlyNamed || name == named; };

  for (problems::Kind* k : problems::kinds()) {
    CLI::App* sub = app.add_subcommand(k->name(), k->help());
    if (!built(k->name())) continue;
    addCommon(sub);
    addKindFlags(sub, k->flags());
  }
  CLI::App* solve = app.add_subcommand("solve", "solve cases of any problem kind: files, directories (every *.json under them, sorted), - (batch)");
  if (built("solve")) {
    addCommon(solve);
    solve->add_flag("--steps", common.steps, "show the derivation, step by step");
    addBatchFlags(solve);
  }
  // `check`: validates cases (the kinds' readers only); a case with "expect" is solved and compared.
  check::CheckOptions checkOpt;
  CLI::App* checkCmd = app.add_subcommand("check", "validate case files without solving; compare a case's \"expect\" "
                                                   "with robosolve's answer (docs/check.md)");
  if (built("check")) {
    checkCmd->add_option("cases", files, "case files, directories (every *.json under them), - (standard input)")->required();
    checkCmd->add_flag("--json", out.json, "JSON output: one object per case (an array for several)");
    checkCmd->add_option("--rtol", checkOpt.rtol, "relative tolerance of numbers and of expressions at random points")
        ->check(CLI::Validator(
            [](std::string& text) -> std::string {
              char* end = nullptr;
              const double x = std::strtod(text.c_str(), &end);
              const bool number = !text.empty() && end != text.c_str() && *end == '\0';
              return number && x >= 0 && x <= 1 ? "" : "expected a number in [0, 1], got '" + text + "'";  // not nan
            },
            "NUMBER in [0, 1]"))
        ->capture_default_str();
    checkCmd->add_flag("--steps", common.steps, "solve with the derivation (to compare \"steps\")");
    addMaxInput(checkCmd);
    addBatchFlags(checkCmd);
  }
  checkCmd->footer("Exit status: 0 every case valid and every expected entry matches; 1 otherwise (one line\n"
                   "FILE: json.path: message on stderr per problem); 2 bad command line.");
  std::string schemaKind;
  std::vector<std::string> kindNames(commands.begin() + 3, commands.end());
  CLI::App* schema = app.add_subcommand("schema", "print the JSON Schema (draft 2020-12) of the case files (docs/schema.md)");
  if (built("schema")) schema->add_option("kind", schemaKind, "only this problem kind's cases")->check(CLI::IsMember(kindNames));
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
    // `robosolve inertiaa x.json`: CLI11 says "A subcommand is required"; name the word it did not know
    const std::vector<std::string>& names = kindNames;
    if (argc > 1 && argv[1][0] != '-' && argv[1] != std::string("generate") &&
        std::find(commands.begin(), commands.end(), argv[1]) == commands.end()) {
      std::cerr << "robosolve: unknown subcommand '" << core::oneLine(argv[1]) << "'" << core::didYouMean(argv[1], commands)
                << " (kinds: " << core::join(names, ", ")
                << "; or solve, for any kind)\nRun with --help for more information.\n";
      return static_cast<int>(ExitCode::BadCommandLine);
    }
    app.exit(e);
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  if (app.got_subcommand(schema)) {
    std::cout << problems::caseSchema(schemaKind).dump(2) << "\n";
    return 0;
  }
  if (app.got_subcommand(generate)) return cli_docs::runGenerate(app, *generate, std::cout);
  if (out.json + out.latex + out.jsonl + out.latexDocument > 1) {
    std::cerr << "robosolve: choose one of --json, --jsonl, --latex and --latex-document\n";
    return static_cast<int>(ExitCode::BadCommandLine);
  }
  out.print.fullNotation = notation == "full";
  if (app.got_subcommand(checkCmd)) {
    checkOpt.maxInputBytes = out.maxInputMb << 20;
    return check::checkFiles(files, common, checkOpt, out.json, std::cout, std::cerr);
  }
  std::string kind = app.got_subcommand(solve) ? "" : app.get_subcommands().front()->get_name();
  return run(files, kind, common, out);
}

}  // namespace

int main(int argc, char** argv) {
  const int status = runCommand(argc, argv);
  // The output flushed, the process ends without running the static destructors of GiNaC, CLN and the
  // rest (a tenth of a small case's instructions); instrumented builds need the normal exit.
  errno = 0;
  std::cout.flush();
  const bool written = std::fflush(stdout) == 0 && !std::ferror(stdout) && std::cout.good();
  const int why = errno;
  std::fflush(nullptr);
  // output lost (a full disk, a closed stdout) is never a success
  if (!written) {
    std::fprintf(stderr, "robosolve: cannot write the output to standard output%s%s\n", why ? ": " : "",
                 why ? std::strerror(why) : "");
    if (status == 0) return static_cast<int>(ExitCode::BadInput);
  }
#if defined(ROBOSOLVE_INSTRUMENTED)
  return status;
#else
  std::_Exit(status);
#endif
}
