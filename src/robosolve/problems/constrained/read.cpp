// Reading a `constrained` case: the dynamics source (robot and/or model), the constraints, the completion,
// the trajectory, lambda_d and the simulation block.
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/constrained/constrained.hpp"

namespace robosolve::constrained {

namespace {

struct ConstraintTables {
  io::Table algebraic, geometric;
};

const ConstraintTables& constraintTables() {
  static const ConstraintTables t{
      {"constrained.h", "constraints h(q) = 0 written as expressions", {
          io::Field{"h", io::Scalar | io::ScalarArray, "h(q), or a list of them"}.required(),
      }},
      {"constrained.geometric", "a coordinate of a link point held at a value", {
          io::Field{"link", io::Integer, "the link (1..n)"}.required(),
          io::Field{"axis", io::String, "the coordinate held (z: DH robots)"}.oneOfStrings({"x", "y", "z"}).required(),
          {"value", io::Scalar, "its value (default 0)"},
          {"at", io::Scalar | io::ScalarArray,
           "planar: distance of the point along the link; DH: [x, y, z] in the link's frame (default: the tip)"},
      }},
  };
  return t;
}

const io::Table& completionTable() {
  static const io::Table t{"constrained.completion", "the rows D completing A to a nonsingular matrix", {
      io::Field{"D", io::ScalarArray | io::ScalarMatrix, "n - k rows of n entries (one row may be flat)"}.required(),
  }};
  return t;
}

const io::Table& trajectoryTable() {
  static const io::Table t{"constrained.trajectory", "the desired motion of one coordinate", {
      io::Field{"type", io::String, "a rest-to-rest quintic, or there and back"}.oneOfStrings({"quintic-cycle", "quintic"}).required(),
      io::Field{"axis", io::String, "the coordinate: \"x\", \"y\" (of a link point), a joint \"q1\"..\"qn\", or \"v\" (the coordinate whose rate is v = D qdot, with a given completion D)"}.required(),
      io::Field{"from", io::Scalar, "the start value"}.required(),
      io::Field{"to", io::Scalar, "the end value"}.required(),
      {"period", io::Scalar, "quintic-cycle: the period"},
      {"duration", io::Scalar, "quintic: the duration"},
      {"link", io::Integer, "for x or y: the link (1..n, default n)"},
  }};
  return t;
}

const io::Table& simulateTable() {
  static const io::Table t{"constrained.simulate", "the closed-loop simulation", {
      {"duration", io::Scalar, "the simulated time"},
      {"dt", io::Scalar, "the sample step"},
      io::Field{"values", io::Map, "parameter values used by the simulation only"}.entries(io::Scalar),
      {"q0", io::ScalarArray, "the initial configuration"},
  }};
  return t;
}

int axisOf(const io::Node& n, bool spatial) {
  const std::string a = n.string();
  if (a == "x") return 0;
  if (a == "y") return 1;
  if (a == "z" && spatial) return 2;
  throw InputError(n.path(), spatial ? "expected \"x\", \"y\" or \"z\", got \"" + a + "\""
                                     : "expected \"x\" or \"y\", got \"" + a + "\"");
}

// "at": a distance along a planar link, or [x, y, z] in the frame of a DH link.
LinkPointSpec readLinkPoint(const io::Node& n, const ConstrainedCase& c) {
  LinkPointSpec p;
  if (!c.dh) {
    p.along = io::parameter(n);
    return p;
  }
  if (!n.json().is_array()) throw InputError(n.path(), "expected [x, y, z]: the point in the link's frame (a DH robot)");
  if (n.size() != 3) throw InputError(n.path(), fmt::format("expected 3 entries [x, y, z], got {}", n.size()));
  p.inFrame = model::Vector3{io::parameter(n.at(0)), io::parameter(n.at(1)), io::parameter(n.at(2))};
  return p;
}

int linkOf(const io::Node& n, int dof) {
  long k = n.integer();
  if (k < 1 || k > dof) throw InputError(n.path(), fmt::format("expected a link number from 1 to {}, got {}", dof, k));
  return static_cast<int>(k - 1);
}


void readConstraintObject(const io::Node& n, const ConstrainedCase& c, std::vector<ConstraintSpec>& out) {
  n.requireObject();
  const auto vars = problems::angleVariables(c.prismatic);
  if (n.has("h")) {
    n.allowOnly(constraintTables().algebraic);
    io::Node h = n.at("h");
    if (h.json().is_array()) {
      if (h.size() == 0) throw InputError(h.path(), "expected at least one constraint");
      for (size_t i = 0; i < h.size(); ++i) out.push_back({h.at(i).path(), problems::readTrig(h.at(i), vars, /*linearAngles=*/true), -1, 0, 0, {}});
    } else {
      out.push_back({h.path(), problems::readTrig(h, vars, /*linearAngles=*/true), -1, 0, 0, {}});
    }
    return;
  }
  n.allowOnly(constraintTables().geometric);
  if (!c.robot && !c.dh) throw InputError(n.path(), "a geometric constraint needs the case's \"robot\" (or give \"h\")");
  ConstraintSpec s;
  s.path = n.path();
  s.link = linkOf(n.at("link"), c.dof);
  s.axis = axisOf(n.at("axis"), c.dh.has_value());
  s.value = n.has("value") ? io::parameter(n.at("value")) : ex(0);
  if (auto a = n.find("at")) s.at = readLinkPoint(*a, c);
  out.push_back(s);
}

core::TrigMatrix readCompletion(const io::Node& n, const ConstrainedCase& c, int k) {
  n.allowOnly(completionTable());
  io::Node Dn = n.at("D");
  Dn.requireArray();
  const bool flat = Dn.size() > 0 && !Dn.at(0).json().is_array();
  const int rows = flat ? 1 : static_cast<int>(Dn.size()), n_ = c.dof;
  if (rows != n_ - k)
    throw InputError(Dn.path(), fmt::format("expected {} rows (n - k = {} - {}), got {}", n_ - k, n_, k, rows));
  const auto vars = problems::angleVariables(c.prismatic);
  core::TrigMatrix D(rows, n_, n_);
  for (int i = 0; i < rows; ++i) {
    io::Node row = flat ? Dn : Dn.at(i);
    io::requireJointEntries(row, n_);
    for (int j = 0; j < n_; ++j) D(i, j) = problems::readTrig(row.at(j), vars);
  }
  return D;
}

TrajectorySpec readTrajectory(const io::Node& n, const ConstrainedCase& c) {
  n.allowOnly(trajectoryTable());
  TrajectorySpec t;
  t.path = n.path();
  const std::string type = n.at("type").string();
  if (type != "quintic-cycle" && type != "quintic")
    throw InputError(n.childPath("type"), "expected \"quintic-cycle\" or \"quintic\", got \"" + type + "\"");
  t.cycle = type == "quintic-cycle";
  const char* timeKey = t.cycle ? "period" : "duration";
  if (n.has(t.cycle ? "duration" : "period"))
    throw InputError(n.childPath(t.cycle ? "duration" : "period"),
                     t.cycle ? "a \"quintic-cycle\" has a \"period\"" : "a \"quintic\" has a \"duration\"");
  t.time = io::parameter(n.at(timeKey));
  t.from = io::parameter(n.at("from"));
  t.to = io::parameter(n.at("to"));
  io::Node ax = n.at("axis");
  const std::string a = ax.string();
  if (a.size() > 1 && a[0] == 'q' && a.find_first_not_of("0123456789", 1) == std::string::npos) {
    long j = std::stol(a.substr(1, 9));
    if (j < 1 || j > c.dof) throw InputError(ax.path(), fmt::format("expected q1..q{}, got \"{}\"", c.dof, a));
    t.joint = static_cast<int>(j - 1);
  } else if (a == "v") {  // s with s' = v = D qdot: needs the given D of one row
    if (!c.D) throw InputError(ax.path(), "\"v\" is the coordinate whose rate is v = D qdot: give the \"completion\" D");
    if (c.D->rows != 1)
      throw InputError(ax.path(), fmt::format("\"v\" tracks one coordinate, but v = D qdot has {} entries", c.D->rows));
    t.alongV = true;
  } else if (a == "x" || a == "y" || (a == "z" && c.dh)) {
    t.axis = a == "x" ? 0 : a == "y" ? 1 : 2;
    if (!c.robot && !c.dh) throw InputError(ax.path(), "tracking x or y needs the case's \"robot\" (or use \"q<i>\")");
  } else {
    throw InputError(ax.path(), fmt::format("expected \"x\", \"y\"{}, a joint \"q1\"..\"q{}\" or \"v\", got \"{}\"",
                                            c.dh ? ", \"z\"" : "", c.dof, a));
  }
  if (auto l = n.find("link")) {
    if (t.joint >= 0 || t.alongV) throw InputError(l->path(), t.alongV ? "\"v\" has no link" : "a joint coordinate has no link");
    t.link = linkOf(*l, c.dof);
  }
  return t;
}

SimulateSpec readSimulate(const io::Node& n, int dof) {
  n.allowOnly(simulateTable());
  SimulateSpec s;
  s.path = n.path();
  if (auto d = n.find("duration")) s.duration = io::parameter(*d);
  if (auto d = n.find("dt")) s.dt = io::parameter(*d);
  if (auto v = n.find("values")) {
    v->requireObject();
    for (auto it = v->json().begin(); it != v->json().end(); ++it) {
      const std::string where = v->childPath(it.key());
      if (core::isJointVariable(it.key())) throw InputError(where, "not a parameter name");
      if (std::string why = core::parameterNameProblem(it.key()); !why.empty()) throw InputError(where, why);
      s.values.emplace_back(it.key(), io::parameter(io::Node(it.value(), where)));
    }
  }
  if (auto q0 = n.find("q0")) {
    io::requireJointEntries(*q0, dof);
    s.q0 = q0->scalars();
  }
  return s;
}

void readDynamicsSource(const io::Node& root, ConstrainedCase& c) {
  const problems::DynamicsFrom from = problems::robotOrModel(root, /*bothAllowed=*/true);
  const bool hasRobot = from != problems::DynamicsFrom::Model, hasModel = from != problems::DynamicsFrom::Robot;
  if (hasModel) {
    c.given = problems::readGivenModel(root.at("model"));
    problems::checkInertiaPositiveDefinite(*c.given, c.common, root);
    c.dof = c.given->M.rows;
    c.prismatic = c.given->prismatic;
  }
  if (hasRobot) {
    // masses are needed when the robot supplies the dynamics, or g of a model without "g" (the robot's gravity)
    const bool needMasses = !c.given || (!c.given->g && root.at("robot").has("gravity"));
    const io::Node rn = root.at("robot");
    const bool dh = io::isDHRobot(rn);
    std::vector<bool> pr;
    if (dh) {
      c.dh = io::readCaseDHRobot(root, rn, needMasses, c.common.values);
      c.dhKin = model::dhKinematics(*c.dh);
      pr = c.dh->prismatic();
    } else {
      c.robot = io::readRobot(rn, io::readCoordinates(root), needMasses);
      io::checkMassesAndInertias(*c.robot, c.common.values, rn);
      for (const auto& j : c.robot->joints) pr.push_back(j.type == model::JointType::Prismatic);
    }
    const int n = static_cast<int>(pr.size());
    if (c.given && n != c.dof)
      throw InputError(dh ? "robot.dh" : "robot.joints", fmt::format("the model has {} joints, the robot {}", c.dof, n));
    if (c.given && pr != c.prismatic)
      throw InputError("model.joints", "the joint types differ from the robot's (" + problems::jointTypes(pr) + ")");
    c.dof = n;
    c.prismatic = pr;
  } else if (root.has("coordinates")) {
    throw InputError("coordinates", "applies to a \"robot\", not to a \"model\"");
  }
  const std::string robotPath = c.dh ? "robot.dh" : "robot.joints";
  if (c.dof < 2) throw InputError(hasModel ? "model.M" : robotPath, "a constrained robot needs at least 2 joints");
  if (c.dof > core::kSymbolicModelJoints)
    throw InputError(hasRobot ? robotPath : "model.M", model::symbolicModelJointsMessage("constrained", c.dof));
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("constrained", "holonomic constraints: A, D, E, F, the control law, a quintic cycle, a simulation", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      io::common("qdot"), io::common("coordinates"), io::anyRobotField(), problems::modelField(),
      io::Field{"constraint", io::Object | io::ArrayOf, "the constraints: one object or a list"}
          .oneOf({&constraintTables().algebraic, &constraintTables().geometric}).required(),
      io::Field{"completion", io::Object, "the completion D (default: chosen)"}.of(completionTable()),
      io::Field{"trajectory", io::Object, "the desired motion"}.of(trajectoryTable()),
      {"lambda_d", io::Scalar | io::ScalarArray, "the desired constraint forces, one per constraint"},
      {"u", io::ScalarArray, "a joint input (one entry per joint): lambda and vdot at (q, qdot, u)"},
      {"kv", io::Scalar | io::ScalarArray | io::ScalarMatrix, "velocity feedback K_v: a scalar, n - k diagonal entries or an (n-k) x (n-k) matrix"},
      {"kf", io::Scalar | io::ScalarArray | io::ScalarMatrix, "force feedback K_f: a scalar, k diagonal entries or a k x k matrix"},
      io::Field{"simulate", io::Object, "the simulation (with a trajectory)"}.of(simulateTable()),
  });
  return t;
}

namespace {

// A gain matrix, size x size row-major: a scalar (times I), `size` diagonal entries, or the matrix.
std::vector<ex> readGain(const io::Node& g, int size, const char* what) {
  std::vector<ex> K(static_cast<std::size_t>(size * size), ex(0));
  if (!g.json().is_array()) {
    const ex k = io::parameter(g);
    for (int i = 0; i < size; ++i) K[static_cast<std::size_t>(i * size + i)] = k;
    return K;
  }
  if (static_cast<int>(g.size()) != size)
    throw InputError(g.path(), fmt::format("expected {} entries or rows ({} = {}), got {}", size, what, size, g.size()));
  for (int i = 0; i < size; ++i) {
    io::Node row = g.at(static_cast<std::size_t>(i));
    if (!row.json().is_array()) {
      K[static_cast<std::size_t>(i * size + i)] = io::parameter(row);
      continue;
    }
    if (static_cast<int>(row.size()) != size)
      throw InputError(row.path(), fmt::format("expected {} entries ({} = {}), got {}", size, what, size, row.size()));
    for (int j = 0; j < size; ++j) K[static_cast<std::size_t>(i * size + j)] = io::parameter(row.at(static_cast<std::size_t>(j)));
  }
  return K;
}

}  // namespace

ConstrainedCase readConstrainedCase(const io::Node& root) {
  root.allowOnly(caseTable());
  ConstrainedCase c;
  c.common = io::readCommon(root);
  readDynamicsSource(root, c);
  problems::checkJointVectors(c.common, c.dof, root);
  io::Node cn = root.at("constraint");
  if (cn.json().is_array()) {
    if (cn.size() == 0) throw InputError(cn.path(), "expected at least one constraint");
    for (size_t i = 0; i < cn.size(); ++i) readConstraintObject(cn.at(i), c, c.constraints);
  } else {
    readConstraintObject(cn, c, c.constraints);
  }
  const int k = static_cast<int>(c.constraints.size());
  if (k >= c.dof)
    throw InputError(cn.path(), fmt::format("{} constraints on {} joints leave no motion (k < n needed)", k, c.dof));
  if (auto d = root.find("completion")) c.D = readCompletion(*d, c, k);
  if (auto t = root.find("trajectory")) c.trajectory = readTrajectory(*t, c);
  c.lambdaD.assign(k, ex(0));
  if (auto l = root.find("lambda_d")) {
    if (l->json().is_array()) {
      if (static_cast<int>(l->size()) != k)
        throw InputError(l->path(), fmt::format("expected {} entries (one per constraint), got {}", k, l->size()));
      for (int i = 0; i < k; ++i) c.lambdaD[i] = io::parameter(l->at(i));
    } else {
      if (k != 1) throw InputError(l->path(), fmt::format("expected a list of {} entries (one per constraint)", k));
      c.lambdaD[0] = io::parameter(*l);
    }
  }
  if (auto u = root.find("u")) {
    io::requireJointEntries(*u, c.dof);
    c.u.emplace();
    for (size_t i = 0; i < u->size(); ++i) c.u->push_back(io::parameter(u->at(i)));
  }
  if (auto g = root.find("kv")) c.kv = readGain(*g, c.dof - k, "n - k");
  if (auto g = root.find("kf")) c.kf = readGain(*g, k, "k");
  if (auto s = root.find("simulate")) {
    if (!c.trajectory) throw InputError(s->path(), "a simulation follows the \"trajectory\": give one");
    if (c.trajectory->alongV) throw alongVSimulationError(*c.trajectory);
    c.simulate = readSimulate(*s, c.dof);
  }
  return c;
}

InputError alongVSimulationError(const TrajectorySpec& t) {
  return InputError(t.path + ".axis", "the motion needs the tracked coordinate as a function of q: with \"v\" the law and the "
                                      "profile are given, not the motion (track x, y or q<i> to simulate)");
}

}  // namespace robosolve::constrained
