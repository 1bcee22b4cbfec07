#include "robosolve/problems/taskspace/taskspace.hpp"

#include <algorithm>
#include <cmath>

#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/core/trig_zeros.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/zero_sets.hpp"

namespace robosolve::taskspace {

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

const io::Table& accelerationTable() {
  static const io::Table t{"taskspace_acceleration", "a joint torque and a force at the point", {
      {"tau", io::ScalarArray, "the joint torques (default 0)"},
      {"force", io::ScalarArray, "the force F at the point, one entry per task row (default 0)"},
      {"at_rest", io::Bool, "qdot = 0 (no velocity terms)"},
  }};
  return t;
}

const io::Table& controlTable() {
  static const io::Table t{"taskspace_control", "the Cartesian feedback-linearizing law", {
      io::Field{"kp", io::Scalar | io::ScalarArray, "the proportional gains, diagonal K_P (one scalar for every row)"}.required(),
      io::Field{"kd", io::Scalar | io::ScalarArray, "the derivative gains, diagonal K_D (one scalar for every row)"}.required(),
      {"p_d", io::ScalarArray, "the desired position (default: the symbols pd1..pdm)"},
      {"pdot_d", io::ScalarArray, "the desired velocity (default 0)"},
      {"pddot_d", io::ScalarArray, "the desired acceleration (default 0)"},
  }};
  return t;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("taskspace", "Cartesian dynamics of a point: M_p, accelerations, the Cartesian law", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      io::common("qdot"), io::common("coordinates"), io::anyRobotField(), problems::modelField(),
      io::Field{"point", io::Object, "the task point (default: the tip of the last link)"}.of(cartesian::pointTable()),
      io::Field{"acceleration", io::Object, "accelerations from a torque and a force at the point"}.of(accelerationTable()),
      io::Field{"control", io::Object, "the Cartesian feedback-linearizing law"}.of(controlTable()),
  });
  return t;
}

TaskspaceCase readTaskspaceCase(const io::Node& root) {
  root.allowOnly(caseTable());
  TaskspaceCase c;
  c.common = io::readCommon(root);
  c.source = cartesian::readSource(root, c.common, "taskspace");
  const int n = c.source.dof();
  c.point = root.has("point") ? cartesian::readPoint(root.at("point"), c.source, /*withRows=*/true)
                              : cartesian::lastTip(c.source, root.childPath("point"));
  const int m = cartesian::rowsOf(c.point, c.source);
  if (auto a = root.find("acceleration")) {
    a->requireObject();
    a->allowOnly(accelerationTable());
    Acceleration acc;
    acc.tau.assign(static_cast<size_t>(n), ex(0));
    acc.force.assign(static_cast<size_t>(m), ex(0));
    if (auto tau = a->find("tau")) {
      acc.tau = cartesian::readEntries(*tau, n, false, "one per joint");
      acc.hasTau = true;
    }
    if (auto f = a->find("force")) {
      acc.force = cartesian::readEntries(*f, m, false, "one per task row");
      acc.hasForce = true;
    }
    if (auto r = a->find("at_rest")) acc.atRest = r->boolean();
    c.acceleration = acc;
  }
  if (auto k = root.find("control")) {
    k->requireObject();
    k->allowOnly(controlTable());
    if (m != n)
      throw InputError(k->path(), fmt::format("Cartesian feedback linearization needs a square Jacobian (task of {} rows, {} joints)", m, n));
    Control law;
    law.kp = cartesian::readEntries(k->at("kp"), m, true, "one per task row");
    law.kd = cartesian::readEntries(k->at("kd"), m, true, "one per task row");
    for (int i = 0; i < m; ++i) law.pd.push_back(core::sym(fmt::format("pd{}", i + 1)));
    law.pdotd.assign(static_cast<size_t>(m), ex(0));
    law.pddotd.assign(static_cast<size_t>(m), ex(0));
    if (auto v = k->find("p_d")) law.pd = cartesian::readEntries(*v, m, false, "one per task row");
    if (auto v = k->find("pdot_d")) law.pdotd = cartesian::readEntries(*v, m, false, "one per task row");
    if (auto v = k->find("pddot_d")) law.pddotd = cartesian::readEntries(*v, m, false, "one per task row");
    c.control = law;
  }
  return c;
}

namespace {

/// What every section needs: the case, its point's kinematics, the model and their numbers at the state.
struct Context {
  const TaskspaceCase& c;
  int n, m;
  problems::Presenter pr;
  problems::Evaluator ev;
  cartesian::PointKinematics k;
  const model::DynamicModel& dyn;
  std::vector<core::symbol> qs;
  bool square;
  std::optional<TrigPoly> detJ;
  ex detJShown = 1;
  bool symbolicInverse = false;  // J square and (n <= 2 or det J free of q): J^-1 in closed form
  // at the state (numbers): present when q and every parameter have values
  std::optional<Eigen::MatrixXd> J, M;
};

Value matrixOf(const std::vector<ex>& cells, int rows, int cols, bool symmetric = false) {
  return cols == 1 ? Value::exprVector(cells) : Value::exprMatrix(rows, cols, cells, symmetric);
}


void addPointSection(io::Report& rep, Context& x) {
  const std::string sec = "Task point";
  const problems::Evaluator& ev = x.ev;
  cartesian::addResult(rep, sec, "p", "p(q)", Value::exprVector(x.k.p), ev, cartesian::describePoint(x.c.point));
  cartesian::addResult(rep, sec, "J", "J(q) = dp/dq", x.pr.matrix(x.k.J, false), ev);
  cartesian::addResult(rep, sec, "J_dot", "J_dot(q, qdot)", x.pr.matrix(x.k.Jdot, false), ev);
  if (x.square) rep.add(sec, Item{"/det_J", "det J(q)", Value::expr(x.detJShown), false, ""});
  cartesian::addResult(rep, "Inertia matrix", "M", "M(q)", x.pr.matrix(x.dyn.M, true), ev);
}

void addCartesianInertia(io::Report& rep, Context& x) {
  const std::string sec = "Cartesian inertia";
  const int n = x.n, m = x.m;
  if (x.square && x.detJ->isZero()) rep.section(sec).notes.push_back("det J = 0 for every q: J is singular everywhere, M_p is not defined");
  if (x.symbolicInverse) {  // M_p = J^-T M J^-1 = adj(J)^T M adj(J) / det(J)^2
    const TrigMatrix adj = core::adjugate(x.k.J);
    const TrigMatrix num = core::multiply(core::multiply(core::transpose(adj), x.dyn.M), adj);
    std::vector<ex> cells;
    for (const auto& e : num.data) cells.push_back(cartesian::ratio(x.pr.expr(e), GiNaC::pow(x.detJShown, 2)));
    const Value Mp = matrixOf(cells, m, m, true);
    rep.add(sec, Item{"/M_p", "M_p(q) = J^-T M J^-1", Mp, false, ""});
    if (!x.J || !x.M) cartesian::addFormulaAtState(rep, sec, "M_p", "M_p", Mp, x.ev);
  }
  if (!x.J || !x.M) return;
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(*x.J);
  const Eigen::VectorXd sv = svd.singularValues();
  const double tol = 1e-9 * std::max(1.0, sv.size() ? sv.maxCoeff() : 0.0);
  const long rank = (sv.array() > tol).count();
  rep.add(sec, Item{"/rank_J", "rank J at q", Value::integer(rank), true, ""});
  if (rank < m)
    throw InputError("q", fmt::format("J is singular at q (rank {} < {}): the Cartesian inertia is not defined", rank, m));
  // M singular at q (a massless link): J M^-1 J^T does not exist, but J^-T M J^-1 does for a square J
  const Eigen::FullPivLU<Eigen::MatrixXd> Mlu(*x.M);
  const bool Minvertible = Mlu.rank() == n && Mlu.rcond() > 1e-13;
  Eigen::MatrixXd Mp, Mpinv;
  if (Minvertible) {
    Mpinv = *x.J * Mlu.solve(x.J->transpose());
    Mp = Mpinv.inverse();
  } else if (x.square) {
    const Eigen::PartialPivLU<Eigen::MatrixXd> Jlu(*x.J);
    Mp = Jlu.transpose().solve(Eigen::MatrixXd(*x.M * Jlu.inverse()));
  } else {
    throw InputError("q", "M is singular at q (a massless link?): M_p = (J M^-1 J^T)^-1 needs M^-1 when J is not square");
  }
  const Eigen::MatrixXd Mps = (Mp + Mp.transpose()) / 2;
  rep.add(sec, Item{"/M_p", "M_p at q", Value::numberMatrix(Mps, true), true, Minvertible ? "(J M^-1 J^T)^-1" : "J^-T M J^-1"});
  if (Minvertible)
    rep.add(sec, Item{"/M_p_inverse", "M_p^-1 = J M^-1 J^T at q", Value::numberMatrix((Mpinv + Mpinv.transpose()) / 2, true), true, ""});
  else
    rep.section(sec).notes.push_back("M is singular at q (a massless link): M^-1 and M_p^-1 = J M^-1 J^T do not exist");
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(Mps);
  const Eigen::VectorXd lambda = eig.eigenvalues();
  rep.add(sec, Item{"/M_p_eigenvalues", "eigenvalues of M_p", Value::numberVector(lambda), true, "ascending"});
  bool distinct = true;
  for (int i = 1; i < m; ++i)
    distinct = distinct && lambda[i] - lambda[i - 1] > 1e-9 * std::max(1.0, std::fabs(lambda[i]));
  if (!distinct) {
    rep.section(sec).notes.push_back("equal eigenvalues: the eigen-directions are not unique (not given)");
    return;
  }
  Eigen::MatrixXd vectors(m, m);  // one per row
  for (int i = 0; i < m; ++i) {
    Eigen::VectorXd v = eig.eigenvectors().col(i).normalized();
    for (int j = 0; j < m; ++j)
      if (std::fabs(v[j]) > 1e-9) {
        if (v[j] < 0) v = -v;
        break;
      }
    vectors.row(i) = v.transpose();
  }
  (void)n;
  rep.add(sec, Item{"/M_p_eigenvectors", "eigenvectors of M_p", Value::numberMatrix(vectors), true,
                    "unit length, one row per eigenvalue; along the largest one the point is the hardest to accelerate"});
}

/// qdd = M^-1 (tau + J^T F - c - g),  p_dd = J qdd + J_dot qdot  (at rest: qdot = 0).
void addAcceleration(io::Report& rep, Context& x, const Acceleration& a) {
  const std::string sec = "Accelerations";
  const int n = x.n, m = x.m;
  const auto rest = [&](const TrigPoly& p) { return a.atRest ? cartesian::atRest(p, n) : p; };
  std::vector<TrigPoly> w(static_cast<size_t>(n));  // tau + J^T F - c - g
  const std::vector<TrigPoly> F = cartesian::constants(a.force, n), tau = cartesian::constants(a.tau, n);
  for (int i = 0; i < n; ++i) {
    TrigPoly s = tau[static_cast<size_t>(i)] - rest(x.dyn.terms.c[static_cast<size_t>(i)]) - x.dyn.terms.g[static_cast<size_t>(i)];
    for (int r = 0; r < m; ++r) s = s + x.k.J(r, i) * F[static_cast<size_t>(r)];
    w[static_cast<size_t>(i)] = s;
  }
  std::vector<TrigPoly> Jdq = core::timesRates(x.k.Jdot);
  for (auto& p : Jdq) p = rest(p);
  // det M of a DH table's M (3 joints and more) is costly and depends on q but for exceptional robots: M itself
  // is tested there (constant M, constant det M)
  bool constantM = true;
  for (const auto& e : x.dyn.M.data) constantM = constantM && cartesian::isConstantInQ(e, x.c.source.prismatic);
  const bool computeDet = n <= 2 || constantM || !x.c.source.dh;
  const TrigPoly detM = computeDet ? core::determinant(x.dyn.M) : TrigPoly(n);
  if (computeDet && detM.isZero())
    throw InputError("acceleration", "M(q) is singular for every q (det M = 0: a massless link?): qddot = M^-1 (tau + J^T F - c - g) "
                                     "is not defined");
  const bool closed = computeDet && (n <= 2 || cartesian::isConstantInQ(detM, x.c.source.prismatic));
  const std::string restNote = a.atRest ? "at rest (qdot = 0)" : "";
  if (closed) {
    const ex den = problems::factoredForm(core::factorTrig(detM, x.qs), x.pr);
    const std::vector<TrigPoly> num = core::columnOf(core::multiply(core::adjugate(x.dyn.M), core::columnMatrix(w)), 0);
    std::vector<ex> qdd, pdd;
    for (const auto& p : num) qdd.push_back(cartesian::ratio(x.pr.expr(p), den));
    const std::vector<TrigPoly> Jnum = core::columnOf(core::multiply(x.k.J, core::columnMatrix(num)), 0);
    ex norm2 = 0;  // the sum of the squared entries as they print (expanded, it is ten times longer)
    for (int r = 0; r < m; ++r) {
      // one fraction over det M, or, where that expanded numerator is the longer, J qddot + J_dot qdot of the printed parts
      const ex expanded = cartesian::ratio(x.pr.expr(Jnum[static_cast<size_t>(r)] + detM * Jdq[static_cast<size_t>(r)]), den);
      ex composed = x.pr.expr(Jdq[static_cast<size_t>(r)]);
      for (int j = 0; j < n; ++j) composed += x.pr.expr(x.k.J(r, j)) * qdd[static_cast<size_t>(j)];
      const ex shown = core::toString(composed).size() < core::toString(expanded).size() ? composed : expanded;
      pdd.push_back(shown);
      norm2 += GiNaC::pow(shown, 2);
    }
    cartesian::addResult(rep, sec, "qddot", "qddot = M^-1 (tau + J^T F - c - g)", Value::exprVector(qdd), x.ev, restNote);
    cartesian::addResult(rep, sec, "p_ddot", "p_ddot = J qddot + J_dot qdot", Value::exprVector(pdd), x.ev);
    cartesian::addResult(rep, sec, "p_ddot_norm2", "||p_ddot||^2", Value::expr(norm2), x.ev);
    return;
  }
  // numbers only (det M depends on q): LU at the state
  const auto Mn = x.ev.matrix(x.dyn.M);
  const auto wn = x.ev.vector(w);
  const auto Jn = x.ev.matrix(x.k.J);
  const auto Jdqn = x.ev.vector(Jdq);
  if (!Mn || !wn || !Jn || !Jdqn) {
    rep.section(sec).notes.push_back(fmt::format("det M depends on q ({} joints): qddot and p_ddot are given at a numeric state only: "
                                                 "q, qdot (or \"at_rest\": true) and every parameter as numbers", n));
    return;
  }
  const Eigen::FullPivLU<Eigen::MatrixXd> Mlu(*Mn);
  if (Mlu.rank() < n || Mlu.rcond() <= 1e-13)
    throw InputError("acceleration", "M is singular at q (a massless link?): qddot = M^-1 (tau + J^T F - c - g) is not defined");
  const Eigen::VectorXd qdd = Mlu.solve(*wn);
  const Eigen::VectorXd pdd = *Jn * qdd + *Jdqn;
  rep.add(sec, Item{"/qddot", "qddot at the state", Value::numberVector(qdd), true, restNote});
  rep.add(sec, Item{"/p_ddot", "p_ddot at the state", Value::numberVector(pdd), true, ""});
  rep.add(sec, Item{"/p_ddot_norm2", "||p_ddot||^2 at the state", Value::number(pdd.squaredNorm()), true, ""});
}

/// With a force only, at rest, 2 rows (3 for a DH point): is p_dd along F?  |p_dd x F| <= 1e-9 ||p_dd|| ||F||.
void addParallelCheck(io::Report& rep, const Context& x, const Acceleration& a) {
  if (!(x.m == 2 || (x.m == 3 && x.c.source.dh)) || !a.hasForce || a.hasTau || !a.atRest) return;
  const std::vector<TrigPoly> F = cartesian::constants(a.force, x.n);
  const auto f = x.ev.vector(F);
  const auto Mn = x.ev.matrix(x.dyn.M);
  if (!f || !Mn || !x.J) return;
  Eigen::VectorXd gn = Eigen::VectorXd::Zero(x.n);
  if (auto g = x.ev.vector(x.dyn.terms.g)) gn = *g;
  else return;
  const Eigen::FullPivLU<Eigen::MatrixXd> Mlu(*Mn);
  if (Mlu.rank() < x.n) return;
  const Eigen::VectorXd pdd = *x.J * Mlu.solve(x.J->transpose() * *f - gn);
  if (f->stableNorm() == 0 || pdd.stableNorm() == 0) {
    rep.section("Accelerations").notes.push_back("F = 0 or p_ddot = 0: whether p_ddot is along F is not asked");
    return;
  }
  const double cross = x.m == 2 ? std::fabs(pdd[0] * (*f)[1] - pdd[1] * (*f)[0])
                                 : Eigen::Vector3d(pdd).cross(Eigen::Vector3d(*f)).norm();
  const bool parallel = cross <= 1e-9 * pdd.stableNorm() * f->stableNorm();
  const bool against = pdd.dot(*f) < 0;
  rep.add("Accelerations", Item{"/p_ddot_parallel_F", "p_ddot parallel to F", Value::text(parallel ? "yes" : "no"), true,
                                !parallel ? ""
                                : against ? "p_ddot points against F (gravity outweighs it)"
                                          : "F is along an eigen-direction of M_p (or gravity aligns them)"});
}

/// a = pddot_d + K_D (pdot_d - J qdot) + K_P (p_d - p),  tau = M J^-1 (a - J_dot qdot) + c + g.
void addControl(io::Report& rep, const Context& x, const Control& law) {
  const std::string sec = "Cartesian feedback linearization";
  const int n = x.n, m = x.m;
  rep.section(sec).notes.push_back("tau = M(q) J^-1(q) (a - J_dot qdot) + c(q, qdot) + g(q) gives p_ddot = a, so e = p_d - p obeys "
                                   "e_dd + K_D e_d + K_P e = 0 axis by axis");
  const std::vector<TrigPoly> Jq = core::timesRates(x.k.J), Jdq = core::timesRates(x.k.Jdot);
  std::vector<ex> a;
  for (int i = 0; i < m; ++i) {
    const size_t s = static_cast<size_t>(i);
    a.push_back(law.pddotd[s] + law.kd[s] * (law.pdotd[s] - x.pr.expr(Jq[s])) + law.kp[s] * (law.pd[s] - x.k.p[s]));
  }
  cartesian::addResult(rep, sec, "a", "a = pddot_d + K_D (pdot_d - J qdot) + K_P (p_d - p)", Value::exprVector(a), x.ev);
  if (x.symbolicInverse) {
    // The formulas in a_1..a_m (what an exam writes), and in full (a substituted) for scripts and the numbers.
    const TrigMatrix adj = core::adjugate(x.k.J);
    std::vector<ex> aSyms;
    for (int i = 0; i < m; ++i) aSyms.push_back(core::sym(fmt::format("a_{}", i + 1)));
    const auto law = [&](const std::vector<ex>& acc, std::vector<ex>& qcmd, std::vector<ex>& tau) {
      for (int i = 0; i < n; ++i) {
        ex s = 0;
        for (int j = 0; j < m; ++j) s += x.pr.expr(adj(i, j)) * (acc[static_cast<size_t>(j)] - x.pr.expr(Jdq[static_cast<size_t>(j)]));
        qcmd.push_back(cartesian::ratio(s, x.detJShown));
      }
      for (int i = 0; i < n; ++i) {
        ex s = x.pr.expr(x.dyn.terms.c[static_cast<size_t>(i)] + x.dyn.terms.g[static_cast<size_t>(i)]);
        for (int j = 0; j < n; ++j) s += x.pr.expr(x.dyn.M(i, j)) * qcmd[static_cast<size_t>(j)];
        tau.push_back(s);
      }
    };
    std::vector<ex> qcmdA, tauA, qcmd, tau;
    law(aSyms, qcmdA, tauA);
    law(a, qcmd, tau);
    rep.add(sec, Item{"/steps/qddot_command_of_a", "qddot = J^-1 (a - J_dot qdot)", Value::exprVector(qcmdA), false, "in the components a_i of a"});
    rep.add(sec, Item{"/steps/tau_of_a", "tau = M J^-1 (a - J_dot qdot) + c + g", Value::exprVector(tauA), false, "in the components a_i of a"});
    Item full{"/qddot_command", "qddot", Value::exprVector(qcmd), false, "a substituted"};
    full.jsonOnly = true;
    rep.add(sec, full);
    full = Item{"/tau", "tau", Value::exprVector(tau), false, "a substituted"};
    full.jsonOnly = true;
    rep.add(sec, full);
    for (const auto& [key, v] : {std::pair{"qddot_command", &qcmd}, std::pair{"tau", &tau}}) {
      const std::string label = key == std::string("tau") ? "tau" : "qddot = J^-1 (a - J_dot qdot)";
      if (auto at = cartesian::numbersAt(Value::exprVector(*v), x.ev))
        rep.add(sec, Item{fmt::format("/{}", key), label + " at the state", *at, true, ""});
      else
        cartesian::addFormulaAtState(rep, sec, key, label, Value::exprVector(*v), x.ev);
    }
  } else if (x.J && x.M) {  // numbers at the state: J^-1 by LU
    std::vector<TrigPoly> cg;
    for (int i = 0; i < n; ++i) cg.push_back(x.dyn.terms.c[static_cast<size_t>(i)] + x.dyn.terms.g[static_cast<size_t>(i)]);
    const auto an = cartesian::numbersAt(Value::exprVector(a), x.ev);
    const auto Jdqn = x.ev.vector(Jdq);
    const auto cgn = x.ev.vector(cg);
    if (an && Jdqn && cgn) {
      const Eigen::VectorXd qcmd = x.J->lu().solve(Eigen::VectorXd(an->numbers.reshaped()) - *Jdqn);
      rep.add(sec, Item{"/qddot_command", "qddot = J^-1 (a - J_dot qdot) at the state", Value::numberVector(qcmd), true, ""});
      rep.add(sec, Item{"/tau", "tau = M qddot + c + g at the state", Value::numberVector(*x.M * qcmd + *cgn), true, ""});
    } else {  // J and M are numbers, a (p_d, qdot, gains) not every one: J^-1 numeric times the formulas at the state
      const Eigen::MatrixXd Jinv = x.J->inverse();
      std::vector<ex> rhs, qcmd, tau;
      for (int j = 0; j < m; ++j)
        rhs.push_back(x.ev.substitute(a[static_cast<size_t>(j)] - x.pr.expr(Jdq[static_cast<size_t>(j)])));
      for (int i = 0; i < n; ++i) {
        ex s = 0;
        for (int j = 0; j < m; ++j) s += GiNaC::numeric(Jinv(i, j)) * rhs[static_cast<size_t>(j)];
        qcmd.push_back(s.expand().evalf());
      }
      for (int i = 0; i < n; ++i) {
        ex s = x.ev.substitute(x.pr.expr(cg[static_cast<size_t>(i)]));
        for (int j = 0; j < n; ++j) s += GiNaC::numeric((*x.M)(i, j)) * qcmd[static_cast<size_t>(j)];
        tau.push_back(s.expand().evalf());
      }
      rep.add(sec, Item{"/qddot_command_at_state", "qddot = J^-1 (a - J_dot qdot) at the state", Value::exprVector(qcmd), false, ""});
      rep.add(sec, Item{"/tau_at_state", "tau = M qddot + c + g at the state", Value::exprVector(tau), false, ""});
    }
  } else {
    rep.section(sec).notes.push_back(fmt::format("qddot = J^-1 (a - J_dot qdot) and tau are given at a numeric q with every parameter a "
                                                 "number: J^-1 has no closed form here ({} joints, det J depends on q)", n));
  }
  std::vector<double> kp, kd;
  for (int i = 0; i < m; ++i) {
    const auto p = x.ev.value(law.kp[static_cast<size_t>(i)]), d = x.ev.value(law.kd[static_cast<size_t>(i)]);
    if (!p || !d) return;
    kp.push_back(*p);
    kd.push_back(*d);
  }
  cartesian::addErrorDynamics(rep, "Error dynamics", kp, kd);
}

}  // namespace

problems::Solution solveTaskspace(const TaskspaceCase& c, const TaskspaceOptions&) {
  const cartesian::Source& s = c.source;
  const int n = s.dof();
  io::Report rep = problems::newReport("taskspace", c.common);
  cartesian::addSourceNotes(rep, s);
  Context x{c, n, 0, s.presenter(), problems::Evaluator(c.common, n), cartesian::pointKinematics(c.point, s), s.model,
            core::qSymbols(n), false, std::nullopt, ex(1), false, std::nullopt, std::nullopt};
  x.m = x.k.rows();
  x.square = x.m == n;
  if (x.square) {
    x.detJ = core::determinant(x.k.J);
    x.detJShown = problems::factoredForm(core::factorTrig(*x.detJ, x.qs), x.pr);
    // det J = 0 for every q (a point on link 1 of a 2R arm): singular everywhere, no inverse at all
    x.symbolicInverse = !x.detJ->isZero() && (n <= 2 || cartesian::isConstantInQ(*x.detJ, s.prismatic));
  }
  if (x.square && x.detJ->isZero()) {
    if (c.control)
      throw InputError("control", "J is singular for every q (det J = 0): the Cartesian law tau = M J^-1 (a - J_dot qdot) + c + g "
                                  "needs J^-1");
  }
  x.J = x.ev.hasQ() ? x.ev.matrix(x.k.J) : std::nullopt;
  x.M = x.ev.hasQ() ? x.ev.matrix(s.model.M) : std::nullopt;
  if (c.common.q) rep.notes.push_back("state " + x.ev.qNote());
  addPointSection(rep, x);
  addCartesianInertia(rep, x);
  if (c.acceleration) {
    addAcceleration(rep, x, *c.acceleration);
    addParallelCheck(rep, x, *c.acceleration);
  }
  if (c.control) addControl(rep, x, *c.control);
  cartesian::requireFiniteNumbers(rep);
  return problems::Solution{std::move(rep), {}};
}

namespace {
std::vector<problems::Flag> taskspaceFlags(TaskspaceOptions&) { return {}; }
}  // namespace

problems::Kind& kind() {
  static problems::KindOf<TaskspaceCase, TaskspaceOptions> k{
      "taskspace", "Cartesian dynamics of a point: M_p, accelerations, the Cartesian law", "docs/taskspace.md",
      readTaskspaceCase, solveTaskspace, taskspaceFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::taskspace
