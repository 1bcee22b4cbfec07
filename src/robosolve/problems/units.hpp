#pragma once
// SI units of the numeric results, for a case that says "units": "SI": by the quantity each result is
// (read off its JSON key), per joint where the joint type decides it (rad or m, N m or N).
#include <string>
#include <vector>

#include "robosolve/io/report.hpp"

namespace robosolve::problems {

/// The unit of one quantity at joint i or entry (i, j): "N m", "kg m^2", "rad/s"; "" when it has none here.
/// `key`: the result's last JSON key ("tau", "M", "qddot"); `prismatic`: the joint types (empty: unknown).
std::vector<std::string> unitsOf(const std::string& key, const io::Value& v, const std::vector<bool>& prismatic,
                                 const std::string& problem);

/// The unit of a per-joint quantity ("q", "qdot", "qddot", "force", ...) for these joints, for a plot's axis: "rad", "N m",
/// or both kinds ("N m, N", revolute first) when the joints are mixed.
std::string axisUnit(const std::string& quantity, const std::vector<bool>& prismatic);

/// Every numeric result of r that has a unit gets it (Item::units), for the text and LaTeX printers.
void attachUnits(io::Report& r);

}  // namespace robosolve::problems
