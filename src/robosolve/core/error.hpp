#pragma once
// Typed errors, each with the exit status the CLI returns for it (as CLI11 does for its own).
#include <stdexcept>
#include <string>

namespace robosolve {

enum class ExitCode : int { Solved = 0, BadInput = 1, Unsolvable = 1, BadCommandLine = 2 };

/// Control characters written as escapes (\n, \t, \x01), so that an error is always one line.
inline std::string oneLine(const std::string& s) {
  std::string out;
  for (unsigned char c : s) {
    if (c == '\n') out += "\\n";
    else if (c == '\t') out += "\\t";
    else if (c == '\r') out += "\\r";
    else if (c < 0x20 || c == 0x7f) {
      const char* hex = "0123456789abcdef";
      out += "\\x";
      out += hex[c >> 4];
      out += hex[c & 15];
    } else out += static_cast<char>(c);
  }
  return out;
}

/// A case file is malformed: unknown field, wrong type, unparsable expression, missing value.
/// `where()` is the JSON path of the offending field (`robot.joints[2].m`), empty for the whole file.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(oneLine(where.empty() ? what : where + ": " + what)), where_(std::move(where)) {}
  const std::string& where() const { return where_; }
  ExitCode exitCode() const { return ExitCode::BadInput; }

 private:
  std::string where_;
};

/// The case is well formed but has no answer (singular constraint, no global bound, ...).
class UnsolvableError : public std::runtime_error {
 public:
  explicit UnsolvableError(const std::string& what) : std::runtime_error(oneLine(what)) {}
  ExitCode exitCode() const { return ExitCode::Unsolvable; }
};

}  // namespace robosolve
