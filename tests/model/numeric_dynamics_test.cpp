// The numeric dynamics against closed forms (2R DH and absolute, RP polar arm) and, on random R/P chains,
// against quantities computed independently here: a forward-kinematics written from the convention in
// robot.hpp, finite differences of it (velocities, Jacobians, potential), the Christoffel symbols of M,
// and the conservation of energy along an RK4 integration of the forward dynamics.
#include "robosolve/model/numeric_dynamics.hpp"

#include <algorithm>
#include <catch2/catch.hpp>
#include <cmath>
#include <random>
#include <stdexcept>
#include <vector>

using namespace robosolve::model;
using Eigen::MatrixXd;
using Eigen::Vector2d;
using Eigen::VectorXd;

namespace {

// ---- reference kinematics, straight from the convention ----

struct ReferencePose {
  std::vector<double> phi;      // link angles
  std::vector<Vector2d> joint;  // p_1 .. p_{n+1}
};

ReferencePose referencePose(const NumericRobot& robot, const VectorXd& q) {
  ReferencePose pose;
  double previous = 0.0;
  Vector2d p(0.0, 0.0);
  pose.joint.push_back(p);
  for (int i = 0; i < robot.dof(); ++i) {
    const NumericJoint& J = robot.joints[i];
    const bool R = J.type == JointType::Revolute;
    double phi;
    if (robot.coordinates == Coordinates::DH)
      phi = previous + J.offset + (R ? q[i] : 0.0);
    else
      phi = R ? q[i] + J.offset : previous + J.offset;
    const double extent = (R ? 0.0 : q[i]) + J.l;
    p = p + extent * Vector2d(std::cos(phi), std::sin(phi));
    pose.phi.push_back(phi);
    pose.joint.push_back(p);
    previous = phi;
  }
  return pose;
}

Vector2d referencePoint(const NumericRobot& robot, const VectorXd& q, int link, double at, double across) {
  const ReferencePose pose = referencePose(robot, q);
  const double phi = pose.phi[link];
  const double s = robot.joints[link].type == JointType::Prismatic ? q[link] : 0.0;
  return pose.joint[link] + (s + at) * Vector2d(std::cos(phi), std::sin(phi)) +
         across * Vector2d(-std::sin(phi), std::cos(phi));
}

// A rigid body of the chain: the CoMs, then the payload (at the tip, turning with the last link).
struct RefBody {
  int link;
  double at, across, m, I;
};

std::vector<RefBody> referenceBodies(const NumericRobot& robot) {
  std::vector<RefBody> bodies;
  for (int i = 0; i < robot.dof(); ++i) {
    const NumericJoint& J = robot.joints[i];
    bodies.push_back({i, J.dc, J.dcy, J.m, J.I});
  }
  const int n = robot.dof();
  bodies.push_back({n - 1, robot.joints[n - 1].l, 0.0, robot.payloadM, robot.payloadI});
  return bodies;
}

/// T(q, qdot) = sum_b 1/2 m_b |v_b|^2 + 1/2 I_b w_b^2, velocities by central differences along qdot.
double referenceKineticEnergy(const NumericRobot& robot, const VectorXd& q, const VectorXd& qdot) {
  const double h = 1e-5;
  const VectorXd qp = q + h * qdot, qm = q - h * qdot;
  const ReferencePose posep = referencePose(robot, qp), posem = referencePose(robot, qm);
  double T = 0.0;
  for (const RefBody& b : referenceBodies(robot)) {
    const Vector2d v = (referencePoint(robot, qp, b.link, b.at, b.across) -
                        referencePoint(robot, qm, b.link, b.at, b.across)) /
                       (2 * h);
    const double w = (posep.phi[b.link] - posem.phi[b.link]) / (2 * h);
    T += 0.5 * b.m * v.squaredNorm() + 0.5 * b.I * w * w;
  }
  return T;
}

/// U(q) = -sum_b m_b gravity . x_b.
double referencePotential(const NumericRobot& robot, const VectorXd& q) {
  const Vector2d gravity(robot.gravity[0], robot.gravity[1]);
  double U = 0.0;
  for (const RefBody& b : referenceBodies(robot))
    U -= b.m * gravity.dot(referencePoint(robot, q, b.link, b.at, b.across));
  return U;
}

// ---- robots ----

NumericJoint revolute(double l, double m, double dc, double I) {
  NumericJoint J;
  J.type = JointType::Revolute;
  J.l = l, J.m = m, J.dc = dc, J.I = I;
  return J;
}

NumericRobot arm2R(Coordinates coordinates) {
  NumericRobot robot;
  robot.coordinates = coordinates;
  robot.joints = {revolute(0.9, 2.5, 0.4, 0.3), revolute(0.7, 1.5, 0.3, 0.12)};
  robot.gravity = {0.0, -9.81};
  return robot;
}

/// A random chain of n joints, R or P, with offsets, lateral CoM offsets and a payload.
NumericRobot randomChain(std::mt19937& rng, int n, Coordinates coordinates) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * unit(rng); };
  NumericRobot robot;
  robot.coordinates = coordinates;
  for (int i = 0; i < n; ++i) {
    NumericJoint J;
    J.type = unit(rng) < 0.35 ? JointType::Prismatic : JointType::Revolute;
    J.l = in(0.3, 1.2);
    J.offset = in(-M_PI, M_PI);
    J.m = in(0.5, 3.0);
    J.dc = in(-0.2, J.l);
    J.dcy = in(-0.3, 0.3);
    J.I = in(0.01, 0.4);
    robot.joints.push_back(J);
  }
  robot.gravity = {in(-3.0, 3.0), -9.81};
  robot.payloadM = in(0.2, 1.5);
  robot.payloadI = in(0.01, 0.1);
  return robot;
}

VectorXd randomConfiguration(std::mt19937& rng, const NumericRobot& robot) {
  std::uniform_real_distribution<double> unit(0.0, 1.0);
  VectorXd q(robot.dof());
  for (int i = 0; i < robot.dof(); ++i)
    q[i] = robot.joints[i].type == JointType::Revolute ? -M_PI + 2 * M_PI * unit(rng) : 0.2 + 0.8 * unit(rng);
  return q;
}

VectorXd randomVelocity(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> unit(-1.5, 1.5);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = unit(rng);
  return v;
}

/// Random chains of 1..6 joints in both conventions, with the configuration to test them at.
struct Sample {
  NumericRobot robot;
  VectorXd q, qdot;
};

std::vector<Sample> randomSamples() {
  std::mt19937 rng(20240611);
  std::vector<Sample> samples;
  for (int n = 1; n <= 6; ++n)
    for (Coordinates coordinates : {Coordinates::DH, Coordinates::Absolute})
      for (int repeat = 0; repeat < 3; ++repeat) {
        Sample s{randomChain(rng, n, coordinates), {}, {}};
        s.q = randomConfiguration(rng, s.robot);
        s.qdot = randomVelocity(rng, n);
        samples.push_back(s);
      }
  return samples;
}

double maxAbs(const MatrixXd& A) { return A.size() == 0 ? 0.0 : A.cwiseAbs().maxCoeff(); }

MatrixXd inertiaAt(const NumericRobot& robot, const VectorXd& q) {
  NumericWorkspace ws(robot);
  MatrixXd M;
  inertiaMatrix(robot, q, ws, M);
  return M;
}

}  // namespace

// ---- closed forms ----

TEST_CASE("the numeric inertia matrix of a 2R DH arm matches the textbook formula") {
  const NumericRobot robot = arm2R(Coordinates::DH);
  const double l1 = 0.9, m1 = 2.5, dc1 = 0.4, I1 = 0.3, m2 = 1.5, dc2 = 0.3, I2 = 0.12;
  NumericWorkspace ws(robot);
  MatrixXd M;
  for (double q2 : {0.0, 0.7, -2.1, M_PI}) {
    const VectorXd q = (VectorXd(2) << 0.4, q2).finished();
    inertiaMatrix(robot, q, ws, M);
    const double c2 = std::cos(q2);
    CHECK(M(0, 0) == Approx(I1 + I2 + m1 * dc1 * dc1 + m2 * (l1 * l1 + dc2 * dc2 + 2 * l1 * dc2 * c2)));
    CHECK(M(0, 1) == Approx(I2 + m2 * (dc2 * dc2 + l1 * dc2 * c2)));
    CHECK(M(1, 0) == Approx(I2 + m2 * (dc2 * dc2 + l1 * dc2 * c2)));
    CHECK(M(1, 1) == Approx(I2 + m2 * dc2 * dc2));
  }
}

TEST_CASE("the numeric Coriolis and gravity vectors of a 2R DH arm match the textbook formulas") {
  const NumericRobot robot = arm2R(Coordinates::DH);
  const double l1 = 0.9, m1 = 2.5, dc1 = 0.4, m2 = 1.5, dc2 = 0.3, g0 = 9.81;
  const double q1 = 0.4, q2 = -1.1, qd1 = 0.8, qd2 = -1.7;
  const VectorXd q = (VectorXd(2) << q1, q2).finished(), qdot = (VectorXd(2) << qd1, qd2).finished();
  NumericWorkspace ws(robot);
  VectorXd c, g;
  coriolisVector(robot, q, qdot, ws, c);
  gravityVector(robot, q, ws, g);
  const double h = m2 * l1 * dc2 * std::sin(q2);
  CHECK(c[0] == Approx(-h * (2 * qd1 * qd2 + qd2 * qd2)));
  CHECK(c[1] == Approx(h * qd1 * qd1));
  CHECK(g[0] == Approx((m1 * dc1 + m2 * l1) * g0 * std::cos(q1) + m2 * dc2 * g0 * std::cos(q1 + q2)));
  CHECK(g[1] == Approx(m2 * dc2 * g0 * std::cos(q1 + q2)));
}

TEST_CASE("in absolute coordinates the 2R inertia coupling is m2 l1 dc2 cos(q2 - q1)") {
  const NumericRobot robot = arm2R(Coordinates::Absolute);
  const double l1 = 0.9, m1 = 2.5, dc1 = 0.4, I1 = 0.3, m2 = 1.5, dc2 = 0.3, I2 = 0.12, g0 = 9.81;
  const double q1 = 0.4, q2 = 1.9, qd1 = 0.8, qd2 = -1.7;
  const VectorXd q = (VectorXd(2) << q1, q2).finished(), qdot = (VectorXd(2) << qd1, qd2).finished();
  NumericWorkspace ws(robot);
  MatrixXd M;
  VectorXd c, g;
  inertiaMatrix(robot, q, ws, M);
  coriolisVector(robot, q, qdot, ws, c);
  gravityVector(robot, q, ws, g);
  const double k = m2 * l1 * dc2;
  CHECK(M(0, 0) == Approx(I1 + m1 * dc1 * dc1 + m2 * l1 * l1));
  CHECK(M(0, 1) == Approx(k * std::cos(q2 - q1)));
  CHECK(M(1, 1) == Approx(I2 + m2 * dc2 * dc2));
  CHECK(c[0] == Approx(-k * std::sin(q2 - q1) * qd2 * qd2));
  CHECK(c[1] == Approx(k * std::sin(q2 - q1) * qd1 * qd1));
  CHECK(g[0] == Approx((m1 * dc1 + m2 * l1) * g0 * std::cos(q1)));
  CHECK(g[1] == Approx(m2 * dc2 * g0 * std::cos(q2)));
}

TEST_CASE("the numeric M, c and g of a polar RP arm match the textbook formulas") {
  NumericRobot robot;
  NumericJoint slide;
  slide.type = JointType::Prismatic;
  slide.m = 2.0, slide.dc = -0.25, slide.I = 0.2;
  robot.joints = {revolute(0.0, 3.0, 0.15, 0.4), slide};
  robot.gravity = {0.0, -9.81};
  const double q1 = 0.6, q2 = 0.8, qd1 = 1.3, qd2 = -0.4, g0 = 9.81, r = q2 - 0.25;
  const VectorXd q = (VectorXd(2) << q1, q2).finished(), qdot = (VectorXd(2) << qd1, qd2).finished();
  NumericWorkspace ws(robot);
  MatrixXd M;
  VectorXd c, g;
  inertiaMatrix(robot, q, ws, M);
  coriolisVector(robot, q, qdot, ws, c);
  gravityVector(robot, q, ws, g);
  CHECK(M(0, 0) == Approx(0.4 + 0.2 + 3.0 * 0.15 * 0.15 + 2.0 * r * r));
  CHECK(M(0, 1) == Approx(0.0).margin(1e-12));
  CHECK(M(1, 1) == Approx(2.0));
  CHECK(c[0] == Approx(2 * 2.0 * r * qd1 * qd2));
  CHECK(c[1] == Approx(-2.0 * r * qd1 * qd1));
  CHECK(g[0] == Approx((3.0 * 0.15 + 2.0 * r) * g0 * std::cos(q1)));
  CHECK(g[1] == Approx(2.0 * g0 * std::sin(q1)));
}

// ---- random R/P chains ----

TEST_CASE("linkPoint and linkAngles follow the joint recursion of the convention") {
  for (const Sample& s : randomSamples()) {
    const ReferencePose pose = referencePose(s.robot, s.q);
    const VectorXd phi = linkAngles(s.robot, s.q);
    for (int k = 0; k < s.robot.dof(); ++k) {
      INFO("dof " << s.robot.dof() << ", link " << k);
      CHECK(phi[k] == Approx(pose.phi[k]));
      const Vector2d x = linkPoint(s.robot, s.q, k, 0.37, -0.21);
      CHECK(maxAbs(x - referencePoint(s.robot, s.q, k, 0.37, -0.21)) < 1e-12);
    }
  }
}

TEST_CASE("pointJacobian and linkAngleJacobian are the derivatives of the point and the angle") {
  const double h = 1e-6;
  for (const Sample& s : randomSamples()) {
    const int n = s.robot.dof();
    for (int k = 0; k < n; ++k) {
      const Eigen::Matrix2Xd J = pointJacobian(s.robot, s.q, k, 0.37, -0.21);
      const Eigen::RowVectorXd Jw = linkAngleJacobian(s.robot, k);
      Eigen::Matrix2Xd Jfd(2, n);
      Eigen::RowVectorXd Jwfd(n);
      for (int j = 0; j < n; ++j) {
        VectorXd qp = s.q, qm = s.q;
        qp[j] += h, qm[j] -= h;
        Jfd.col(j) =
            (referencePoint(s.robot, qp, k, 0.37, -0.21) - referencePoint(s.robot, qm, k, 0.37, -0.21)) /
            (2 * h);
        Jwfd[j] = (referencePose(s.robot, qp).phi[k] - referencePose(s.robot, qm).phi[k]) / (2 * h);
      }
      INFO("dof " << n << ", link " << k << ", absolute " << (s.robot.coordinates == Coordinates::Absolute));
      CHECK(maxAbs(J - Jfd) < 1e-8);
      CHECK(maxAbs(Jw - Jwfd) < 1e-8);
    }
  }
}

TEST_CASE("the numeric inertia matrix of a random chain is symmetric positive definite") {
  for (const Sample& s : randomSamples()) {
    const MatrixXd M = inertiaAt(s.robot, s.q);
    CHECK(maxAbs(M - M.transpose()) == 0.0);
    CHECK(Eigen::LLT<MatrixXd>(M).info() == Eigen::Success);  // Cholesky exists iff M > 0
  }
}

TEST_CASE("the numeric inertia matrix gives the kinetic energy of the bodies, T = 1/2 qdot^T M qdot") {
  for (const Sample& s : randomSamples()) {
    const int n = s.robot.dof();
    const MatrixXd M = inertiaAt(s.robot, s.q);
    // Every entry by polarisation: 2 T(e_i) = M_ii, T(e_i + e_j) - T(e_i) - T(e_j) = M_ij.
    auto T = [&](int i, int j) {
      VectorXd qdot = VectorXd::Zero(n);
      qdot[i] += 1.0;
      if (j >= 0) qdot[j] += 1.0;
      return referenceKineticEnergy(s.robot, s.q, qdot);
    };
    MatrixXd Mref(n, n);
    for (int i = 0; i < n; ++i) Mref(i, i) = 2 * T(i, -1);
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < i; ++j) Mref(i, j) = Mref(j, i) = T(i, j) - 0.5 * (Mref(i, i) + Mref(j, j));
    INFO("dof " << n << ", absolute " << (s.robot.coordinates == Coordinates::Absolute));
    CHECK(maxAbs(M - Mref) < 1e-7 * (1 + maxAbs(M)));
    CHECK(0.5 * s.qdot.dot(M * s.qdot) == Approx(referenceKineticEnergy(s.robot, s.q, s.qdot)).epsilon(1e-8));
  }
}

TEST_CASE("the numeric Coriolis vector equals the Christoffel form of dM/dq") {
  const double h = 1e-6;
  for (const Sample& s : randomSamples()) {
    const int n = s.robot.dof();
    std::vector<MatrixXd> dM(n);  // dM[k] = dM/dq_k
    for (int k = 0; k < n; ++k) {
      VectorXd qp = s.q, qm = s.q;
      qp[k] += h, qm[k] -= h;
      dM[k] = (inertiaAt(s.robot, qp) - inertiaAt(s.robot, qm)) / (2 * h);
    }
    VectorXd cref = VectorXd::Zero(n);  // c_i = sum_jk (dM_ij/dq_k - 1/2 dM_jk/dq_i) qd_j qd_k
    for (int i = 0; i < n; ++i)
      for (int j = 0; j < n; ++j)
        for (int k = 0; k < n; ++k) cref[i] += (dM[k](i, j) - 0.5 * dM[i](j, k)) * s.qdot[j] * s.qdot[k];
    NumericWorkspace ws(s.robot);
    VectorXd c;
    coriolisVector(s.robot, s.q, s.qdot, ws, c);
    INFO("dof " << n << ", absolute " << (s.robot.coordinates == Coordinates::Absolute));
    CHECK(maxAbs(c - cref) < 1e-7 * (1 + maxAbs(cref)));
  }
}

TEST_CASE("the numeric gravity vector is the gradient of the potential energy") {
  const double h = 1e-6;
  for (const Sample& s : randomSamples()) {
    const int n = s.robot.dof();
    VectorXd gref(n);
    for (int i = 0; i < n; ++i) {
      VectorXd qp = s.q, qm = s.q;
      qp[i] += h, qm[i] -= h;
      gref[i] = (referencePotential(s.robot, qp) - referencePotential(s.robot, qm)) / (2 * h);
    }
    NumericWorkspace ws(s.robot);
    VectorXd g;
    gravityVector(s.robot, s.q, ws, g);
    INFO("dof " << n << ", absolute " << (s.robot.coordinates == Coordinates::Absolute));
    CHECK(maxAbs(g - gref) < 1e-7 * (1 + maxAbs(gref)));
  }
}

TEST_CASE("free motion under forwardDynamics conserves the energy") {
  // RK4 on x = (q, qdot), tau = 0: T stays constant without gravity, T + U with it.
  for (bool withGravity : {false, true}) {
    for (const Sample& sample : randomSamples()) {
      NumericRobot robot = sample.robot;
      if (!withGravity) robot.gravity = {0.0, 0.0};
      const int n = robot.dof();
      NumericWorkspace ws(robot);
      const VectorXd tau = VectorXd::Zero(n);
      auto rate = [&](const VectorXd& q, const VectorXd& qdot, VectorXd& qddot) {
        forwardDynamics(robot, q, qdot, tau, ws, qddot);
      };
      auto energy = [&](const VectorXd& q, const VectorXd& qdot) {
        return 0.5 * qdot.dot(inertiaAt(robot, q) * qdot) + referencePotential(robot, q);
      };
      VectorXd q = sample.q, qdot = sample.qdot, a1, a2, a3, a4;
      const double E0 = energy(q, qdot), T0 = 0.5 * qdot.dot(inertiaAt(robot, q) * qdot);
      VectorXd c0;
      coriolisVector(robot, q, qdot, ws, c0);
      const double dt = 1e-3;
      for (int step = 0; step < 300; ++step) {
        rate(q, qdot, a1);
        const VectorXd v2 = qdot + 0.5 * dt * a1;
        rate(q + 0.5 * dt * qdot, v2, a2);
        const VectorXd v3 = qdot + 0.5 * dt * a2;
        rate(q + 0.5 * dt * v2, v3, a3);
        const VectorXd v4 = qdot + dt * a3;
        rate(q + dt * v3, v4, a4);
        q += dt / 6 * (qdot + 2 * v2 + 2 * v3 + v4);
        qdot += dt / 6 * (a1 + 2 * a2 + 2 * a3 + a4);
      }
      INFO("dof " << n << ", absolute " << (robot.coordinates == Coordinates::Absolute) << ", gravity "
                  << withGravity);
      const double T1 = 0.5 * qdot.dot(inertiaAt(robot, q) * qdot);
      CHECK(std::abs(energy(q, qdot) - E0) < 1e-6 * std::max(T0, T1));
      // where c or g act, the velocity changed, so a wrong c or g could not pass unnoticed
      if (withGravity || c0.norm() > 1e-2) CHECK((qdot - sample.qdot).norm() > 1e-3);
    }
  }
}

TEST_CASE("forwardDynamics inverts M qddot + c + g = tau") {
  std::mt19937 rng(7);
  for (const Sample& s : randomSamples()) {
    const int n = s.robot.dof();
    const VectorXd tau = randomVelocity(rng, n);
    NumericWorkspace ws(s.robot);
    VectorXd qddot, c, g;
    MatrixXd M;
    forwardDynamics(s.robot, s.q, s.qdot, tau, ws, qddot);
    inertiaMatrix(s.robot, s.q, ws, M);
    coriolisVector(s.robot, s.q, s.qdot, ws, c);
    gravityVector(s.robot, s.q, ws, g);
    CHECK(maxAbs(M * qddot + c + g - tau) < 1e-9 * (1 + tau.norm() + g.norm()));
  }
}

TEST_CASE("the numeric dynamics reject vectors and workspaces of the wrong size") {
  const NumericRobot robot = arm2R(Coordinates::DH);
  NumericRobot bigger = robot;
  bigger.joints.push_back(revolute(0.5, 1.0, 0.2, 0.1));
  NumericWorkspace ws(robot), wrongWs(bigger);
  const VectorXd q2 = VectorXd::Zero(2), q3 = VectorXd::Zero(3);
  MatrixXd M;
  VectorXd v;
  CHECK_THROWS_AS(inertiaMatrix(robot, q3, ws, M), std::invalid_argument);
  CHECK_THROWS_AS(inertiaMatrix(robot, q2, wrongWs, M), std::invalid_argument);
  CHECK_THROWS_AS(coriolisVector(robot, q2, q3, ws, v), std::invalid_argument);
  CHECK_THROWS_AS(coriolisVector(robot, q3, q2, ws, v), std::invalid_argument);
  CHECK_THROWS_AS(gravityVector(robot, q3, ws, v), std::invalid_argument);
  CHECK_THROWS_AS(forwardDynamics(robot, q2, q2, q3, ws, v), std::invalid_argument);
  CHECK_THROWS_AS(forwardDynamics(robot, q2, q3, q2, ws, v), std::invalid_argument);
  CHECK_THROWS_AS(linkPoint(robot, q3, 0, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(linkPoint(robot, q2, 2, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(pointJacobian(robot, q2, -1, 0.1), std::invalid_argument);
  CHECK_THROWS_AS(linkAngles(robot, q3), std::invalid_argument);
  CHECK_THROWS_AS(linkAngleJacobian(robot, 5), std::invalid_argument);
  CHECK_NOTHROW(forwardDynamics(robot, q2, q2, q2, ws, v));
}

TEST_CASE("forwardDynamics refuses a chain whose inertia matrix is singular") {
  NumericRobot robot = arm2R(Coordinates::DH);
  robot.joints[1].m = 0.0, robot.joints[1].I = 0.0;  // a massless last link: M is singular
  NumericWorkspace ws(robot);
  const VectorXd zero = VectorXd::Zero(2);
  VectorXd qddot;
  CHECK_THROWS_AS(forwardDynamics(robot, zero, zero, zero, ws, qddot), std::domain_error);
}
