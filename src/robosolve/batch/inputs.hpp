#pragma once
// The cases of one command: the paths it names (directories expanded, "-" for standard input), each
// file read once, and the list of cases in input order with the names their outputs carry.
#include <cstdio>
#include <deque>
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/case.hpp"

namespace robosolve::batch {

/// How standard input ("-" on the command line) is named in sources and error lines.
inline const std::string kStdinName = "<stdin>";

/// The paths a command line names, in order. With `directories`, a directory stands for every `*.json`
/// file under it, recursively, sorted by path (byte order); otherwise it stays (and fails to load as a
/// case file). "-" stays: standard input.
std::vector<std::string> expandPaths(const std::vector<std::string>& args, bool directories);

/// An error kept as data (a case's outcome), with the exit status it gives.
struct Failure {
  ExitCode code = ExitCode::BadInput;
  std::string where, message;
  std::string excerpt;  // the expression with a caret under the offending character, or ""
  static Failure of(const Error& e) { return {e.exitCode(), e.where(), e.message(), e.excerpt()}; }
  /// As Error::what(): "where: message", then the excerpt lines.
  std::string line() const {
    // one line each, whatever a key holds: a newline in it cannot forge a second error line
    std::string s = where.empty() ? core::oneLine(message) : core::oneLine(where) + ": " + core::oneLine(message);
    return excerpt.empty() ? s : s + "\n" + excerpt;
  }
};

/// One case of the batch, or a file that yields no case (`root` empty, `failure` set).
struct CaseItem {
  std::string file;              // as named on the command line ("<stdin>" for "-")
  std::optional<io::Node> root;  // the case's node, path "" or "[2]"
  std::optional<Failure> failure;
  std::string source;  // file + root path: "arr.json[2]"
  std::string name;    // the case's name for output files: file stem + "-i" inside an array ("arr-2")
};

struct Batch {
  std::deque<io::CaseFile> files;  // stable addresses: items point into them
  std::vector<CaseItem> items;
  bool singleObject = false;  // one path naming one file that holds one case object (--json shape)
};

/// Reads every path (standard input at most once: a second "-" reads nothing). A file that cannot be
/// read or parsed becomes one failed item in its place; the others are still read.
/// Each file, and standard input, is read up to `maxBytes`.
Batch loadBatch(const std::vector<std::string>& paths, std::FILE* standardInput = stdin, std::size_t maxBytes = io::kMaxCaseBytes);

}  // namespace robosolve::batch
