#include "robosolve/problems/pdgain/pdgain.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/pdgain/simulate.hpp"
#include "robosolve/problems/pdgain/structure.hpp"

namespace robosolve::pdgain {

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

std::string childPath(const std::string& root, const std::string& key) { return root.empty() ? key : root + "." + key; }

/// The word "unbounded" as a symbol, so that it sits in expression vectors (JSON: "unbounded").
const core::symbol& unboundedSymbol() {
  static const core::symbol s("unbounded", "\\text{unbounded}");
  return s;
}

std::string fmtNumber(double x) { return fmt::format("{:.6g}", x); }

/// dg/dq with the case's values as a numeric trigonometric matrix; nullopt (and the symbols without a
/// value in `missing`) when a coefficient is not a number once the prismatic positions are factored out.
std::optional<NumericTrigMatrix> numericMatrix(const TrigMatrix& H, const core::Values& values,
                                               const std::vector<bool>& inCoef, std::vector<std::string>& missing) {
  const int n = H.rows;
  std::map<std::tuple<core::AngleCoeffs, bool, std::vector<int>>, Eigen::MatrixXd> acc;
  bool ok = true;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < H.cols; ++j)
      for (const auto& [key, c] : H(i, j).terms()) {
        ex v = values.subs(c).expand();
        GiNaC::exvector terms;
        if (GiNaC::is_a<GiNaC::add>(v))
          for (size_t k = 0; k < v.nops(); ++k) terms.push_back(v.op(k));
        else
          terms.push_back(v);
        for (const ex& t : terms) {
          ex rest = t;
          std::vector<int> powers(n, 0);
          for (int p = 0; p < n; ++p) {
            if (!inCoef[p]) continue;
            int d = rest.degree(core::q(p));
            if (d > 0) {
              rest = rest.coeff(core::q(p), d);
              powers[p] = d;
            }
          }
          double x;
          if (!core::toDouble(rest, x)) {
            ok = false;
            for (const auto& s : core::freeSymbols(rest))
              if (std::find(missing.begin(), missing.end(), s.get_name()) == missing.end()) missing.push_back(s.get_name());
            continue;
          }
          auto k = std::make_tuple(key.angle, key.wave == core::Wave::Sin, powers);
          auto it = acc.find(k);
          if (it == acc.end()) it = acc.emplace(k, Eigen::MatrixXd::Zero(n, H.cols)).first;
          it->second(i, j) += x;
        }
      }
  std::sort(missing.begin(), missing.end());
  if (!ok) return std::nullopt;
  NumericTrigMatrix out;
  out.variables = n;
  out.rows = n;
  out.cols = H.cols;
  for (auto& [k, C] : acc) out.terms.push_back({std::get<0>(k), std::get<1>(k), std::get<2>(k), C});
  return out;
}

}  // namespace


// ---------------------------------------------------------------------------------------- reading
namespace {

/// The names qd<i> that "qd" gives as its entries (entry i-1 exactly the name qd<i>): those names may be
/// keys of "values". Read leniently from the raw JSON (the entries are checked later, in their order).
std::vector<std::string> desiredValueNames(const io::Node& root) {
  std::vector<std::string> names;
  if (!root.json().is_object()) return names;
  auto it = root.json().find("qd");
  if (it == root.json().end() || !it->is_array()) return names;
  static const std::regex name("^\\s*(qd[1-9][0-9]*)\\s*$");
  for (size_t i = 0; i < it->size(); ++i) {
    std::smatch m;
    const auto& e = (*it)[i];
    if (!e.is_string()) continue;
    const std::string s = e.get<std::string>();
    if (std::regex_match(s, m, name) && m[1] == fmt::format("qd{}", i + 1)) names.push_back(m[1]);
  }
  return names;
}

/// One entry per joint; with `scalarForAll` one scalar stands for every joint.
std::optional<std::vector<ex>> jointVector(const io::Node& root, const char* key, int n, bool scalarForAll) {
  auto node = root.find(key);
  if (!node) return std::nullopt;
  std::vector<ex> v;
  for (const auto& e : io::jointEntries(*node, n, {.oneForAll = scalarForAll})) v.push_back(e->scalar());
  return v;
}

/// An entry without symbols must be a finite double ("1e400" is not); symbolic entries stay symbolic.
void checkFiniteEntries(const std::optional<std::vector<ex>>& v, const io::Node& root, const char* key,
                        const core::Values& values) {
  if (!v) return;
  io::Node node = root.at(key);
  for (size_t i = 0; i < v->size(); ++i) {
    const ex e = values.subs((*v)[i]);
    if (!core::freeSymbols(e).empty()) continue;
    double x;
    if (!core::toDouble(e, x) || !std::isfinite(x)) {
      const bool scalar = !node.json().is_array();
      throw InputError(scalar ? node.path() : node.at(i).path(),
                       "expected a finite real number, got " + (scalar ? node.json() : node.json()[i]).dump());
    }
  }
}

/// Entry i of qd is the name qd<i+1> or an expression in parameters: another joint variable there (q1,
/// qd2 in entry 1, ...) would make g(qd) a function of the robot's state.
void checkDesiredEntries(const std::optional<std::vector<ex>>& qd, const io::Node& root) {
  if (!qd) return;
  for (size_t i = 0; i < qd->size(); ++i) {
    if ((*qd)[i].is_equal(core::qd(static_cast<int>(i)))) continue;
    for (const auto& s : core::freeSymbols((*qd)[i]))
      if (core::isJointVariable(s.get_name()))
        throw InputError(root.at("qd").at(i).path(),
                         fmt::format("{} is a joint variable: entry {} of qd is a number, an expression in parameters "
                                     "or the name qd{} (its number in \"values\")",
                                     s.get_name(), i, i + 1));
  }
}

/// "duration" > 0 seconds.
std::optional<double> readDuration(const io::Node& root) {
  auto d = root.find("duration");
  if (!d) return std::nullopt;
  double T = d->number();
  if (!(T > 0)) throw InputError(d->path(), "expected a positive duration in seconds, got " + io::describe(d->json()));
  return T;
}

/// The 0-based prismatic joint named by a "limits" key q<j>.
int limitJoint(const io::Node& ln, const std::string& key, const std::vector<bool>& prismatic) {
  static const std::regex name("^q([1-9][0-9]*)$");
  const int n = static_cast<int>(prismatic.size());
  std::smatch m;
  if (!std::regex_match(key, m, name)) throw InputError(ln.path(), "expected a joint variable name q1..q" + std::to_string(n));
  const std::string digits = m[1];
  const long j = digits.size() > 9 ? std::numeric_limits<long>::max() : std::stol(digits) - 1;  // no stoi overflow
  if (j >= n) throw InputError(ln.path(), fmt::format("the robot has {} joints", n));
  if (!prismatic[static_cast<size_t>(j)])
    throw InputError(ln.path(), fmt::format("joint {} is revolute: limits apply to prismatic joints (the angles "
                                            "range over the whole circle)",
                                            j + 1));
  return static_cast<int>(j);
}

/// [lo, hi] with lo < hi when both are numbers; without symbols each must be a finite double ("1e400" is not).
std::array<ex, 2> limitRange(const io::Node& ln, const core::Values& values) {
  if (!ln.json().is_array() || ln.size() != 2)
    throw InputError(ln.path(), "expected [lo, hi], got " + io::describe(ln.json()));
  ex lo = ln.at(0).scalar(), hi = ln.at(1).scalar();
  auto a = io::number(lo, values), b = io::number(hi, values);
  const auto notFinite = [&](const ex& e, const std::optional<double>& x) {
    return x ? !std::isfinite(*x) : core::freeSymbols(values.subs(e)).empty();
  };
  if (notFinite(lo, a) || notFinite(hi, b)) throw InputError(ln.path(), "expected finite limits, got " + ln.json().dump());
  if (a && b && !(*a < *b))
    throw InputError(ln.path(), fmt::format("expected lo < hi, got [{}, {}]", fmtNumber(*a), fmtNumber(*b)));
  return {lo, hi};
}

/// "limits": {"q2": [lo, hi]} for prismatic joints.
std::map<int, std::array<ex, 2>> readLimits(const io::Node& root, const std::vector<bool>& prismatic, const core::Values& values) {
  std::map<int, std::array<ex, 2>> limits;
  auto lim = root.find("limits");
  if (!lim) return limits;
  lim->requireObject();
  for (auto it = lim->json().begin(); it != lim->json().end(); ++it) {
    // A key that is not a name is quoted (JSON-escaped) in the path, so the message stays on one line.
    const std::string where = core::isIdentifier(it.key()) ? lim->childPath(it.key())
                                                               : lim->path() + "[" + nlohmann::json(it.key()).dump() + "]";
    io::Node ln(it.value(), where);
    const int j = limitJoint(ln, it.key(), prismatic);
    limits[j] = limitRange(ln, values);
  }
  return limits;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("pdgain", "PD control with gravity compensation: alpha, K_P, simulation", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("coordinates"),
      io::anyRobotField().required(), io::common("q"), io::common("qdot"),
      {"qd", io::ScalarArray, "the desired configuration (entries may be the names qd1..qdn, numbers in values)"},
      io::Field{"limits", io::Map, "ranges of prismatic joints: {\"q2\": [lo, hi]}"}.entries(io::ScalarArray).withLength(2),
      {"kp", io::Scalar | io::ScalarArray, "the proportional gains (diagonal K_P; one scalar for every joint)"},
      {"kd", io::Scalar | io::ScalarArray, "the derivative gains (diagonal K_D; one scalar for every joint)"},
      {"q0", io::ScalarArray, "the simulation's initial configuration"},
      {"qdot0", io::ScalarArray, "the simulation's initial velocity"},
      {"duration", io::Scalar, "the simulated time in seconds (> 0)"},
  });
  return t;
}

PdgainCase readPdgainCase(const io::Node& root) {
  root.allowOnly(caseTable());
  PdgainCase c;
  c.path = root.path();
  c.common = io::readCommon(root, desiredValueNames(root));
  io::Node rn = root.at("robot");
  const core::Values& values = c.common.values;
  if (io::isDHRobot(rn)) {
    c.dh = io::readCaseDHRobot(root, rn, /*needMasses=*/true, values);
    if (!c.dh->gravity)
      throw InputError(rn.childPath("gravity"), "missing field (pdgain needs gravity, e.g. [0, 0, \"-g0\"])");
  } else {
    c.robot = io::readRobot(rn, io::readCoordinates(root), /*needMasses=*/true);
    if (!c.robot.gravity)
      throw InputError(rn.childPath("gravity"),
                       "missing field: pdgain needs the acceleration of gravity in the base frame, e.g. [0, \"-g0\"]");
    io::checkMassesAndInertias(c.robot, values, rn);
  }
  const int n = c.dof();
  problems::checkJointVectors(c.common, n, root);
  c.qd = jointVector(root, "qd", n, false);
  c.kp = jointVector(root, "kp", n, true);
  c.kd = jointVector(root, "kd", n, true);
  c.kpScalar = c.kp && !root.at("kp").json().is_array();
  c.kdScalar = c.kd && !root.at("kd").json().is_array();
  c.q0 = jointVector(root, "q0", n, false);
  c.qdot0 = jointVector(root, "qdot0", n, false);
  checkDesiredEntries(c.qd, root);
  checkFiniteEntries(c.qd, root, "qd", values);
  checkFiniteEntries(c.kp, root, "kp", values);
  checkFiniteEntries(c.kd, root, "kd", values);
  checkFiniteEntries(c.q0, root, "q0", values);
  checkFiniteEntries(c.qdot0, root, "qdot0", values);
  c.duration = readDuration(root);
  c.limits = readLimits(root, c.prismatic(), values);
  return c;
}

std::vector<bool> PdgainCase::prismatic() const {
  if (dh) return dh->prismatic();
  std::vector<bool> p;
  for (const auto& j : robot.joints) p.push_back(j.type == model::JointType::Prismatic);
  return p;
}

// ---------------------------------------------------------------------------------------- solving
namespace {

const char* const kSecG = "Gravity";
const char* const kSecH = "Hessian of the potential";
const char* const kSecA = "Bound alpha >= max_q ||dg/dq||";
const char* const kSecK = "Proportional gains";
const char* const kSecS = "Closed-loop simulation";

/// An expression without symbols (a robot given in numbers): printed as its number, the exact form in --steps.
bool isPureNumber(const ex& e) { return core::freeSymbols(e).empty(); }

std::optional<Eigen::MatrixXd> numericC(const SymbolicAlpha& sa, const core::Values& values, int n);

/// U(q), g = (dU/dq)^T and dg/dq = d^2U/dq^2 (prismatic positions may sit in the coefficients).
struct GravityModel {
  std::vector<bool> inCoef;  // q_p may appear in coefficients (prismatic joints)
  TrigPoly U;
  std::vector<TrigPoly> g;
  TrigMatrix H;  // dg/dq
};

GravityModel gravityModel(const PdgainCase& c) {
  GravityModel m = c.dh ? GravityModel{c.dh->prismatic(), model::potentialEnergy(*c.dh, model::dhKinematics(*c.dh)), {}, {}}
                        : GravityModel{model::coefficientVariables(c.robot), model::potentialEnergy(c.robot), {}, {}};
  m.g = model::gradient(m.U, m.inCoef);
  m.H = core::jacobian(m.g, m.inCoef);  // dg/dq, the Hessian of U
  return m;
}

/// alpha with the case's numbers: the search's value (attained) and its certified upper bound.
struct NumericAlpha {
  std::optional<double> value, upper;
};

void addIntroNotes(io::Report& rep, const PdgainCase& c) {
  const model::Robot& robot = c.robot;
  const int n = c.dof();
  if (c.dh) {
    rep.notes.push_back(fmt::format("{} joints ({}), DH table: alpha is computed numerically (the certified branch and bound "
                                    "over the angles and the prismatic limits; no closed form for a spatial chain)",
                                    n, problems::jointTypes(c.prismatic())));
  } else {
    rep.notes.push_back(fmt::format("{} joints ({}), coordinates {}", n, problems::jointTypes(robot),
                                    robot.coordinates == model::Coordinates::Absolute ? "q (absolute link angles)"
                                                                                       : "q (DH joint variables)"));
  }
  rep.notes.push_back("control law tau = K_P (qd - q) - K_D qdot + g(qd), K_P and K_D diagonal and positive; qd is "
                      "globally asymptotically stable when K_P,min > alpha >= ||dg/dq|| for all q");
  if (robot.payload) rep.notes.push_back("the payload at the tip of link " + std::to_string(n) + " is part of U");
}

// ---- the U/g section ----

/// Entry i of qd given as the name qd<i+1> (its number, if any, from "values").
bool namedDesired(const PdgainCase& c, int i) { return c.qd && (*c.qd)[static_cast<size_t>(i)].is_equal(core::qd(i)); }

bool allNamedDesired(const PdgainCase& c) {
  if (!c.qd) return false;
  for (int i = 0; i < c.dof(); ++i)
    if (!namedDesired(c, i)) return false;
  return true;
}

/// g(qd) as the report writes it: in the symbols qd1..qdn when qd is absent or given by those names, else
/// at the case's qd (with its values; entries given by name stay the symbols qd_i).
std::vector<ex> feedforwardSymbolic(const PdgainCase& c, const GravityModel& m, const GiNaC::lst& groupBy) {
  const int n = c.dof();
  const bool inSymbols = !c.qd || allNamedDesired(c);
  std::vector<ex> qdv;
  std::vector<core::symbol> qdSyms;
  for (int i = 0; i < n; ++i) {
    qdSyms.push_back(core::qd(i));
    qdv.push_back(inSymbols || namedDesired(c, i) ? ex(core::qd(i)) : c.common.values.subs((*c.qd)[i]));
  }
  GiNaC::exmap prism;  // prismatic positions in the coefficients of g: q_p -> qd_p
  for (int p = 0; p < n; ++p)
    if (m.inCoef[p]) prism[core::q(p)] = qdv[p];
  std::vector<ex> gqd;
  for (const auto& gi : m.g) {
    TrigPoly p = gi.mapCoefficients([&](const ex& x) { return x.subs(prism).expand(); });
    gqd.push_back(inSymbols ? core::presentTrig(p, qdSyms, groupBy)
                            : core::presentPolynomial(p.atAngles(qdv).expand(), groupBy));
  }
  return gqd;
}

/// g(qd) in numbers (nullopt when qd is absent or an entry or a parameter has no value).
std::optional<Eigen::VectorXd> feedforwardNumeric(const PdgainCase& c, const GravityModel& m) {
  if (!c.qd) return std::nullopt;
  const int n = c.dof();
  const auto qs = core::qSymbols(n);
  GiNaC::exmap at = c.common.values.map;
  for (int i = 0; i < n; ++i) at[qs[i]] = c.common.values.subs((*c.qd)[i]);
  Eigen::VectorXd num(n);
  for (int i = 0; i < n; ++i) {
    double x;
    if (!core::toDouble(m.g[i].toEx(qs).subs(at, GiNaC::subs_options::no_pattern), x)) return std::nullopt;
    num[i] = x;
  }
  return num;
}

/// U = -sum_i m_i g^T p_ci, g = (dU/dq)^T, the feedforward g(qd), and g at the case's q.
void addGravitySection(io::Report& rep, const PdgainCase& c, const GravityModel& m, const problems::Presenter& pr,
                       const problems::Evaluator& ev) {
  rep.add(kSecG, Item{"/U", "U(q)", pr.scalar(m.U), false,
                      c.dh ? "U = -sum_i m_i g^T p_ci" : "U = -sum_i m_i g^T p_ci (payload included)"});
  rep.add(kSecG, Item{"/g", "g(q)", pr.vector(m.g), false, "g = (dU/dq)^T"});
  const std::string note = !c.qd                ? "the feedforward, in the desired values qd1..qdn"
                           : allNamedDesired(c) ? "the feedforward, in the case's desired values qd1..qdn"
                                                : "the feedforward at the case's qd";
  rep.add(kSecG, Item{"/g_qd", "g(qd)", Value::exprVector(feedforwardSymbolic(c, m, pr.groupBy())), false, note});
  if (auto num = feedforwardNumeric(c, m)) rep.add(kSecG, Item{"/g_qd", "g(qd)", Value::numberVector(*num), true, ""});
  if (ev.hasQ())
    if (auto v = ev.vector(m.g)) rep.add(kSecG, Item{"/g", "g at q", Value::numberVector(*v), true, ev.qNote()});
}

/// dg/dq = d^2U/dq^2 (symmetric), at the case's q with its spectral norm.
void addHessianSection(io::Report& rep, const GravityModel& m, const problems::Presenter& pr,
                       const problems::Evaluator& ev) {
  rep.add(kSecH, Item{"/dg_dq", "dg/dq", pr.matrix(m.H, true), false, "d^2U/dq^2, symmetric"});
  if (ev.hasQ())
    if (auto v = ev.matrix(m.H)) {
      rep.add(kSecH, Item{"/dg_dq", "dg/dq at q", Value::numberMatrix(*v, true), true, ev.qNote()});
      rep.add(kSecH, Item{"/dg_dq_norm", "||dg/dq|| at q", Value::number(spectralNorm(*v, true)), true, ""});
    }
}

// ---- the derivation (--steps), in the order of the June 2023 exam's Exercise 3 solution ----

const char* const kSecD = "Derivation";

/// U_i = -m_i g^T p_ci per link (the payload with the last link), each a trigonometric polynomial in q.
std::vector<TrigPoly> linkPotentials(const PdgainCase& c) {
  if (c.dh) return model::linkPotentialEnergies(*c.dh, model::dhKinematics(*c.dh));
  const model::Robot& robot = c.robot;
  const int n = robot.dof();
  const auto angles = model::linkAngles(robot);
  const auto& g0 = *robot.gravity;
  std::vector<TrigPoly> Ui;
  for (int k = 0; k < n; ++k) {
    TrigPoly::Builder b(n);
    const auto body = [&](const model::PlanarVector& p, const ex& mass) {
      if (mass.is_zero()) return;
      auto xy = model::components(p, angles);
      b.add(xy[0], -mass * g0[0]);
      b.add(xy[1], -mass * g0[1]);
    };
    body(model::comPosition(robot, k), robot.joints[static_cast<size_t>(k)].m.value());
    if (k == n - 1 && robot.payload) body(model::linkTip(robot, k), robot.payload->m);
    Ui.push_back(b.build());
  }
  return Ui;
}

/// U_i, U = sum U_i, g = (dU/dq)^T, g(qd), dg/dq, the argument for alpha, the gain conditions.
void addDerivation(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                   const problems::Presenter& pr) {
  const model::Robot& robot = c.robot;
  const int n = c.dof();
  const auto Ui = linkPotentials(c);
  for (int k = 0; k < n; ++k)
    rep.add(kSecD, Item{fmt::format("/steps/U_links/{}", k), fmt::format("U{}", k + 1), pr.scalar(Ui[static_cast<size_t>(k)]),
                        false, k == n - 1 && robot.payload ? "U_i = -m_i g^T p_ci (payload included)" : "U_i = -m_i g^T p_ci"});
  rep.add(kSecD, Item{"/steps/U", "U = " + std::string(n > 2 ? "U1 + ... + U" + std::to_string(n) : n == 2 ? "U1 + U2" : "U1"), pr.scalar(m.U), false, ""});
  rep.add(kSecD, Item{"/steps/g", "g(q) = (dU/dq)^T", pr.vector(m.g), false, "component i: dU/dq_i"});
  rep.add(kSecD, Item{"/steps/g_qd", "g(qd)", Value::exprVector(feedforwardSymbolic(c, m, pr.groupBy())), false,
                      "g(q) at q = qd (direct substitution): the feedforward"});
  rep.add(kSecD, Item{"/steps/dg_dq", "dg/dq = d^2U/dq^2", pr.matrix(m.H, true), false, "symmetric: the Hessian of U"});
  rep.add(kSecD, Item{"/steps/alpha/definition", "definition of alpha",
                      Value::text("||dg/dq|| = sqrt(lambda_max((dg/dq)^T dg/dq)) <= alpha for all q"),
                      false, ""});
  rep.add(kSecD, Item{"/steps/alpha/argument", "argument", Value::text(sa.method.empty() ? alphaKindName(sa.kind) : sa.method), false, ""});
  if (sa.C && !sa.numericOnly) rep.add(kSecD, Item{"/steps/alpha/C", "C (alpha = lambda_max(C))", Value::exprMatrix(n, n, *sa.C, true), false, ""});
  if (sa.kind == AlphaKind::Unbounded)
    rep.add(kSecD, Item{"/steps/alpha/exact", "alpha", Value::text("unbounded"), false, ""});
  else if (!sa.numericOnly)  // a DH robot's alpha has no exact form (docs/spatial.md)
    rep.add(kSecD, Item{"/steps/alpha/exact", sa.kind == AlphaKind::Exact ? "alpha (exact form)" : "alpha (upper bound, exact form)",
                        Value::expr(sa.value), false, ""});
  std::vector<std::string> conditions{"K_P,min > alpha (K_P,min the smallest diagonal element of K_P): sufficient for the "
                                      "global asymptotic stability of qd"};
  for (int i = 0; i < n; ++i)
    conditions.push_back(sa.support[static_cast<size_t>(i)]
                             ? fmt::format("K_P,{} > alpha", i + 1)
                             : fmt::format("K_P,{} > 0: row and column {} of dg/dq vanish identically", i + 1, i + 1));
  conditions.push_back("K_D > 0 (positive definite)");
  rep.add(kSecD, Item{"/steps/conditions", "gain conditions", Value::textList(conditions), false, ""});
}

// ---- the alpha section ----

/// "q1, q3 do not enter dg/dq (...)": the joints whose variable is in no angle and no coefficient of dg/dq.
std::string absentVariablesNote(const GravityModel& m, int n) {
  std::vector<std::string> absent;
  for (int j = 0; j < n; ++j) {
    bool in = false;
    for (const auto& e : m.H.data)
      for (const auto& [k, cf] : e.terms()) in = in || k.angle[j] != 0 || (m.inCoef[j] && cf.has(core::q(j)));
    if (!in) absent.push_back(fmt::format("q{}", j + 1));
  }
  return absent.empty() ? "" : core::join(absent, ", ") + " do not enter dg/dq (any value; 0 shown)";
}

/// The symbolic alpha (structure.hpp): exact, a closed-form bound, or unbounded; C and a maximiser.
void addSymbolicAlpha(io::Report& rep, const SymbolicAlpha& sa, const GravityModel& m, int n) {
  if (sa.numericOnly && sa.kind != AlphaKind::Unbounded) {
    rep.add(kSecA, Item{"/alpha_kind", "alpha_kind", Value::text("numeric"), false, ""});
    rep.section(kSecA).notes.push_back("alpha: " + sa.method);
    return;
  }
  rep.add(kSecA, Item{"/alpha_kind", "alpha_kind", Value::text(alphaKindName(sa.kind)), false, ""});
  if (sa.kind == AlphaKind::Unbounded)
    rep.add(kSecA, Item{"/alpha", "alpha", Value::text("unbounded"), false, sa.method});
  else if (isPureNumber(sa.value))  // every parameter a number: the number below; the exact form in --steps
    rep.section(kSecA).notes.push_back("alpha: " + sa.method + " (the exact form with --steps: /steps/alpha/exact)");
  else
    rep.add(kSecA, Item{"/alpha", sa.kind == AlphaKind::Exact ? "alpha" : "alpha (upper bound)", Value::expr(sa.value),
                        false, sa.method});
  if (sa.assumesNonnegative) rep.section(kSecA).notes.push_back(
        "signs of symbolic coefficients decided with the case's values, assuming nonnegative parameters (masses, "
        "lengths, g0) where there is none");
  if (sa.C) {
    std::optional<Eigen::MatrixXd> Cn;
    if (std::all_of(sa.C->begin(), sa.C->end(), isPureNumber)) Cn = numericC(sa, core::Values{}, n);
    if (Cn)
      rep.add(kSecA, Item{"/alpha_matrix", "C (alpha = lambda_max(C))", Value::numberMatrix(*Cn, true), true, ""});
    else
      rep.add(kSecA, Item{"/alpha_matrix", "C (alpha = lambda_max(C))", Value::exprMatrix(n, n, *sa.C, true), false, ""});
  }
  if (sa.at) rep.add(kSecA, Item{"/alpha_at", "alpha attained at q", Value::exprVector(*sa.at), false, absentVariablesNote(m, n)});
}

/// The search ranges: [lo, hi] of each prismatic joint in dg/dq; the symbols lacking a value go to `missing`.
bool prismaticRanges(const PdgainCase& c, const SymbolicAlpha& sa,
                     std::vector<std::optional<std::array<double, 2>>>& ranges, std::vector<std::string>& missing) {
  ranges.assign(static_cast<size_t>(c.dof()), std::nullopt);
  bool ok = true;
  for (int p : sa.prismaticInH) {
    const auto& lim = c.limits.at(p);
    auto lo = io::number(lim[0], c.common.values), hi = io::number(lim[1], c.common.values);
    if (!lo || !hi) {
      ok = false;
      for (const auto& e : {lim[0], lim[1]})
        for (const auto& s : core::freeSymbols(c.common.values.subs(e))) missing.push_back(s.get_name());
      continue;
    }
    ranges[p] = std::array<double, 2>{*lo, *hi};
  }
  return ok;
}

/// C of the structured case (alpha = lambda_max(C), structure.hpp) in numbers; nullopt without structure or
/// when an entry has no finite value.
std::optional<Eigen::MatrixXd> numericC(const SymbolicAlpha& sa, const core::Values& values, int n) {
  std::optional<Eigen::MatrixXd> Cn;
  if (sa.C) {
    Cn = Eigen::MatrixXd(n, n);
    for (int i = 0; i < n && Cn; ++i)
      for (int j = 0; j < n && Cn; ++j)
        if (auto x = io::number((*sa.C)[static_cast<size_t>(i * n + j)], values))
          (*Cn)(i, j) = *x;
        else
          Cn.reset();
  }
  if (Cn && !Cn->allFinite()) Cn.reset();
  return Cn;
}

/// lambda_max of a symmetric matrix.
double largestEigenvalue(const Eigen::MatrixXd& C) {
  return Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
}

/// Beyond the branch and bound's size the structure still gives the exact maximum: alpha = lambda_max(C)
/// (structure.hpp), with C in numbers.
NumericAlpha lambdaMaxAlpha(io::Report& rep, const SymbolicAlpha& sa, const core::Values& values, int n,
                            const std::string& tooLarge) {
  const std::optional<Eigen::MatrixXd> Cn = numericC(sa, values, n);
  if (!Cn) {
    rep.section(kSecA).notes.push_back("numeric alpha: not computed (" + tooLarge + "); the symbolic alpha holds");
    return {};
  }
  const double lam = largestEigenvalue(*Cn);
  rep.add(kSecA, Item{"/alpha", "alpha", Value::number(lam), true,
                      "lambda_max(C) with the case's numbers, the exact maximum of ||dg/dq|| by the structure "
                      "above (the branch and bound was not run: " + tooLarge + ")"});
  return {lam, lam};
}

/// The exact structured alpha is tried before the search: with C known, alpha = lambda_max(C) exactly
/// (structure.hpp), in microseconds at any size. Up to this many joints the branch and bound still runs
/// (it also gives a maximiser and a certified bound, and cross-checks the structure).
constexpr int kSearchCrossCheckJoints = 3;

NumericAlpha structuredAlpha(io::Report& rep, const Eigen::MatrixXd& C) {
  const double lam = largestEigenvalue(C);
  if (!std::isfinite(lam)) throw InputError("robot", "lambda_max(C) overflows floating point with these numbers (they are too large)");
  rep.add(kSecA, Item{"/alpha", "alpha", Value::number(lam), true,
                      "lambda_max(C) with the case's numbers: the exact maximum of ||dg/dq|| over all q by the "
                      "structure above (no search needed)"});
  return {lam, lam};
}

/// The branch and bound's result (alpha.hpp): the maximum attained, where, and the certified upper bound.
NumericAlpha addSearchResult(io::Report& rep, const TrigAlphaResult& r, const SymbolicAlpha& sa, int n,
                             const std::string& numbersPath) {
  if (!std::isfinite(r.search.alpha) || !std::isfinite(r.search.upperBound))
    throw InputError(numbersPath, "||dg/dq|| overflows floating point with these numbers (they are too large)");
  std::vector<std::string> free;
  for (int j = 0; j < n; ++j)
    if (!r.relevant[j]) free.push_back(fmt::format("q{}", j + 1));
  rep.add(kSecA, Item{"/alpha", "alpha", Value::number(r.search.alpha), true,
                      fmt::format("global maximum of ||dg/dq|| over {}{}", sa.prismaticInH.empty() ? "all q" : "q within the limits",
                                  r.dimension ? fmt::format(" ({} search coordinates{})", r.dimension,
                                                            r.angleCoordinates ? ": the independent angles a_t.q" : "")
                                              : "")});
  std::string atNote = free.empty() ? "" : core::join(free, ", ") + " do not enter dg/dq (any value; 0 shown)";
  if (r.blocks > 1)
    atNote += fmt::format("{}dg/dq is block diagonal ({} blocks on disjoint variables): the variables of the other "
                          "blocks are set to 0",
                          atNote.empty() ? "" : "; ", r.blocks);
  rep.add(kSecA, Item{"/alpha_at", "alpha attained at q", Value::numberVector(r.q), true, atNote});
  rep.add(kSecA, Item{"/alpha_upper", "certified upper bound", Value::number(r.search.upperBound), true,
                      fmt::format("||dg/dq|| <= this for every q: branch and bound, {} boxes{}", r.search.boxes,
                                  r.search.converged ? "" : " (stopped at its evaluation budget)")});
  rep.add(kSecA, Item{"/alpha_evaluations", "evaluations of dg/dq", Value::integer(r.search.evaluations), true, ""});
  return {r.search.alpha, r.search.upperBound};
}

/// The symbolic alpha with the case's numbers against the numeric one: equal when exact, above when a bound.
void compareAlphas(io::Report& rep, const SymbolicAlpha& sa, const core::Values& values, const NumericAlpha& num) {
  if (sa.numericOnly) return;
  auto sv = io::number(sa.value, values);
  if (!sv || !num.value) return;
  const double alphaNum = *num.value;
  const double tol = 1e-7 * std::max(1.0, std::fabs(alphaNum));
  if (sa.kind == AlphaKind::Exact && std::fabs(*sv - alphaNum) > tol)
    rep.section(kSecA).notes.push_back(fmt::format("WARNING: the exact symbolic alpha evaluates to {} but the search "
                                                   "found {}",
                                                   fmtNumber(*sv), fmtNumber(alphaNum)));
  if (sa.kind == AlphaKind::Bound)
    rep.section(kSecA).notes.push_back(fmt::format("the closed-form bound evaluates to {} (the true maximum is {})",
                                                   fmtNumber(*sv), fmtNumber(alphaNum)));
}

/// The search's evaluation budget scaled to the cost of one evaluation of dg/dq (its terms times its entries), so
/// that a spatial chain's many-termed dg/dq stays within seconds: a budget stop still gives a certified upper bound
/// (and kp_min uses it). Applied to DH robots only (planar chains keep the given budget).
AlphaOptions searchOptions(const NumericTrigMatrix& H, AlphaOptions opt) {
  constexpr double kTermEvaluations = 4e8;
  const double cost = std::max<double>(1.0, static_cast<double>(H.terms.size()) * H.rows * H.cols);
  opt.maxEvaluations = std::min<long>(opt.maxEvaluations, std::max<long>(10000, static_cast<long>(kTermEvaluations / cost)));
  return opt;
}

/// max_q ||dg/dq|| with the case's numbers (over the limits of the prismatic joints in dg/dq): the certified
/// branch and bound, or lambda_max(C) where the search would be too large; a note when a value is missing.
NumericAlpha addNumericAlpha(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                             const AlphaOptions& opt) {
  const int n = c.dof();
  const core::Values& values = c.common.values;
  std::vector<std::string> missing;
  auto Hn = numericMatrix(m.H, values, m.inCoef, missing);
  std::vector<std::optional<std::array<double, 2>>> ranges;
  const bool rangesOk = prismaticRanges(c, sa, ranges, missing);
  if (!Hn || !rangesOk) {
    if (missing.empty())  // every symbol has a value, yet a coefficient is not a finite number
      throw InputError(childPath(c.path, "robot"),
                       "the coefficients of dg/dq are not finite real numbers with the case's values (too large "
                       "or too small for floating point, or not real)");
    std::sort(missing.begin(), missing.end());
    missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
    rep.section(kSecA).notes.push_back("numeric alpha: needs a value for " + core::join(missing, ", "));
    return {};
  }
  const std::string numbersPath = childPath(c.path, sa.prismaticInH.empty() ? "robot" : "limits");
  if (n > kSearchCrossCheckJoints)
    if (auto Cn = numericC(sa, values, n)) {
      const NumericAlpha num = structuredAlpha(rep, *Cn);
      compareAlphas(rep, sa, values, num);
      return num;
    }
  TrigAlphaResult r;
  std::optional<std::string> tooLarge;  // more search coordinates than the branch and bound handles
  try {
    r = maximizeTrigNorm(*Hn, ranges, c.dh ? searchOptions(*Hn, opt) : opt);
  } catch (const TooManyCoordinatesError& e) {
    tooLarge = e.what();
  } catch (const std::invalid_argument& e) {  // curvature bounds that overflow: numbers too large
    throw InputError(numbersPath, std::string("the numeric search for alpha fails with these numbers: ") + e.what());
  }
  const NumericAlpha num = tooLarge ? lambdaMaxAlpha(rep, sa, values, n, *tooLarge) : addSearchResult(rep, r, sa, n, numbersPath);
  compareAlphas(rep, sa, values, num);
  return num;
}

// ---- the gain conditions ----

/// K_P,min > kp_min = alpha (0 when dg/dq = 0); per joint K_P,i > alpha, or > 0 when row and column i of
/// dg/dq vanish (the closed-loop Hessian is then block diagonal with K_P,i alone in its block).
void addGainConditions(io::Report& rep, const SymbolicAlpha& sa, const NumericAlpha& num, int n) {
  const bool unbounded = sa.kind == AlphaKind::Unbounded;
  bool anySupport = false;
  for (bool s : sa.support) anySupport = anySupport || s;
  const ex alphaSym = unbounded ? ex(unboundedSymbol()) : sa.value;
  // numbers only: the exact form is in --steps; a DH robot's alpha has no symbolic form at all
  const bool pure = !unbounded && (sa.numericOnly || isPureNumber(sa.value));
  std::vector<ex> condSym;
  for (int i = 0; i < n; ++i) condSym.push_back(sa.support[i] ? alphaSym : ex(0));
  if (unbounded) {
    rep.add(kSecK, Item{"/kp_min", "kp_min", Value::text("unbounded"), false, "no constant K_P satisfies the condition"});
    // a script reading "numeric" finds every key
    rep.add(kSecA, Item{"/alpha", "alpha", Value::text("unbounded"), true, ""});
    rep.add(kSecK, Item{"/kp_min", "kp_min", Value::text("unbounded"), true, ""});
    rep.add(kSecK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::exprVector(condSym), true, ""});
  } else {
    std::vector<std::string> relaxed;  // joints whose row and column of dg/dq vanish: K_P,i > 0 is enough
    for (int i = 0; i < n; ++i)
      if (!sa.support[i]) relaxed.push_back(std::to_string(i + 1));
    std::string note = "sufficient: K_P,min > kp_min (K_P,min the smallest diagonal element of K_P)";
    if (anySupport && !relaxed.empty())
      note += fmt::format("; by the per-joint conditions below, joint{} {} need{} only K_P,i > 0", relaxed.size() > 1 ? "s" : "",
                          core::join(relaxed, ", "), relaxed.size() > 1 ? "" : "s");
    if (pure)
      rep.section(kSecK).notes.push_back("kp_min: " + note);
    else
      rep.add(kSecK, Item{"/kp_min", "kp_min", Value::expr(anySupport ? alphaSym : ex(0)), false, note});
  }
  if (!pure) rep.add(kSecK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::exprVector(condSym), false, ""});
  std::optional<double> alphaNum = num.value;
  // a search stopped at its budget has found alpha only to within its certified upper bound: the sufficient
  // condition must use the bound
  if (num.value && num.upper && *num.upper > *num.value * (1 + 1e-6) + 1e-12) {
    alphaNum = num.upper;
    rep.section(kSecK).notes.push_back(fmt::format("kp_min is the certified upper bound {} of alpha (the search stopped at "
                                                   "its evaluation budget with alpha >= {} attained)",
                                                   fmtNumber(*num.upper), fmtNumber(*num.value)));
  }
  if (!alphaNum && pure && !unbounded && !sa.numericOnly) alphaNum = io::number(sa.value, core::Values{});
  if (alphaNum) {
    Eigen::VectorXd condNum = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < n; ++i) condNum[i] = sa.support[i] ? *alphaNum : 0.0;
    rep.add(kSecK, Item{"/kp_min", "kp_min", Value::number(anySupport ? *alphaNum : 0.0), true, ""});
    rep.add(kSecK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::numberVector(condNum), true, ""});
  }
  for (int i = 0; i < n; ++i) {
    std::string what = sa.support[i] ? (unbounded ? "unbounded: no global bound" : "alpha")
                                     : fmt::format("0: row and column {} of dg/dq vanish identically", i + 1);
    rep.section(kSecK).notes.push_back(fmt::format("K_P,{} > {}", i + 1, what));
  }
  if (!sa.prismaticInH.empty() && !unbounded)
    rep.section(kSecK).notes.push_back("the conditions hold for q within the limits only");
}

// ---- the kp/kd checks ----

/// "K_P > alpha I holds: kp_min = 136.4 < K_P,min = 200" (the bound over the joints that need it), or why not.
std::string kpSentence(const std::string& verdict, const std::vector<std::string>& details,
                       const std::optional<Eigen::VectorXd>& kp, const std::optional<double>& bound, const SymbolicAlpha& sa) {
  if (verdict != "holds") return fmt::format("K_P > alpha I {}: {}", verdict == "fails" ? "fails" : "is undecided", core::join(details, "; "));
  if (!kp || !bound) return "K_P > alpha I holds";
  double smallest = std::numeric_limits<double>::infinity();
  for (int i = 0; i < kp->size(); ++i)
    if (sa.support[static_cast<size_t>(i)]) smallest = std::min(smallest, (*kp)[i]);
  if (!std::isfinite(smallest)) return "K_P > 0 holds (dg/dq = 0: every positive K_P will do)";
  return fmt::format("K_P > alpha I holds: kp_min = {} < {} = {}", fmtNumber(*bound),
                     std::count(sa.support.begin(), sa.support.end(), true) == static_cast<long>(sa.support.size())
                         ? "K_P,min"
                         : "the smallest K_P,i of the joints in dg/dq",
                     fmtNumber(smallest));
}

/// The given K_P against the conditions: K_P,i > 0 off the support, else K_P,i > the certified upper bound
/// of alpha (or the symbolic alpha with the case's numbers). "undecided" where a number is missing.
void addKpCheck(io::Report& rep, const PdgainCase& c, const SymbolicAlpha& sa, const NumericAlpha& num) {
  const bool unbounded = sa.kind == AlphaKind::Unbounded;
  const core::Values& values = c.common.values;
  std::string verdict = "holds";
  std::vector<std::string> details;
  for (int i = 0; i < c.dof(); ++i) {
    auto k = io::number((*c.kp)[i], values);
    std::optional<double> bound;
    if (!sa.support[i])
      bound = 0.0;
    else if (num.upper)
      bound = *num.upper;  // the certified bound (alpha to within the search tolerance)
    else if (!unbounded && !sa.numericOnly)
      bound = io::number(sa.value, values);
    if (sa.support[i] && unbounded) {
      verdict = "fails";
      details.push_back(fmt::format("K_P,{}: no global bound exists", i + 1));
    } else if (!k || !bound) {
      if (verdict == "holds") verdict = "undecided";
      details.push_back(fmt::format("K_P,{}: {} (not a number)", i + 1, !k ? "the gain" : "the bound"));
    } else if (!(*k > 0)) {
      verdict = "fails";
      details.push_back(fmt::format("K_P,{} = {} is not positive (K_P must be positive definite: the closed loop is "
                                    "unstable otherwise)",
                                    i + 1, fmtNumber(*k)));
    } else if (!(*k > *bound)) {
      verdict = "fails";
      details.push_back(fmt::format("K_P,{} = {} is not > {}", i + 1, fmtNumber(*k), fmtNumber(*bound)));
    }
  }
  auto kpv = io::numbers(*c.kp, values);
  if (kpv) rep.add(kSecK, Item{"/kp", "K_P (diagonal)", Value::numberVector(*kpv), true, ""});
  rep.add(kSecK, Item{"/checks/kp", "check K_P > alpha I", Value::text(verdict), false,
                      kpSentence(verdict, details, kpv,
                                 num.upper ? num.upper : (unbounded || sa.numericOnly ? std::nullopt : io::number(sa.value, values)),
                                 sa)});
}

/// K_D > 0 (positive definite diagonal): "undecided" where an entry is symbolic.
void addKdCheck(io::Report& rep, const PdgainCase& c) {
  std::string verdict = "holds";
  for (int i = 0; i < c.dof(); ++i) {
    auto k = io::number((*c.kd)[i], c.common.values);
    if (!k) {
      if (verdict == "holds") verdict = "undecided";
    } else if (!(*k > 0)) {
      verdict = "fails";
    }
  }
  rep.add(kSecK, Item{"/checks/kd", "K_D > 0", Value::text(verdict), false,
                      verdict == "fails" ? "K_D must be positive definite (every entry > 0)" : ""});
}

// ---- the simulation section ----

/// The simulation needs kp, kd, qd and q0: a missing one is an error naming it.
void requireSimulationFields(const PdgainCase& c) {
  const auto need = [&](bool ok, const char* key, const std::string& what) {
    if (!ok) throw InputError(childPath(c.path, key), "missing field: --simulate needs " + what);
  };
  need(c.kp.has_value(), "kp", "the gains kp and kd");
  need(c.kd.has_value(), "kd", "the gains kp and kd");
  need(c.qd.has_value(), "qd", "the desired configuration qd");
  need(c.q0.has_value(), "q0", "the initial configuration q0");
}

/// A joint vector of the case in numbers (the simulation needs every entry).
Eigen::VectorXd simulationVector(const PdgainCase& c, const std::optional<std::vector<ex>>& v, const char* key) {
  auto x = io::numbers(*v, c.common.values);
  if (!x) throw InputError(childPath(c.path, key), "--simulate needs numbers");
  return *x;
}

/// --simulate needs K_P > 0 and K_D > 0: otherwise qd is not an asymptotically stable equilibrium and the
/// simulation would only diverge.
void requirePositiveGains(const PdgainCase& c, const Eigen::VectorXd& k, const char* key, const char* name) {
  for (int i = 0; i < k.size(); ++i)
    if (!(k[i] > 0)) {
      const bool scalar = std::string(key) == "kp" ? c.kpScalar : c.kdScalar;  // one number for every joint
      throw InputError(childPath(c.path, scalar ? std::string(key) : fmt::format("{}[{}]", key, i)),
                       fmt::format("{} must be positive: {},{} = {} makes {} not positive definite, so the closed loop "
                                   "is unstable (qd is not an asymptotically stable equilibrium)",
                                   key, name, i + 1, fmtNumber(k[i]), name));
    }
}

/// The closed loop M qddot + c + g = K_P (qd - q) - K_D qdot + g(qd) on the numeric dynamics (simulate.hpp);
/// the solver's errors become input errors naming the field, or unsolvable for a singular M.
Simulation runSimulation(model::NumericModel& nr, const SimulationSpec& spec, const std::string& casePath) {
  try {
    return simulatePdGravity(nr, spec);
  } catch (const SimulationBudgetError& e) {
    throw InputError(childPath(casePath, "duration"), e.what());
  } catch (const std::domain_error& e) {
    throw UnsolvableError(std::string("simulation: ") + e.what());
  } catch (const std::invalid_argument& e) {  // non-finite numbers in qd, kp, kd, q0 (sizes are checked above)
    throw InputError(casePath, std::string("simulation: ") + e.what());
  }
}

/// With --simulate (or --plot, --csv): the final error ||q(T) - qd|| ("converged" below 1e-6 ||qd||), the
/// final speed, the largest error; the CSV and the plot as output files.
void addSimulationSection(io::Report& rep, std::vector<problems::OutputFile>& files, const PdgainCase& c,
                          const PdgainOptions& opt) {
  const model::Robot& robot = c.robot;
  const core::Values& values = c.common.values;
  requireSimulationFields(c);
  std::unique_ptr<model::NumericModel> nr;  // the CAS-free model of either robot form
  if (c.dh) {
    if (auto r = io::numericDHRobot(*c.dh, values)) nr = std::make_unique<model::DHNumericModel>(*r);
  } else if (auto r = io::numericRobot(robot, values)) {
    nr = std::make_unique<model::PlanarNumericModel>(*r);
  }
  if (!nr)
    throw InputError(childPath(c.path, "values"), "--simulate needs a value for every parameter (missing: " +
                                                      core::join(c.dh ? io::missingDHValues(*c.dh, values)
                                                                      : io::missingRobotValues(robot, values), ", ") + ")");
  SimulationSpec spec;
  spec.qd = simulationVector(c, c.qd, "qd");
  spec.kp = simulationVector(c, c.kp, "kp");
  spec.kd = simulationVector(c, c.kd, "kd");
  spec.q0 = simulationVector(c, c.q0, "q0");
  requirePositiveGains(c, spec.kp, "kp", "K_P");
  requirePositiveGains(c, spec.kd, "kd", "K_D");
  if (c.qdot0) spec.qdot0 = simulationVector(c, c.qdot0, "qdot0");
  if (c.duration) spec.duration = *c.duration;
  const Simulation sim = runSimulation(*nr, spec, c.path);
  const double scale = std::max(1.0, spec.qd.norm());
  const bool settled = sim.finalError <= 1e-6 * scale && sim.finalSpeed <= 1e-6 * scale;
  rep.add(kSecS, Item{"/simulation/duration", "duration [s]", Value::number(spec.duration), true,
                      fmt::format("{} samples, dopri5 (abs/rel tolerance {:g})", sim.t.size(), spec.absTol)});
  rep.add(kSecS, Item{"/simulation/final_q", "q(T)", Value::numberVector(sim.q.back()), true, ""});
  rep.add(kSecS, Item{"/simulation/final_error", "||q(T) - qd||", Value::number(sim.finalError), true,
                      settled ? "converged to qd" : "not settled at qd within 1e-6 at the final time"});
  rep.add(kSecS, Item{"/simulation/final_speed", "||qdot(T)||", Value::number(sim.finalSpeed), true, ""});
  rep.add(kSecS, Item{"/simulation/max_error", "max_t ||q(t) - qd||", Value::number(sim.maxError), true, ""});
  rep.add(kSecS, Item{"/simulation/rhs_evaluations", "forward-dynamics evaluations", Value::integer(sim.rhsEvaluations), true, ""});
  if (!opt.csv.empty()) files.push_back({opt.csv, trajectoryCsv(sim), fmt::format("q(t) ({} samples)", sim.t.size())});
  if (!opt.plot.empty()) {
    std::vector<std::string> units;
    for (bool p : c.prismatic()) units.push_back(p ? "m" : "rad");
    files.push_back({opt.plot,
                     trajectoryPlotSvg(sim, spec.qd, units, c.common.name.empty() ? "PD + gravity compensation" : c.common.name),
                     "plot of q(t) against qd"});
  }
}

}  // namespace

namespace {
problems::Solution solveWithinBudget(const PdgainCase& c, const PdgainOptions& opt);
}  // namespace

/// pdgain's size limit: dg/dq of an n-joint chain has ~n^3 terms, all of them presented and searched; 16
/// joints take a fraction of a second, 50 joints in numbers ~40 s. Above it the case is refused at once.
constexpr int kPdgainJoints = 16;

problems::Solution solvePdgain(const PdgainCase& c, const PdgainOptions& opt) {
  if (c.dof() > kPdgainJoints)
    throw InputError(childPath(c.path, c.dh ? "robot.dh" : "robot.joints"),
                     fmt::format("{} joints: pdgain is solved for chains of at most {} joints (dg/dq has about n^3 "
                                 "terms); use at most {} joints",
                                 c.dof(), kPdgainJoints, kPdgainJoints));
  return solveWithinBudget(c, opt);  // within the registry's term budget
}

namespace {

/// A DH robot's alpha is numeric only (docs/spatial.md, section 7): the support of dg/dq and its prismatic
/// positions, unbounded when one of them has no limits; no closed form, no structured C.
SymbolicAlpha numericOnlyAlpha(const GravityModel& m, const std::map<int, std::array<ex, 2>>& limits, int n) {
  SymbolicAlpha sa;
  sa.numericOnly = true;
  sa.kind = AlphaKind::Bound;
  sa.method = "numeric only for a DH robot: the certified branch and bound";
  sa.support.assign(n, false);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sa.support[i] = sa.support[i] || !m.H(i, j).isZero();
  for (int p = 0; p < n; ++p) {
    if (!m.inCoef[p]) continue;
    bool in = false;
    for (const auto& e : m.H.data)
      for (const auto& [k, cf] : e.terms()) in = in || cf.has(core::q(p));
    if (!in) continue;
    sa.prismaticInH.push_back(p);
    if (!limits.count(p)) {
      sa.kind = AlphaKind::Unbounded;
      sa.method = fmt::format("q{} enters dg/dq and has no limits: ||dg/dq|| is unbounded", p + 1);
    }
  }
  return sa;
}

problems::Solution solveWithinBudget(const PdgainCase& c, const PdgainOptions& opt) {
  problems::Solution out;
  const int n = c.dof();
  io::Report rep = problems::newReport("pdgain", c.common);
  const problems::Presenter pr = c.dh ? problems::Presenter::forJoints(c.prismatic()) : problems::Presenter(c.robot);
  const problems::Evaluator ev(c.common, n);
  const GravityModel m = gravityModel(c);

  addIntroNotes(rep, c);
  const SymbolicAlpha sa = c.dh ? numericOnlyAlpha(m, c.limits, n)
                                : symbolicAlpha(m.U, m.H, m.inCoef, c.limits, pr.groupBy(), &c.common.values);
  if (opt.steps) addDerivation(rep, c, m, sa, pr);
  addGravitySection(rep, c, m, pr, ev);
  addHessianSection(rep, m, pr, ev);
  addSymbolicAlpha(rep, sa, m, n);
  const NumericAlpha num = sa.kind == AlphaKind::Unbounded ? NumericAlpha{} : addNumericAlpha(rep, c, m, sa, opt.alpha);
  addGainConditions(rep, sa, num, n);
  if (c.kp) addKpCheck(rep, c, sa, num);
  if (c.kd) addKdCheck(rep, c);
  if (opt.simulate || !opt.plot.empty() || !opt.csv.empty()) addSimulationSection(rep, out.files, c, opt);
  out.report = std::move(rep);
  return out;
}

std::vector<problems::Flag> pdgainFlags(PdgainOptions& o) {
  return {{"--steps", "show the derivation: U_i, U, g, g(qd), dg/dq, the argument for alpha, the gain conditions", &o.steps, ""},
          {"--simulate", "simulate the closed loop from the case's q0 (needs kp, kd)", &o.simulate, ""},
          {"--plot", "with --simulate: plot q(t) against qd into this SVG file", &o.plot, "", ".svg"},
          {"--csv", "with --simulate: write t, q(t) into this CSV file", &o.csv, "", ".csv"}};
}

}  // namespace

problems::Kind& kind() {
  static problems::KindOf<PdgainCase, PdgainOptions> k{
      "pdgain", "PD + gravity compensation: g(q), alpha >= ||dg/dq||, minimum K_P", "docs/pdgain.md", readPdgainCase,
      solvePdgain, pdgainFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::pdgain
