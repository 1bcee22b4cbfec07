#pragma once
// A case solved as the CLI solves it (problems::solveCase: the registry's guarded call), or the error it gets.
#include <string>

#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"

namespace robosolve::testing {

/// e.what() of the case's error of type E: InputError (the default) lets any other error escape and fail
/// the test; Error takes every robosolve error. `kind` as problems::solveCase expects it ("" for any).
template <class E = InputError>
std::string solveError(const nlohmann::json& j, const std::string& kind = "") {
  io::Node root(j, "");
  try {
    problems::solveCase(root, kind, {});
  } catch (const E& e) {
    return e.what();
  }
  return "(no error)";
}

/// The case's report as JSON (default options), solved through the registry as the CLI solves it.
inline nlohmann::json solvedReport(const nlohmann::json& j, const std::string& kind = "") {
  io::Node root(j, "");
  return io::toJson(problems::solveCase(root, kind, {}).report);
}

}  // namespace robosolve::testing
