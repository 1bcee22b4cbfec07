// The case as the constrained kind models it: link points of the robot (planar or DH), the dynamics, h(q), the
// default completion and its rows' meaning, the tracked coordinate.
#include "robosolve/problems/constrained/parts.hpp"

#include <algorithm>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/model/dynamics.hpp"

namespace robosolve::constrained {

using core::jacobian;
using core::rowMatrix;

using core::TrigMatrix;
using core::TrigPoly;

namespace {

model::PlanarVector planarPoint(const model::Robot& robot, int link, const LinkPointSpec& at) {
  return at.along ? model::linkPoint(robot, link, *at.along) : model::linkTip(robot, link);
}

// The point's coordinates in the base frame: (x, y) on a planar chain, (x, y, z) on a DH table.
std::vector<TrigPoly> pointCoordinates(const ConstrainedCase& c, int link, const LinkPointSpec& at) {
  if (c.dh) {
    const auto p = model::framePoint(*c.dhKin, link + 1, at.inFrame.value_or(model::Vector3{0, 0, 0}));
    return {p[0], p[1], p[2]};
  }
  const auto xy = model::components(planarPoint(*c.robot, link, at), model::linkAngles(*c.robot));
  return {xy[0], xy[1]};
}

// Its Jacobian (2 x n or 3 x n): the planar chain's in phasor form, the DH table's geometric Jv.
TrigMatrix pointJacobian(const ConstrainedCase& c, int link, const LinkPointSpec& at) {
  if (c.dh)
    return model::pointJacobian(*c.dhKin, link + 1, at.inFrame.value_or(model::Vector3{0, 0, 0})).Jv;
  return model::pointJacobian(planarPoint(*c.robot, link, at), model::linkAngles(*c.robot));
}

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

}  // namespace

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

bool hasGeometry(const ConstrainedCase& c) { return c.robot || c.dh; }

// The dynamics: M, c (Christoffel), g from the model, or derived from the robot.
model::DynamicTerms dynamicsOf(const ConstrainedCase& c, TrigMatrix& M) {
  if (!c.given) {
    model::DynamicModel m = c.dh ? model::DynamicModel::fromDH(*c.dh, *c.dhKin)
                                 : model::DynamicModel::fromRobot(*c.robot);
    M = std::move(m.M);
    return std::move(m.terms);
  }
  M = c.given->M;
  model::DynamicTerms d = model::DynamicModel::fromGiven(M, c.prismatic, c.given->g).terms;
  if (!c.given->g && ((c.dh && c.dh->gravity) || (c.robot && c.robot->gravity))) {
    model::GravityTerms t = c.dh ? model::GravityTerms::fromDH(*c.dh, *c.dhKin) : model::GravityTerms::fromRobot(*c.robot);
    d.U = std::move(t.U);
    d.g = std::move(t.g);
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
  if (t.alongV) {  // s' = v = D qdot: J_s = D (s itself, a function of q, is not needed by the law)
    out.Jy = *c.D;
    out.Jydot = timeDerivative(out.Jy, c.prismatic);
    out.name = "s";
    out.description = "the coordinate s whose rate is v = D qdot";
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

}  // namespace robosolve::constrained
