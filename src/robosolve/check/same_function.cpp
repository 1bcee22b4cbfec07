#include "robosolve/check/same_function.hpp"

#include <cmath>
#include <random>
#include <regex>

#include "robosolve/core/error.hpp"
#include "robosolve/core/names.hpp"
#include "robosolve/core/trig.hpp"

namespace robosolve::check {
namespace {

// q1, th2, qd3: the symbols that are angles (their random values cover a full turn).
bool isAngle(const std::string& name) {
  static const std::regex angle("^(q|th|qd)[1-9][0-9]*$");
  return std::regex_match(name, angle);
}

bool exactlyZero(const core::ex& difference) {
  const core::ex d = difference.expand();
  if (d.is_zero()) return true;
  std::vector<core::symbol> angles;
  for (const auto& s : core::freeSymbols(d))
    if (isAngle(s.get_name())) angles.push_back(s);
  try {
    if (core::TrigPoly::fromEx(d, angles).isZero()) return true;
  } catch (const std::exception&) {  // not a trigonometric polynomial in the angles (sqrt(q1), ...)
  }
  try {
    return GiNaC::normal(d).is_zero();
  } catch (const std::exception&) {
    return false;
  }
}

bool valueAt(const core::ex& e, const core::exmap& point, double& out) {
  try {
    return core::toDouble(e.subs(point, GiNaC::subs_options::no_pattern), out);
  } catch (const std::exception&) {  // a division by zero at this point
    return false;
  }
}

}  // namespace

Sameness sameFunction(const core::ex& a, const core::ex& b, double rtol, int points) {
  if (exactlyZero(a - b)) return Sameness::Exact;
  std::vector<core::symbol> symbols = core::freeSymbols(a - b);
  for (const auto& s : core::freeSymbols(a)) symbols.push_back(s);  // a - b may have lost some
  for (const auto& s : core::freeSymbols(b)) symbols.push_back(s);
  std::mt19937 gen(20230615);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), parameter(0.5, 2.0);
  int compared = 0;
  for (int k = 0; k < points; ++k) {
    core::exmap point;
    for (const auto& s : symbols)
      if (!point.count(s)) point[s] = GiNaC::numeric(isAngle(s.get_name()) ? angle(gen) : parameter(gen));
    double x = 0, y = 0;
    if (!valueAt(a, point, x) || !valueAt(b, point, y)) continue;
    ++compared;
    const double gap = std::fabs(x - y);
    if (gap > rtol * std::max(std::fabs(x), std::fabs(y)) && gap > 1e-12) return Sameness::Different;
  }
  return compared > 0 ? Sameness::Numeric : Sameness::Undecided;
}

core::ex parseAnswer(const std::string& text, const std::string& where) {
  const std::string& s = text;
  // exam notation: c12 -> cos(q1+q2), s3 -> sin(q3) (a whole name; c_{2-1} is not accepted)
  static const std::regex exam("\\b([cs])([1-9]+)\\b");
  std::string out;
  auto begin = std::sregex_iterator(s.begin(), s.end(), exam);
  size_t last = 0;
  for (auto it = begin; it != std::sregex_iterator(); ++it) {
    const std::smatch& m = *it;
    out.append(s, last, m.position(0) - last);
    std::string angles;
    for (char d : m[2].str()) angles += (angles.empty() ? "q" : "+q") + std::string(1, d);
    out += (m[1] == "c" ? "cos(" : "sin(") + angles + ")";
    last = m.position(0) + m.length(0);
  }
  out.append(s, last, std::string::npos);
  return core::parseExpression(out, where);
}

}  // namespace robosolve::check
