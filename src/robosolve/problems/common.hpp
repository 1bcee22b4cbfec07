#pragma once
// What every problem kind needs between its solver and its Report: exam-style presentation of
// canonical results in the robot's own symbols, and evaluation at the case's q, qdot and values.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/present.hpp"
#include "robosolve/core/trig.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::problems {

using core::ex;

io::Report newReport(const std::string& problem, const io::CaseCommon& c);

/// "q" and "qdot", when given, have one entry per joint.
void checkJointVectors(const io::CaseCommon& c, int dof, const io::Node& root);

/// "RRPR".
/// Which joints are prismatic, in order.
std::vector<bool> prismaticJoints(const model::Robot& robot);
std::string jointTypes(const model::Robot& robot);
std::string jointTypes(const std::vector<bool>& prismatic);
std::string formatVector(const Eigen::VectorXd& v, int decimals = 4);
io::Value integerMatrix(const Eigen::MatrixXi& m);

/// Canonical trigonometric polynomials -> exam-form expressions (coefficients collected on the
/// robot's length symbols), in q1..qn or th1..thn.
class Presenter {
 public:
  explicit Presenter(const model::Robot& robot);
  Presenter(int dof, GiNaC::lst groupBy);
  /// A DH robot or a given model: collected on the prismatic joint positions.
  static Presenter forJoints(const std::vector<bool>& prismatic);
  ex expr(const core::TrigPoly& p, bool dh = false) const;
  io::Value scalar(const core::TrigPoly& p, bool dh = false) const;
  io::Value vector(const std::vector<core::TrigPoly>& v, bool dh = false) const;
  io::Value matrix(const core::TrigMatrix& m, bool symmetric, bool dh = false) const;
  /// 1/2 sum_j A_jj dq_j^2 + sum_{j<k} A_jk dq_j dq_k with each A_jk presented (or taken from
  /// `presented`, the matrix(A) value, when given).
  io::Value quadratic(const core::TrigMatrix& A, const io::Value* presented = nullptr) const;
  /// The matrix at the case's q (and values), still symbolic in whatever has no value.
  io::Value matrixAt(const core::TrigMatrix& m, const class Evaluator& at, bool symmetric) const;
  const GiNaC::lst& groupBy() const { return form_.groupBy(); }
  int dof() const { return n_; }

 private:
  int n_;
  core::ExamForm form_;
};

/// Evaluates results at the case's values, q and qdot (or at given DH angles theta).
class Evaluator {
 public:
  Evaluator(const io::CaseCommon& c, int dof);
  Evaluator(const io::CaseCommon& c, int dof, const Eigen::VectorXd& theta);  // DH angles th1..thn
  bool hasQ() const { return hasQ_; }  // q given and every entry a number
  bool qGiven() const { return !qValues_.empty(); }
  /// e with the values, q and qdot substituted; functions of numbers that have no exact value
  /// (cos(7/10)) evaluated to floating point.
  ex substitute(const ex& e) const;
  bool hasQdot() const { return hasQdot_; }
  std::vector<ex> qValues() const { return qValues_; }
  std::optional<std::vector<double>> qNumbers() const;
  std::string qNote() const;
  std::optional<double> scalar(const core::TrigPoly& p) const;
  std::optional<Eigen::VectorXd> vector(const std::vector<core::TrigPoly>& v) const;
  std::optional<Eigen::MatrixXd> matrix(const core::TrigMatrix& m) const;
  /// Any expression in q, dq and the case's symbols.
  std::optional<double> value(const ex& e) const;

 private:
  int n_;
  bool dh_ = false, hasQ_ = false, hasQdot_ = false;
  std::vector<ex> qValues_;
  GiNaC::exmap subs_;
};

}  // namespace robosolve::problems
