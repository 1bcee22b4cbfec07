#include "robosolve/model/kinematics.hpp"

#include "robosolve/core/budget.hpp"

namespace robosolve::model {

ex LinkAngle::expression() const {
  ex phi = offset;
  for (size_t j = 0; j < coeffs.size(); ++j) phi += coeffs[j] * core::q(static_cast<int>(j));
  return phi;
}
namespace {

ex jointTravel(const Robot& robot, int k) {
  return robot.joints[k].type == JointType::Prismatic ? ex(core::q(k)) : ex(0);
}

}  // namespace

std::vector<LinkAngle> linkAngles(const Robot& robot) {
  const int n = robot.dof();
  std::vector<LinkAngle> out(n);
  LinkAngle prev{core::AngleCoeffs(n, 0), 0};
  for (int i = 0; i < n; ++i) {
    const Joint& j = robot.joints[i];
    LinkAngle a = prev;
    if (j.type == JointType::Revolute && robot.coordinates == Coordinates::Absolute) {
      a = LinkAngle{core::AngleCoeffs(n, 0), 0};
      a.coeffs[i] = 1;
    } else if (j.type == JointType::Revolute) {
      a.coeffs[i] += 1;
    }
    a.offset = (a.offset + j.offset).expand();
    out[i] = a;
    prev = a;
  }
  return out;
}

PlanarVector linkPoint(const Robot& robot, int k, const ex& at) {
  PlanarVector p;
  for (int i = 0; i < k; ++i) p.terms.push_back({i, (jointTravel(robot, i) + robot.joints[i].l).expand(), 0});
  p.terms.push_back({k, (jointTravel(robot, k) + at).expand(), 0});
  return p;
}

PlanarVector linkTip(const Robot& robot, int k) { return linkPoint(robot, k, robot.joints[k].l); }

PlanarVector comPosition(const Robot& robot, int k) {
  PlanarVector p = linkPoint(robot, k, robot.joints[k].dc);
  p.terms.back().normal = robot.joints[k].dcy;
  return p;
}

PlanarVector partial(const PlanarVector& p, const std::vector<LinkAngle>& angles, int j) {
  PlanarVector out;
  const core::symbol& qj = core::q(j);
  for (const Phasor& t : p.terms) {
    int kj = angles[t.link].coeffs[j];
    // d/dq_j (a u + b n) = (da - b k_j) u + (db + a k_j) n
    ex along = t.along.diff(qj), normal = t.normal.diff(qj);
    if (kj != 0) {
      along = along - kj * t.normal;
      normal = normal + kj * t.along;
    }
    along = along.expand();
    normal = normal.expand();
    if (!along.is_zero() || !normal.is_zero()) out.terms.push_back({t.link, along, normal});
  }
  return out;
}

std::vector<PlanarVector> jacobianColumns(const PlanarVector& p, const std::vector<LinkAngle>& angles) {
  std::vector<PlanarVector> cols;
  const int n = static_cast<int>(angles.size());
  cols.reserve(n);
  for (int j = 0; j < n; ++j) cols.push_back(partial(p, angles, j));
  return cols;
}

std::array<TrigPoly, 2> components(const PlanarVector& p, const std::vector<LinkAngle>& angles) {
  const int n = static_cast<int>(angles.size());
  TrigPoly::Builder x(n), y(n);
  for (const Phasor& t : p.terms) {
    const LinkAngle& a = angles[t.link];
    // a u(phi) + b n(phi) = (a cos phi - b sin phi, a sin phi + b cos phi)
    auto add = [&](TrigPoly::Builder& b, core::Wave w, const ex& c) {
      if (c.is_zero()) return;
      b.add(TrigPoly::shiftedWave(a.coeffs, a.offset, w, c));
    };
    add(x, core::Wave::Cos, t.along);
    add(x, core::Wave::Sin, -t.normal);
    add(y, core::Wave::Sin, t.along);
    add(y, core::Wave::Cos, t.normal);
  }
  return {x.build(), y.build()};
}

TrigPoly dot(const PlanarVector& a, const PlanarVector& b, const std::vector<LinkAngle>& angles) {
  const int n = static_cast<int>(angles.size());
  TrigPoly::Builder out(n);
  for (const Phasor& s : a.terms) {
    for (const Phasor& t : b.terms) {
      core::TermBudget::charge(2 * (core::estimatedTerms(s.along) + core::estimatedTerms(s.normal)) *
                               (core::estimatedTerms(t.along) + core::estimatedTerms(t.normal)));  // before expanding
      ex cc = (s.along * t.along + s.normal * t.normal).expand();
      ex ss = (s.along * t.normal - s.normal * t.along).expand();
      if (cc.is_zero() && ss.is_zero()) continue;
      const LinkAngle &pa = angles[s.link], &pb = angles[t.link];
      core::AngleCoeffs d(n);
      for (int i = 0; i < n; ++i) d[i] = pa.coeffs[i] - pb.coeffs[i];
      ex off = (pa.offset - pb.offset).expand();
      if (off.is_zero()) {
        out.addWave(d, core::Wave::Cos, cc);
        out.addWave(d, core::Wave::Sin, ss);
      } else {
        if (!cc.is_zero()) out.add(TrigPoly::shiftedWave(d, off, core::Wave::Cos, cc));
        if (!ss.is_zero()) out.add(TrigPoly::shiftedWave(d, off, core::Wave::Sin, ss));
      }
    }
  }
  return out.build();
}

core::TrigMatrix pointJacobian(const PlanarVector& p, const std::vector<LinkAngle>& angles) {
  const int n = static_cast<int>(angles.size());
  core::TrigMatrix J(2, n, n);
  for (int j = 0; j < n; ++j) {
    auto xy = components(partial(p, angles, j), angles);
    J(0, j) = xy[0];
    J(1, j) = xy[1];
  }
  return J;
}

}  // namespace robosolve::model
