// The JSON Schema of the case files (problems/schema) and the field tables the readers check (io/fields).
#include <catch2/catch.hpp>

#include <functional>
#include <set>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/problems/schema.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

std::string errorOf(const json& j) { return testing::solveError<Error>(j); }

std::vector<std::string> namesOf(const io::Table& t) {
  std::vector<std::string> out;
  for (const auto& f : t.fields) out.push_back(f.name);
  return out;
}

// The tables reachable from `t` (itself included), each once.
void walk(const io::Table& t, std::set<const io::Table*>& seen, const std::function<void(const io::Table&)>& visit) {
  if (!seen.insert(&t).second) return;
  visit(t);
  for (const auto& f : t.fields) {
    if (f.nested) walk(*f.nested, seen, visit);
    for (const io::Table* v : f.variants) walk(*v, seen, visit);
  }
}

const json& defOf(const json& schema, const std::string& name) {
  static const json none;
  auto& defs = schema.at("$defs");
  return defs.contains(name) ? defs.at(name) : none;
}

}  // namespace

TEST_CASE("the schema is valid JSON of draft 2020-12 and accepts a case or an array of cases", "[schema]") {
  const json s = json::parse(problems::caseSchema().dump());
  CHECK(s.at("$schema") == "https://json-schema.org/draft/2020-12/schema");
  REQUIRE(s.at("oneOf").size() == 2);
  CHECK(s.at("oneOf")[0] == json{{"$ref", "#/$defs/case"}});
  CHECK(s.at("oneOf")[1].at("type") == "array");
  CHECK(s.at("oneOf")[1].at("minItems") == 1);
  for (const auto& k : problems::kinds()) {
    const json one = json::parse(problems::caseSchema(k->name()).dump());
    CHECK(one.at("$schema") == s.at("$schema"));
    CHECK(one.at("oneOf")[0] == json{{"$ref", "#/$defs/case." + k->name()}});
  }
  CHECK_THROWS_AS(problems::caseSchema("motion"), std::invalid_argument);
}

TEST_CASE("the schema lists every kind of the registry, each with its field table", "[schema]") {
  const json s = problems::caseSchema();
  const json& c = defOf(s, "case");
  std::vector<std::string> names;
  for (const auto& k : problems::kinds()) {
    names.push_back(k->name());
    INFO(k->name());
    REQUIRE(k->caseTable() != nullptr);
    const json& d = defOf(s, "case." + k->name());
    REQUIRE(d.is_object());
    CHECK(d.at("properties").at("problem").at("const") == k->name());
    CHECK(d.at("required").at(0) == "problem");
    CHECK(d.at("additionalProperties") == false);
  }
  CHECK(c.at("properties").at("problem").at("enum") == json(names));
  CHECK(c.at("allOf").size() == names.size());
}

TEST_CASE("every field a reader accepts is in the schema, and no other", "[schema]") {
  const json s = problems::caseSchema();
  for (const auto& k : problems::kinds()) {
    std::set<const io::Table*> seen;
    walk(*k->caseTable(), seen, [&](const io::Table& t) {
      const bool root = &t == k->caseTable();
      const json& d = defOf(s, root ? "case." + k->name() : t.name);
      INFO(k->name() << ": table " << t.name);
      REQUIRE(d.is_object());
      CHECK(d.at("additionalProperties") == false);
      std::vector<std::string> props, required;
      for (auto it = d.at("properties").begin(); it != d.at("properties").end(); ++it) props.push_back(it.key());
      std::vector<std::string> fields = namesOf(t);
      std::sort(fields.begin(), fields.end());
      CHECK(props == fields);  // nlohmann sorts the keys
      for (const auto& f : t.fields) {
        CHECK_FALSE(d.at("properties").at(f.name).at("description").get<std::string>().empty());
        if (f.isRequired) required.push_back(f.name);
      }
      if (!required.empty()) CHECK(d.at("required") == json(required));
    });
  }
}

TEST_CASE("every kind's root takes problem, name, description and expect (an object)", "[schema]") {
  const json s = problems::caseSchema();
  for (const auto& k : problems::kinds()) {
    INFO(k->name());
    const io::Table& t = *k->caseTable();
    for (const char* f : {"problem", "name", "description", "expect"}) CHECK(t.find(f) != nullptr);
    CHECK(defOf(s, "case." + k->name()).at("properties").at("expect").at("type") == "object");
  }
}

TEST_CASE("the robot's joints take type, l, offset, m, dc, dcy and I", "[schema]") {
  const json s = problems::caseSchema();
  const json& joint = defOf(s, "joint");
  for (const char* f : {"type", "l", "offset", "m", "dc", "dcy", "I"}) CHECK(joint.at("properties").contains(f));
  CHECK(joint.at("properties").at("type").at("enum") == json({"R", "P", "r", "p"}));
  CHECK(joint.at("properties").at("m").at("allOf")[0] == json{{"$ref", "#/$defs/scalar"}});
  const json& robot = defOf(s, "robot");
  CHECK(robot.at("required") == json({"joints"}));
  CHECK(robot.at("properties").at("joints").at("items") == json{{"$ref", "#/$defs/joint"}});
  CHECK(robot.at("properties").at("gravity").at("minItems") == 2);
  CHECK(robot.at("properties").at("gravity").at("maxItems") == 2);
  CHECK(defOf(s, "payload").at("required") == json({"m"}));
  // a scalar: a number or a non-blank expression string
  CHECK(defOf(s, "scalar").at("anyOf")[0] == json{{"type", "number"}});
  CHECK(defOf(s, "scalar").at("anyOf")[1].at("type") == "string");
}

TEST_CASE("the schema says what the readers check beyond field names", "[schema]") {
  const json s = problems::caseSchema();
  // tasks: qdot only with redundancy requests
  CHECK(defOf(s, "case.tasks").at("dependentRequired") == json{{"qdot", {"redundancy"}}});
  // objectives and profiles: one variant per "type" / "profile"
  const json& objective = defOf(s, "null").at("properties").at("objective").at("allOf")[0].at("oneOf");
  CHECK(objective.size() == 5);
  CHECK(defOf(s, "objective.obstacle").at("properties").at("type").at("const") == "obstacle");
  CHECK(defOf(s, "profile.polynomial").at("properties").at("profile").at("enum") == json({"cubic", "quintic"}));
  CHECK(defOf(s, "profile.trapezoidal").at("properties").contains("t_acc"));
  CHECK_FALSE(defOf(s, "profile.polynomial").at("properties").contains("t_switch"));
  // a field that is an object or a list of objects
  const json& constraint = defOf(s, "case.constrained").at("properties").at("constraint").at("allOf")[0].at("anyOf");
  CHECK(constraint.size() == 2);
  CHECK(defOf(s, "case.acceleration").at("required") == json({"problem", "q", "qdot", "tasks", "redundancy"}));
}

TEST_CASE("a reader refuses a field outside its table and lists the table's fields", "[schema]") {
  for (const auto& k : problems::kinds()) {
    INFO(k->name());
    std::vector<std::string> allowed;
    for (const auto& f : k->caseTable()->fields)
      if (f.needs.empty()) allowed.push_back(f.name);
    CHECK(errorOf({{"problem", k->name()}, {"zz_unknown", 1}}) ==
          "zz_unknown: unknown field (expected one of: " + core::join(allowed, ", ") + ")");
    // expect is never the error
    CHECK_THAT(errorOf({{"problem", k->name()}, {"expect", {{"M", "anything"}}}}), !Catch::StartsWith("expect"));
  }
}

TEST_CASE("a field that needs another is unknown without it", "[schema]") {
  const io::Table t{"t", "a table", {{"a", io::Scalar, "a"}, io::Field{"b", io::Scalar, "b"}.needing("c"), {"c", io::Bool, "c"}}};
  const json without = {{"a", 1}, {"b", 2}}, with = {{"a", 1}, {"b", 2}, {"c", true}};
  CHECK_THROWS_WITH(io::Node(without, "x").allowOnly(t), "x.b: unknown field (expected one of: a, c)");
  CHECK_NOTHROW(io::Node(with, "x").allowOnly(t));
}

TEST_CASE("two different tables of one name are refused by the schema generator", "[schema]") {
  const io::Table a{"same", "one", {}}, b{"same", "other", {}};
  const io::Table root{"root", "root", {io::Field{"x", io::Object, "x"}.of(a), io::Field{"y", io::Object, "y"}.of(b)}};
  json defs;
  CHECK_THROWS_AS(problems::tableSchema(root, defs), std::logic_error);
}
