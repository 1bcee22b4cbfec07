#pragma once
// The registry of problem kinds: the command line builds one subcommand per kind from it, and
// `solve` dispatches a case to its kind through it. Adding a kind: one line in registry.cpp.
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::problems {

/// Every kind, in the order `--help` lists them.
const std::vector<Kind*>& kinds();

/// The kind named `name`, or nullptr.
Kind* findKind(const std::string& name);

/// Solves one case of a file (its "expect" field, if any, is ignored: see withoutExpect). `root` is the case's node in its file (path "" or "[2]"); the kind sees
/// it as the root of its paths, and errors come back with the file's path ("[2].robot"). `expected` is
/// the subcommand's kind ("" accepts any kind). Anything the algebra refuses becomes an UnsolvableError.
Solution solveCase(const io::Node& root, const std::string& expected, const CommonOptions& common);

/// Validates one case of a file without solving it (its kind's reader only), with the paths of solveCase.
void validateCase(const io::Node& root, const std::string& expected);

/// The case without its "expect" field (a result the case expects, read by `robosolve check`): every
/// kind ignores it. `root` itself when it has none; InputError("expect") when it is not an object.
nlohmann::json withoutExpect(const io::Node& root);

/// Writes the solution's files and notes each in its report ("plot written to arm.svg").
void writeFiles(Solution& s);

}  // namespace robosolve::problems
