#pragma once
// The fields of a case file as plain data: each reader declares its tables once and checks a JSON object
// against one (io::Node::allowOnly), and the JSON Schema of the case files (problems/schema) is generated
// from the same tables, so the schema and the readers cannot disagree on which fields exist.
#include <string>
#include <vector>

namespace robosolve::io {

struct Table;

/// The JSON shapes a field accepts: a bit set (Scalar | ScalarArray: a number for every joint or one each).
enum Type : unsigned {
  Scalar = 1u << 0,               // a JSON number or an expression string ("pi/6", "m1 + m2")
  ScalarArray = 1u << 1,          // an array of scalars
  ScalarMatrix = 1u << 2,         // an array of equal-length arrays of scalars
  OptionalScalarArray = 1u << 3,  // an array of scalars and nulls (null: none)
  String = 1u << 4,               // a string; one of Field::values when they are given (an enum)
  StringArray = 1u << 5,          // an array of strings
  Bool = 1u << 6,
  Integer = 1u << 7,
  IntegerArray = 1u << 8,
  Null = 1u << 9,
  Object = 1u << 10,   // an object of Field::nested (or of one of Field::variants)
  ArrayOf = 1u << 11,  // an array whose entries are Field::items (Object: of the nested table / variants)
  Map = 1u << 12,      // an object of free names, each value of type Field::items ("values": name -> Scalar)
  AnyObject = 1u << 13,  // any object (the schema says no more)
  Any = 1u << 14,
};
constexpr Type operator|(Type a, Type b) { return static_cast<Type>(static_cast<unsigned>(a) | static_cast<unsigned>(b)); }
constexpr bool has(Type set, Type t) { return (static_cast<unsigned>(set) & static_cast<unsigned>(t)) != 0; }

/// One field of an object. Plain data with a few builders: {"m", Scalar, "mass of the link"}.required().
struct Field {
  std::string name;
  Type type;
  std::string description;
  bool isRequired = false;                // always required (the schema's "required"; the reader still checks it)
  const Table* nested = nullptr;          // Object, ArrayOf of objects
  std::vector<const Table*> variants{};   // Object, ArrayOf: one of these tables (each tells itself apart)
  std::vector<std::string> values{};      // String: the only strings allowed
  Type items = Scalar;                    // ArrayOf, Map: the type of each entry
  int length = 0;                         // arrays: the exact number of entries (0: any)
  std::string needs{};                    // allowed only when this other field is given

  Field required() const;
  Field of(const Table& t) const;  // nested (for ArrayOf: items Object)
  Field oneOf(std::vector<const Table*> tables) const;
  Field oneOfStrings(std::vector<std::string> strings) const;
  Field entries(Type t) const;
  Field withLength(int n) const;
  Field needing(std::string other) const;
};

/// The fields an object may have, in the order messages list them.
struct Table {
  std::string name;         // the schema's $defs key ("robot", "joint")
  std::string description;  // one line
  std::vector<Field> fields;

  const Field* find(const std::string& field) const;
};

}  // namespace robosolve::io
