#pragma once
// The CAS-free dynamic model of any robot description, behind one interface: M(q), c(q, qdot), g(q) and the
// forward dynamics qddot = M^-1 (tau - c - g). The planar chain (numeric_dynamics) and the DH table
// (dh_numeric) each implement it; simulations are written once against it.
#include <memory>

#include <Eigen/Cholesky>
#include <Eigen/Core>

#include "robosolve/core/compiled_trig.hpp"

#include "robosolve/model/dh_numeric.hpp"
#include "robosolve/model/numeric_dynamics.hpp"

namespace robosolve::model {

class NumericModel {
 public:
  virtual ~NumericModel() = default;
  virtual int dof() const = 0;
  virtual void inertiaMatrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) = 0;
  virtual void coriolisVector(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::VectorXd& c) = 0;
  virtual void gravityVector(const Eigen::VectorXd& q, Eigen::VectorXd& g) = 0;
  /// qddot = M^-1 (tau - c - g) by LLT; std::domain_error when M is not positive definite (massless links).
  virtual void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                               Eigen::VectorXd& qddot);

 protected:
  /// qddot = M^-1 rhs by LLT of the M_ just computed (std::domain_error when not positive definite).
  void solveWithInertia(Eigen::VectorXd& rhs);
  Eigen::MatrixXd M_;
  Eigen::VectorXd c_, g_;
  Eigen::LLT<Eigen::MatrixXd> llt_;
};

class PlanarNumericModel final : public NumericModel {
 public:
  explicit PlanarNumericModel(NumericRobot robot) : robot_(std::move(robot)), ws_(robot_) {}
  int dof() const override { return robot_.dof(); }
  void inertiaMatrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) override { model::inertiaMatrix(robot_, q, ws_, M); }
  void coriolisVector(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::VectorXd& c) override {
    model::coriolisVector(robot_, q, qdot, ws_, c);
  }
  void gravityVector(const Eigen::VectorXd& q, Eigen::VectorXd& g) override { model::gravityVector(robot_, q, ws_, g); }
  void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                       Eigen::VectorXd& qddot) override {
    model::forwardDynamics(robot_, q, qdot, tau, ws_, qddot);  // M, c and g from one placement of the bodies
  }

 private:
  NumericRobot robot_;
  NumericWorkspace ws_;
};

class DHNumericModel final : public NumericModel {
 public:
  explicit DHNumericModel(NumericDHRobot robot) : robot_(std::move(robot)), ws_(robot_.dof()) {}
  int dof() const override { return robot_.dof(); }
  void inertiaMatrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) override { model::inertiaMatrix(robot_, q, ws_, M); }
  void coriolisVector(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::VectorXd& c) override;
  void gravityVector(const Eigen::VectorXd& q, Eigen::VectorXd& g) override;
  /// One placement of the frames for M and one recursion for c + g (qdd = 0, base acceleration -gravity).
  void forwardDynamics(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, const Eigen::VectorXd& tau,
                       Eigen::VectorXd& qddot) override;

 private:
  NumericDHRobot robot_;
  DHWorkspace ws_;
  Eigen::VectorXd zero_;
};

/// A model given as expressions (M, c, g compiled from the symbolic model): the plant of a simulation without a
/// robot's masses.
class CompiledNumericModel final : public NumericModel {
 public:
  CompiledNumericModel(core::CompiledMatrix M, core::CompiledMatrix c, core::CompiledMatrix g)
      : Mc_(std::move(M)), cc_(std::move(c)), gc_(std::move(g)) {}
  int dof() const override { return Mc_.rows; }
  void inertiaMatrix(const Eigen::VectorXd& q, Eigen::MatrixXd& M) override { Mc_.evaluate(q, q, M); }
  void coriolisVector(const Eigen::VectorXd& q, const Eigen::VectorXd& qdot, Eigen::VectorXd& c) override {
    c = cc_(q, qdot).col(0);
  }
  void gravityVector(const Eigen::VectorXd& q, Eigen::VectorXd& g) override { g = gc_(q, q).col(0); }

 private:
  core::CompiledMatrix Mc_, cc_, gc_;
};

}  // namespace robosolve::model
