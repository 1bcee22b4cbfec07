#pragma once
// A dynamic model written as expressions instead of a robot ("model": {"M", "g", "joints"}), shared by
// the kinds that accept one (inertia, regressor).
#include <optional>
#include <vector>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/case.hpp"

namespace robosolve::problems {

/// "model": {"M": [[...]], "g": [...], "joints": "RRP"}: M(q) (and g(q)) as expressions in q1..qn.
/// Revolute variables may appear only inside cos/sin, prismatic ones polynomially.
struct GivenModel {
  core::TrigMatrix M;
  std::optional<std::vector<core::TrigPoly>> g;
  std::vector<bool> prismatic;
};

/// Reads and checks the "model" block (square, symmetric, trigonometric polynomials in q1..qn).
GivenModel readGivenModel(const io::Node& node);

}  // namespace robosolve::problems
