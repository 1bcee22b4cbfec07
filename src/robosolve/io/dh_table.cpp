#include "robosolve/io/dh_table.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "robosolve/core/names.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/robot.hpp"

namespace robosolve::io {

using model::JointType;

const Table& rodTable() {
  static const Table t{"rod", "a thin uniform rod through the CoM: m L^2/12 on the two transverse axes", {
      Field{"rod", String, "the rod's axis in the link frame"}.oneOfStrings({"x", "y", "z"}).required(),
      Field{"length", Scalar, "the rod's length L"}.required(),
  }};
  return t;
}

const Table& dhRowTable() {
  static const Table t{"dh_row", "row i of a DH table: joint i and link i (frame i at the link's distal end)", {
      jointTypeField(),
      {"name", String, "a label"},
      {"a", Scalar, "a_i, the distance between z_{i-1} and z_i along x_i (default 0)"},
      {"alpha", Scalar, "alpha_i, the twist from z_{i-1} to z_i about x_i (default 0)"},
      {"d", Scalar, "d_i along z_{i-1}; a P joint: q_i + constant, or the constant alone (default 0)"},
      {"theta", Scalar, "theta_i about z_{i-1}; an R joint: q_i + constant, or the constant alone (default 0)"},
      {"m", Scalar, "mass of link i (an error where the problem needs it and it is missing)"},
      Field{"com", ScalarArray, "the CoM of link i in frame i [x, y, z] (default the origin)"}.withLength(3),
      Field{"inertia", Scalar | ScalarArray | ScalarMatrix | Object,
            "barycentric inertia of link i, axes of frame i: a 3x3 symmetric matrix, its diagonal [Ixx, Iyy, Izz], "
            "one scalar I (I times the identity) or {\"rod\": axis, \"length\": L} (default 0)"}
          .of(rodTable()),
  }};
  return t;
}

const Table& dhRobotTable() {
  static const Table t{"dh_robot", "a spatial serial chain given by a standard Denavit-Hartenberg table", {
      Field{"dh", ArrayOf, "the rows of the table, from the base: row i gives joint i and link i"}.of(dhRowTable()).required(),
      Field{"gravity", ScalarArray, "the acceleration of gravity in the base frame, e.g. [0, 0, \"-g0\"]"}.withLength(3),
  }};
  return t;
}

Field anyRobotField() {
  return Field{"robot", Object, "a planar serial chain (\"joints\") or a DH table (\"dh\", docs/spatial.md)"}.oneOf(
      {&robotTable(), &dhRobotTable()});
}

bool isDHRobot(const Node& robot) {
  robot.requireObject();
  const bool dh = robot.has("dh"), planar = robot.has("joints");
  if (dh && planar) throw InputError(robot.path(), "give either \"joints\" (planar chain) or \"dh\" (DH table), not both");
  return dh;
}

namespace {

// The row's joint variable in its own field: q_i + constant with coefficient 1, or the constant alone.
ex jointField(const Node& n, int i) {
  ex e = n.scalar().expand();
  const core::symbol& qi = core::q(i);
  ex k = e.coeff(qi, 1);
  if (e.has(qi) && (!k.is_equal(1) || (e - qi).expand().has(qi)))
    throw InputError(n.path(), fmt::format("expected q{} + constant (coefficient 1), got '{}'", i + 1, core::toString(e)));
  ex rest = e.has(qi) ? (e - qi).expand() : e;
  for (const auto& s : core::freeSymbols(rest))
    if (core::isJointVariable(s.get_name()))
      throw InputError(n.path(), fmt::format("{} is not allowed here (the joint variable q{} may appear only in {} of row {}, "
                                             "as q{} + constant)",
                                             s.get_name(), i + 1, n.path().substr(n.path().rfind('.') + 1), i + 1, i + 1));
  return rest;
}

// Any other field of the table: no joint variable at all.
ex tableParameter(const Node& n, const model::DHRobot& robot, int row) {
  ex e = n.scalar();
  for (const auto& s : core::freeSymbols(e))
    if (core::isJointVariable(s.get_name())) {
      if (row >= 0 && row < robot.dof()) {
        const bool P = robot.rows[row].type == JointType::Prismatic;
        throw InputError(n.path(), fmt::format("{} is not allowed here (the joint variable q{} may appear only in {} of row {}, "
                                               "as q{} + constant)",
                                               s.get_name(), row + 1, P ? "d" : "theta", row + 1, row + 1));
      }
      throw InputError(n.path(), s.get_name() + " is a joint variable, not a parameter");
    }
  return e;
}

model::Matrix3 readInertia(const Node& n, const model::DHRobot& robot, int row) {
  const ex zero = 0;
  model::Matrix3 I{{{zero, zero, zero}, {zero, zero, zero}, {zero, zero, zero}}};
  const auto& j = n.json();
  if (j.is_object()) {
    n.allowOnly(rodTable());
    std::string axis = n.at("rod").string();
    if (axis != "x" && axis != "y" && axis != "z")
      throw InputError(n.childPath("rod"), "expected \"x\", \"y\" or \"z\" (the rod's axis in the link frame)");
    if (!n.has("length")) throw InputError(n.childPath("length"), "missing field (the rod's length)");
    ex L = tableParameter(n.at("length"), robot, row);
    const auto& m = robot.rows[row].m;
    if (!m) throw InputError(n.path(), "a rod's inertia m L^2/12 needs the row's m");
    const int a = axis[0] - 'x';
    for (int k = 0; k < 3; ++k)
      if (k != a) I[k][k] = (*m * L * L / 12).expand();
    return I;
  }
  if (!j.is_array()) {
    ex s = tableParameter(n, robot, row);
    for (int k = 0; k < 3; ++k) I[k][k] = s;
    return I;
  }
  if (j.size() == 3 && std::none_of(j.begin(), j.end(), [](const auto& e) { return e.is_array(); })) {
    for (int k = 0; k < 3; ++k) I[k][k] = tableParameter(n.at(static_cast<size_t>(k)), robot, row);
    return I;
  }
  if (j.size() != 3) throw InputError(n.path(), fmt::format("expected 3 entries (the diagonal) or a 3x3 matrix, got {}", j.size()));
  for (int r = 0; r < 3; ++r) {
    Node rn = n.at(static_cast<size_t>(r));
    rn.requireArray();
    if (rn.size() != 3) throw InputError(rn.path(), fmt::format("expected 3 entries, got {}", rn.size()));
    for (int c = 0; c < 3; ++c) I[r][c] = tableParameter(rn.at(static_cast<size_t>(c)), robot, row);
  }
  for (int r = 0; r < 3; ++r)
    for (int c = r + 1; c < 3; ++c)
      if (!(I[r][c] - I[c][r]).expand().is_zero())
        throw InputError(fmt::format("{}[{}][{}]", n.path(), r, c),
                         fmt::format("the inertia matrix is not symmetric ({} != {})", core::toString(I[r][c]),
                                     core::toString(I[c][r])));
  return I;
}

model::Vector3 readVector3(const Node& n, const model::DHRobot& robot, int row) {
  n.requireArray();
  if (n.size() != 3) throw InputError(n.path(), fmt::format("expected 3 entries, got {}", n.size()));
  return {tableParameter(n.at(size_t{0}), robot, row), tableParameter(n.at(size_t{1}), robot, row),
          tableParameter(n.at(size_t{2}), robot, row)};
}

// A barycentric inertia tensor with numbers is positive semidefinite (1e-9 relative slack for rounding). The
// triangle inequality I1 + I2 >= I3 of a real body is not required: exams give only the moments that enter the
// model ("inertia": [0, 0, "I1"] for a link turning about its z axis).
void requirePhysicalInertia(const model::Matrix3& I, const core::Values& values, const std::string& where) {
  Eigen::Matrix3d A;
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) {
      auto x = number(I[r][c], values);
      if (!x || !std::isfinite(*x)) return;  // symbolic: not checked
      A(r, c) = *x;
    }
  const Eigen::Vector3d p = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(A, Eigen::EigenvaluesOnly).eigenvalues();
  const double tol = 1e-9 * std::max(1.0, p.cwiseAbs().maxCoeff());
  if (p[0] < -tol)
    throw InputError(where, fmt::format("not the inertia of a body: its principal moments ({:.6g}, {:.6g}, {:.6g}) must be "
                                        "nonnegative (the matrix positive semidefinite)",
                                        p[0], p[1], p[2]));
}

}  // namespace

model::DHRobot readCaseDHRobot(const Node& root, const Node& robot, bool needMasses, const core::Values& values) {
  if (auto co = root.find("coordinates"); co && co->string() != "dh")
    throw InputError(co->path(), "a DH robot has DH coordinates only (\"absolute\" is for planar chains)");
  return readDHRobot(robot, needMasses, values);
}

model::DHRobot readDHRobot(const Node& node, bool needMasses, const core::Values& values) {
  if (node.has("payload"))
    throw InputError(node.childPath("payload"), "not available with a DH table (add the load to the last row's m, com and inertia)");
  node.allowOnly(dhRobotTable());
  model::DHRobot r;
  Node rows = node.at("dh");
  rows.requireArray();
  if (rows.size() == 0) throw InputError(rows.path(), "a robot needs at least one row");
  requireJointCount(rows.size(), rows.path());
  // types first: a joint variable's home (theta or d) is known for every row before any field is read
  for (size_t i = 0; i < rows.size(); ++i) {
    Node rn = rows.at(i);
    rn.allowOnly(dhRowTable());
    model::DHRow row;
    if (auto t = rn.find("type")) row.type = readJointType(*t);
    if (auto v = rn.find("name")) row.name = v->string();
    r.rows.push_back(row);
  }
  for (size_t i = 0; i < rows.size(); ++i) {
    const int k = static_cast<int>(i);
    Node rn = rows.at(i);
    model::DHRow& row = r.rows[i];
    const bool P = row.type == JointType::Prismatic;
    if (auto v = rn.find("a")) row.a = tableParameter(*v, r, k);
    if (auto v = rn.find("alpha")) row.alpha = tableParameter(*v, r, k);
    if (auto v = rn.find("theta")) row.theta = P ? tableParameter(*v, r, k) : jointField(*v, k);
    if (auto v = rn.find("d")) row.d = P ? jointField(*v, k) : tableParameter(*v, r, k);
    if (auto v = rn.find("m")) {
      row.m = tableParameter(*v, r, k);
      requireNonnegative(*row.m, values, v->path(), "mass");
    }
    if (needMasses && !row.m) throw InputError(rn.childPath("m"), "missing field (the link mass is needed by this problem)");
    if (auto v = rn.find("com")) row.com = readVector3(*v, r, k);
    if (auto v = rn.find("inertia")) {
      if (v->json().is_object() && v->has("length"))
        requireNonnegative(tableParameter(v->at("length"), r, k), values, v->childPath("length"), "rod length");
      row.inertia = readInertia(*v, r, k);
      for (int d = 0; d < 3; ++d) requireNonnegative(row.inertia[d][d], values, v->path(), "moment of inertia");
      requirePhysicalInertia(row.inertia, values, v->path());
    }
    for (const auto& [e, key] : {std::pair{row.a, "a"}, {row.alpha, "alpha"}, {row.d, "d"}, {row.theta, "theta"}})
      if (std::string why = core::numberProblem(values.subs(e)); !why.empty())
        throw InputError(rn.childPath(key), "with the values " + why);
  }
  if (auto g = node.find("gravity")) r.gravity = readVector3(*g, r, -1);
  return r;
}

std::optional<model::NumericDHRobot> numericDHRobot(const model::DHRobot& robot, const core::Values& values) {
  model::NumericDHRobot out;
  bool ok = true;
  auto num = [&](const ex& e) {
    auto x = number(e, values);
    ok = ok && x && std::isfinite(*x);
    return x.value_or(0.0);
  };
  for (const auto& r : robot.rows) {
    model::NumericDHRow n;
    n.type = r.type;
    n.a = num(r.a), n.alpha = num(r.alpha), n.d = num(r.d), n.theta = num(r.theta), n.m = num(r.m.value_or(0));
    for (int i = 0; i < 3; ++i) {
      n.com[i] = num(r.com[i]);
      for (int j = 0; j < 3; ++j) n.inertia(i, j) = num(r.inertia[i][j]);
    }
    out.rows.push_back(n);
  }
  if (robot.gravity)
    for (int i = 0; i < 3; ++i) out.gravity[i] = num((*robot.gravity)[i]);
  if (!ok) return std::nullopt;
  return out;
}

std::vector<std::string> missingDHValues(const model::DHRobot& robot, const core::Values& values) {
  std::vector<std::string> names;
  for (const auto& p : model::robotParameters(robot))
    for (const auto& s : core::freeSymbols(values.subs(p.value))) names.push_back(s.get_name());
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

}  // namespace robosolve::io
