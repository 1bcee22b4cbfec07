#pragma once
// One case solved into what the command prints for it: its stdout part in the chosen format, its stderr
// line, and its exit status. Plain strings, so a worker process can send it back through a pipe.
#include <string>

#include "robosolve/batch/inputs.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::batch {

enum class Format { Text, Latex, LatexDocument, Json, Jsonl };

struct Outcome {
  ExitCode code = ExitCode::Solved;
  std::string out;  // Text/Latex: the block; LatexDocument: its section; Json: one compact object; Jsonl: one line with its "\n"
  std::string err;  // "FILE: json.path: message\n" for a failed case, else ""
};

/// What the whole command is asked for.
struct Settings {
  std::string kind;  // the subcommand's kind, "" for `solve` (any kind)
  problems::CommonOptions common;
  Format format = Format::Text;
  io::PrintOptions print;
};

/// The error object of a failed case in --json and --jsonl: {"source", "error": {"path", "message"}}.
nlohmann::json errorJson(const std::string& source, const Failure& f);

/// Solves one case (writing the files its options ask for) and renders it. Never throws for a case's
/// error: it becomes the outcome.
Outcome solveItem(const CaseItem& item, const Settings& s);

}  // namespace robosolve::batch
