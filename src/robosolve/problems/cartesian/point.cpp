#include "robosolve/problems/cartesian/point.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Core>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::cartesian {

using core::TrigMatrix;
using core::TrigPoly;

problems::Presenter Source::presenter() const {
  return robot && !given ? problems::Presenter(*robot) : problems::Presenter::forJoints(prismatic);
}

Source readSource(const io::Node& root, const io::CaseCommon& common, const std::string& kind) {
  const problems::DynamicsFrom from = problems::robotOrModel(root, /*bothAllowed=*/true);
  Source s;
  if (from != problems::DynamicsFrom::Robot) {
    s.given = problems::readGivenModel(root.at("model"));
    problems::checkInertiaPositiveDefinite(*s.given, common, root);
    s.prismatic = s.given->prismatic;
  }
  if (from != problems::DynamicsFrom::Model) {
    const io::Node rn = root.at("robot");
    std::vector<bool> pr;
    if (io::isDHRobot(rn)) {
      s.dh = io::readCaseDHRobot(root, rn, /*needMasses=*/!s.given, common.values);
      if (!s.given && s.dh->dof() > core::kSymbolicModelJoints)
        throw InputError(rn.childPath("dh"), model::symbolicModelJointsMessage(kind + " with a DH robot", s.dh->dof()));
      s.dhKin = model::dhKinematics(*s.dh);
      pr = s.dh->prismatic();
    } else {
      s.robot = io::readRobot(rn, io::readCoordinates(root), /*needMasses=*/!s.given);
      if (!s.given) io::checkMassesAndInertias(*s.robot, common.values, rn);
      pr = problems::prismaticJoints(*s.robot);
    }
    const std::string robotPath = s.dh ? "robot.dh" : "robot.joints";
    if (s.given && static_cast<int>(pr.size()) != s.given->M.rows)
      throw InputError(robotPath, fmt::format("the model has {} joints, the robot {}", s.given->M.rows, pr.size()));
    if (s.given && pr != s.prismatic)
      throw InputError("model.joints", "the joint types differ from the robot's (" + problems::jointTypes(pr) + ")");
    s.prismatic = pr;
  } else if (root.has("coordinates")) {
    throw InputError("coordinates", "applies to a \"robot\", not to a \"model\"");
  }
  s.model = s.given ? model::DynamicModel::fromGiven(s.given->M, s.prismatic, s.given->g)
            : s.dh  ? model::DynamicModel::fromDH(*s.dh, *s.dhKin)
                    : model::DynamicModel::fromRobot(*s.robot);
  problems::checkJointVectors(common, s.dof(), root);
  return s;
}

std::unique_ptr<model::NumericModel> numericPlant(const Source& s, const core::Values& values) {
  if (s.robot && !s.given) {
    if (auto r = io::numericRobot(*s.robot, values)) return std::make_unique<model::PlanarNumericModel>(*r);
  } else if (s.dh && !s.given) {
    if (auto r = io::numericDHRobot(*s.dh, values)) return std::make_unique<model::DHNumericModel>(*r);
  } else {
    auto M = core::compile(s.model.M, values);
    auto c = core::compileColumn(s.model.terms.c, values), g = core::compileColumn(s.model.terms.g, values);
    if (M && c && g) return std::make_unique<model::CompiledNumericModel>(*M, *c, *g);
  }
  return nullptr;
}

const io::Table& pointTable() {
  static const io::Table t{"point", "a point of the chain: {\"link\": k, \"at\": s} or {\"p\": [expressions in q]}", {
      {"link", io::Integer, "the link (1..n) the point is on"},
      {"at", io::Scalar | io::ScalarArray, "planar: its distance along the link from the link's joint (default: the link's length, "
                                           "the tip); DH: [x, y, z] in frame k (default: its origin)"},
      {"angle", io::Bool, "append the link's direction angle phi_k (a 3-row task x, y, alpha; planar chains)"},
      io::Field{"axis", io::String, "keep one coordinate of the point (z: DH robots)"}.oneOfStrings({"x", "y", "z"}),
      {"p", io::ScalarArray, "the point's coordinates as expressions in q (without a robot)"},
  }};
  return t;
}

PointSpec readPoint(const io::Node& node, const Source& s, bool withRows, bool ownFields) {
  node.requireObject();
  if (ownFields && withRows) node.allowOnly(pointTable());
  else if (ownFields) node.allowOnly({"link", "at", "p"});
  PointSpec p;
  if (auto given = node.find("p")) {
    if (node.has("link")) throw InputError(node.childPath("link"), "give either p (the point's coordinates) or link and at, not both");
    if (node.has("at")) throw InputError(node.childPath("at"), "applies to a point on a link (\"link\"), not to a given p");
    const std::vector<core::symbol> vars = problems::angleVariables(s.prismatic);
    given->requireArray();
    if (given->size() < 1 || static_cast<int>(given->size()) > s.dimensions())
      throw InputError(given->path(), fmt::format("expected 1 to {} coordinates, got {}", s.dimensions(), given->size()));
    for (size_t i = 0; i < given->size(); ++i) p.p.push_back(problems::readTrig(given->at(i), vars));
    p.given = true;
  } else {
    if (!s.hasGeometry())
      throw InputError(node.childPath("p"), "missing field (without a robot the point is given as \"p\": [expressions in q])");
    const io::Node ln = node.at("link");
    const long k = ln.integer();
    if (k < 1 || k > s.dof()) throw InputError(ln.path(), fmt::format("expected a link number from 1 to {}, got {}", s.dof(), k));
    p.link = static_cast<int>(k - 1);
    if (auto at = node.find("at")) {
      if (s.dh) {
        if (!at->json().is_array() || at->size() != 3)
          throw InputError(at->path(), fmt::format("expected 3 entries [x, y, z] in frame {} (a DH robot), got {}", k, at->json().dump()));
        model::Vector3 v;
        for (size_t i = 0; i < 3; ++i) v[i] = io::parameter(at->at(i));
        p.inFrame = v;
      } else {
        p.at = io::parameter(*at);
      }
    }
  }
  if (auto a = node.find("angle")) {
    p.angle = a->boolean();
    if (p.angle && p.given) throw InputError(a->path(), "applies to a point on a link (\"link\"), not to a given p");
    if (p.angle && s.dh)
      throw InputError(a->path(), "a planar chain's link angle: the orientation of a DH frame is not one angle (use the kind tasks' angular task)");
  }
  if (auto ax = node.find("axis")) {
    const std::string v = ax->string();
    if (v != "x" && v != "y" && !(s.dh && v == "z"))
      throw InputError(ax->path(), s.dh ? fmt::format("expected \"x\", \"y\" or \"z\", got \"{}\"", v)
                                        : fmt::format("expected \"x\" or \"y\", got \"{}\"", v));
    if (p.angle) throw InputError(ax->path(), "keeps one coordinate of the point: not with \"angle\"");
    if (p.given && p.p.size() < 2) throw InputError(ax->path(), "the given p has one coordinate already");
    p.axis = v[0] - 'x';
  }
  return p;
}

std::vector<ex> readEntries(const io::Node& node, int count, bool oneForAll, const char* what) {
  if (oneForAll && !node.json().is_array()) return std::vector<ex>(static_cast<size_t>(count), io::parameter(node));
  node.requireArray();
  if (static_cast<int>(node.size()) != count)
    throw InputError(node.path(), fmt::format("expected {} entries ({}), got {}", count, what, node.size()));
  std::vector<ex> v;
  for (size_t i = 0; i < node.size(); ++i) v.push_back(io::parameter(node.at(i)));
  return v;
}

std::vector<TrigPoly> constants(const std::vector<ex>& v, int n) {
  std::vector<TrigPoly> out;
  for (const auto& e : v) out.push_back(TrigPoly::constant(n, e));
  return out;
}

void addSourceNotes(io::Report& rep, const Source& s) {
  if (s.robot && !s.given) problems::addRobotNotes(rep, *s.robot);
  else if (s.dh && !s.given) problems::addJointsNote(rep, s.dof(), s.prismatic, problems::kDHJointVariables);
  else problems::addJointsNote(rep, s.dof(), s.prismatic, s.hasGeometry() ? "model given as expressions; the robot gives the geometry"
                                                                         : "model given as expressions");
}

int rowsOf(const PointSpec& p, const Source& s) {
  if (p.axis) return 1;
  return (p.given ? static_cast<int>(p.p.size()) : s.dimensions()) + (p.angle ? 1 : 0);
}

PointSpec lastTip(const Source& s, const std::string& path) {
  if (!s.hasGeometry()) throw InputError(path, "missing field (without a robot the point is given as \"p\": [expressions in q])");
  PointSpec p;
  p.link = s.dof() - 1;
  return p;
}

std::string describePoint(const PointSpec& p) {
  const std::string axis = p.axis ? std::string(1, static_cast<char>('x' + *p.axis)) : "";
  if (p.given) return p.axis ? fmt::format("the coordinate {} of the given point p(q)", axis) : "the given point p(q)";
  std::string where = p.inFrame ? fmt::format("the point ({}, {}, {}) of frame {}", io::formatText((*p.inFrame)[0]),
                                              io::formatText((*p.inFrame)[1]), io::formatText((*p.inFrame)[2]), p.link + 1)
                      : p.at    ? fmt::format("the point at s = {} of link {}", io::formatText(*p.at), p.link + 1)
                                : fmt::format("the tip of link {}", p.link + 1);
  if (p.axis) where = fmt::format("the {} coordinate of {}", axis, where);
  if (p.angle) where += fmt::format(" and the link angle phi_{}", p.link + 1);
  return where;
}

PointKinematics pointKinematics(const PointSpec& spec, const Source& s) {
  const int n = s.dof();
  const problems::Presenter pr = s.presenter();
  std::vector<TrigPoly> rows;
  TrigMatrix J;
  if (spec.given) {
    rows = spec.p;
    J = core::jacobian(rows, s.prismatic);
  } else if (s.dh) {  // p = 0T_k (at, 1), J its linear geometric Jacobian
    const model::Vector3 at = spec.inFrame.value_or(model::Vector3{0, 0, 0});
    const model::TrigVector3 p = model::framePoint(*s.dhKin, spec.link + 1, at);
    rows = {p[0], p[1], p[2]};
    J = model::pointJacobian(*s.dhKin, spec.link + 1, at).Jv;
  } else {
    const std::vector<model::LinkAngle> angles = model::linkAngles(*s.robot);
    const model::PlanarVector point = spec.at ? model::linkPoint(*s.robot, spec.link, *spec.at) : model::linkTip(*s.robot, spec.link);
    const auto xy = model::components(point, angles);
    rows = {xy[0], xy[1]};
    J = model::pointJacobian(point, angles);
  }
  if (spec.axis) {
    rows = {rows[static_cast<size_t>(*spec.axis)]};
    J = core::rowMatrix(std::vector<TrigPoly>(J.data.begin() + *spec.axis * n, J.data.begin() + (*spec.axis + 1) * n));
  }
  PointKinematics k;
  for (const auto& r : rows) k.p.push_back(pr.expr(r));
  if (spec.angle) {  // phi_k = a . q + offset: a constant row of J
    const model::LinkAngle phi = model::linkAngles(*s.robot)[static_cast<size_t>(spec.link)];
    std::vector<TrigPoly> row;
    for (int j = 0; j < n; ++j) row.push_back(TrigPoly::constant(n, phi.coeffs[static_cast<size_t>(j)]));
    k.p.push_back(phi.expression());
    J = core::stackRows(J, core::rowMatrix(row));
  }
  k.J = J;
  k.Jdot = core::timeDerivative(J, s.prismatic);
  return k;
}

TrigPoly atRest(const TrigPoly& p, int n) {
  TrigPoly::Builder kept(n);
  for (const auto& [key, c] : p.terms()) {
    bool rate = false;
    for (unsigned char r : key.rates) rate = rate || r != 0;
    if (!rate) kept.add(key, c);
  }
  return kept.build();
}

bool isConstantInQ(const TrigPoly& p, const std::vector<bool>& prismatic) {
  const std::vector<core::symbol> qs = core::qSymbols(static_cast<int>(prismatic.size()));
  for (const auto& [key, c] : p.terms()) {
    if (!key.isConstant() || !key.rates.empty()) return false;
    for (size_t j = 0; j < prismatic.size(); ++j)
      if (prismatic[j] && c.has(qs[j])) return false;
  }
  return true;
}

}  // namespace robosolve::cartesian

namespace robosolve::cartesian {

std::optional<io::Value> numbersAt(const io::Value& shown, const problems::Evaluator& ev) {
  Eigen::MatrixXd m(shown.rows, shown.cols);
  for (int i = 0; i < shown.rows; ++i)
    for (int j = 0; j < shown.cols; ++j) {
      std::optional<double> x;
      try {
        x = ev.value(shown.exprs[static_cast<size_t>(i * shown.cols + j)]);
      } catch (const Error&) {  // an overflow: an error naming the case's largest number
        throw;
      } catch (const std::exception&) {  // a denominator the state's numbers make 0: no number there
        return std::nullopt;
      }
      if (!x) return std::nullopt;
      m(i, j) = *x;
    }
  if (shown.shape == io::Value::Shape::Scalar) return io::Value::number(m(0, 0));
  if (shown.shape == io::Value::Shape::Vector) return io::Value::numberVector(Eigen::VectorXd(m.reshaped()));
  return io::Value::numberMatrix(m, shown.symmetric);
}

namespace {

// "tau giving qddot = 0: c + g - J^T F" -> "tau giving qddot = 0 at the state"; "J(q) = dp/dq" -> "J(q) at the state"
std::string atStateLabel(const std::string& label) {
  return label.substr(0, label.find(": ") != std::string::npos ? label.find(": ") : label.find(" = ")) + " at the state";
}

void addSubstituted(io::Report& rep, const std::string& section, const std::string& key, const std::string& label,
                    const io::Value& shown, const problems::Evaluator& ev) {
  io::Value at = shown;
  for (auto& e : at.exprs) e = ev.substitute(e).normal();
  rep.add(section, io::Item{"/" + key + "_at_state", atStateLabel(label), at, false, ""});
}

}  // namespace

void addFormulaAtState(io::Report& rep, const std::string& section, const std::string& key, const std::string& label,
                       const io::Value& shown, const problems::Evaluator& ev) {
  if (!ev.qGiven() || numbersAt(shown, ev)) return;
  try {
    addSubstituted(rep, section, key, label, shown, ev);
  } catch (const Error&) {
    throw;
  } catch (const std::exception&) {
    rep.section(section).notes.push_back(label.substr(0, label.find(" = ")) +
                                         " is not defined at the state: a denominator of its formula is 0 there (singular)");
  }
}

void addResult(io::Report& rep, const std::string& section, const std::string& key, const std::string& label,
               const io::Value& shown, const problems::Evaluator& ev, const std::string& note) {
  rep.add(section, io::Item{"/" + key, label, shown, false, note});
  try {
    if (auto numbers = numbersAt(shown, ev)) {
      rep.add(section, io::Item{"/" + key, atStateLabel(label), *numbers, true, ""});
    } else if (ev.qGiven()) {
      addSubstituted(rep, section, key, label, shown, ev);
    }
  } catch (const Error&) {
    throw;
  } catch (const std::exception&) {  // a denominator (det J, det M) that the state's numbers make 0
    rep.section(section).notes.push_back(label.substr(0, label.find(" = ")) +
                                         " is not defined at the state: a denominator of its formula is 0 there (singular)");
  }
}

double simulationNumber(const ex& e, const problems::Evaluator& ev, const std::string& path) {
  const auto v = ev.value(e);
  if (!v || !std::isfinite(*v)) throw InputError(path, "--simulate needs a number (with the case's values)");
  return *v;
}

Eigen::VectorXd simulationVector(const std::vector<ex>& v, const problems::Evaluator& ev, const std::string& path) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) out[static_cast<Eigen::Index>(i)] = simulationNumber(v[i], ev, fmt::format("{}[{}]", path, i));
  return out;
}

void requireFiniteNumbers(const io::Report& rep) {
  for (const auto& section : rep.sections)
    for (const auto& item : section.items)
      if (item.value.kind == io::Value::Kind::Number && !item.value.numbers.allFinite())
        throw NumberOverflowError(item.label + " is not a finite number (an overflow in floating point)");
}

ex ratio(const ex& num, const ex& den) { return den.is_equal(1) ? num : num / den; }

void addErrorDynamics(io::Report& rep, const std::string& section, const std::vector<double>& kp, const std::vector<double>& kd) {
  std::vector<std::string> oscillatory;
  Eigen::VectorXd zeta(static_cast<Eigen::Index>(kp.size()));
  bool unstable = false;
  for (size_t i = 0; i < kp.size(); ++i) {
    // in long double: kd^2 of a gain near 1e300 does not overflow
    const long double b = kd[i], c = kp[i], disc = b * b - 4 * c;
    Eigen::MatrixXd roots(2, 2);
    if (disc < 0) {
      const double im = static_cast<double>(std::sqrt(-disc) / 2);
      roots << -kd[i] / 2, -im, -kd[i] / 2, im;
    } else {  // the root of larger magnitude first, the other as c / it (no cancellation)
      const long double big = b >= 0 ? (-b - std::sqrt(disc)) / 2 : (-b + std::sqrt(disc)) / 2;
      const long double other = big != 0 ? c / big : 0;
      roots << static_cast<double>(std::min(big, other)), 0, static_cast<double>(std::max(big, other)), 0;
    }
    unstable = unstable || roots(1, 0) >= 0;
    rep.add(section, io::Item{fmt::format("/error_poles/{}", i), fmt::format("poles of s^2 + kd{0} s + kp{0} (axis {0})", i + 1),
                              io::Value::numberMatrix(roots), true, "[re, im]"});
    oscillatory.push_back(disc < 0 ? "yes" : "no");
    zeta[static_cast<Eigen::Index>(i)] = kp[i] > 0 ? kd[i] / (2 * std::sqrt(kp[i])) : std::nan("");
  }
  rep.add(section, io::Item{"/oscillatory", "oscillatory (kd^2 < 4 kp)", io::Value::textList(oscillatory), true, ""});
  if (unstable) rep.section(section).notes.push_back("a pole with real part >= 0: the error does not converge (K_P, K_D must be positive)");
  if (zeta.allFinite()) rep.add(section, io::Item{"/damping_ratio", "damping ratio kd / (2 sqrt(kp))", io::Value::numberVector(zeta), true, ""});
  else rep.section(section).notes.push_back("no damping ratio: it needs every kp > 0");
}

}  // namespace robosolve::cartesian
