#pragma once
// Typed errors, each with the exit status the CLI returns for it (as CLI11 does for its own).
#include <stdexcept>
#include <string>

#include "robosolve/core/text.hpp"

namespace robosolve {

enum class ExitCode : int { Solved = 0, BadInput = 1, Unsolvable = 1, BadCommandLine = 2 };

/// A case file is malformed: unknown field, wrong type, unparsable expression, missing value.
/// `where()` is the JSON path of the offending field (`robot.joints[2].m`), empty for the whole file.
class InputError : public std::runtime_error {
 public:
  InputError(std::string where, const std::string& what)
      : std::runtime_error(core::oneLine(where.empty() ? what : where + ": " + what)), where_(std::move(where)) {}
  const std::string& where() const { return where_; }
  ExitCode exitCode() const { return ExitCode::BadInput; }

 private:
  std::string where_;
};

/// The case is well formed but has no answer (singular constraint, no global bound, ...).
class UnsolvableError : public std::runtime_error {
 public:
  explicit UnsolvableError(const std::string& what) : std::runtime_error(core::oneLine(what)) {}
  ExitCode exitCode() const { return ExitCode::Unsolvable; }
};

}  // namespace robosolve
