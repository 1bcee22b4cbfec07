#pragma once
// A case's "expect" against robosolve's JSON output (the --json object of the case).
//
// Mapping: "symbolic", "numeric", "checks", "steps" in expect are those objects of the output; any other
// key K is the first of symbolic.K, numeric.K, checks.K, steps.K the output has ("M" is symbolic.M).
// Nested objects follow the output. Leaves: two numbers agree within rtol; anything else that reads as
// an expression (a string, or a number against a string) is compared as a function (sameFunction);
// text that is no expression ("rank 3 < 4") must be equal. Arrays must have the output's shape and are
// compared entry by entry.
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace robosolve::check {

/// An entry whose value differs from robosolve's (or whose shape does).
struct Mismatch {
  std::string expectPath;  // "expect.M[1][0]", relative to the case
  std::string outputPath;  // "symbolic.M[1][0]", in the --json output
  std::string expected;    // as the case writes it
  std::string got;         // as the --json output writes it
  std::string message;     // "expected by the case 'a', robosolve gives 'b'"
};

/// A key of expect that is not in the output (or is given twice), or an expect value that is no result.
struct ExpectError {
  std::string expectPath;
  std::string message;
};

struct Comparison {
  std::vector<std::string> matches;  // output paths of the leaves that agree
  std::vector<Mismatch> mismatches;
  std::vector<ExpectError> errors;
  std::vector<std::string> notGiven;  // output keys the expect does not cover ("symbolic.T")
  bool ok() const { return mismatches.empty() && errors.empty(); }
};

/// Compares `expect` (the case's "expect" object) with `output` (io::toJson of the case's report).
Comparison compareExpect(const nlohmann::json& expect, const nlohmann::json& output, double rtol);

/// The output objects an expect key may address, in the order a bare key is looked up.
const std::vector<std::string>& resultObjects();

}  // namespace robosolve::check
