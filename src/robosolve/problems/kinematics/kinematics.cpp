#include "robosolve/problems/kinematics/kinematics.hpp"

#include <set>

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/core/names.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/problems/common.hpp"

namespace robosolve::kinematics {

using core::ex;
using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

const io::Table& pointTable() {
  static const io::Table t{"link_point", "a point fixed to a link", {
      io::Field{"name", io::String, "an identifier, unique among the points"}.required(),
      io::Field{"link", io::Integer, "the link k it is fixed to (0: the base frame)"}.required(),
      io::Field{"at", io::ScalarArray, "its coordinates in frame k (default the origin of frame k)"}.withLength(3),
  }};
  return t;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("kinematics", "direct kinematics of a DH robot: A_i, 0T_i, p, R, J, points, calibration", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      io::Field{"robot", io::Object, "a DH table (docs/spatial.md)"}.of(io::dhRobotTable()).required(),
      io::Field{"points", io::ArrayOf, "points fixed to links, each with its position and Jacobians"}.of(pointTable()),
      {"calibration", io::StringArray, "DH parameters a<i>, alpha<i>, d<i>, theta<i>: the columns of Phi = dp/d(parameters)"},
  });
  return t;
}

KinematicsCase readKinematicsCase(const io::Node& root) {
  root.allowOnly(caseTable());
  KinematicsCase c;
  c.common = io::readCommon(root);
  if (!root.has("robot")) throw InputError(root.childPath("robot"), "missing field (the kinematics kind needs a DH robot)");
  io::Node rn = root.at("robot");
  if (!io::isDHRobot(rn)) throw InputError(rn.childPath("dh"), "missing field (the kinematics kind needs a DH robot)");
  c.robot = io::readDHRobot(rn, /*needMasses=*/false, c.common.values);
  const int n = c.robot.dof();
  if (n > core::kSymbolicModelJoints)
    throw InputError(rn.childPath("dh"), model::symbolicModelJointsMessage("kinematics", n));
  problems::checkJointVectors(c.common, n, root);
  if (auto pts = root.find("points")) {
    pts->requireArray();
    std::set<std::string> names;
    for (size_t i = 0; i < pts->size(); ++i) {
      io::Node pn = pts->at(i);
      pn.allowOnly(pointTable());
      LinkPoint p;
      p.name = pn.at("name").string();
      if (!core::isIdentifier(p.name))
        throw InputError(pn.childPath("name"), "expected an identifier (letters, digits, _), got \"" + p.name + "\"");
      if (!names.insert(p.name).second) throw InputError(pn.childPath("name"), "the name \"" + p.name + "\" is used twice");
      io::Node ln = pn.at("link");
      const long k = ln.integer();
      if (k < 0 || k > n) throw InputError(ln.path(), fmt::format("expected a link number from 0 to {}, got {}", n, k));
      p.link = static_cast<int>(k);
      if (auto at = pn.find("at")) {
        std::vector<ex> v = at->scalars();
        if (v.size() != 3) throw InputError(at->path(), fmt::format("expected 3 entries, got {}", v.size()));
        for (int r = 0; r < 3; ++r) {
          for (const auto& s : core::freeSymbols(v[r]))
            if (core::isJointVariable(s.get_name()))
              throw InputError(fmt::format("{}[{}]", at->path(), r), s.get_name() + " is a joint variable, not a parameter");
          p.at[r] = v[r];
        }
      }
      c.points.push_back(p);
    }
  }
  if (auto cal = root.find("calibration")) {
    cal->requireArray();
    for (size_t i = 0; i < cal->size(); ++i) {
      io::Node pn = cal->at(i);
      const std::string s = pn.string();
      DHParameter par{s};
      std::string head;
      size_t digits = s.find_first_of("0123456789");
      if (digits != std::string::npos) head = s.substr(0, digits);
      const std::string tail = digits == std::string::npos ? "" : s.substr(digits);
      const bool number = !tail.empty() && tail.size() <= 4 && tail.find_first_not_of("0123456789") == std::string::npos &&
                          tail[0] != '0';
      const int row = number ? std::stoi(tail) : 0;
      static const std::pair<const char*, DHParameter::Which> heads[] = {
          {"a", DHParameter::A}, {"alpha", DHParameter::Alpha}, {"d", DHParameter::D}, {"theta", DHParameter::Theta}};
      bool known = false;
      for (const auto& [h, w] : heads)
        if (head == h) known = true, par.which = w;
      if (!known || row < 1 || row > n)
        throw InputError(pn.path(), fmt::format("expected a, alpha, d or theta followed by a row number 1..{}, got \"{}\"", n, s));
      par.row = row - 1;
      for (const auto& other : c.calibration)
        if (other.which == par.which && other.row == par.row)
          throw InputError(pn.path(), "the parameter \"" + s + "\" is listed twice");
      c.calibration.push_back(par);
    }
  }
  return c;
}

std::array<TrigPoly, 3> calibrationColumn(const model::DHRobot& robot, const model::DHKinematics& kin,
                                          const DHParameter& par) {
  // A_i with the parameter moved by a fresh eps, differentiated in eps at 0 (exact: A_i is smooth in it)
  const int n = robot.dof();
  const core::symbol eps("(calibration eps)");
  model::DHRobot moved = robot;
  model::DHRow& row = moved.rows[par.row];
  ex* field = par.which == DHParameter::A ? &row.a : par.which == DHParameter::Alpha ? &row.alpha
              : par.which == DHParameter::D ? &row.d : &row.theta;
  *field = *field + eps;
  TrigMatrix dA = model::dhTransform(moved, par.row);
  for (auto& e : dA.data) e = e.mapCoefficients([&](const ex& c) { return c.diff(eps).subs(eps == 0).expand(); });
  TrigMatrix P = core::multiply(kin.T0[par.row], dA);
  for (int i = par.row + 1; i < n; ++i) P = core::multiply(P, kin.A[i]);
  return {P(0, 3), P(1, 3), P(2, 3)};
}

namespace {

TrigMatrix stack(const TrigMatrix& top, const TrigMatrix& bottom) { return core::stackRows(top, bottom); }

TrigMatrix columnsOf(const std::vector<std::array<TrigPoly, 3>>& cols, int n) {
  TrigMatrix X(3, static_cast<int>(cols.size()), n);
  for (size_t c = 0; c < cols.size(); ++c)
    for (int r = 0; r < 3; ++r) X(r, static_cast<int>(c)) = cols[c][r];
  return X;
}

std::vector<TrigPoly> asVector(const model::TrigVector3& v) { return {v[0], v[1], v[2]}; }

// A result symbolic, and numeric at q when everything has a value.
void addMatrix(io::Report& rep, const std::string& sec, const std::string& ptr, const std::string& label,
               const problems::Presenter& pr, const problems::Evaluator& ev, const TrigMatrix& X) {
  rep.add(sec, Item{ptr, label, pr.matrix(X, false), false, ""});
  if (ev.hasQ())
    if (auto v = ev.matrix(X)) rep.add(sec, Item{ptr, label + " at q", Value::numberMatrix(*v), true, ""});
}

void addVector(io::Report& rep, const std::string& sec, const std::string& ptr, const std::string& label,
               const problems::Presenter& pr, const problems::Evaluator& ev, const std::vector<TrigPoly>& x) {
  rep.add(sec, Item{ptr, label, pr.vector(x), false, ""});
  if (ev.hasQ())
    if (auto v = ev.vector(x)) rep.add(sec, Item{ptr, label + " at q", Value::numberVector(*v), true, ""});
}

// --steps: z_{j-1} and p_{j-1}, the columns of J.
void addSteps(io::Report& rep, const model::DHKinematics& kin, const problems::Presenter& pr) {
  const std::string sec = "Derivation: the axes of the joints";
  for (int j = 0; j < kin.dof(); ++j) {
    const std::string idx = std::to_string(j);
    rep.add(sec, Item{"/steps/z/" + idx, fmt::format("z{} (axis of joint {})", j, j + 1),
                      pr.vector({kin.T0[j](0, 2), kin.T0[j](1, 2), kin.T0[j](2, 2)}), false, ""});
    rep.add(sec, Item{"/steps/p/" + idx, fmt::format("p{} (origin of frame {})", j, j),
                      pr.vector({kin.T0[j](0, 3), kin.T0[j](1, 3), kin.T0[j](2, 3)}), false, ""});
    rep.add(sec, Item{"/steps/column/" + idx, fmt::format("J column {}", j + 1),
                      Value::text(kin.prismatic[j] ? fmt::format("P joint: (z{0}; 0)", j)
                                                   : fmt::format("R joint: (z{0} x (p - p{0}); z{0})", j)),
                      false, ""});
  }
}

}  // namespace

problems::Solution solveKinematics(const KinematicsCase& c, const KinematicsOptions& opt) {
  const model::DHRobot& robot = c.robot;
  const int n = robot.dof();
  const auto prismatic = robot.prismatic();
  io::Report rep = problems::newReport("kinematics", c.common);
  const problems::Presenter pr = problems::Presenter::forJoints(prismatic);
  problems::Evaluator ev(c.common, n);
  rep.notes.push_back(fmt::format("{} joint{} ({}), standard DH convention: i-1Ai = Rot(z, theta_i) Trans(z, d_i) "
                                  "Trans(x, a_i) Rot(x, alpha_i)",
                                  n, n == 1 ? "" : "s", problems::jointTypes(prismatic)));
  const model::DHKinematics kin = model::dhKinematics(robot);
  if (opt.steps) addSteps(rep, kin, pr);
  const std::string tr = "Transforms";
  for (int i = 0; i < n; ++i)
    addMatrix(rep, tr, fmt::format("/A/{}", i), fmt::format("{}A{}", i, i + 1), pr, ev, kin.A[i]);
  for (int i = 0; i < n; ++i)
    addMatrix(rep, tr, fmt::format("/T0/{}", i), fmt::format("0T{}", i + 1), pr, ev, kin.T0[i + 1]);

  const std::string ee = "End effector";
  const model::PointJacobian Je = model::pointJacobian(kin, n, {0, 0, 0});
  addVector(rep, ee, "/p", "p (origin of frame " + std::to_string(n) + ")", pr, ev,
            {kin.T0[n](0, 3), kin.T0[n](1, 3), kin.T0[n](2, 3)});
  addMatrix(rep, ee, "/R", "R = 0R" + std::to_string(n), pr, ev, model::rotationOf(kin.T0[n]));
  const TrigMatrix J = stack(Je.Jv, Je.Jw);
  addMatrix(rep, ee, "/J", "J (rows 1-3 linear, 4-6 angular; base frame)", pr, ev, J);
  if (ev.hasQ())
    if (auto Jq = ev.matrix(J)) {
      const double tol = core::defaultRankTolerance(core::largestSingularValue(*Jq));
      const int rank = core::numericalRank(*Jq, tol);
      rep.add(ee, Item{"/rank_J", "rank J at q", Value::integer(rank), true,
                       rank < std::min(6, n) ? "J loses rank: a singular configuration" : "full rank"});
    }

  for (const LinkPoint& p : c.points) {
    const std::string sec = "Point " + p.name, base = "/points/" + p.name;
    addVector(rep, sec, base + "/p", "p_" + p.name, pr, ev, asVector(model::framePoint(kin, p.link, p.at)));
    const model::PointJacobian Jp = model::pointJacobian(kin, p.link, p.at);
    addMatrix(rep, sec, base + "/J", "J_" + p.name + " (linear)", pr, ev, Jp.Jv);
    addMatrix(rep, sec, base + "/Jw", "Jw (angular velocity of link " + std::to_string(p.link) + ")", pr, ev, Jp.Jw);
  }

  if (!c.calibration.empty()) {
    std::vector<std::array<TrigPoly, 3>> cols;
    std::vector<std::string> names;
    for (const DHParameter& par : c.calibration) {
      cols.push_back(calibrationColumn(robot, kin, par));
      names.push_back(par.name);
    }
    const std::string sec = "Calibration";
    rep.add(sec, Item{"/calibration", "Phi = dp/d(" + core::join(names, ", ") + ")", pr.matrix(columnsOf(cols, n), false),
                      false, "Delta p = Phi Delta(parameters) to first order, at the table's values"});
    if (ev.hasQ())
      if (auto v = ev.matrix(columnsOf(cols, n)))
        rep.add(sec, Item{"/calibration", "Phi at q", Value::numberMatrix(*v), true, ""});
  }
  problems::Solution out;
  out.report = std::move(rep);
  return out;
}

namespace {
std::vector<problems::Flag> kinematicsFlags(KinematicsOptions& o) {
  return {{"--steps", "show the joint axes z_{j-1} and origins p_{j-1} behind J", &o.steps, ""}};
}
}  // namespace

problems::Kind& kind() {
  static problems::KindOf<KinematicsCase, KinematicsOptions> k{
      "kinematics", "direct kinematics of a DH robot: A_i, 0T_i, p, R, J, points, calibration", "docs/spatial.md",
      readKinematicsCase, solveKinematics, kinematicsFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::kinematics
