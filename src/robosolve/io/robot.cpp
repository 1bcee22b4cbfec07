// Reading the planar chain of a case ("robot": {"joints": ...}, README): its tables, the joints, the
// coordinates, the checks of masses and inertias, and its numbers (the input of the CAS-free model).
#include "robosolve/io/robot.hpp"

#include <algorithm>
#include <set>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/names.hpp"
#include "robosolve/core/text.hpp"

namespace robosolve::io {

const Table& robotTable() {
  static const Table t{"robot", "a planar serial chain; base frame x0 horizontal, y0 up", {
      Field{"joints", ArrayOf, "the joints and links, from the base"}.of(jointTable()).required(),
      Field{"gravity", ScalarArray, "the acceleration of gravity [gx, gy] in the base frame, e.g. [0, \"-g0\"]"}.withLength(2),
      Field{"payload", Object, "a body rigidly attached at the tip of the last link"}.of(payloadTable()),
  }};
  return t;
}

const Table& jointTable() {
  static const Table t{"joint", "a joint and the link that follows it", {
      jointTypeField(),
      {"l", Scalar, "link length (default 0)"},
      {"offset", Scalar, "constant angle added to the link direction (default 0)"},
      {"m", Scalar, "link mass (an error where the problem needs it and it is missing)"},
      {"dc", Scalar, "distance of the link's centre of mass along the link (default 0)"},
      {"dcy", Scalar, "offset of the centre of mass normal to the link (default 0)"},
      {"I", Scalar, "barycentric inertia about the plane normal (default 0)"},
      {"name", String, "a label"},
  }};
  return t;
}

const Table& payloadTable() {
  static const Table t{"payload", "a body at the tip of the last link", {
      Field{"m", Scalar, "its mass"}.required(),
      {"I", Scalar, "its barycentric inertia about the plane normal (default 0)"},
  }};
  return t;
}

model::Coordinates readCoordinates(const Node& root) {
  auto n = root.find("coordinates");
  if (!n) return model::Coordinates::DH;
  std::string s = n->string();
  if (s == "dh") return model::Coordinates::DH;
  if (s == "absolute") return model::Coordinates::Absolute;
  throw InputError(n->path(), "expected \"dh\" or \"absolute\", got \"" + s + "\"");
}

Field jointTypeField() {
  return Field{"type", String, "R (revolute, the default) or P (prismatic)"}.oneOfStrings({"R", "P", "r", "p"});
}

model::JointType readJointType(const Node& type) {
  const std::string s = type.string();
  if (s == "R" || s == "r") return model::JointType::Revolute;
  if (s == "P" || s == "p") return model::JointType::Prismatic;
  throw InputError(type.path(), "expected \"R\" or \"P\", got \"" + s + "\"");
}

model::Robot readRobot(const Node& node, model::Coordinates coordinates, bool needMasses) {
  node.requireObject();
  if (node.has("dh")) {
    if (node.has("joints"))
      throw InputError(node.path(), "give either \"joints\" (planar chain) or \"dh\" (DH table), not both");
    throw InputError(node.childPath("dh"), "a DH table where a planar chain (\"joints\") is expected");
  }
  node.allowOnly(robotTable());
  model::Robot r;
  r.coordinates = coordinates;
  Node joints = node.at("joints");
  joints.requireArray();
  if (joints.size() == 0) throw InputError(joints.path(), "a robot needs at least one joint");
  requireJointCount(joints.size(), joints.path());
  for (size_t i = 0; i < joints.size(); ++i) {
    Node jn = joints.at(i);
    jn.allowOnly(jointTable());
    model::Joint j;
    if (auto t = jn.find("type")) j.type = readJointType(*t);
    if (auto v = jn.find("l")) j.l = parameter(*v);
    if (auto v = jn.find("offset")) j.offset = parameter(*v);
    if (auto v = jn.find("dc")) j.dc = parameter(*v);
    if (auto v = jn.find("dcy")) j.dcy = parameter(*v);
    if (auto v = jn.find("I")) j.I = parameter(*v);
    if (auto v = jn.find("m")) j.m = parameter(*v);
    if (needMasses && !j.m) throw InputError(jn.childPath("m"), "missing mass (the problem needs every link's mass)");
    r.joints.push_back(j);
  }
  if (auto g = node.find("gravity")) {
    g->requireArray();
    std::vector<ex> v;
    for (size_t i = 0; i < g->size(); ++i) v.push_back(parameter(g->at(i)));
    if (v.size() != 2) throw InputError(g->path(), fmt::format("expected 2 entries [gx, gy], got {}", v.size()));
    r.gravity = std::array<ex, 2>{v[0], v[1]};
  }
  if (auto p = node.find("payload")) {
    p->allowOnly(payloadTable());
    model::Payload pl;
    pl.m = parameter(p->at("m"));
    if (auto v = p->find("I")) pl.I = parameter(*v);
    r.payload = pl;
  }
  return r;
}

void checkMassesAndInertias(const model::Robot& robot, const core::Values& values, const Node& rn) {
  const auto check = [&](const ex& e, const std::string& where, const char* what) { requireNonnegative(e, values, where, what); };
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const auto& j = robot.joints[i];
    const std::string jp = fmt::format("{}.joints[{}]", rn.path(), i);
    if (j.m) check(*j.m, jp + ".m", "mass");
    check(j.I, jp + ".I", "inertia");
  }
  if (robot.payload) {
    check(robot.payload->m, rn.childPath("payload") + ".m", "mass");
    check(robot.payload->I, rn.childPath("payload") + ".I", "inertia");
  }
  // every other parameter with a numeric value is real and finite (l = "sqrt(a)" with a = -1 is not)
  const auto real = [&](const ex& e, const std::string& where) {
    if (std::string why = core::numberProblem(values.subs(e)); !why.empty())
      throw InputError(where, "with the values " + why);
  };
  for (std::size_t i = 0; i < robot.joints.size(); ++i) {
    const auto& j = robot.joints[i];
    const std::string jp = fmt::format("{}.joints[{}]", rn.path(), i);
    for (const auto& [e, key] : {std::pair{j.l, "l"}, {j.offset, "offset"}, {j.dc, "dc"}, {j.dcy, "dcy"}})
      real(e, jp + "." + key);
  }
  if (robot.gravity)
    for (int k = 0; k < 2; ++k) real((*robot.gravity)[static_cast<std::size_t>(k)], fmt::format("{}[{}]", rn.childPath("gravity"), k));
}

std::optional<model::NumericRobot> numericRobot(const model::Robot& robot, const core::Values& values) {
  model::NumericRobot out;
  out.coordinates = robot.coordinates;
  auto num = [&](const ex& e, double& x) { return core::toDouble(values.subs(e), x); };
  for (const auto& j : robot.joints) {
    model::NumericJoint nj;
    nj.type = j.type;
    if (!num(j.l, nj.l) || !num(j.offset, nj.offset) || !num(j.dc, nj.dc) || !num(j.dcy, nj.dcy) || !num(j.I, nj.I))
      return std::nullopt;
    if (j.m && !num(*j.m, nj.m)) return std::nullopt;
    out.joints.push_back(nj);
  }
  if (robot.gravity && (!num((*robot.gravity)[0], out.gravity[0]) || !num((*robot.gravity)[1], out.gravity[1])))
    return std::nullopt;
  if (robot.payload && (!num(robot.payload->m, out.payloadM) || !num(robot.payload->I, out.payloadI)))
    return std::nullopt;
  return out;
}

std::vector<std::string> missingRobotValues(const model::Robot& robot, const core::Values& values) {
  std::vector<std::string> names;
  for (const auto& p : model::robotParameters(robot))
    for (const auto& s : core::freeSymbols(values.subs(p.value))) names.push_back(s.get_name());
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return names;
}

}  // namespace robosolve::io
