#pragma once
// `kinematics`: the direct kinematics of a DH robot (docs/spatial.md): every i-1 A i and 0T_i, the end
// effector's p, R and 6 x n geometric Jacobian, link points with their Jacobians, the calibration matrix
// Phi = dp/d(DH parameters) and the rank of J at q.
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::kinematics {

/// A named point fixed to link k (k = 0: the base frame), at `at` in frame k.
struct LinkPoint {
  std::string name;
  int link = 0;
  model::Vector3 at{0, 0, 0};
};

/// A DH parameter of the table: a<i>, alpha<i>, d<i>, theta<i> (row 0-based here).
struct DHParameter {
  std::string name;  // as written, "alpha2"
  enum Which { A, Alpha, D, Theta } which = A;
  int row = 0;
};

struct KinematicsCase {
  io::CaseCommon common;
  model::DHRobot robot;
  std::vector<LinkPoint> points;
  std::vector<DHParameter> calibration;
};

struct KinematicsOptions {
  bool steps = false;
};

const io::Table& caseTable();
KinematicsCase readKinematicsCase(const io::Node& root);
problems::Solution solveKinematics(const KinematicsCase& c, const KinematicsOptions& opt);

/// Column of Phi for one parameter: d p / d(parameter) of the end effector at the table's values,
/// p = [0A1 ... (d i-1Ai / d par) ... n-1An (0, 0, 0, 1)]_{1:3}.
std::array<core::TrigPoly, 3> calibrationColumn(const model::DHRobot& robot, const model::DHKinematics& kin,
                                                const DHParameter& par);

problems::Kind& kind();

}  // namespace robosolve::kinematics
