#include "robosolve/problems/given_model.hpp"

#include <stdexcept>

#include <fmt/format.h>
#include <fmt/ranges.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/common.hpp"

namespace robosolve::problems {

using core::ex;

// Revolute variables must sit inside cos/sin; prismatic ones are ordinary polynomial symbols.
std::vector<core::symbol> angleVariables(const std::vector<bool>& prismatic) {
  std::vector<core::symbol> vars;
  for (size_t j = 0; j < prismatic.size(); ++j)
    vars.push_back(prismatic[j] ? core::symbol("(no angle)") : core::q(static_cast<int>(j)));
  return vars;
}

core::TrigPoly readTrig(const io::Node& node, const std::vector<core::symbol>& vars, bool linearAngles) {
  ex e = node.scalar();
  for (const auto& s : core::freeSymbols(e)) {
    const std::string& name = s.get_name();
    bool ownQ = false;
    for (int j = 0; j < static_cast<int>(vars.size()); ++j) ownQ = ownQ || s.is_equal(core::q(j));
    if (core::isJointVariable(name) && !ownQ)
      throw InputError(node.path(), name + " is not one of the model's joint variables q1..q" + std::to_string(vars.size()));
  }
  const int n = static_cast<int>(vars.size());
  ex linear = 0;  // sum a_j q_j over revolute joints, a_j free of q (an orientation: q1 + q2 + q3 - beta)
  if (linearAngles) {
    e = e.expand();
    for (int j = 0; j < n; ++j) {
      if (!vars[j].is_equal(core::q(j)) || e.degree(core::q(j)) != 1) continue;
      const ex a = e.coeff(core::q(j), 1);
      bool constant = true;
      for (int k = 0; k < n; ++k) constant = constant && !a.has(core::q(k));
      if (!constant) continue;
      linear += a * core::q(j);
      e = (e - a * core::q(j)).expand();
    }
  }
  core::TrigPoly p(n);
  try {
    p = core::TrigPoly::fromEx(e, vars) + core::TrigPoly::constant(n, linear);
  } catch (const std::domain_error& err) {
    throw InputError(node.path(), std::string(err.what()) +
                                      (linearAngles ? " (a constraint is a polynomial in the sines and cosines of the angles, "
                                                      "plus a linear combination of the angles: q1 + q2 + q3 - beta)"
                                                    : ""));
  }
  // a prismatic position (no angle variable) lives in the coefficients, polynomially: sin(q2) is no polynomial
  for (int j = 0; j < static_cast<int>(vars.size()); ++j) {
    if (vars[j].is_equal(core::q(j))) continue;
    for (const auto& [key, c] : p.terms())
      if (c.has(core::q(j)) && !c.is_polynomial(core::q(j)))
        throw InputError(node.path(), fmt::format("q{0} is the position of prismatic joint {0}: it may enter only "
                                                  "polynomially (not inside sin, cos or a denominator)", j + 1));
  }
  return p;
}

const io::Table& modelTable() {
  static const io::Table t{"model", "a dynamic model written as expressions in q1..qn instead of a robot", {
      io::Field{"M", io::ScalarMatrix, "the inertia matrix M(q), square and symmetric"}.required(),
      {"g", io::ScalarArray, "the gravity vector g(q), one entry per joint"},
      {"joints", io::String, "the joint types, one letter R or P per joint (default all R)"},
  }};
  return t;
}

io::Field modelField() {
  return io::Field{"model", io::Object, "the inertia matrix and gravity vector as expressions (instead of a robot)"}.of(modelTable());
}

GivenModel readGivenModel(const io::Node& node) {
  node.allowOnly(modelTable());
  io::Node Mn = node.at("M");
  auto rows = Mn.scalarMatrix();
  const int n = static_cast<int>(rows.size());
  io::requireJointCount(rows.size(), Mn.path());
  if (static_cast<int>(rows[0].size()) != n)
    throw InputError(Mn.path(), fmt::format("expected a square matrix, got {} x {}", n, rows[0].size()));
  GivenModel g;
  g.prismatic.assign(n, false);
  if (auto j = node.find("joints")) {
    std::string types = j->string();
    if (static_cast<int>(types.size()) != n || types.find_first_not_of("RP") != std::string::npos)
      throw InputError(j->path(), fmt::format("expected {} letters R or P (one per joint), got \"{}\"", n, types));
    for (int k = 0; k < n; ++k) g.prismatic[k] = types[k] == 'P';
  }
  auto vars = angleVariables(g.prismatic);
  g.M = core::TrigMatrix(n, n, n);
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k) g.M(i, k) = readTrig(Mn.at(i).at(k), vars);
  for (int i = 0; i < n; ++i)
    for (int k = i + 1; k < n; ++k)
      if (!(g.M(i, k) - g.M(k, i)).isZero())
        throw InputError(Mn.path(), fmt::format("an inertia matrix is symmetric, but M[{0}][{1}] != M[{1}][{0}]", i, k));
  if (auto gn = node.find("g")) {
    io::requireJointEntries(*gn, n);
    std::vector<core::TrigPoly> gv;
    for (int i = 0; i < n; ++i) gv.push_back(readTrig(gn->at(i), vars));
    g.g = gv;
  }
  return g;
}

DynamicsFrom robotOrModel(const io::Node& root, bool bothAllowed) {
  const bool hasRobot = root.has("robot"), hasModel = root.has("model");
  if (!hasRobot && !hasModel)
    throw InputError(root.childPath("robot"), bothAllowed ? "missing field (give a \"robot\", a \"model\" or both)"
                                                          : "missing field (or give a \"model\")");
  if (hasRobot && hasModel && !bothAllowed)
    throw InputError(root.childPath("model"), "give either \"robot\" or \"model\", not both");
  if (!hasRobot && root.has("coordinates"))
    throw InputError(root.childPath("coordinates"), "applies to a \"robot\", not to a \"model\"");
  return hasRobot && hasModel ? DynamicsFrom::Both : hasRobot ? DynamicsFrom::Robot : DynamicsFrom::Model;
}

RobotOrModel readRobotOrModel(const io::Node& root, const io::CaseCommon& common, bool needMasses) {
  RobotOrModel out;
  if (robotOrModel(root) == DynamicsFrom::Robot && io::isDHRobot(root.at("robot"))) {
    out.dh = io::readCaseDHRobot(root, root.at("robot"), needMasses, common.values);
  } else if (robotOrModel(root) == DynamicsFrom::Robot) {
    out.robot = io::readRobot(root.at("robot"), io::readCoordinates(root), needMasses);
    io::checkMassesAndInertias(*out.robot, common.values, root.at("robot"));
  } else {
    out.given = readGivenModel(root.at("model"));
    checkInertiaPositiveDefinite(*out.given, common, root);
  }
  return out;
}

void checkInertiaPositiveDefinite(const GivenModel& g, const io::CaseCommon& common, const io::Node& root) {
  const int n = g.M.rows;
  const std::string path = root.at("model").childPath("M");
  checkJointVectors(common, n, root);  // q of the model's size before M is evaluated at it
  const std::vector<core::symbol> qs = core::qSymbols(n);
  bool onPrismatic = false, onQ = false;
  for (int i = 0; i < n; ++i)
    for (int k = 0; k < n; ++k)
      for (int j = 0; j < n; ++j) {
        const bool has = g.M(i, k).toEx(qs).has(qs[j]);
        onQ = onQ || has;
        onPrismatic = onPrismatic || (g.prismatic[j] && has);
      }
  const Evaluator atCase(common, n);
  std::vector<std::vector<ex>> configurations;
  if (atCase.hasQ()) configurations.push_back(atCase.qValues());
  if (!onQ) configurations.assign(1, std::vector<ex>(n, ex(0)));
  else if (atCase.hasQ() || !onPrismatic)
    for (int s = 0; s < 32; ++s) {
      std::vector<ex> q(n, ex(0));
      for (int j = 0; j < n; ++j)  // angles spread over the circle, a different stride per joint
        q[j] = g.prismatic[j] ? (atCase.hasQ() ? atCase.qValues()[j] : ex(0)) : ex(-3.1 + 6.2 * ((s * (2 * j + 3) + j) % 32) / 31.0);
      configurations.push_back(q);
    }
  for (const auto& q : configurations) {
    io::CaseCommon at = common;
    at.q = q;
    at.qdot.reset();
    const std::optional<Eigen::MatrixXd> M = Evaluator(at, n).matrix(g.M);
    if (!M) return;  // symbolic: nothing to check
    const core::Definiteness d = core::definiteness(*M);
    const double smallest = d.smallest;
    if (!d.positive) {
      if (!onQ)
        throw InputError(path, fmt::format("an inertia matrix is positive definite, but with the values M has the eigenvalue {:.4g}", smallest));
      std::vector<double> qn;
      for (const ex& e : q) qn.push_back(*Evaluator(at, n).value(e));
      throw InputError(path, fmt::format("an inertia matrix is positive definite at every q, but with the values M at q = ({:.4g}) "
                                         "has the eigenvalue {:.4g}",
                                         fmt::join(qn, ", "), smallest));
    }
  }
}

}  // namespace robosolve::problems
