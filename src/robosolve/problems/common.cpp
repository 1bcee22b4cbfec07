#include "robosolve/problems/common.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/io/format.hpp"

namespace robosolve::problems {

using io::Value;

io::Report newReport(const std::string& problem, const io::CaseCommon& c) {
  io::Report r;
  r.problem = problem;
  r.name = c.name;
  r.description = c.description;
  r.siUnits = c.siUnits;
  return r;
}

void checkJointVectors(const io::CaseCommon& c, int dof, const io::Node& root) {
  auto check = [&](const std::optional<std::vector<ex>>& v, const char* key) {
    if (v && static_cast<int>(v->size()) != dof)
      throw io::jointCountError(root.childPath(key), dof, v->size());
  };
  check(c.q, "q");
  check(c.qdot, "qdot");
  // sin and cos of huge numbers lose every digit in double precision: say so rather than print noise
  if (c.q)
    for (size_t i = 0; i < c.q->size(); ++i) {
      double x;
      if (core::toDouble(c.values.subs((*c.q)[i]), x) && std::fabs(x) > 1e6)
        throw InputError(fmt::format("{}[{}]", root.childPath("q"), i), "too large for a joint position (|q| <= 1e6)");
    }
}

std::string jointTypes(const std::vector<bool>& prismatic) {
  std::string s;
  for (bool p : prismatic) s += p ? 'P' : 'R';
  return s;
}

std::vector<bool> prismaticJoints(const model::Robot& robot) {
  std::vector<bool> prismatic;
  for (const auto& j : robot.joints) prismatic.push_back(j.type == model::JointType::Prismatic);
  return prismatic;
}

std::string jointTypes(const model::Robot& robot) { return jointTypes(prismaticJoints(robot)); }

std::string formatVector(const Eigen::VectorXd& v, int decimals) {
  std::string out;
  const double scale = io::noiseScale(v.data(), v.size());
  for (int i = 0; i < v.size(); ++i) out += (i ? ", " : "") + io::formatNumber(v[i], decimals, scale);
  return "(" + out + ")";
}

Value integerMatrix(const Eigen::MatrixXi& m) {
  std::vector<ex> cells;
  for (int i = 0; i < m.rows(); ++i)
    for (int j = 0; j < m.cols(); ++j) cells.push_back(m(i, j));
  return Value::exprMatrix(static_cast<int>(m.rows()), static_cast<int>(m.cols()), cells);
}

// ---------------------------------------------------------------------------------------- Presenter
Presenter Presenter::forJoints(const std::vector<bool>& prismatic) {
  GiNaC::lst groupBy;
  for (std::size_t j = 0; j < prismatic.size(); ++j)
    if (prismatic[j]) groupBy.append(core::q(static_cast<int>(j)));
  return Presenter(static_cast<int>(prismatic.size()), groupBy);
}

Presenter::Presenter(const model::Robot& robot) : n_(robot.dof()), form_(GiNaC::lst{}) {
  GiNaC::lst groupBy;
  // Collect on lengths first (l_i, then dc_i, dcy_i): (m2 + m3 + m4) l1^2, (m3 + m4) l2.
  std::vector<core::symbol> seen;
  auto addSymbols = [&](const ex& e) {
    for (const auto& s : core::freeSymbols(e)) {
      bool dup = false;
      for (const auto& t : seen) dup = dup || t.is_equal(s);
      if (!dup) {
        seen.push_back(s);
        groupBy.append(s);
      }
    }
  };
  for (int i = 0; i < robot.dof(); ++i)
    if (robot.joints[i].type == model::JointType::Prismatic) addSymbols(core::q(i));
  for (const auto& j : robot.joints) addSymbols(j.l);
  for (const auto& j : robot.joints) addSymbols(j.dc);
  for (const auto& j : robot.joints) addSymbols(j.dcy);
  form_ = core::ExamForm(groupBy);
}

Presenter::Presenter(int dof, GiNaC::lst groupBy) : n_(dof), form_(std::move(groupBy)) {}

ex Presenter::expr(const core::TrigPoly& p, bool dh) const {
  return form_.trig(p, dh ? core::thSymbols(n_) : core::qSymbols(n_));
}

Value Presenter::scalar(const core::TrigPoly& p, bool dh) const { return Value::expr(expr(p, dh)); }

Value Presenter::vector(const std::vector<core::TrigPoly>& v, bool dh) const {
  std::vector<ex> out;
  for (const auto& p : v) out.push_back(expr(p, dh));
  return Value::exprVector(out);
}

Value Presenter::matrix(const core::TrigMatrix& m, bool symmetric, bool dh) const {
  std::vector<ex> out;
  for (const auto& p : m.data) out.push_back(expr(p, dh));
  return Value::exprMatrix(m.rows, m.cols, out, symmetric);
}

Value Presenter::quadratic(const core::TrigMatrix& A, const Value* presented) const {
  auto entry = [&](int i, int j) { return presented ? presented->exprs[i * A.cols + j] : expr(A(i, j)); };
  GiNaC::exvector parts;
  for (int i = 0; i < A.rows; ++i) {
    if (!A(i, i).isZero()) parts.push_back(GiNaC::numeric(1, 2) * entry(i, i) * GiNaC::pow(core::dq(i), 2));
    for (int j = i + 1; j < A.cols; ++j)
      if (!A(i, j).isZero()) parts.push_back(entry(i, j) * core::dq(i) * core::dq(j));
  }
  return Value::expr(GiNaC::add(parts));
}

Value Presenter::matrixAt(const core::TrigMatrix& m, const Evaluator& at, bool symmetric) const {
  auto qs = core::qSymbols(n_);
  std::vector<ex> out;
  for (const auto& p : m.data) out.push_back(form_.polynomial(at.substitute(p.toEx(qs)).expand()));
  return Value::exprMatrix(m.rows, m.cols, out, symmetric);
}

// ---------------------------------------------------------------------------------------- Evaluator
Evaluator::Evaluator(const io::CaseCommon& c, int dof) : n_(dof) {
  // the readers check q and qdot against the joints first (checkJointVectors): a mismatch here is a defect
  if ((c.q && static_cast<int>(c.q->size()) != dof) || (c.qdot && static_cast<int>(c.qdot->size()) != dof))
    throw std::logic_error("Evaluator: q or qdot does not have one entry per joint");
  subs_ = c.values.map;
  if (c.q) {
    hasQ_ = true;
    for (int i = 0; i < dof; ++i) {
      ex v = c.values.subs((*c.q)[i]);
      double x;
      hasQ_ = hasQ_ && core::toDouble(v, x);
      qValues_.push_back(v);
      subs_[core::q(i)] = v;
    }
  }
  if (c.qdot) {
    hasQdot_ = true;
    for (int i = 0; i < dof; ++i) {
      ex v = c.values.subs((*c.qdot)[i]);
      double x;
      hasQdot_ = hasQdot_ && core::toDouble(v, x);
      subs_[core::dq(i)] = v;
    }
  }
}

Evaluator::Evaluator(const io::CaseCommon& c, int dof, const Eigen::VectorXd& theta) : Evaluator(c, dof) {
  dh_ = true;
  for (int i = 0; i < dof; ++i) subs_[core::th(i)] = theta[i];
}

std::optional<std::vector<double>> Evaluator::qNumbers() const {
  if (!hasQ_) return std::nullopt;
  std::vector<double> out;
  for (const auto& v : qValues_) {
    double x = 0;
    core::toDouble(v, x);
    out.push_back(x);
  }
  return out;
}

std::string Evaluator::qNote() const {
  std::string s;
  for (const auto& v : qValues_) s += (s.empty() ? "" : ", ") + io::formatText(v);
  return "q = (" + s + ")";
}

namespace {
struct EvalfConstantFunctions : GiNaC::map_function {
  ex operator()(const ex& e) override {
    if (GiNaC::is_a<GiNaC::function>(e) && core::freeSymbols(e).empty()) return e.evalf();
    return e.map(*this);
  }
};
}  // namespace

ex Evaluator::substitute(const ex& e) const {
  EvalfConstantFunctions f;
  return f(e.subs(subs_, GiNaC::subs_options::no_pattern));
}

std::optional<double> Evaluator::value(const ex& e) const {
  const ex v = e.subs(subs_, GiNaC::subs_options::no_pattern);
  double x;
  if (core::toDouble(v, x)) return x;
  // a number that is no finite double is never left out of the numeric results in silence (1e308^3)
  if (core::freeSymbols(v).empty())
    if (const std::string why = core::numberProblem(v); !why.empty()) {
      if (why.find("too large") != std::string::npos) throw NumberOverflowError("a numeric result cannot be given: " + why);
      throw UnsolvableError("a numeric result cannot be given: " + why);
    }
  return std::nullopt;
}

std::optional<double> Evaluator::scalar(const core::TrigPoly& p) const {
  return value(p.toEx(dh_ ? core::thSymbols(n_) : core::qSymbols(n_)));
}

std::optional<Eigen::VectorXd> Evaluator::vector(const std::vector<core::TrigPoly>& v) const {
  Eigen::VectorXd out(v.size());
  for (size_t i = 0; i < v.size(); ++i) {
    auto x = scalar(v[i]);
    if (!x) return std::nullopt;
    out[i] = *x;
  }
  return out;
}

std::optional<Eigen::MatrixXd> Evaluator::matrix(const core::TrigMatrix& m) const {
  Eigen::MatrixXd out(m.rows, m.cols);
  for (int i = 0; i < m.rows; ++i)
    for (int j = 0; j < m.cols; ++j) {
      auto x = scalar(m(i, j));
      if (!x) return std::nullopt;
      out(i, j) = *x;
    }
  return out;
}

}  // namespace robosolve::problems
