// The joint-space context of the laws: the model's M, S, c, g in exam form, the errors e = qd - q, de = dqd - dq.
#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/problems/control/laws.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/problems/trajectory/motion.hpp"

namespace robosolve::control {

std::vector<ex> times(const std::vector<ex>& A, int n, const std::vector<ex>& v) {
  std::vector<ex> out;
  for (int i = 0; i < n; ++i) {
    ex s = 0;
    for (int j = 0; j < n; ++j)
      if (!A[static_cast<size_t>(i * n + j)].is_zero()) s += A[static_cast<size_t>(i * n + j)] * v[static_cast<size_t>(j)];
    out.push_back(s);
  }
  return out;
}

namespace {

// The case's state with its instant: t is substituted like a value.
io::CaseCommon withTime(const ControlCase& c) {
  io::CaseCommon common = c.common;
  if (c.joint && c.joint->t) common.values.map[trajectory::timeSymbol()] = common.values.subs(*c.joint->t);
  return common;
}

}  // namespace

std::vector<ex> JointContext::timesM(const std::vector<ex>& v) const { return times(M, n, v); }
std::vector<ex> JointContext::timesS(const std::vector<ex>& v) const { return times(S, n, v); }
std::vector<ex> JointContext::friction(const std::vector<ex>& v) const {
  std::vector<ex> out;
  for (int i = 0; i < n; ++i) out.push_back(js.fv[static_cast<size_t>(i)] * v[static_cast<size_t>(i)]);
  return out;
}

std::vector<ex> plus(const std::vector<ex>& a, const std::vector<ex>& b) {
  std::vector<ex> out;
  for (size_t i = 0; i < a.size(); ++i) out.push_back(a[i] + b[i]);
  return out;
}

JointContext jointContext(const ControlCase& c) {
  const JointSpace& js = *c.joint;
  const int n = js.source.dof();
  JointContext x{c, js, n, js.source.presenter(), problems::Evaluator(withTime(c), n), {}, {}, {}, {}, {}, {}, {}, {}};
  const model::DynamicModel& d = js.source.model;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      x.M.push_back(x.pr.expr(d.M(i, j)));
      x.S.push_back(x.pr.expr(d.terms.S(i, j)));
    }
  for (int i = 0; i < n; ++i) {
    const size_t k = static_cast<size_t>(i);
    x.cq.push_back(x.pr.expr(d.terms.c[k]));
    x.g.push_back(x.pr.expr(d.terms.g[k]));
    x.q.push_back(core::q(i));
    x.dq.push_back(core::dq(i));
    x.e.push_back(js.desired.q[k] - core::q(i));
    x.de.push_back(js.desired.dq[k] - core::dq(i));
  }
  return x;
}

void addModelAndErrors(io::Report& rep, const JointContext& x, bool withErrors) {
  const model::DynamicModel& d = x.js.source.model;
  problems::addInertiaMatrix(rep, x.pr, x.ev, d.M);
  problems::addDynamicModel(rep, x.pr, x.ev, d.terms);
  if (x.js.friction) rep.add("Dynamic model", io::Item{"/Fv", "F_v (viscous friction)", io::Value::exprVector(x.js.fv), false, ""});
  if (!withErrors) return;
  const std::string sec = "Desired motion and errors";
  rep.add(sec, io::Item{"/qd", "qd", io::Value::exprVector(x.js.desired.q), false, x.js.desired.inTime ? "in t" : ""});
  rep.add(sec, io::Item{"/dqd", "dqd", io::Value::exprVector(x.js.desired.dq), false, ""});
  rep.add(sec, io::Item{"/ddqd", "ddqd", io::Value::exprVector(x.js.desired.ddq), false, ""});
  for (const auto& [key, v, label] : {std::tuple{"e", &x.e, "e = qd - q"}, {"de", &x.de, "de = dqd - dq"}}) {
    if (auto at = cartesian::numbersAt(io::Value::exprVector(*v), x.ev))
      rep.add(sec, io::Item{std::string("/") + key, std::string(label) + " at the state", *at, true, ""});
    else
      cartesian::addFormulaAtState(rep, sec, key, label, io::Value::exprVector(*v), x.ev);
  }
  if (x.js.desired.inTime && !x.js.t && x.ev.qGiven())
    rep.section(sec).notes.push_back("the desired motion depends on t: give \"t\" for its values at the state");
}

void addTorque(io::Report& rep, const std::string& section, const JointContext& x, const std::vector<ex>& tau, const std::string& label,
               bool printed) {
  const io::Value v = io::Value::exprVector(tau);
  if (printed) {
    cartesian::addResult(rep, section, "tau", label, v, x.ev);
    return;
  }
  io::Item full{"/tau", label, v, false, "in full"};
  full.jsonOnly = true;
  rep.add(section, full);
  if (auto at = cartesian::numbersAt(v, x.ev))
    rep.add(section, io::Item{"/tau", "tau at the state", *at, true, ""});
  else
    cartesian::addFormulaAtState(rep, section, "tau", "tau", v, x.ev);
}

void addPositiveDefinite(io::Report& rep, const std::string& section, const JointContext& x, const Gain& k, const std::string& key,
                         const std::string& label) {
  Eigen::MatrixXd K(k.n, k.n);
  for (int i = 0; i < k.n; ++i)
    for (int j = 0; j < k.n; ++j) {
      const auto v = x.ev.value(k(i, j));
      if (!v) return;
      K(i, j) = *v;
    }
  // x^T K x > 0 for every x != 0: the symmetric part's eigenvalues (K = Kd^-1 Kp need not be symmetric)
  const bool symmetric = (K - K.transpose()).norm() <= 1e-12 * std::max(1.0, K.norm());
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig((K + K.transpose()) / 2);
  const double smallest = eig.eigenvalues().minCoeff();
  rep.add(section, io::Item{"/checks/" + key, label + " positive definite", io::Value::text(smallest > 0 ? "yes" : "no"), true,
                            fmt::format("smallest eigenvalue {:.4g}{}", smallest, symmetric ? "" : " of its symmetric part")});
}

}  // namespace robosolve::control
