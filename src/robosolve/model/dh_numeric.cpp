#include "robosolve/model/dh_numeric.hpp"

#include <cmath>
#include <stdexcept>

#include <Eigen/Geometry>

namespace robosolve::model {
namespace {

void checkSize(const NumericDHRobot& robot, const Eigen::VectorXd& v, const char* what) {
  if (v.size() != robot.dof()) throw std::invalid_argument(std::string("DH inverse dynamics: ") + what + " has the wrong size");
}

}  // namespace

void DHWorkspace::resize(int n) {
  for (auto* v : {&z, &step, &rc, &w, &wd, &ac}) v->assign(static_cast<size_t>(n), Eigen::Vector3d::Zero());
  I0.assign(static_cast<size_t>(n), Eigen::Matrix3d::Zero());
  rest = unit = column = Eigen::VectorXd::Zero(n);
}

void frames(const NumericDHRobot& robot, const Eigen::VectorXd& q, DHWorkspace& ws) {
  checkSize(robot, q, "q");
  const int n = robot.dof();
  if (static_cast<int>(ws.z.size()) != n) ws.resize(n);
  Eigen::Matrix3d R = Eigen::Matrix3d::Identity();
  for (int i = 0; i < n; ++i) {
    const NumericDHRow& r = robot.rows[static_cast<size_t>(i)];
    const bool P = r.type == JointType::Prismatic;
    const double th = P ? r.theta : r.theta + q[i], d = P ? r.d + q[i] : r.d;
    const double ct = std::cos(th), st = std::sin(th), ca = std::cos(r.alpha), sa = std::sin(r.alpha);
    Eigen::Matrix3d Ri;
    Ri << ct, -st * ca, st * sa, st, ct * ca, -ct * sa, 0, sa, ca;
    ws.z[i] = R.col(2);
    ws.step[i] = R * Eigen::Vector3d(r.a * ct, r.a * st, d);  // p_i - p_{i-1} in the base frame
    R = R * Ri;
    ws.rc[i] = R * r.com;  // pc_i - p_i
    ws.I0[i] = R * r.inertia * R.transpose();
  }
}

void recursion(const NumericDHRobot& robot, const DHWorkspace& fr, const Eigen::VectorXd& qd, const Eigen::VectorXd& qdd,
               const Eigen::Vector3d& a0, DHWorkspace& ws, Eigen::VectorXd& tau) {
  const int n = robot.dof();
  Eigen::Vector3d wi = Eigen::Vector3d::Zero(), wdi = Eigen::Vector3d::Zero(), ai = a0;
  for (int i = 0; i < n; ++i) {
    const bool P = robot.rows[static_cast<size_t>(i)].type == JointType::Prismatic;
    const Eigen::Vector3d& z = fr.z[i];
    const Eigen::Vector3d& r = fr.step[i];
    if (P) {
      ai = ai + wdi.cross(r) + wi.cross(wi.cross(r)) + 2 * qd[i] * wi.cross(z) + qdd[i] * z;
    } else {
      const Eigen::Vector3d wPrev = wi;
      wi = wi + qd[i] * z;
      wdi = wdi + qdd[i] * z + qd[i] * wPrev.cross(z);
      ai = ai + wdi.cross(r) + wi.cross(wi.cross(r));
    }
    ws.w[i] = wi;
    ws.wd[i] = wdi;
    ws.ac[i] = ai + wdi.cross(fr.rc[i]) + wi.cross(wi.cross(fr.rc[i]));
  }
  if (tau.size() != n) tau.resize(n);
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), mu = Eigen::Vector3d::Zero();  // of link i+1 on link i, about p_i
  for (int i = n - 1; i >= 0; --i) {
    const NumericDHRow& row = robot.rows[static_cast<size_t>(i)];
    const Eigen::Vector3d mac = row.m * ws.ac[i];
    // about p_{i-1}: the force from link i+1 acts at p_i, the inertial force at pc_i = p_i + rc_i
    mu = mu + fr.step[i].cross(f) + (fr.step[i] + fr.rc[i]).cross(mac) + fr.I0[i] * ws.wd[i] + ws.w[i].cross(fr.I0[i] * ws.w[i]);
    f = f + mac;
    tau[i] = row.type == JointType::Prismatic ? fr.z[i].dot(f) : fr.z[i].dot(mu);
  }
}

// Column j of M is Newton-Euler at qd = 0, qdd = e_j, without gravity: no angular velocity anywhere, links below
// j at rest, and by symmetry only the rows i >= j are needed (the links from j outwards):
//   R joint j: wd = z_j, a_i = a_{i-1} + z_j x r_i;   P joint j: wd = 0, a_i = z_j   (i >= j, a_{j-1} = 0)
void inertiaMatrix(const NumericDHRobot& robot, const Eigen::VectorXd& q, DHWorkspace& ws, Eigen::MatrixXd& M) {
  const int n = robot.dof();
  frames(robot, q, ws);
  if (M.rows() != n || M.cols() != n) M.resize(n, n);
  for (int j = 0; j < n; ++j) {
    const bool P = robot.rows[static_cast<size_t>(j)].type == JointType::Prismatic;
    const Eigen::Vector3d wd = P ? Eigen::Vector3d::Zero() : ws.z[j];
    Eigen::Vector3d a = Eigen::Vector3d::Zero();
    for (int i = j; i < n; ++i) {
      a = P ? ws.z[j] : Eigen::Vector3d(a + wd.cross(ws.step[i]));
      ws.ac[i] = a + wd.cross(ws.rc[i]);
    }
    Eigen::Vector3d f = Eigen::Vector3d::Zero(), mu = Eigen::Vector3d::Zero();
    for (int i = n - 1; i >= j; --i) {
      const NumericDHRow& row = robot.rows[static_cast<size_t>(i)];
      const Eigen::Vector3d mac = row.m * ws.ac[i];
      mu += ws.step[i].cross(f) + (ws.step[i] + ws.rc[i]).cross(mac) + ws.I0[i] * wd;
      f += mac;
      M(i, j) = M(j, i) = row.type == JointType::Prismatic ? ws.z[i].dot(f) : ws.z[i].dot(mu);
    }
  }
}

Eigen::VectorXd inverseDynamics(const NumericDHRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                const Eigen::VectorXd& qdd, bool withGravity) {
  checkSize(robot, qd, "qdot");
  checkSize(robot, qdd, "qddot");
  DHWorkspace ws(robot.dof());
  frames(robot, q, ws);
  Eigen::VectorXd tau;
  recursion(robot, ws, qd, qdd, withGravity ? Eigen::Vector3d(-robot.gravity) : Eigen::Vector3d::Zero(), ws, tau);
  return tau;
}

Eigen::MatrixXd inertiaMatrix(const NumericDHRobot& robot, const Eigen::VectorXd& q) {
  DHWorkspace ws(robot.dof());
  Eigen::MatrixXd M;
  inertiaMatrix(robot, q, ws, M);
  return M;
}

Eigen::VectorXd coriolisVector(const NumericDHRobot& robot, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  return inverseDynamics(robot, q, qd, Eigen::VectorXd::Zero(robot.dof()), false);
}

Eigen::VectorXd gravityVector(const NumericDHRobot& robot, const Eigen::VectorXd& q) {
  const Eigen::VectorXd zero = Eigen::VectorXd::Zero(robot.dof());
  return inverseDynamics(robot, q, zero, zero, true);
}

}  // namespace robosolve::model
