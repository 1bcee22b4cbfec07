#include "cli_docs.hpp"

#include <ostream>
#include <sstream>

#include "robosolve/core/error.hpp"

namespace robosolve::cli_docs {

namespace {

/// The subcommands --help lists (a hidden one, like `generate`, has an empty group).
std::vector<const CLI::App*> visibleSubcommands(const CLI::App& app) {
  return app.get_subcommands([](const CLI::App* s) { return !s->get_group().empty(); });
}

/// A flag takes no value (--json); an option takes one (--precision 4).
bool isFlag(const CLI::Option* o) { return o->get_expected_max() == 0; }

/// The values of an IsMember check, from the type name CLI11 shows ("TEXT:{exam,full}"); empty if none.
std::vector<std::string> choices(const CLI::Option* o) {
  const std::string t = o->get_type_name();
  const auto a = t.find('{'), b = t.rfind('}');
  std::vector<std::string> out;
  if (a == std::string::npos || b == std::string::npos || b < a) return out;
  std::stringstream in(t.substr(a + 1, b - a - 1));
  for (std::string item; std::getline(in, item, ',');) out.push_back(item);
  return out;
}

/// The value's kind for the man page: "INT", "TEXT", "FILE.svg", ...
std::string valueName(const CLI::Option* o) {
  const std::string n = o->get_name(false, false);
  if (n == "--plot") return "FILE.svg";
  if (n == "--csv") return "FILE.csv";
  const std::string t = o->get_type_name();
  return t.substr(0, t.find(':'));
}

/// What bash offers after an option: a file pattern ("svg", "csv"), choices, or nothing (a free value).
std::string bashValueCompletion(const CLI::Option* o) {
  const std::string n = o->get_name(false, false);
  if (n == "--plot") return "_robosolve_files svg";
  if (n == "--csv") return "_robosolve_files csv";
  const auto c = choices(o);
  std::string words;
  for (const auto& w : c) words += (words.empty() ? "" : " ") + w;
  return c.empty() ? "" : "COMPREPLY=($(compgen -W \"" + words + "\" -- \"$cur\"))";
}

/// Every long and short name of the subcommand's named options (positionals excluded).
std::string optionWords(const CLI::App& sub) {
  std::string words;
  for (const CLI::Option* o : sub.get_options()) {
    if (o->get_positional() && o->get_lnames().empty() && o->get_snames().empty()) continue;
    for (const auto& s : o->get_snames()) words += (words.empty() ? "-" : " -") + s;
    for (const auto& l : o->get_lnames()) words += (words.empty() ? "--" : " --") + l;
  }
  return words;
}

/// Escapes text for roff: backslashes, and a leading . or ' that would be read as a request.
std::string roff(const std::string& s) {
  std::string out;
  for (char c : s) {
    if (c == '\\') out += "\\e";
    else if (c == '-') out += "\\-";
    else out += c;
  }
  if (!out.empty() && (out[0] == '.' || out[0] == '\'')) out = "\\&" + out;
  return out;
}

/// The option's names in bold, comma-separated, and its value in italics: \fB\-p\fR, \fB\-\-plot\fR \fIFILE\fR.
std::string manOptionHead(const CLI::Option* o) {
  std::string head;
  for (const auto& s : o->get_snames()) head += (head.empty() ? "" : ", ") + std::string("\\fB\\-") + roff(s) + "\\fR";
  for (const auto& l : o->get_lnames()) head += (head.empty() ? "" : ", ") + std::string("\\fB\\-\\-") + roff(l) + "\\fR";
  if (!isFlag(o)) head += " \\fI" + roff(valueName(o)) + "\\fR";
  return head;
}

/// The option's help with its choices, default and dependencies.
std::string manOptionBody(const CLI::Option* o) {
  std::string body = o->get_description();
  const auto c = choices(o);
  if (!c.empty()) {
    std::string list;
    for (const auto& w : c) list += (list.empty() ? "" : ", ") + w;
    body += " (one of: " + list + ")";
  }
  const std::string type = o->get_type_name();
  if (c.empty() && type.find(':') != std::string::npos) body += " (" + type.substr(type.find(':') + 1) + ")";  // a range
  if (!o->get_default_str().empty()) body += "; default: " + o->get_default_str();
  for (const CLI::Option* need : o->get_needs()) body += "; needs " + need->get_name(false, false);
  return roff(body) + ".";
}

/// An option every subcommand has, with the same help (--json, --precision, ...): listed once.
bool isCommon(const CLI::Option* o, const std::vector<const CLI::App*>& subs) {
  const std::string name = o->get_name(false, true);
  for (const CLI::App* s : subs) {
    const auto opts = s->get_options([&](const CLI::Option* x) { return x->get_name(false, true) == name; });
    if (opts.empty() || opts.front()->get_description() != o->get_description()) return false;
  }
  return true;
}

/// The named options of `sub`: the common ones (`common` true) or its own ones.
void manOptions(std::ostream& out, const CLI::App& sub, const std::vector<const CLI::App*>& subs, bool common) {
  for (const CLI::Option* o : sub.get_options()) {
    if (o->get_positional() && o->get_lnames().empty()) continue;
    if (!subs.empty() && isCommon(o, subs) != common) continue;
    out << ".TP\n" << manOptionHead(o) << "\n" << manOptionBody(o) << "\n";
  }
}

void manPositionals(std::ostream& out, const CLI::App& sub) {
  for (const CLI::Option* o : sub.get_options())
    if (o->get_positional() && o->get_lnames().empty())
      out << ".TP\n\\fI" << roff(o->get_name(true, false)) << "\\fR...\n" << roff(o->get_description())
          << (o->get_required() ? "; at least one." : ".") << "\n";
}

void manExitStatus(std::ostream& out) {
  out << ".SH \"EXIT STATUS\"\n"
      << ".TP\n.B " << static_cast<int>(ExitCode::Solved) << "\nEvery case was solved.\n"
      << ".TP\n.B " << static_cast<int>(ExitCode::BadInput)
      << "\nA bad input (malformed JSON, a wrong or unknown field, a missing value) or an unsolvable case. Each error is "
         "one line \\fIFILE\\fR: \\fIjson.path\\fR: \\fImessage\\fR on standard error; the other cases are still solved.\n"
      << ".TP\n.B " << static_cast<int>(ExitCode::BadCommandLine)
      << "\nA bad command line (an unknown subcommand or option, a bad option value, no case file).\n";
}

void manTrailer(std::ostream& out) {
  out << ".SH FILES\n"
      << "Case files are JSON: one case (an object with a \\fBproblem\\fR field naming the subcommand) or an "
         "array of cases. The bundled cases are in the \\fIcases/\\fR folder of the source tree, one folder per "
         "problem kind; each kind's fields are described in \\fIdocs/\\fR\\fIKIND\\fR\\fI.md\\fR. "
         "\\fB\\-\\-plot\\fR writes an SVG file, \\fB\\-\\-csv\\fR a CSV file.\n"
      << ".SH EXAMPLES\n"
      << ".nf\n"
      << "robosolve inertia \\-\\-dynamics \\-\\-steps \\-\\-latex case.json\n"
      << "robosolve inertia \\-\\-plot robot.svg cases/inertia/2r\\-vertical\\-numeric.json\n"
      << "robosolve pdgain \\-\\-simulate \\-\\-plot q.svg \\-\\-csv q.csv cases/pdgain/2r\\-vertical.json\n"
      << "robosolve solve \\-\\-json cases/*/*.json\n"
      << ".fi\n"
      << ".SH \"SEE ALSO\"\n"
      << "\\fBrobosolve \\-\\-help\\fR, \\fBrobosolve\\fR \\fISUBCOMMAND\\fR \\fB\\-\\-help\\fR\n";
}

}  // namespace

CLI::App* addGenerateCommand(CLI::App& app) {
  CLI::App* gen = app.add_subcommand("generate", "print the bash completion script or the man page");
  gen->group("");  // hidden from --help, the completion and the man page
  static std::string what;
  gen->add_option("what", what, "bash-completion or man")->required()->check(CLI::IsMember({"bash-completion", "man"}));
  return gen;
}

int runGenerate(const CLI::App& app, const CLI::App& generate, std::ostream& out) {
  const std::string what = generate.get_option("what")->as<std::string>();
  out << (what == "man" ? manPage(app, ROBOSOLVE_VERSION) : bashCompletion(app));
  return 0;
}

std::string bashCompletion(const CLI::App& app) {
  std::ostringstream out;
  const auto subs = visibleSubcommands(app);
  std::string names;
  for (const CLI::App* s : subs) names += (names.empty() ? "" : "|") + s->get_name();
  std::string top;
  for (const CLI::App* s : subs) top += (top.empty() ? "" : " ") + s->get_name();
  top += " " + optionWords(app);
  out << "# bash completion for robosolve (generated by `robosolve generate bash-completion`: do not edit)\n"
      << "_robosolve_files() {\n"
      << "  local IFS=$'\\n'\n"
      << "  COMPREPLY=($(compgen -f -X \"!*.$1\" -- \"$cur\") $(compgen -d -- \"$cur\"))\n"
      << "  compopt -o filenames 2>/dev/null\n"
      << "}\n\n"
      << "_robosolve() {\n"
      << "  local cur=${COMP_WORDS[COMP_CWORD]} prev=${COMP_WORDS[COMP_CWORD-1]} sub= i opts=\n"
      << "  for ((i = 1; i < COMP_CWORD; i++)); do\n"
      << "    case ${COMP_WORDS[i]} in\n"
      << "      " << names << ") sub=${COMP_WORDS[i]}; break ;;\n"
      << "    esac\n"
      << "  done\n"
      << "  case $sub in\n"
      << "    '')\n"
      << "      COMPREPLY=($(compgen -W \"" << top << "\" -- \"$cur\"))\n"
      << "      return ;;\n";
  for (const CLI::App* s : subs) {
    out << "    " << s->get_name() << ")\n"
        << "      case $prev in\n";
    for (const CLI::Option* o : s->get_options()) {
      if (isFlag(o) || o->get_lnames().empty()) continue;
      const std::string action = bashValueCompletion(o);
      out << "        --" << o->get_lnames().front() << ") " << (action.empty() ? "" : action + "; ") << "return ;;\n";
    }
    out << "      esac\n"
        << "      opts=\"" << optionWords(*s) << "\" ;;\n";
  }
  out << "  esac\n"
      << "  if [[ $cur == -* ]]; then\n"
      << "    COMPREPLY=($(compgen -W \"$opts\" -- \"$cur\"))\n"
      << "  else\n"
      << "    _robosolve_files json\n"
      << "  fi\n"
      << "}\n"
      << "complete -F _robosolve robosolve\n";
  return out.str();
}

std::string manPage(const CLI::App& app, const std::string& version) {
  std::ostringstream out;
  const auto subs = visibleSubcommands(app);
  std::string description = app.get_description();
  const auto colon = description.find(": ");
  const std::string summary = colon == std::string::npos ? description : description.substr(colon + 2);
  out << ".\\\" The man page of robosolve, generated by `robosolve generate man`: do not edit.\n"
      << ".TH ROBOSOLVE 1 \"\" \"robosolve " << roff(version) << "\" \"User Commands\"\n"
      << ".SH NAME\nrobosolve \\- " << roff(summary) << "\n"
      << ".SH SYNOPSIS\n"
      << ".B robosolve\n.I SUBCOMMAND\n[\\fIOPTIONS\\fR] \\fICASE.json\\fR...\n.br\n"
      << ".B robosolve\n[\\fB\\-\\-help\\fR | \\fB\\-\\-version\\fR]\n"
      << ".SH DESCRIPTION\n"
      << "\\fBrobosolve\\fR solves " << roff(summary)
      << ". Each subcommand solves one problem kind; \\fBsolve\\fR takes cases of any kind. Results are printed as "
         "text (the exam's notation), JSON (\\fB\\-\\-json\\fR) or LaTeX (\\fB\\-\\-latex\\fR); pictures and samples "
         "go into the files named by \\fB\\-\\-plot\\fR and \\fB\\-\\-csv\\fR.\n"
      << ".SH OPTIONS\n";
  manOptions(out, app, {}, true);
  if (!subs.empty()) {
    out << ".SH \"COMMON OPTIONS\"\nEvery subcommand takes these, and one or more case files:\n";
    manPositionals(out, *subs.front());
    manOptions(out, *subs.front(), subs, true);
  }
  out << ".SH SUBCOMMANDS\n";
  for (const CLI::App* s : subs) {
    out << ".SS \"robosolve " << roff(s->get_name()) << " [OPTIONS] CASES...\"\n" << roff(s->get_description()) << ".\n";
    std::ostringstream own;
    manOptions(own, *s, subs, false);
    out << (own.str().empty() ? "No options beyond the common ones.\n" : own.str());
  }
  manExitStatus(out);
  manTrailer(out);
  return out.str();
}

}  // namespace robosolve::cli_docs
