#include "robosolve/problems/constrained/constrained.hpp"

#include <cmath>

#include <Eigen/LU>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/constrained/plot.hpp"
#include "robosolve/problems/constrained/present.hpp"
#include "robosolve/problems/constrained/reduced_model.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/problems/model_sections.hpp"

namespace robosolve::constrained {

using core::columnMatrix;
using core::jacobian;
using core::rowMatrix;

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

const char* axisName(int axis) { return axis == 0 ? "x" : axis == 1 ? "y" : "z"; }

std::string pointName(int link, const LinkPointSpec& at) {
  if (at.inFrame) {
    const auto& p = *at.inFrame;
    return fmt::format("the point ({}, {}, {}) of frame {}", io::formatText(p[0]), io::formatText(p[1]),
                       io::formatText(p[2]), link + 1);
  }
  if (!at.along) return fmt::format("the tip of link {}", link + 1);
  return fmt::format("the point at {} along link {}", io::formatText(*at.along), link + 1);
}

model::PlanarVector planarPoint(const model::Robot& robot, int link, const LinkPointSpec& at) {
  return at.along ? model::linkPoint(robot, link, *at.along) : model::linkTip(robot, link);
}

// The point's coordinates in the base frame: (x, y) on a planar chain, (x, y, z) on a DH table.
std::vector<TrigPoly> pointCoordinates(const ConstrainedCase& c, int link, const LinkPointSpec& at) {
  if (c.dh) {
    const auto p = model::framePoint(model::dhKinematics(*c.dh), link + 1, at.inFrame.value_or(model::Vector3{0, 0, 0}));
    return {p[0], p[1], p[2]};
  }
  const auto xy = model::components(planarPoint(*c.robot, link, at), model::linkAngles(*c.robot));
  return {xy[0], xy[1]};
}

// Its Jacobian (2 x n or 3 x n): the planar chain's in phasor form, the DH table's geometric Jv.
TrigMatrix pointJacobian(const ConstrainedCase& c, int link, const LinkPointSpec& at) {
  if (c.dh)
    return model::pointJacobian(model::dhKinematics(*c.dh), link + 1, at.inFrame.value_or(model::Vector3{0, 0, 0})).Jv;
  return model::pointJacobian(planarPoint(*c.robot, link, at), model::linkAngles(*c.robot));
}

bool hasGeometry(const ConstrainedCase& c) { return c.robot || c.dh; }

// The dynamics: M, c (Christoffel), g from the model, or derived from the robot.
model::DynamicTerms dynamicsOf(const ConstrainedCase& c, TrigMatrix& M) {
  if (!c.given) {
    model::DynamicModel m = c.dh ? model::DynamicModel::fromDH(*c.dh, model::dhKinematics(*c.dh))
                                 : model::DynamicModel::fromRobot(*c.robot);
    M = std::move(m.M);
    return std::move(m.terms);
  }
  M = c.given->M;
  model::DynamicTerms d = model::DynamicModel::fromGiven(M, c.prismatic, c.given->g).terms;
  if (!c.given->g && c.dh && c.dh->gravity) {
    d.U = model::potentialEnergy(*c.dh, model::dhKinematics(*c.dh));
    d.g = model::gradient(*d.U, c.prismatic);
    d.gNote = "g = (dU/dq)^T of the robot";
  } else if (!c.given->g && c.robot && c.robot->gravity) {
    d.U = model::potentialEnergy(*c.robot);
    d.g = model::gradient(*d.U, c.prismatic);
    d.gNote = "g = (dU/dq)^T of the robot";
  }
  return d;
}

std::vector<TrigPoly> constraintFunctions(const ConstrainedCase& c) {
  std::vector<TrigPoly> h;
  for (const ConstraintSpec& s : c.constraints) {
    if (s.h) {
      h.push_back(*s.h);
      continue;
    }
    h.push_back(pointCoordinates(c, s.link, s.at)[s.axis] - TrigPoly::constant(c.dof, s.value));
  }
  return h;
}

// A number for a polynomial at the case's q (or a generic configuration) with every other symbol given a
// generic value: enough to tell which completion rows keep [A; D] nonsingular.
class GenericPoint {
 public:
  GenericPoint(const ConstrainedCase& c, const problems::Evaluator& ev) : n_(c.dof), values_(c.common.values) {
    auto qn = ev.qNumbers();
    for (int j = 0; j < n_; ++j) subs_[core::q(j)] = qn ? (*qn)[j] : 0.31 + 0.47 * j;
    atQ_ = qn.has_value();
  }
  double operator()(const TrigPoly& p) const {
    ex e = values_.subs(p.toEx(core::qSymbols(n_))).subs(subs_);
    int i = 0;
    GiNaC::exmap rest;
    for (const auto& s : core::freeSymbols(e)) rest[s] = 1.1 + 0.1 * i++;
    double x = 0;
    core::toDouble(e.subs(rest), x);
    return x;
  }
  Eigen::MatrixXd operator()(const TrigMatrix& m) const {
    Eigen::MatrixXd out(m.rows, m.cols);
    for (int i = 0; i < m.rows; ++i)
      for (int j = 0; j < m.cols; ++j) out(i, j) = (*this)(m(i, j));
    return out;
  }
  bool atQ() const { return atQ_; }

 private:
  int n_;
  const core::Values& values_;
  GiNaC::exmap subs_;
  bool atQ_ = false;
};

struct Row {
  std::vector<TrigPoly> row;
  std::string meaning;
};

// Rows whose meaning is known: Jacobian rows of the constrained points and of every link tip, joint rates.
std::vector<Row> knownRows(const ConstrainedCase& c) {
  std::vector<Row> rows;
  const int n = c.dof;
  if (hasGeometry(c)) {
    const int dim = c.dh ? 3 : 2;
    auto addPoint = [&](int link, const LinkPointSpec& at, int axis) {
      const TrigMatrix J = pointJacobian(c, link, at);
      std::vector<TrigPoly> r;
      for (int j = 0; j < n; ++j) r.push_back(J(axis, j));
      rows.push_back({r, fmt::format("the velocity of {} along {}", pointName(link, at), axisName(axis))});
    };
    for (const auto& s : c.constraints)  // the directions the constraint leaves free
      if (!s.h)
        for (int axis = 0; axis < dim; ++axis)
          if (axis != s.axis) addPoint(s.link, s.at, axis);
    for (int l = n - 1; l >= 0; --l)
      for (int axis = 0; axis < dim; ++axis) addPoint(l, {}, axis);
  }
  for (int j = 0; j < n; ++j) {
    std::vector<TrigPoly> r(n, TrigPoly(n));
    r[j] = TrigPoly::constant(n, 1);
    rows.push_back({r, fmt::format("dq{}, the rate of joint {}", j + 1, j + 1)});
  }
  return rows;
}

struct Completion {
  TrigMatrix D;
  std::vector<std::string> meaning;  // one per row ("" when unknown)
  std::string note;
};

// The default completion: greedily the known rows that raise rank [A; D] at q (or at a generic point).
Completion chooseCompletion(const ConstrainedCase& c, const TrigMatrix& A, const GenericPoint& at) {
  const int n = c.dof, k = A.rows;
  Completion out;
  out.D = TrigMatrix(0, n, n);
  Eigen::MatrixXd stacked = at(A);
  int rank = core::numericalRank(stacked, 1e-9 * std::max(1.0, core::largestSingularValue(stacked)));
  if (rank < k)
    throw UnsolvableError(fmt::format("the constraints are dependent: rank A = {} < {} {}{}", rank, k,
                                      at.atQ() ? "at q" : "at a generic configuration",
                                      rank == 0 ? " (A = 0 there; a squared h = p^2 has A = 2 p dp/dq = 0 wherever h = 0: "
                                                  "write it as p = 0)"
                                                : ""),
                          "constraint");
  for (const Row& r : knownRows(c)) {
    if (out.D.rows == n - k) break;
    Eigen::MatrixXd trial(stacked.rows() + 1, n);
    trial << stacked, at(rowMatrix(r.row));
    if (core::numericalRank(trial, 1e-9 * std::max(1.0, core::largestSingularValue(trial))) <= rank) continue;
    stacked = trial;
    ++rank;
    out.D = stackRows(out.D, rowMatrix(r.row));
    out.meaning.push_back(r.meaning);
  }
  out.note = fmt::format("chosen: rows that keep [A; D] nonsingular {}", at.atQ() ? "at q" : "at a generic configuration");
  return out;
}

// The meaning of each row of a given D, when it is one of the known rows (up to sign).
std::vector<std::string> meaningOf(const ConstrainedCase& c, const TrigMatrix& D) {
  const auto known = knownRows(c);
  std::vector<std::string> out;
  for (int i = 0; i < D.rows; ++i) {
    std::string m;
    for (const Row& r : known) {
      bool same = true, opposite = true;
      for (int j = 0; j < D.cols; ++j) {
        same = same && (D(i, j) - r.row[j]).isZero();
        opposite = opposite && (D(i, j) + r.row[j]).isZero();
      }
      if (same || opposite) {
        m = (opposite && !same ? "minus " : "") + r.meaning;
        break;
      }
    }
    out.push_back(m);
  }
  return out;
}

// The tracked coordinate y(q) (a point's x or y) and its Jacobian row, or the unit row of a joint.
struct Tracked {
  std::optional<TrigPoly> y;
  TrigMatrix Jy, Jydot;
  std::string name, description;  // "p_y", "the y coordinate of the tip of link 2"
  int joint = -1;
};

Tracked trackedCoordinate(const ConstrainedCase& c) {
  const TrajectorySpec& t = *c.trajectory;
  const int n = c.dof;
  Tracked out;
  if (t.joint >= 0) {
    out.joint = t.joint;
    std::vector<TrigPoly> r(n, TrigPoly(n));
    r[t.joint] = TrigPoly::constant(n, 1);
    out.Jy = rowMatrix(r);
    out.Jydot = TrigMatrix(1, n, n);
    out.name = fmt::format("q{}", t.joint + 1);
    out.description = fmt::format("the joint variable q{}", t.joint + 1);
    return out;
  }
  int link = n - 1;
  LinkPointSpec at;
  if (t.link) {
    link = *t.link;
  } else {
    for (const auto& s : c.constraints)
      if (!s.h) {
        link = s.link;
        at = s.at;
        break;
      }
  }
  out.y = pointCoordinates(c, link, at)[t.axis];
  out.Jy = jacobian({*out.y}, c.prismatic);
  out.Jydot = timeDerivative(out.Jy, c.prismatic);
  out.name = fmt::format("p_{}", axisName(t.axis));
  out.description = fmt::format("the {} coordinate of {}", axisName(t.axis), pointName(link, at));
  return out;
}

// What the report needs of a solved case besides the model.
struct Context {
  const ConstrainedCase& c;
  const problems::Presenter& pr;
  const problems::Evaluator& ev;
  core::ExamForm form;
  std::vector<core::symbol> qs;
  ex detShown;
};

Value presentedMatrix(const Context& x, const TrigMatrix& m) { return x.pr.matrix(m, false); }

// Entries of adj / det as expressions (E, F): each entry a fraction with the determinant as denominator.
Value overDet(const Context& x, const TrigMatrix& adj) {
  std::vector<ex> cells;
  for (const auto& p : adj.data) cells.push_back(ratio(x.pr.expr(p), x.detShown));
  return Value::exprMatrix(adj.rows, adj.cols, cells);
}

void addNumericMatrix(io::Report& rep, const std::string& sec, const Context& x, const std::string& ptr,
                      const std::string& label, const TrigMatrix& m, bool needsQdot, double divideBy = 1) {
  if (!x.ev.hasQ() || (needsQdot && !x.ev.hasQdot())) return;
  if (auto v = x.ev.matrix(m)) rep.add(sec, Item{ptr, label, Value::numberMatrix(*v / divideBy), true, ""});
}

void addConstraint(io::Report& rep, const Context& x, const ConstrainedModel& m) {
  const std::string sec = "Constraint";
  std::vector<std::string> origin;
  for (const auto& s : x.c.constraints)
    origin.push_back(s.h ? "given" : fmt::format("{} on the {} {} = {}", pointName(s.link, s.at), x.c.dh ? "plane" : "line",
                                                 axisName(s.axis), io::formatText(s.value)));
  rep.add(sec, Item{"/h", "h(q)", x.pr.vector(m.h), false, core::join(origin, "; ")});
  rep.add(sec, Item{"/A", "A(q) = dh/dq", presentedMatrix(x, m.A), false, ""});
  if (x.ev.hasQ())
    if (auto v = x.ev.vector(m.h)) rep.add(sec, Item{"/h", "h at q", Value::numberVector(*v), true, ""});
  addNumericMatrix(rep, sec, x, "/A", "A at q", m.A, false);
}

void addCompletion(io::Report& rep, const Context& x, const ConstrainedModel& m, const Completion& comp) {
  const std::string sec = "Completion and inverse";
  rep.add(sec, Item{"/D", "D(q)", presentedMatrix(x, m.D), false, comp.note});
  rep.add(sec, Item{"/det_AD", "det [A; D]", x.pr.scalar(m.det), false, ""});
  rep.add(sec, Item{"/adj_AD", "adj [A; D] = det [A; D] [E F]", presentedMatrix(x, m.adj), false,
                    "[A; D]^-1 = [E F] = 1/det [A; D] adj [A; D]"});
  rep.add(sec, Item{"/E", "E(q)", overDet(x, m.adjE), false, ""});
  rep.add(sec, Item{"/F", "F(q)", overDet(x, m.adjF), false, ""});
  rep.add(sec, Item{"/A_dot", "A_dot(q, qdot)", presentedMatrix(x, m.Adot), false, ""});
  rep.add(sec, Item{"/D_dot", "D_dot(q, qdot)", presentedMatrix(x, m.Ddot), false, ""});
  rep.add(sec, Item{"/v", "v = D(q) qdot", x.pr.vector(m.v), false, ""});
  std::vector<std::string> meaning;
  for (size_t i = 0; i < comp.meaning.size(); ++i)
    meaning.push_back(comp.meaning[i].empty() ? fmt::format("v{} = row {} of D times qdot (no simpler meaning found)", i + 1, i + 1)
                                              : comp.meaning[i]);
  rep.add(sec, Item{"/v_meaning", "meaning of v", meaning.size() == 1 ? Value::text(meaning[0]) : Value::textList(meaning), false, ""});
  if (!x.ev.hasQ()) return;
  auto det = x.ev.scalar(m.det);
  addNumericMatrix(rep, sec, x, "/D", "D at q", m.D, false);
  if (!det) return;
  rep.add(sec, Item{"/det_AD", "det [A; D] at q", Value::number(*det), true,
                    std::fabs(*det) < 1e-9 ? "singular at q: D does not complete A here" : ""});
  if (std::fabs(*det) < 1e-9) return;
  addNumericMatrix(rep, sec, x, "/E", "E at q", m.adjE, false, *det);
  addNumericMatrix(rep, sec, x, "/F", "F at q", m.adjF, false, *det);
  addNumericMatrix(rep, sec, x, "/A_dot", "A_dot at (q, qdot)", m.Adot, true);
  addNumericMatrix(rep, sec, x, "/D_dot", "D_dot at (q, qdot)", m.Ddot, true);
  if (x.ev.hasQdot())
    if (auto v = x.ev.vector(m.v)) rep.add(sec, Item{"/v", "v at (q, qdot)", Value::numberVector(*v), true, ""});
}

// F^T M F = adjF^T M adjF / det^2, each entry in the shorter of product and canonical form.
void addReducedInertia(io::Report& rep, const Context& x, const ConstrainedModel& m) {
  const std::string sec = "Reduced inertia";
  const int r = m.n - m.k;
  std::vector<ex> cells;
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < r; ++j) {
      GiNaC::exvector prod;
      for (int a = 0; a < m.n; ++a)
        for (int b = 0; b < m.n; ++b)
          if (!m.M(a, b).isZero())
            prod.push_back(m.adjF(a, i).toEx(x.qs) * m.M(a, b).toEx(x.qs) * m.adjF(b, j).toEx(x.qs));
      ex num = shorterForm(m.reducedNumerator(i, j), GiNaC::add(prod), x.form, x.qs);
      cells.push_back(ratio(num, GiNaC::pow(x.detShown, 2)));
    }
  Value shown = r == 1 ? Value::expr(cells[0]) : Value::exprMatrix(r, r, cells, true);
  rep.add(sec, Item{"/reduced_inertia", "F^T M F", shown, false, "= adj_F^T M adj_F / det[A; D]^2"});
  if (!x.ev.hasQ()) return;
  auto det = x.ev.scalar(m.det);
  auto num = x.ev.matrix(m.reducedNumerator);
  if (!det || !num || std::fabs(*det) < 1e-9) return;
  Eigen::MatrixXd R = *num / (*det * *det);
  Eigen::LLT<Eigen::MatrixXd> llt(R);
  rep.add(sec, Item{"/reduced_inertia", "F^T M F at q", r == 1 ? Value::number(R(0, 0)) : Value::numberMatrix(R, true),
                    true, llt.info() == Eigen::Success ? "positive definite" : "NOT positive definite: check M"});
}

void addControlLaw(io::Report& rep, const Context& x, const ConstrainedModel& m) {
  const std::string sec = "Control law";
  const int r = m.n - m.k;
  std::vector<ex> vdot;
  for (const auto& s : pseudoAccelerationSymbols(r)) vdot.push_back(s);
  const auto scaledQdd = scaledDesiredAcceleration(m, vdot);
  const ControlLaw law = controlLaw(m, vdot, x.c.lambdaD);
  std::vector<ex> qdd, tau;
  for (int i = 0; i < m.n; ++i) {
    qdd.push_back(ratio(x.pr.expr(scaledQdd[i]), x.detShown));
    // M_i. (det qdd_d) / det + (c + g - A^T lambda_d)_i, the products left unexpanded (as the law reads)
    GiNaC::exvector prod;
    for (int j = 0; j < m.n; ++j)
      if (!m.M(i, j).isZero() && !scaledQdd[j].isZero()) prod.push_back(x.pr.expr(m.M(i, j)) * x.pr.expr(scaledQdd[j]));
    tau.push_back(ratio(GiNaC::add(prod), x.detShown) + x.pr.expr(law.rest[i]));
  }
  rep.add(sec, Item{"/lambda_d", "lambda_d", Value::exprVector(x.c.lambdaD), false, "the desired constraint force"});
  rep.add(sec, Item{"/qddot_d", "qdd_d = F vdot_d - (E A_dot + F D_dot) qdot", Value::exprVector(qdd), false, ""});
  rep.add(sec, Item{"/tau", "tau", Value::exprVector(tau), false,
                    "tau = M (F vdot_d - (E A_dot + F D_dot) qdot) + c + g - A^T lambda_d: vdot = vdot_d, lambda = lambda_d"});
  if (!x.ev.hasQ() || !x.ev.hasQdot()) return;
  auto det = x.ev.scalar(m.det);
  auto in = x.ev.vector(law.inertial);
  auto rest = x.ev.vector(law.rest);
  if (det && in && rest && std::fabs(*det) > 1e-9)
    rep.add(sec, Item{"/tau", "tau at (q, qdot)", Value::numberVector(*in / *det + *rest), true,
                      "with values.vdot_d and lambda_d"});
  if (auto l = io::numbers(x.c.lambdaD, x.c.common.values))
    rep.add(sec, Item{"/lambda_d", "lambda_d", Value::numberVector(*l), true, ""});
}

// --steps: the derivation in the exam's order (each step's intermediate result).
void addSteps(io::Report& rep, const Context& x, const ConstrainedModel& m, const model::DynamicTerms& dyn) {
  const std::string sec = "Derivation";
  for (int k = 0; k < m.n; ++k) {
    TrigMatrix dM(m.n, m.n, m.n);
    for (size_t e = 0; e < dM.data.size(); ++e) dM.data[e] = m.M.data[e].diff(k, core::q(k), m.inCoefficients[k]);
    rep.add(sec, Item{fmt::format("/steps/dM_dq/{}", k), fmt::format("dM/dq{}", k + 1), x.pr.matrix(dM, true), false,
                      k == 0 ? "c_i = sum_jk Gamma_ijk dq_j dq_k, Gamma_ijk = 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i)" : ""});
  }
  if (dyn.U) rep.add(sec, Item{"/steps/U", "U(q)", x.pr.scalar(*dyn.U), false, "g(q) = (dU/dq)^T"});
  rep.add(sec, Item{"/steps/AD", "[A; D]", x.pr.matrix(stackRows(m.A, m.D), false), false,
                    "A = dh/dq (row i: the gradient of h_i), completed by D"});
  rep.add(sec, Item{"/steps/det_AD", "det [A; D]", x.pr.scalar(m.det), false,
                    "cofactor expansion; [A; D] adj [A; D] = det [A; D] I, so [A; D]^-1 = adj / det"});
  rep.add(sec, Item{"/steps/drift", "det [A; D] (E A_dot + F D_dot) qdot", x.pr.vector(m.drift), false,
                    "A_dot = sum_k dA/dq_k dq_k, D_dot likewise"});
  rep.add(sec, Item{"/steps/reduced_inertia_canonical", "det^2 F^T M F (canonical form)",
                    m.n - m.k == 1 ? x.pr.scalar(m.reducedNumerator(0, 0)) : x.pr.matrix(m.reducedNumerator, true), false,
                    "adj_F^T M adj_F, products turned into sums"});
  rep.add(sec, Item{"/steps/control", "the law",
                    Value::textList({"on the constraint A qdot = 0, so A qdd + A_dot qdot = 0; with v = D qdot, D qdd + D_dot qdot = vdot",
                                     "[A; D] qdd = (-A_dot qdot, vdot - D_dot qdot), so qdd = F vdot - (E A_dot + F D_dot) qdot",
                                     "tau = M (F vdot_d - (E A_dot + F D_dot) qdot) + c + g - A^T lambda_d in M qdd + c + g = tau + A^T lambda",
                                     "gives M (qdd - qdd_d) = A^T (lambda - lambda_d) with A (qdd - qdd_d) = 0 (A E = I, A F = 0)",
                                     "so (A M^-1 A^T)(lambda - lambda_d) = 0: lambda = lambda_d, and then qdd = qdd_d, vdot = vdot_d"}),
                    false, ""});
  if (x.c.trajectory)
    rep.add(sec, Item{"/steps/profile", "the profile",
                      Value::textList({"y(0) = from, y(Ts) = to, y' = y'' = 0 at both ends of each segment of length Ts",
                                       "gives the quintic 10 sigma^3 - 15 sigma^4 + 6 sigma^5, sigma = t/Ts, whose second derivative "
                                       "60 (sigma - 3 sigma^2 + 2 sigma^3)/Ts^2 vanishes at the switches: qdd is continuous"}),
                      false, ""});
}

// Does vdot_d = (J_y F)^# (y_d'' - J_y_dot qdot + J_y (E A_dot + F D_dot) qdot) reduce to y_d''?
bool commandIsProfileAcceleration(const ConstrainedModel& m, const Tracked& t) {
  if (m.n - m.k != 1) return false;
  const TrigPoly JyAdjF = multiply(t.Jy, m.adjF)(0, 0);
  const TrigPoly JyDrift = multiply(t.Jy, columnMatrix(m.drift))(0, 0);
  const TrigPoly JydotQdot = timesRates(t.Jydot)[0];
  return (JyAdjF - m.det).isZero() && (JyDrift - m.det * JydotQdot).isZero();
}

void addProfile(io::Report& rep, const Context& x, const ConstrainedModel& m, const Tracked& t) {
  const std::string sec = "Trajectory";
  const TrajectorySpec& tr = *x.c.trajectory;
  const bool exact = commandIsProfileAcceleration(m, t);
  const std::string yname = t.name + ",d";
  ProfileFormulas f = profileFormulas(tr.cycle, tr.from, tr.to, tr.time, yname, exact ? "vdot_d" : yname + "''");
  rep.add(sec, Item{"/tracked", "tracked coordinate", Value::text(t.description), false, ""});
  rep.add(sec, Item{"/vdot_d_profile/position", yname + "(t)", Value::textList(f.position), false,
                    tr.cycle ? "quintic rest to rest, out and back in one period" : "quintic rest to rest"});
  rep.add(sec, Item{"/vdot_d_profile/acceleration", exact ? "vdot_d(t) = " + yname + "''(t)" : yname + "''(t)",
                    Value::textList(f.acceleration), false, ""});
  rep.add(sec, Item{"/vdot_d_profile/command", "vdot_d",
                    Value::text(exact ? yname + "''(t)"
                                      : fmt::format("(J_y F)^# ({}'' - J_y_dot qdot + J_y (E A_dot + F D_dot) qdot)", yname)),
                    false, exact ? "J_y F = 1 and J_y (E A_dot + F D_dot) qdot = J_y_dot qdot identically"
                                 : "J_y = d" + t.name + "/dq: the command that makes the coordinate follow the profile"});
}

core::Values simulationValues(const ConstrainedCase& c) {
  if (!c.simulate || c.simulate->values.empty()) return c.common.values;
  std::vector<std::pair<std::string, ex>> raw = c.simulate->values;
  for (const auto& [s, v] : c.common.values.map) {
    const std::string name = GiNaC::ex_to<core::symbol>(s).get_name();
    bool overridden = false;
    for (const auto& [n, e] : c.simulate->values) overridden = overridden || n == name;
    if (!overridden) raw.emplace_back(name, v);
  }
  return core::resolveValues(raw, c.simulate->path + ".values");
}

// The names a numeric evaluation still misses.
std::string missingSymbols(const std::vector<const TrigMatrix*>& ms, const core::Values& values) {
  std::vector<std::string> names;
  for (const TrigMatrix* m : ms)
    for (const auto& p : m->data)
      for (const auto& [k, coeff] : p.terms())
        for (const auto& s : core::freeSymbols(values.subs(coeff)))
          if (!core::isJointVariable(s.get_name())) names.push_back(s.get_name());
  std::sort(names.begin(), names.end());
  names.erase(std::unique(names.begin(), names.end()), names.end());
  return core::join(names, ", ");
}

NumericSystem numericSystem(const ConstrainedCase& c, const ConstrainedModel& m, const Tracked& t, const core::Values& values,
                            const std::string& where) {
  NumericSystem s;
  s.n = m.n;
  s.k = m.k;
  const TrigMatrix H = columnMatrix(m.h);
  TrigMatrix y = t.y ? columnMatrix({*t.y}) : TrigMatrix(1, 1, m.n);
  std::vector<const TrigMatrix*> all = {&H, &m.A, &m.Adot, &m.D, &m.Ddot, &y, &t.Jy, &t.Jydot};
  const TrigMatrix cm = columnMatrix(m.c), gm = columnMatrix(m.g);
  if (c.given) all.insert(all.end(), {&m.M, &cm, &gm});
  auto need = [&](std::optional<CompiledMatrix> x) {
    if (!x) throw InputError(where, "the motion needs a value for every parameter (missing: " + missingSymbols(all, values) + ")");
    return *x;
  };
  s.h = need(compile(H, values));
  s.A = need(compile(m.A, values));
  s.Adot = need(compile(m.Adot, values));
  s.D = need(compile(m.D, values));
  s.Ddot = need(compile(m.Ddot, values));
  s.y = need(compile(y, values));
  s.Jy = need(compile(t.Jy, values));
  s.Jydot = need(compile(t.Jydot, values));
  s.trackedJoint = t.joint;
  if (c.given) {
    s.M = need(compile(m.M, values));
    s.c = need(compile(cm, values));
    s.g = need(compile(gm, values));
  } else {
    if (c.dh) {
      if (auto r = io::numericDHRobot(*c.dh, values)) s.robot = std::make_shared<model::DHNumericModel>(std::move(*r));
    } else if (auto r = io::numericRobot(*c.robot, values)) {
      s.robot = std::make_shared<model::PlanarNumericModel>(std::move(*r));
    }
    if (!s.robot) throw InputError(where, "the simulation needs a value for every robot parameter");
  }
  auto l = io::numbers(c.lambdaD, values);
  if (!l) throw InputError("lambda_d", "the simulation needs numbers for lambda_d");
  s.lambdaD = *l;
  return s;
}

double numberOf(const ex& e, const core::Values& values, const std::string& path, const std::string& what) {
  auto x = io::number(e, values);
  if (!x || !std::isfinite(*x)) throw InputError(path, what + " needs a number (give the values)");
  return *x;
}

QuinticProfile numericProfile(const TrajectorySpec& t, const core::Values& values) {
  QuinticProfile p;
  p.cycle = t.cycle;
  p.from = numberOf(t.from, values, t.path + ".from", "the trajectory");
  p.to = numberOf(t.to, values, t.path + ".to", "the trajectory");
  const double T = numberOf(t.time, values, t.path + (t.cycle ? ".period" : ".duration"), "the trajectory");
  if (!(T > 0)) throw InputError(t.path + (t.cycle ? ".period" : ".duration"), "must be positive");
  io::requireDurationRange(T, t.path + (t.cycle ? ".period" : ".duration"), " (with the simulation's values)");
  for (const auto& [x, key] : {std::pair{p.from, ".from"}, {p.to, ".to"}})
    if (!(std::fabs(x) <= 1e6)) throw InputError(t.path + key, fmt::format("expected |x| <= 1e6, got {:g}", x));
  p.segment = t.cycle ? T / 2 : T;
  return p;
}

Eigen::VectorXd startGuess(const ConstrainedCase& c, const core::Values& values) {
  const std::optional<std::vector<ex>>& g = c.simulate && c.simulate->q0 ? c.simulate->q0 : c.common.q;
  const std::string path = c.simulate && c.simulate->q0 ? c.simulate->path + ".q0" : "q";
  if (!g) throw InputError("simulate.q0", "missing field: the motion starts from Newton's method on h(q) = 0, y(q) = from, "
                                           "which needs a guess (\"simulate.q0\" or \"q\")");
  auto x = io::numbers(*g, values);
  if (!x) throw InputError(path, "the starting guess needs numbers");
  return *x;
}

std::string qText(const Eigen::VectorXd& q) { return "q = " + problems::formatVector(q); }

struct Motion {
  NumericSystem system;
  QuinticProfile profile;
  SimulationSpec spec;
  Eigen::VectorXd q0;
};

// The numbers of the motion, its start on the constraint and its scan (min |det [A; D]|, workspace).
Motion scanTrajectory(io::Report& rep, const ConstrainedCase& c, const ConstrainedModel& m, const Tracked& t) {
  const std::string sec = "Motion along the trajectory";
  const core::Values values = simulationValues(c);
  const std::string where = "values";
  Motion mo{numericSystem(c, m, t, values, where), numericProfile(*c.trajectory, values), {}, {}};
  const std::string spath = c.simulate ? c.simulate->path : "simulate";
  mo.spec.duration = c.simulate && c.simulate->duration ? numberOf(*c.simulate->duration, values, spath + ".duration", "the duration")
                                                        : (mo.profile.cycle ? 2 * mo.profile.segment : mo.profile.segment);
  if (c.simulate && c.simulate->dt) mo.spec.dt = numberOf(*c.simulate->dt, values, spath + ".dt", "dt");
  if (!(mo.spec.duration > 0) || mo.spec.duration > 1e4) throw InputError(spath + ".duration", "expected 0 < duration <= 1e4 s");
  if (!(mo.spec.dt > 0) || mo.spec.duration / mo.spec.dt > 1e6)
    throw InputError(spath + ".dt", "expected dt > 0 with at most 1e6 samples");
  const Eigen::VectorXd guess = startGuess(c, values);
  auto q0 = solveConfiguration(mo.system, mo.profile.from, guess);
  if (!q0) {
    if (auto bad = degenerateConstraintPoint(mo.system, guess))
      throw UnsolvableError(fmt::format("A = dh/dq is 0 where h(q) = 0 is reached from the guess (at {}): no regular point of "
                                        "the constraint there, as for a squared h = p^2 (A = 2 p dp/dq: write it as p = 0) or a "
                                        "curve the robot meets only at a singular configuration (stretched out)",
                                        qText(*bad)),
                            "constraint");
    throw UnsolvableError(fmt::format("no configuration near the guess {} satisfies h(q) = 0 with {} = {} (the start "
                                      "of the trajectory is outside the workspace)",
                                      problems::formatVector(guess), t.name, mo.profile.from),
                          c.trajectory->path + ".from");
  }
  mo.q0 = *q0;
  rep.add(sec, Item{"/motion/q0", "start q0 (h = 0, y = from)", Value::numberVector(mo.q0), true, "Newton from " + problems::formatVector(guess)});
  const int samples = std::max(201, static_cast<int>(std::min(2001.0, 200 * mo.spec.duration / mo.profile.segment)));
  MotionScan scan = scanMotion(mo.system, mo.profile, mo.spec.duration, mo.q0, samples);
  if (scan.leaves)
    throw UnsolvableError(fmt::format("the motion leaves the workspace at t = {:.6g} s: no q satisfies h(q) = 0 and {} = {:.6g} "
                                      "near the last configuration {}",
                                      scan.tFail, t.name, mo.profile.at(scan.tFail).y, qText(scan.qFail)),
                          c.trajectory->path);
  rep.add(sec, Item{"/min_abs_det", "min |det [A; D]| over the motion", Value::number(scan.minAbsDet), true,
                    fmt::format("at t = {:.6g} s, {} ({} samples of t in [0, {:g}])", scan.tMin, qText(scan.qMin), scan.samples,
                                mo.spec.duration)});
  rep.add(sec, Item{"/motion/min_abs_det_q", "configuration of min |det|", Value::numberVector(scan.qMin), true, ""});
  if (scan.minAbsDet < 1e-6)
    throw UnsolvableError(fmt::format("the completion is singular along the motion: |det [A; D]| = {:.3g} at t = {:.6g} s, {}",
                                      scan.minAbsDet, scan.tMin, qText(scan.qMin)),
                          c.D ? "completion.D" : "constraint");
  return mo;
}

ConstrainedSimulation addSimulation(io::Report& rep, const Motion& mo) {
  const std::string sec = "Closed-loop simulation";
  ConstrainedSimulation sim;
  try {
    sim = simulate(mo.system, mo.profile, mo.q0, mo.spec);
  } catch (const SimulationError& e) {
    throw UnsolvableError(e.what(), "simulate");
  }
  auto num = [&](const std::string& key, const std::string& label, double v, const std::string& note = "") {
    rep.add(sec, Item{"/simulation/" + key, label, Value::number(v), true, note});
  };
  num("duration", "duration [s]", mo.spec.duration,
      fmt::format("dopri5 (abs/rel tolerance {:g}), restarted at the switching instants; Baumgarte omega = {:g} rad/s", mo.spec.absTol,
                  mo.spec.omega));
  rep.add(sec, Item{"/simulation/samples", "samples", Value::integer(static_cast<long>(sim.t.size())), true,
                    fmt::format("dt = {:g} s", mo.spec.dt)});
  num("max_abs_lambda", "max |lambda|", sim.maxAbsLambda);
  num("max_lambda_error", "max |lambda - lambda_d|", sim.maxLambdaError);
  num("max_tracking_error", "max |y - y_d|", sim.maxTrackingError);
  num("max_constraint_violation", "max |h(q)|", sim.maxConstraintViolation);
  num("max_vdot_error", "max |vdot - vdot_d|", sim.maxVdotError);
  num("max_qddot_jump", "max |qdd(t+) - qdd(t-)| at the switches", sim.maxQddJump,
      fmt::format("{} switching instants", sim.switching.size()));
  rep.add(sec, Item{"/simulation/qddot_continuous", "qdd continuous", Value::text(sim.maxQddJump < 1e-6 ? "yes" : "no"), true, ""});
  rep.add(sec, Item{"/simulation/evaluations", "closed-loop evaluations", Value::integer(sim.evaluations), true, ""});
  const double lscale = std::max(1.0, mo.system.lambdaD.cwiseAbs().maxCoeff());
  rep.add(sec, Item{"/checks/lambda_equals_lambda_d", "lambda = lambda_d (1e-6)",
                    Value::text(sim.maxLambdaError < 1e-6 * lscale ? "holds" : "fails"), false, ""});
  rep.add(sec, Item{"/checks/tracking", "|y - y_d| < 1e-6", Value::text(sim.maxTrackingError < 1e-6 ? "holds" : "fails"), false, ""});
  return sim;
}

}  // namespace

namespace {
problems::Solution solveWithinBudget(const ConstrainedCase& c, const ConstrainedOptions& opt);
}

// The kind is symbolic in q whatever the values: an exceeded term budget is the number of joints, not missing numbers.
problems::Solution solveConstrained(const ConstrainedCase& c, const ConstrainedOptions& opt) {
  try {
    return solveWithinBudget(c, opt);
  } catch (const core::TermBudgetExceeded& e) {
    if (c.dof < 5) throw;  // a small robot: a large expression in the case (named by the registry)
    throw InputError(c.robot ? "robot.joints" : c.dh ? "robot.dh" : "model.M",
                     fmt::format("the symbolic model would exceed {} terms (expression too large): A, D, E, F and the control "
                                 "law are derived in q even when every value is a number; use fewer joints ({} given)",
                                 core::termCount(e.limit), c.dof));
  }
}

namespace {

problems::Solution solveWithinBudget(const ConstrainedCase& c, const ConstrainedOptions& opt) {
  problems::Solution out;
  const int n = c.dof;
  io::Report rep = problems::newReport("constrained", c.common);
  GiNaC::lst groupBy;
  for (int j = 0; j < n; ++j)
    if (c.prismatic[j]) groupBy.append(core::q(j));
  for (const auto& s : pseudoAccelerationSymbols(n - static_cast<int>(c.constraints.size()))) groupBy.append(s);
  problems::Presenter pr = c.robot && !c.given ? problems::Presenter(*c.robot) : problems::Presenter(n, groupBy);
  problems::Evaluator ev(c.common, n);
  if (c.robot) problems::addRobotNotes(rep, *c.robot);
  if (c.dh) rep.notes.push_back(problems::dhJointsNote(c.prismatic));
  if (c.given)
    rep.notes.push_back("the dynamic model is given as expressions" + std::string(hasGeometry(c) ? "; the robot gives the geometry" : ""));
  TrigMatrix M;
  model::DynamicTerms dyn = dynamicsOf(c, M);
  problems::addInertiaMatrix(rep, pr, ev, M);
  problems::addDynamicModel(rep, pr, ev, dyn);
  const std::vector<TrigPoly> h = constraintFunctions(c);
  const TrigMatrix A = jacobian(h, c.prismatic);
  for (int i = 0; i < A.rows; ++i) {
    bool zero = true;
    for (int j = 0; j < n; ++j) zero = zero && A(i, j).isZero();
    if (zero) throw InputError(c.constraints[i].path, "this constraint does not depend on q (A has a zero row)");
  }
  GenericPoint at(c, ev);
  Completion comp;
  if (c.D) {
    comp.D = *c.D;
    comp.meaning = meaningOf(c, comp.D);
    comp.note = "as given";
  } else {
    comp = chooseCompletion(c, A, at);
    if (comp.D.rows < n - A.rows) throw UnsolvableError("no completion keeps [A; D] nonsingular", "constraint");
  }
  ConstrainedModel m = constrainedModel(M, dyn.c, dyn.g, h, comp.D, c.prismatic);
  if (m.det.isZero()) throw InputError(c.D ? "completion.D" : "constraint", "det [A; D] = 0 identically: D does not complete A");
  Context x{c, pr, ev, core::ExamForm(pr.groupBy()), core::qSymbols(n), pr.expr(m.det)};
  if (opt.steps) addSteps(rep, x, m, dyn);
  addConstraint(rep, x, m);
  addCompletion(rep, x, m, comp);
  addReducedInertia(rep, x, m);
  addControlLaw(rep, x, m);
  if (c.trajectory) {
    Tracked t = trackedCoordinate(c);
    addProfile(rep, x, m, t);
    const bool wantSim = c.simulate || opt.simulate || !opt.plot.empty() || !opt.csv.empty();
    if (wantSim) {
      Motion mo = scanTrajectory(rep, c, m, t);
      ConstrainedSimulation sim = addSimulation(rep, mo);
      if (!opt.csv.empty())
        out.files.push_back({opt.csv, simulationCsv(sim), fmt::format("simulated motion ({} samples)", sim.t.size())});
      if (!opt.plot.empty()) {
        auto picture = c.robot ? io::numericRobot(*c.robot, simulationValues(c)) : std::nullopt;
        out.files.push_back({opt.plot, motionPlotSvg(c, picture, mo.system, sim, t.name), "plot"});
      }
    }
  }
  out.report = std::move(rep);
  return out;
}

std::vector<problems::Flag> constrainedFlags(ConstrainedOptions& o) {
  return {{"--steps", "show the derivation in the exam's order", &o.steps, ""},
          {"--simulate", "simulate the closed loop along the trajectory (duration one period, dt 1e-3 by default)", &o.simulate, ""},
          {"--plot", "the robot with the guide and the path, p_d(t), vdot_d(t), lambda(t), tau(t) into this SVG file", &o.plot, "", ".svg"},
          {"--csv", "the simulated t, q, qdot, qdd, tau, lambda, y_d, y into this CSV file", &o.csv, "", ".csv"}};
}

}  // namespace

problems::Kind& kind() {
  static problems::KindOf<ConstrainedCase, ConstrainedOptions> k{
      "constrained", "robots under holonomic constraints: A, D, E, F, F^T M F, the control law, motion and simulation",
      "docs/constrained.md", readConstrainedCase, solveConstrained, constrainedFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::constrained
