#include "robosolve/problems/schema.hpp"

#include <map>
#include <stdexcept>

#include "robosolve/core/text.hpp"
#include "robosolve/problems/registry.hpp"

namespace robosolve::problems {

using nlohmann::json;

namespace {

const char* const kDraft = "https://json-schema.org/draft/2020-12/schema";

json ref(const std::string& name) { return {{"$ref", "#/$defs/" + name}}; }

// A scalar: a JSON number, or a non-blank string that robosolve parses as an expression.
void addScalarDef(json& defs) {
  defs["scalar"] = {{"description", "a number, or an expression string in Python's (SymPy's) grammar such as \"pi/6\", "
                                    "\"m1 + m2\" or \"l1**2*-sin(q1)\" (^ or ** for powers, decimals exact); every name but "
                                    "pi, the functions, e, E and Python keywords is a symbol (I, beta, S too): the output "
                                    "lists them in \"symbols\""},
                    {"anyOf", json::array({{{"type", "number"}}, {{"type", "string"}, {"pattern", "\\S"}}})}};
}

json array(json items, int length) {
  json a = {{"type", "array"}, {"items", std::move(items)}};
  if (length > 0) a["minItems"] = a["maxItems"] = length;
  return a;
}

/// Registers `t` in defs under its name (once) and returns a $ref to it.
json tableRef(const io::Table& t, json& defs, std::map<std::string, const io::Table*>& seen);

json objectOf(const io::Field& f, json& defs, std::map<std::string, const io::Table*>& seen) {
  if (!f.variants.empty()) {
    json one = json::array();
    for (const io::Table* t : f.variants) one.push_back(tableRef(*t, defs, seen));
    return {{"oneOf", one}};
  }
  if (f.nested) return tableRef(*f.nested, defs, seen);
  return {{"type", "object"}};
}

// The schema of one shape of `type` (a single bit), for field f; `length` applies to arrays.
json shapeSchema(io::Type shape, const io::Field& f, int length, json& defs, std::map<std::string, const io::Table*>& seen);

json typeSchema(io::Type type, const io::Field& f, int length, json& defs, std::map<std::string, const io::Table*>& seen) {
  json any = json::array();
  for (unsigned bit = 1; bit <= static_cast<unsigned>(io::Any); bit <<= 1)
    if (io::has(type, static_cast<io::Type>(bit))) any.push_back(shapeSchema(static_cast<io::Type>(bit), f, length, defs, seen));
  if (any.size() == 1) return any[0];
  return {{"anyOf", any}};
}

json shapeSchema(io::Type shape, const io::Field& f, int length, json& defs, std::map<std::string, const io::Table*>& seen) {
  const json scalar = ref("scalar");
  switch (shape) {
    case io::Scalar: return scalar;
    case io::ScalarArray: return array(scalar, length);
    case io::ScalarMatrix: {
      json row = array(scalar, 0);
      row["minItems"] = 1;
      json m = array(row, length);
      m["minItems"] = 1;
      return m;
    }
    case io::OptionalScalarArray: return array({{"anyOf", json::array({scalar, {{"type", "null"}}})}}, length);
    case io::String:
      if (f.values.size() == 1) return {{"const", f.values[0]}};
      if (!f.values.empty()) return {{"enum", f.values}};
      return {{"type", "string"}};
    case io::StringArray: return array({{"type", "string"}}, length);
    case io::Bool: return {{"type", "boolean"}};
    case io::Integer: return {{"type", "integer"}};
    case io::IntegerArray: return array({{"type", "integer"}}, length);
    case io::Null: return {{"type", "null"}};
    case io::Object: return objectOf(f, defs, seen);
    case io::ArrayOf: return array(typeSchema(f.items, f, 0, defs, seen), length);
    case io::Map:
      return {{"type", "object"}, {"additionalProperties", typeSchema(f.items, f, length, defs, seen)}};
    case io::AnyObject: return {{"type", "object"}};
    case io::Any: return json::object();
  }
  throw std::logic_error("unknown field type of " + f.name);
}

json fieldSchema(const io::Field& f, json& defs, std::map<std::string, const io::Table*>& seen) {
  // Map and ArrayOf: the length is of their entries' arrays (Map) or of the array itself (ArrayOf).
  json s = typeSchema(f.type, f, f.length, defs, seen);
  if (s.contains("$ref") || s.contains("oneOf") || s.contains("anyOf")) s = {{"allOf", json::array({s})}};
  s["description"] = f.description;
  return s;
}

json objectSchema(const io::Table& t, json& defs, std::map<std::string, const io::Table*>& seen) {
  json props = json::object(), required = json::array(), dependent = json::object();
  for (const io::Field& f : t.fields) {
    props[f.name] = fieldSchema(f, defs, seen);
    if (f.isRequired) required.push_back(f.name);
    if (!f.needs.empty()) dependent[f.name] = json::array({f.needs});
  }
  json s = {{"type", "object"}, {"description", t.description}, {"properties", props}, {"additionalProperties", false}};
  if (!required.empty()) s["required"] = required;
  if (!dependent.empty()) s["dependentRequired"] = dependent;
  return s;
}

json tableRef(const io::Table& t, json& defs, std::map<std::string, const io::Table*>& seen) {
  auto it = seen.find(t.name);
  if (it != seen.end()) {
    if (it->second != &t) throw std::logic_error("two field tables are named " + t.name);
    return ref(t.name);
  }
  seen[t.name] = &t;
  defs[t.name] = objectSchema(t, defs, seen);
  return ref(t.name);
}

// A kind's case: its table with "problem" fixed to the kind's name (any object naming it without a table).
json kindSchema(const Kind& k, json& defs, std::map<std::string, const io::Table*>& seen) {
  const std::string key = "case." + k.name();
  if (const io::Table* t = k.caseTable()) {
    json s = objectSchema(*t, defs, seen);
    s["properties"]["problem"] = {{"const", k.name()}, {"description", "the problem kind: " + k.help()}};
    s["description"] = k.help() + " (" + k.docs() + ")";
    defs[key] = s;
  } else {
    defs[key] = {{"type", "object"}, {"description", k.help() + " (no field table: fields are not described)"},
                 {"required", json::array({"problem"})}, {"properties", {{"problem", {{"const", k.name()}}}}}};
  }
  return ref(key);
}

}  // namespace

json tableSchema(const io::Table& table, json& defs) {
  std::map<std::string, const io::Table*> seen;
  addScalarDef(defs);
  return objectSchema(table, defs, seen);
}

json caseSchema(const std::string& kind) {
  json defs = json::object();
  addScalarDef(defs);
  std::map<std::string, const io::Table*> seen;
  json caseRef;
  std::string title;
  if (kind.empty()) {
    json names = json::array(), branches = json::array();
    for (const Kind* k : kinds()) {
      names.push_back(k->name());
      branches.push_back({{"if", {{"properties", {{"problem", {{"const", k->name()}}}}}, {"required", json::array({"problem"})}}},
                          {"then", kindSchema(*k, defs, seen)}});
    }
    defs["case"] = {{"description", "one case: its \"problem\" names its kind, whose fields follow"},
                    {"type", "object"},
                    {"required", json::array({"problem"})},
                    {"properties", {{"problem", {{"enum", names}, {"description", "the problem kind (the subcommand)"}}}}},
                    {"allOf", branches}};
    caseRef = ref("case");
    title = "robosolve case file";
  } else {
    const Kind* k = findKind(kind);
    if (!k) {
      std::vector<std::string> names;
      for (const Kind* kk : kinds()) names.push_back(kk->name());
      throw std::invalid_argument("unknown problem kind \"" + kind + "\"" + core::didYouMean(kind, names) +
                                  " (expected one of: " + core::join(names, ", ") + ")");
    }
    caseRef = kindSchema(*k, defs, seen);
    title = "robosolve " + kind + " case file";
  }
  json nonEmpty = {{"type", "array"}, {"minItems", 1}, {"items", caseRef}};
  return {{"$schema", kDraft},
          {"$id", "urn:robosolve:case" + (kind.empty() ? std::string() : ":" + kind)},
          {"title", title},
          {"description", "a case file: one case object, or a non-empty array of cases (generated by `robosolve schema`)"},
          {"oneOf", json::array({caseRef, nonEmpty})},
          {"$defs", defs}};
}

}  // namespace robosolve::problems
