#pragma once
// The JSON Schema (draft 2020-12) of the case files, generated from the field tables the readers check
// (io/fields.hpp, each kind's caseTable()): one source of truth for `robosolve schema` and the readers.
#include <string>

#include <nlohmann/json.hpp>

#include "robosolve/io/fields.hpp"

namespace robosolve::problems {

/// The schema of a case file of any kind (`kind` empty: a case is discriminated by its "problem") or of one
/// kind. A file holds one case object or a non-empty array of them: the schema accepts both.
/// std::invalid_argument for an unknown kind.
nlohmann::json caseSchema(const std::string& kind = "");

/// The schema of an object of `table` (its nested tables go into `defs` by name, referenced with $ref).
/// std::logic_error when two different tables share a name.
nlohmann::json tableSchema(const io::Table& table, nlohmann::json& defs);

}  // namespace robosolve::problems
