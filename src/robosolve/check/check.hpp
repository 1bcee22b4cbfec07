#pragma once
// `robosolve check`: validates cases without solving them, and compares a case's "expect" (a student's
// answer, a previous result) with robosolve's. One line `FILE: json.path: message` per problem.
#include <iosfwd>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "robosolve/check/compare.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::check {

struct CheckOptions {
  double rtol = 1e-6;  // relative tolerance of numbers and of expressions evaluated at random points
  std::size_t maxInputBytes = io::kMaxCaseBytes;  // of each case file and of standard input
};

/// A problem of a case, with its path in the file ("[1].expect.M[0][1]") and its message.
struct Problem {
  std::string path;
  std::string message;
};

/// What `check` found in one case of a file.
struct CaseCheck {
  std::string source;  // "file.json", "file.json[2]"
  std::string root;    // the case's path in its file: "" or "[2]"
  std::string problem, name;
  std::optional<Problem> invalid;  // the reader's (or solver's) first error: the case is not valid
  std::vector<Problem> moreInvalid;  // the reader's further errors (laterInputErrors)
  bool compared = false;           // the case has "expect": it was solved and compared
  Comparison comparison;
  bool ok() const { return !invalid && comparison.ok(); }
  /// Every problem: the invalid case's errors, or each mismatch and expect error.
  std::vector<Problem> problems() const;
};

/// The reader stops at a case's first error; the others come from reading it again without the field at
/// fault (erased when it is a key of an object: an unknown or malformed field), until the case reads,
/// a path fails twice (a required field), the path ends in an array index, or 20 problems are listed.
/// Paths are placed under `root`; `first` (already reported) is left out.
std::vector<Problem> laterInputErrors(const nlohmann::json& caseJson, const std::string& root, const Problem& first);

/// Checks one case: without "expect" it runs only the kind's reader (problems::validateCase); with
/// "expect" it solves the case (`common` as `solve` would) and compares (compareExpect).
CaseCheck checkCase(const io::Node& root, const std::string& source, const problems::CommonOptions& common,
                    const CheckOptions& opt);

/// One line for a person: "valid", "all 16 expected entries match", "1 of 16 expected entries differ", and
/// what the expect does not cover (briefly).
std::string summary(const CaseCheck& c);

/// {"source", "problem", "name", "valid", "compared", "ok", "error": {path, message} (the first input error),
/// "input_errors": [{path, message}] (all of them), "matches", "mismatches": [{path, output, expected, got,
/// message}], "errors": [{path, message}] (of expect keys), "not_given"}.
nlohmann::json toJson(const CaseCheck& c);

/// Checks every case of every file: summaries (or the JSON) to `out`, one line per problem to `err`
/// ("FILE: json.path: message"). Returns the exit status: 0 when every case is valid and matches, else 1.
int checkFiles(const std::vector<std::string>& files, const problems::CommonOptions& common,
               const CheckOptions& opt, bool json, std::ostream& out, std::ostream& err);

}  // namespace robosolve::check
