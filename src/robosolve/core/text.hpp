#pragma once
// Small text helpers shared by messages and reports.
#include <cstddef>
#include <string>
#include <vector>

namespace robosolve::core {

/// Natural order of names: by stem, then by the trailing number (l2 < l10, a2 < a10).
bool naturalLess(const std::string& a, const std::string& b);

/// "1 joint", "3 joints"; `plural` for the irregular ones ("entry", "entries").
std::string counted(long n, const std::string& singular, const std::string& plural = "");

/// parts[0] + sep + parts[1] + ...
std::string join(const std::vector<std::string>& parts, const std::string& sep);

/// The allowed name closest to `name` by edit distance (insertions, deletions, substitutions and swaps of two
/// neighbours, case ignored), when it is close enough to be a typo: at most 1 edit for names of up to 4
/// characters, 2 up to 8, 3 beyond; "" otherwise ("mas" -> "mass", "inertai" -> "inertia").
std::string closestName(const std::string& name, const std::vector<std::string>& allowed);

/// ', did you mean "mass"?' for a typo of an allowed name, "" otherwise.
std::string didYouMean(const std::string& name, const std::vector<std::string>& allowed);

/// Length of the valid UTF-8 sequence starting at s[i] (0 when s[i] does not start one).
std::size_t utf8Length(const std::string& s, std::size_t i);

/// The text as it can be quoted in a one-line message: control characters and bytes that are not UTF-8
/// written as escapes (\n, \t, \x00), every other character (also non-ASCII ones) as it is.
std::string oneLine(const std::string& s);

}  // namespace robosolve::core
