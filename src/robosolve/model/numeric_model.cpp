#include "robosolve/model/numeric_model.hpp"

#include <stdexcept>

namespace robosolve::model {

void NumericModel::forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                                   Eigen::VectorXd& qddot) {
  if (tau.size() != dof()) throw std::invalid_argument("forward dynamics: tau has the wrong size");
  inertiaMatrix(q, M_);
  coriolisVector(q, qdot, c_);
  gravityVector(q, g_);
  qddot = tau - c_ - g_;
  solveWithInertia(qddot);
}

void NumericModel::solveWithInertia(Eigen::VectorXd& rhs) {
  llt_.compute(M_);
  if (llt_.info() != Eigen::Success) throw std::domain_error("the inertia matrix is not positive definite (massless links?)");
  llt_.solveInPlace(rhs);
}

void DHNumericModel::forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                                     Eigen::VectorXd& qddot) {
  if (tau.size() != dof()) throw std::invalid_argument("forward dynamics: tau has the wrong size");
  if (qdot.size() != dof()) throw std::invalid_argument("DH inverse dynamics: qdot has the wrong size");
  if (zero_.size() != dof()) zero_ = Eigen::VectorXd::Zero(dof());
  model::inertiaMatrix(robot_, q, ws_, M_);  // leaves the frames at q in ws_
  recursion(robot_, ws_, qdot, zero_, -robot_.gravity, ws_, c_);  // c + g
  qddot = tau - c_;
  solveWithInertia(qddot);
}

void DHNumericModel::coriolisVector(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::VectorXd& c) {
  if (qdot.size() != dof()) throw std::invalid_argument("DH inverse dynamics: qdot has the wrong size");
  if (zero_.size() != dof()) zero_ = Eigen::VectorXd::Zero(dof());
  frames(robot_, q, ws_);
  recursion(robot_, ws_, qdot, zero_, Eigen::Vector3d::Zero(), ws_, c);
}

void DHNumericModel::gravityVector(const Eigen::VectorXd& q, Eigen::VectorXd& g) {
  if (zero_.size() != dof()) zero_ = Eigen::VectorXd::Zero(dof());
  frames(robot_, q, ws_);
  recursion(robot_, ws_, zero_, zero_, -robot_.gravity, ws_, g);
}

}  // namespace robosolve::model
