#pragma once
// Planar chains as case-file JSON (numbers only), and results read back from a solved case: for tests that
// solve a case as the CLI does and check its numbers against an independent computation.
#include <algorithm>
#include <cmath>
#include <map>
#include <random>
#include <string>

#include <Eigen/Core>
#include <catch2/catch.hpp>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/reader.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/robot.hpp"
#include "robosolve/problems/registry.hpp"

namespace robosolve::testing {

/// "robot": the chain with its numbers (gravity and payload as in `r`).
inline nlohmann::json robotJson(const model::NumericRobot& r) {
  nlohmann::json joints = nlohmann::json::array();
  for (const auto& j : r.joints)
    joints.push_back({{"type", j.type == model::JointType::Prismatic ? "P" : "R"}, {"l", j.l}, {"offset", j.offset},
                      {"m", j.m}, {"dc", j.dc}, {"dcy", j.dcy}, {"I", j.I}});
  nlohmann::json robot = {{"joints", joints}, {"gravity", {r.gravity[0], r.gravity[1]}}};
  if (r.payloadM != 0 || r.payloadI != 0) robot["payload"] = {{"m", r.payloadM}, {"I", r.payloadI}};
  return robot;
}

/// n numbers uniform in [lo, hi], rounded to thousandths (what a case file would hold).
inline Eigen::VectorXd randomVector(std::mt19937& rng, int n, double lo, double hi) {
  std::uniform_real_distribution<double> u(lo, hi);
  Eigen::VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = std::round(u(rng) * 1000) / 1000;
  return v;
}

/// ||a - b|| / max(1, ||b||).
inline double relativeError(const Eigen::MatrixXd& a, const Eigen::MatrixXd& b) { return (a - b).norm() / std::max(1.0, b.norm()); }

/// A case of `problem` on the chain at (q, qdot), in the chain's own coordinates.
inline nlohmann::json chainCase(const std::string& problem, const model::NumericRobot& r, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qdot);

inline nlohmann::json vectorJson(const Eigen::VectorXd& v) {
  nlohmann::json a = nlohmann::json::array();
  for (Eigen::Index i = 0; i < v.size(); ++i) a.push_back(v[i]);
  return a;
}

inline nlohmann::json chainCase(const std::string& problem, const model::NumericRobot& r, const Eigen::VectorXd& q,
                                const Eigen::VectorXd& qdot) {
  return {{"problem", problem}, {"robot", robotJson(r)}, {"q", vectorJson(q)}, {"qdot", vectorJson(qdot)},
          {"coordinates", r.coordinates == model::Coordinates::Absolute ? "absolute" : "dh"}};
}

/// The JSON answer of a case solved as the CLI solves it.
inline nlohmann::json solvedJson(const nlohmann::json& c, const problems::CommonOptions& options = {}) {
  io::Node root(c, "");
  return io::toJson(problems::solveCase(root, "", options).report);
}

inline Eigen::MatrixXd matrixOf(const nlohmann::json& j) {
  if (!j.is_array()) return Eigen::MatrixXd::Constant(1, 1, j.get<double>());
  if (!j.at(0).is_array()) {
    Eigen::MatrixXd v(j.size(), 1);
    for (size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i), 0) = j[i].get<double>();
    return v;
  }
  Eigen::MatrixXd m(j.size(), j.at(0).size());
  for (size_t i = 0; i < j.size(); ++i)
    for (size_t k = 0; k < j[i].size(); ++k) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = j[i][k].get<double>();
  return m;
}

/// A symbolic result (a SymPy-readable string of the JSON) read back by robosolve's reader and evaluated with
/// these numbers for its symbols (q1.., dq1.., parameters by name).
inline double evaluateString(const std::string& text, const std::map<std::string, double>& at) {
  GiNaC::exmap m;
  for (const auto& [name, v] : at) m[core::sym(name)] = core::exactNumber(v);
  double v = 0;
  REQUIRE(core::toDouble(core::parseExpression(text, "result").subs(m), v));
  return v;
}

inline Eigen::MatrixXd evaluateStrings(const nlohmann::json& j, const std::map<std::string, double>& at) {
  if (j.is_string()) return Eigen::MatrixXd::Constant(1, 1, evaluateString(j.get<std::string>(), at));
  if (!j.at(0).is_array()) {
    Eigen::MatrixXd v(j.size(), 1);
    for (size_t i = 0; i < j.size(); ++i) v(static_cast<Eigen::Index>(i), 0) = evaluateString(j[i].get<std::string>(), at);
    return v;
  }
  Eigen::MatrixXd m(j.size(), j.at(0).size());
  for (size_t i = 0; i < j.size(); ++i)
    for (size_t k = 0; k < j[i].size(); ++k)
      m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = evaluateString(j[i][k].get<std::string>(), at);
  return m;
}

}  // namespace robosolve::testing
