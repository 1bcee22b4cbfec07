#include "robosolve/check/compare.hpp"

#include <algorithm>
#include <cctype>
#include <cmath>
#include <map>
#include <optional>

#include "robosolve/check/same_function.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::check {
namespace {

using nlohmann::json;

// A value as a person reads it in a message: strings as written, the rest as JSON.
std::string shown(const json& j) { return j.is_string() ? j.get<std::string>() : j.dump(); }

// "a scalar", "a list of 3", "a 2x2 matrix", "an object"
std::string shapeOf(const json& j) {
  if (j.is_object()) return "an object";
  if (!j.is_array()) return "a scalar";
  bool matrix = !j.empty() && j[0].is_array();
  for (const auto& row : j) matrix = matrix && row.is_array() && row.size() == j[0].size();
  if (matrix) return "a " + std::to_string(j.size()) + "x" + std::to_string(j[0].size()) + " matrix";
  return "a list of " + std::to_string(j.size());
}

// The leaf as an expression, or nullopt when it is text (or a boolean).
std::optional<core::ex> asExpression(const json& j) {
  try {
    if (j.is_number_integer()) return core::exactNumber(j.get<long long>());
    if (j.is_number()) return core::exactNumber(j.get<double>());
    if (j.is_string()) return parseAnswer(j.get<std::string>(), "");
  } catch (const std::exception&) {
  }
  return std::nullopt;
}

bool sameNumber(double a, double b, double rtol) {
  const double gap = std::fabs(a - b);
  return a == b || gap <= rtol * std::max(std::fabs(a), std::fabs(b)) || gap <= 1e-12;
}

bool isVerdict(const json& j) {
  return j.is_string() && (j == "holds" || j == "fails" || j == "undecided");
}

// A student's verdict: holds / fails / undecided, or true / false, yes / no (any case); nullopt for other text.
std::optional<std::string> verdictOf(const json& j) {
  if (j.is_boolean()) return j.get<bool>() ? "holds" : "fails";
  if (!j.is_string()) return std::nullopt;
  std::string w = j.get<std::string>();
  std::transform(w.begin(), w.end(), w.begin(), [](unsigned char ch) { return static_cast<char>(std::tolower(ch)); });
  if (w == "holds" || w == "true" || w == "yes") return "holds";
  if (w == "fails" || w == "false" || w == "no") return "fails";
  if (w == "undecided") return w;
  return std::nullopt;
}

bool sameLeaf(const json& want, const json& got, double rtol) {
  if (want.is_number() && got.is_number()) return sameNumber(want.get<double>(), got.get<double>(), rtol);
  if (want.is_boolean() || got.is_boolean() || want.is_null() || got.is_null()) return want == got;
  auto a = asExpression(want), b = asExpression(got);
  if (!a || !b) return want.is_string() && got.is_string() && want == got;  // text: "holds", "rank 3 < 4"
  const Sameness s = sameFunction(*a, *b, rtol);
  return s == Sameness::Exact || s == Sameness::Numeric;
}

struct Walker {
  double rtol;
  Comparison out;

  void mismatch(const std::string& ep, const std::string& op, const json& want, const json& got, std::string msg) {
    out.mismatches.push_back({ep, op, shown(want), shown(got), msg + " (" + op + ")"});
  }

  void value(const json& want, const json& got, const std::string& ep, const std::string& op) {
    if (want.is_object() || want.is_array() || got.is_object() || got.is_array()) {
      if (shapeOf(want) != shapeOf(got) && !(want.is_object() && got.is_object())) {
        mismatch(ep, op, want, got, "expected by the case " + shapeOf(want) + ", robosolve gives " + shapeOf(got));
        return;
      }
      if (want.is_object()) {
        std::map<std::string, std::pair<const json*, std::string>> keys;
        for (auto it = want.begin(); it != want.end(); ++it) keys[it.key()] = {&it.value(), ep + "." + it.key()};
        object(keys, got, op);
        return;
      }
      for (size_t i = 0; i < want.size(); ++i) {
        const std::string idx = "[" + std::to_string(i) + "]";
        value(want[i], got[i], ep + idx, op + idx);
      }
      return;
    }
    if (isVerdict(got)) {  // a check: compared as a verdict, never as the symbol "holds"
      const auto v = verdictOf(want);
      if (!v)
        mismatch(ep, op, want, got, "expected by the case '" + shown(want) + "', which is no verdict (holds, fails or undecided); robosolve says '" + shown(got) + "'");
      else if (*v == got.get<std::string>())
        out.matches.push_back(op);
      else
        mismatch(ep, op, want, got, "expected by the case '" + shown(want) + "', robosolve's verdict is '" + shown(got) + "'");
      return;
    }
    if (sameLeaf(want, got, rtol))
      out.matches.push_back(op);
    else
      mismatch(ep, op, want, got, "expected by the case '" + shown(want) + "', robosolve gives '" + shown(got) + "'");
  }

  // `keys`: key -> (its expected value, its path in the case)
  void object(const std::map<std::string, std::pair<const json*, std::string>>& keys, const json& got,
              const std::string& op) {
    for (const auto& [key, entry] : keys) {
      if (!got.contains(key)) {
        std::vector<std::string> have;
        for (auto it = got.begin(); it != got.end(); ++it) have.push_back(it.key());
        out.errors.push_back({entry.second, "robosolve's output has no '" + key + "' in " + op +
                                                (have.empty() ? " (it is empty)" : " (it has: " + core::join(have, ", ") + ")")});
        continue;
      }
      value(*entry.first, got.at(key), entry.second, op + "." + key);
    }
    for (auto it = got.begin(); it != got.end(); ++it)
      if (!keys.count(it.key())) out.notGiven.push_back(op + "." + it.key());
  }
};

}  // namespace

const std::vector<std::string>& resultObjects() {
  static const std::vector<std::string> all = {"symbolic", "numeric", "checks", "steps", "descriptions"};
  return all;
}

Comparison compareExpect(const json& expect, const json& output, double rtol) {
  Walker w{rtol, {}};
  // Each result object's expected keys, from its own object in expect and from bare keys.
  std::map<std::string, std::map<std::string, std::pair<const json*, std::string>>> byObject;
  auto place = [&](const std::string& object, const std::string& key, const json& value, const std::string& ep) {
    auto [it, fresh] = byObject[object].insert({key, {&value, ep}});
    if (!fresh) w.out.errors.push_back({ep, object + "." + key + " is also given by " + it->second.second});
  };
  for (auto it = expect.begin(); it != expect.end(); ++it) {
    const std::string& key = it.key();
    const std::string ep = "expect." + key;
    const auto& objects = resultObjects();
    if (std::find(objects.begin(), objects.end(), key) != objects.end()) {
      if (!it->is_object()) {
        w.out.errors.push_back({ep, "expected an object (robosolve's " + key + " results by key)"});
        continue;
      }
      for (auto inner = it->begin(); inner != it->end(); ++inner) place(key, inner.key(), inner.value(), ep + "." + inner.key());
      continue;
    }
    auto home = std::find_if(objects.begin(), objects.end(), [&](const std::string& o) {
      return output.contains(o) && output.at(o).contains(key);
    });
    if (home == objects.end()) {
      w.out.errors.push_back({ep, "robosolve's output has no result '" + key + "' (in symbolic, numeric, checks, steps or descriptions)"});
      continue;
    }
    place(*home, key, it.value(), ep);
  }
  for (const auto& object : resultObjects()) {
    const json& got = output.contains(object) ? output.at(object) : json::object();
    w.object(byObject[object], got, object);
  }
  return w.out;
}

}  // namespace robosolve::check
