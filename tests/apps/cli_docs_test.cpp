// `robosolve generate bash-completion` and `robosolve generate man`: generated from the CLI's own option
// definitions, so every subcommand --help lists is in both, with its options; the script is valid bash and
// the page renders with groff; `cmake --install` installs the program, the page and the script.
#include <catch2/catch.hpp>

#include <cstdlib>
#include <filesystem>
#include <regex>

#include <unistd.h>

#include "support/run.hpp"

using robosolve::testing::runRobosolve;
using robosolve::testing::slurp;

namespace {

/// The subcommands `robosolve --help` lists.
std::vector<std::string> helpSubcommands() {
  const std::string help = runRobosolve("--help").out;
  const auto at = help.find("Subcommands:");
  REQUIRE(at != std::string::npos);
  std::vector<std::string> out;
  const std::string rest = help.substr(at);
  const std::regex re("\n  ([a-z]+) ");
  for (auto it = std::sregex_iterator(rest.begin(), rest.end(), re); it != std::sregex_iterator(); ++it) out.push_back((*it)[1]);
  return out;
}

std::string tempFile(const std::string& name, const std::string& text) {
  const std::string path = "/tmp/robosolve_cli_docs_" + std::to_string(::getpid()) + "_" + name;
  std::ofstream(path) << text;
  return path;
}

int shell(const std::string& cmd) {
  const int st = std::system(cmd.c_str());
  return WIFEXITED(st) ? WEXITSTATUS(st) : -1;
}

}  // namespace

TEST_CASE("the bash completion script is valid bash and offers every subcommand and its options", "[cli]") {
  auto r = runRobosolve("generate bash-completion");
  REQUIRE(r.status == 0);
  const std::string script = tempFile("completion.bash", r.out);
  CHECK(shell("bash -n " + script) == 0);
  const auto subs = helpSubcommands();
  CHECK(subs.size() >= 8);
  for (const auto& s : subs) {
    INFO(s);
    CHECK_THAT(r.out, Catch::Contains("    " + s + ")\n"));
  }
  CHECK_THAT(r.out, !Catch::Contains("    generate)"));  // hidden
  CHECK_THAT(r.out, Catch::Contains("--dynamics"));
  CHECK_THAT(r.out, Catch::Contains("compgen -W \"exam full\""));
  CHECK_THAT(r.out, Catch::Contains("complete -F _robosolve robosolve"));
  std::remove(script.c_str());
}

TEST_CASE("completing after `robosolve inertia --` offers inertia's flags, and a case file after the subcommand", "[cli]") {
  auto r = runRobosolve("generate bash-completion");
  REQUIRE(r.status == 0);
  const std::string script = tempFile("completion2.bash", r.out);
  const std::string dir = "/tmp/robosolve_cli_docs_dir_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/arm.json") << "{}";
  std::ofstream(dir + "/notes.txt") << "";
  const std::string out = dir + "/out.txt";
  auto complete = [&](const std::string& words) {
    shell("cd " + dir + " && bash -c 'source " + script + "; COMP_WORDS=(" + words + "); COMP_CWORD=$((${#COMP_WORDS[@]} - 1)); " +
          "_robosolve; printf \"%s\\n\" \"${COMPREPLY[@]}\"' > " + out + " 2>/dev/null");
    return slurp(out);
  };
  const std::string flags = complete("robosolve inertia --d");
  CHECK_THAT(flags, Catch::Contains("--dynamics"));
  const std::string subs = complete("robosolve co");
  CHECK_THAT(subs, Catch::Contains("constrained"));
  const std::string files = complete("robosolve inertia \"\"");
  CHECK_THAT(files, Catch::Contains("arm.json"));
  CHECK_THAT(files, !Catch::Contains("notes.txt"));
  CHECK_THAT(complete("robosolve inertia --json \"\""), Catch::Contains("arm.json"));  // a flag takes no value
  CHECK_THAT(complete("robosolve inertia --precision \"\""), !Catch::Contains("arm.json"));  // a number
  const std::string notation = complete("robosolve tasks --notation \"\"");
  CHECK(notation == "exam\nfull\n");
  std::filesystem::remove_all(dir);
  std::remove(script.c_str());
}

TEST_CASE("the man page lists every subcommand with its options and defaults, and the exit codes", "[cli]") {
  auto r = runRobosolve("generate man");
  REQUIRE(r.status == 0);
  const std::string& page = r.out;
  CHECK_THAT(page, Catch::StartsWith(".\\\""));
  for (const char* section : {".SH NAME", ".SH SYNOPSIS", ".SH DESCRIPTION", ".SH SUBCOMMANDS", ".SH \"EXIT STATUS\"", ".SH FILES", ".SH EXAMPLES"})
    CHECK_THAT(page, Catch::Contains(section));
  for (const auto& s : helpSubcommands()) CHECK_THAT(page, Catch::Contains(".SS \"robosolve " + s + " [OPTIONS] CASES...\""));
  CHECK_THAT(page, Catch::Contains("\\fB\\-\\-dynamics\\fR"));
  CHECK_THAT(page, Catch::Contains("\\fB\\-\\-precision\\fR \\fIINT\\fR"));  // an option shows its value
  CHECK_THAT(page, Catch::Contains(".TP\n\\fB\\-\\-json\\fR\n"));             // a flag does not
  CHECK_THAT(page, Catch::Contains("default: 4"));  // --precision
  for (const char* code : {".B 0\n", ".B 1\n", ".B 2\n"}) CHECK_THAT(page, Catch::Contains(code));
  if (::access("/usr/bin/groff", X_OK) == 0) {
    const std::string src = tempFile("robosolve.1", page), txt = src + ".txt", err = src + ".err";
    CHECK(shell("groff -man -Tutf8 -P-cbou -ww " + src + " > " + txt + " 2> " + err) == 0);
    CHECK(slurp(err).empty());  // no warnings
    const std::string text = slurp(txt);
    CHECK_THAT(text, Catch::Contains("EXIT STATUS"));
    CHECK_THAT(text, Catch::Contains("robosolve inertia [OPTIONS] CASES..."));
    for (const auto& f : {src, txt, err}) std::remove(f.c_str());
  }
}

TEST_CASE("generate takes bash-completion or man, anything else is a bad command line", "[cli]") {
  CHECK(runRobosolve("generate html").status == 2);
  CHECK(runRobosolve("generate").status == 2);
  CHECK_THAT(runRobosolve("--help").out, !Catch::Contains("generate"));
}
