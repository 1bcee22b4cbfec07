#pragma once
// A random DH robot written as a case file, as a user would write it (numbers as decimal strings, which the
// reader keeps exact; the joint variable in theta_i or d_i).
#include <string>

#include <nlohmann/json.hpp>

#include "robosolve/core/expr.hpp"
#include "support/random_dh_robot.hpp"

namespace robosolve::testing {

/// An expression in the case grammar (GiNaC prints the constant as Pi; the grammar spells it pi).
inline std::string caseText(const core::ex& e) {
  std::string s = core::toString(e);
  for (size_t p; (p = s.find("Pi")) != std::string::npos;) s.replace(p, 2, "pi");
  return s;
}

/// Row i's geometry: type, a, alpha and d, theta with q_i in the joint's own field.
inline nlohmann::json dhGeometryRow(const model::DHRow& x, size_t i) {
  const std::string var = "q" + std::to_string(i + 1);
  const bool P = x.type == model::JointType::Prismatic;
  return {{"type", P ? "P" : "R"}, {"a", caseText(x.a)}, {"alpha", caseText(x.alpha)},
          {"d", P ? var + " + " + caseText(x.d) : caseText(x.d)},
          {"theta", P ? caseText(x.theta) : var + " + " + caseText(x.theta)}};
}

/// {"problem": problem, "robot": {"dh": rows, "gravity": g}}; with `dynamics` each row also carries its
/// mass, CoM and full inertia tensor.
inline nlohmann::json dhCase(const RandomDH& r, const std::string& problem, bool dynamics = true) {
  nlohmann::json rows = nlohmann::json::array();
  for (size_t i = 0; i < r.robot.rows.size(); ++i) {
    const auto& x = r.robot.rows[i];
    nlohmann::json row = dhGeometryRow(x, i);
    if (dynamics) {
      nlohmann::json I = nlohmann::json::array();
      for (const auto& line : x.inertia) I.push_back({caseText(line[0]), caseText(line[1]), caseText(line[2])});
      row["m"] = caseText(*x.m);
      row["com"] = {caseText(x.com[0]), caseText(x.com[1]), caseText(x.com[2])};
      row["inertia"] = I;
    }
    rows.push_back(row);
  }
  const auto& g = *r.robot.gravity;
  return {{"problem", problem},
          {"robot", {{"dh", rows}, {"gravity", {caseText(g[0]), caseText(g[1]), caseText(g[2])}}}}};
}

}  // namespace robosolve::testing
