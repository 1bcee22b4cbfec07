#pragma once
// Typed errors, each carrying the exit status the CLI returns for it (as CLI11's errors do).
// One base, robosolve::Error: the CLI has one catch.
#include <stdexcept>
#include <string>

#include "robosolve/core/text.hpp"

namespace robosolve {

enum class ExitCode : int { Solved = 0, BadInput = 1, Unsolvable = 1, BadCommandLine = 2 };

/// Every error robosolve reports. `where()` is the JSON path of the offending field relative to the
/// case (`robot.joints[2].m`), empty for the whole case or file; `message()` says what is wrong.
/// what() is "where: message" (one line: control characters escaped), followed by the `excerpt` lines when
/// there are some (an expression and a caret under the offending character: "  2*μ\n    ^").
class Error : public std::runtime_error {
 public:
  Error(ExitCode code, std::string where, const std::string& message, std::string excerpt = "")
      : std::runtime_error(message), code_(code), where_(std::move(where)), message_(core::oneLine(message)),
        excerpt_(std::move(excerpt)) {
    compose();
  }
  ExitCode exitCode() const { return code_; }
  const std::string& where() const { return where_; }
  const std::string& message() const { return message_; }
  const std::string& excerpt() const { return excerpt_; }
  const char* what() const noexcept override { return what_.c_str(); }
  /// Places the path under a case's root inside its file ("[1]" + "robot" -> "[1].robot").
  void within(const std::string& root) {
    if (root.empty()) return;
    where_ = where_.empty() ? root : (where_[0] == '[' ? root + where_ : root + "." + where_);
    compose();
  }

 private:
  void compose() {
    what_ = core::oneLine(where_).empty() ? message_ : core::oneLine(where_) + ": " + message_;
    if (!excerpt_.empty()) what_ += "\n" + excerpt_;
  }
  ExitCode code_;
  std::string where_, message_, excerpt_, what_;
};

/// A case file is malformed: unknown field, wrong type, unparsable expression, missing value.
class InputError : public Error {
 public:
  InputError(std::string where, const std::string& what, std::string excerpt = "")
      : Error(ExitCode::BadInput, std::move(where), what, std::move(excerpt)) {}
};

/// A file the command line asks for (--plot, --csv) that this case cannot give (a symbolic robot is not
/// drawn), though the rest of its answer can be given: a batch solves the case without it.
class FileOptionError : public InputError {
 public:
  using InputError::InputError;

  /// "--plot: the simulation it needs cannot run: <why>", for --plot or --csv given without --simulate.
  static FileOptionError simulationCannotRun(const std::string& option, const Error& why) {
    return FileOptionError(why.where(), option + ": the simulation it needs cannot run: " + why.message());
  }
};

/// The case is well formed but has no answer (singular constraint, no global bound, ...).
class UnsolvableError : public Error {
 public:
  explicit UnsolvableError(const std::string& what, std::string where = "")
      : Error(ExitCode::Unsolvable, std::move(where), what) {}
};

/// A numeric result beyond double precision (1e300 squared): solveCase names the case's largest number.
class NumberOverflowError : public UnsolvableError {
 public:
  using UnsolvableError::UnsolvableError;
};

/// The command line asks for something impossible (an option without the one it needs).
class CommandLineError : public Error {
 public:
  explicit CommandLineError(const std::string& what) : Error(ExitCode::BadCommandLine, "", what) {}
};

}  // namespace robosolve
