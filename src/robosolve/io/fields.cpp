#include "robosolve/io/fields.hpp"

namespace robosolve::io {

Field Field::required() const {
  Field f = *this;
  f.isRequired = true;
  return f;
}

Field Field::of(const Table& t) const {
  Field f = *this;
  f.nested = &t;
  if (has(f.type, ArrayOf) && f.items == Scalar) f.items = Object;
  return f;
}

Field Field::oneOf(std::vector<const Table*> tables) const {
  Field f = *this;
  f.variants = std::move(tables);
  if (has(f.type, ArrayOf) && f.items == Scalar) f.items = Object;  // call entries() after for Scalar | Object
  return f;
}

Field Field::oneOfStrings(std::vector<std::string> strings) const {
  Field f = *this;
  f.values = std::move(strings);
  return f;
}

Field Field::entries(Type t) const {
  Field f = *this;
  f.items = t;
  return f;
}

Field Field::withLength(int n) const {
  Field f = *this;
  f.length = n;
  return f;
}

Field Field::needing(std::string other) const {
  Field f = *this;
  f.needs = std::move(other);
  return f;
}

const Field* Table::find(const std::string& field) const {
  for (const Field& f : fields)
    if (f.name == field) return &f;
  return nullptr;
}

}  // namespace robosolve::io
