#include "robosolve/model/dh_chain.hpp"

#include <tuple>

namespace robosolve::model {
namespace {

TrigPoly constant(int n, const ex& c) { return TrigPoly::constant(n, c); }

// (cos x, sin x) of a constant angle: exact where GiNaC has an exact value (pi/3, pi/2, symbols), else a
// floating-point number (cos(1327/1000) kept exact makes every product a new constant: a numeric 3R with such
// twists passed the term budget)
std::pair<ex, ex> phase(const ex& angle, bool exact) {
  auto [c, s] = core::constantPhase(angle);
  if (exact) return {c, s};
  const auto approximate = [](const ex& e) {
    const bool inexact = core::freeSymbols(e).empty() && !GiNaC::is_a<GiNaC::numeric>(e) &&
                         (e.has(GiNaC::cos(GiNaC::wild())) || e.has(GiNaC::sin(GiNaC::wild())));
    return inexact ? e.evalf() : e;
  };
  return {approximate(c), approximate(s)};
}

// cos(q_i + offset), sin(q_i + offset) = cos o cos q_i - sin o sin q_i, cos o sin q_i + sin o cos q_i
std::pair<TrigPoly, TrigPoly> jointWaves(int n, int i, const ex& offset, bool exact) {
  core::AngleCoeffs axis(n, 0);
  axis[i] = 1;
  auto [co, so] = phase(offset, exact);
  const TrigPoly c = TrigPoly::wave(axis, core::Wave::Cos, 1), s = TrigPoly::wave(axis, core::Wave::Sin, 1);
  return {c.scaled(co) - s.scaled(so), s.scaled(co) + c.scaled(so)};
}

// cos^2 + sin^2 = 1 of the constant angles (twists, offsets) after every product: zero stays structural
void tidy(TrigMatrix& X) {
  for (auto& e : X.data) e = e.withConstantPhasesReduced();
}
void tidy(TrigVector3& v) {
  for (auto& e : v) e = e.withConstantPhasesReduced();
}

TrigVector3 zero3(int n) { return {TrigPoly(n), TrigPoly(n), TrigPoly(n)}; }

TrigVector3 cross(const TrigVector3& a, const TrigVector3& b) {
  return {a[1] * b[2] - a[2] * b[1], a[2] * b[0] - a[0] * b[2], a[0] * b[1] - a[1] * b[0]};
}

TrigVector3 cross(const TrigVector3& a, const Vector3& b) {
  return {a[1].scaled(b[2]) - a[2].scaled(b[1]), a[2].scaled(b[0]) - a[0].scaled(b[2]),
          a[0].scaled(b[1]) - a[1].scaled(b[0])};
}

TrigVector3 add(const TrigVector3& a, const TrigVector3& b) { return {a[0] + b[0], a[1] + b[1], a[2] + b[2]}; }

/// R^T x for a 3 x 3 block R.
TrigVector3 transposeTimes(const TrigMatrix& R, const TrigVector3& x) {
  TrigVector3 out = zero3(R.data[0].angles());
  for (int r = 0; r < 3; ++r) {
    TrigPoly::Builder b(R.data[0].angles());
    for (int k = 0; k < 3; ++k)
      if (!R(k, r).isZero() && !x[k].isZero()) b.add(R(k, r) * x[k]);
    out[r] = b.build();
  }
  return out;
}

TrigPoly dot(const TrigVector3& a, const TrigVector3& b) {
  TrigPoly::Builder s(a[0].angles());
  for (int k = 0; k < 3; ++k)
    if (!a[k].isZero() && !b[k].isZero()) s.add(a[k] * b[k]);
  return s.build();
}

/// x^T I x with a constant symmetric I.
TrigPoly quadratic(const TrigVector3& x, const Matrix3& I) {
  TrigPoly::Builder s(x[0].angles());
  for (int r = 0; r < 3; ++r)
    for (int c = r; c < 3; ++c) {
      if (I[r][c].is_zero() || x[r].isZero() || x[c].isZero()) continue;
      s.add(x[r] * x[c], r == c ? I[r][c] : 2 * I[r][c]);
    }
  return s.build();
}

TrigVector3 column(const TrigMatrix& T, int c) { return {T(0, c), T(1, c), T(2, c)}; }

bool isZero(const Matrix3& I) {
  for (const auto& row : I)
    for (const auto& e : row)
      if (!e.is_zero()) return false;
  return true;
}

}  // namespace

std::vector<bool> DHRobot::prismatic() const {
  std::vector<bool> p;
  for (const auto& r : rows) p.push_back(r.type == JointType::Prismatic);
  return p;
}

TrigMatrix dhTransform(const DHRobot& robot, int i) {
  const int n = robot.dof();
  const DHRow& row = robot.rows[i];
  TrigPoly cth(n), sth(n), d(n);
  if (row.type == JointType::Revolute) {
    std::tie(cth, sth) = jointWaves(n, i, row.theta, robot.exactConstants);
    d = constant(n, row.d);
  } else {
    auto [c, s] = phase(row.theta, robot.exactConstants);
    cth = constant(n, c);
    sth = constant(n, s);
    d = constant(n, core::q(i) + row.d);
  }
  auto [cal, sal] = phase(row.alpha, robot.exactConstants);
  TrigMatrix A(4, 4, n);
  A(0, 0) = cth;
  A(0, 1) = sth.scaled(-cal);
  A(0, 2) = sth.scaled(sal);
  A(0, 3) = cth.scaled(row.a);
  A(1, 0) = sth;
  A(1, 1) = cth.scaled(cal);
  A(1, 2) = cth.scaled(-sal);
  A(1, 3) = sth.scaled(row.a);
  A(2, 1) = constant(n, sal);
  A(2, 2) = constant(n, cal);
  A(2, 3) = d;
  A(3, 3) = constant(n, 1);
  return A;
}

DHKinematics dhKinematics(const DHRobot& robot) {
  const int n = robot.dof();
  DHKinematics kin;
  kin.prismatic = robot.prismatic();
  TrigMatrix I(4, 4, n);
  for (int k = 0; k < 4; ++k) I(k, k) = constant(n, 1);
  kin.T0.push_back(I);
  for (int i = 0; i < n; ++i) {
    kin.A.push_back(dhTransform(robot, i));
    kin.T0.push_back(core::multiply(kin.T0.back(), kin.A.back()));
    tidy(kin.T0.back());
  }
  return kin;
}

TrigMatrix rotationOf(const TrigMatrix& T) {
  TrigMatrix R(3, 3, T.data[0].angles());
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) R(r, c) = T(r, c);
  return R;
}

TrigVector3 framePoint(const DHKinematics& kin, int k, const Vector3& at) {
  const TrigMatrix& T = kin.T0[k];
  TrigVector3 p = zero3(T.data[0].angles());
  for (int r = 0; r < 3; ++r) {
    TrigPoly::Builder b(T.data[0].angles());
    for (int c = 0; c < 3; ++c)
      if (!at[c].is_zero()) b.add(T(r, c), at[c]);
    b.add(T(r, 3));
    p[r] = b.build();
  }
  return p;
}

PointJacobian pointJacobian(const DHKinematics& kin, int k, const Vector3& at) {
  const int n = kin.dof();
  const TrigVector3 p = framePoint(kin, k, at);
  PointJacobian J{TrigMatrix(3, n, n), TrigMatrix(3, n, n)};
  for (int j = 0; j < k; ++j) {  // column j (0-based) moves about / along z_{j} of frame j
    const TrigVector3 z = column(kin.T0[j], 2);
    TrigVector3 v = z;
    if (!kin.prismatic[j]) {
      const TrigVector3 pj = column(kin.T0[j], 3);
      v = cross(z, TrigVector3{p[0] - pj[0], p[1] - pj[1], p[2] - pj[2]});
      for (int r = 0; r < 3; ++r) J.Jw(r, j) = z[r];
    }
    tidy(v);
    for (int r = 0; r < 3; ++r) J.Jv(r, j) = v[r];
  }
  return J;
}

std::vector<MovingFrame> movingFrames(const DHRobot& robot, const DHKinematics& kin) {
  const int n = robot.dof();
  std::vector<MovingFrame> out;
  TrigVector3 w = zero3(n), v = zero3(n);
  for (int i = 0; i < n; ++i) {
    const DHRow& row = robot.rows[i];
    const TrigMatrix R = rotationOf(kin.A[i]);
    const bool P = row.type == JointType::Prismatic;
    TrigVector3 wIn = w, vIn = v;
    (P ? vIn : wIn)[2] += TrigPoly::rate(n, i);
    w = transposeTimes(R, wIn);
    // r_i = (a_i, d_i sin alpha_i, d_i cos alpha_i), d_i = q_i + d_i0 for a prismatic joint
    auto [cal, sal] = phase(row.alpha, robot.exactConstants);
    const ex di = P ? ex(core::q(i) + row.d) : row.d;
    const TrigVector3 r{constant(n, row.a), constant(n, di * sal), constant(n, di * cal)};
    v = add(transposeTimes(R, vIn), cross(w, r));
    tidy(w);
    tidy(v);
    TrigVector3 vc = add(v, cross(w, row.com));
    tidy(vc);
    out.push_back({w, v, vc});
  }
  return out;
}

std::vector<TrigPoly> linkKineticEnergies(const DHRobot& robot, const std::vector<MovingFrame>& frames) {
  std::vector<TrigPoly> T;
  for (size_t i = 0; i < frames.size(); ++i) {
    const int n = robot.dof();
    TrigPoly::Builder b(n);
    b.add(dot(frames[i].vc, frames[i].vc), robot.rows[i].m.value() / 2);
    b.add(quadratic(frames[i].omega, robot.rows[i].inertia), GiNaC::numeric(1, 2));
    T.push_back(b.build().withConstantPhasesReduced());
  }
  return T;
}

std::vector<TrigMatrix> linkInertiaMatrices(const DHRobot& robot, const DHKinematics& kin) {
  const int n = robot.dof();
  std::vector<TrigMatrix> out;
  for (int i = 0; i < n; ++i) {
    const DHRow& row = robot.rows[i];
    const PointJacobian J = pointJacobian(kin, i + 1, row.com);
    // the angular part in frame i: Jw^T 0R_i Ic 0R_i^T Jw = (0R_i^T Jw)^T Ic (0R_i^T Jw)
    TrigMatrix Wi(3, n, n);
    if (!isZero(row.inertia)) {
      Wi = core::multiply(core::transpose(rotationOf(kin.T0[i + 1])), J.Jw);
      tidy(Wi);
    }
    TrigMatrix Mi(n, n, n);
    for (int a = 0; a < n; ++a)
      for (int b = a; b < n; ++b) {
        TrigPoly::Builder acc(n);
        if (!row.m->is_zero()) acc.add(dot(column(J.Jv, a), column(J.Jv, b)), *row.m);
        if (!isZero(row.inertia))
          for (int r = 0; r < 3; ++r)
            for (int c = 0; c < 3; ++c)
              if (!row.inertia[r][c].is_zero() && !Wi(r, a).isZero() && !Wi(c, b).isZero())
                acc.add(Wi(r, a) * Wi(c, b), row.inertia[r][c]);
        Mi(a, b) = acc.build().withConstantPhasesReduced();
        if (a != b) Mi(b, a) = Mi(a, b);
      }
    out.push_back(std::move(Mi));
  }
  return out;
}

std::vector<TrigPoly> linkPotentialEnergies(const DHRobot& robot, const DHKinematics& kin) {
  const int n = robot.dof();
  const Vector3& g = robot.gravity.value();
  std::vector<TrigPoly> out;
  for (int i = 0; i < n; ++i) {
    TrigPoly::Builder U(n);
    const TrigVector3 p = framePoint(kin, i + 1, robot.rows[i].com);
    for (int r = 0; r < 3; ++r)
      if (!g[r].is_zero()) U.add(p[r], -robot.rows[i].m.value() * g[r]);
    out.push_back(U.build().withConstantPhasesReduced());
  }
  return out;
}

TrigPoly potentialEnergy(const DHRobot& robot, const DHKinematics& kin) {
  TrigPoly::Builder U(robot.dof());
  for (const auto& Ui : linkPotentialEnergies(robot, kin)) U.add(Ui);
  return U.build();
}

std::vector<RobotParameter> robotParameters(const DHRobot& robot) {
  std::vector<RobotParameter> out;
  for (std::size_t i = 0; i < robot.rows.size(); ++i) {
    const DHRow& r = robot.rows[i];
    const std::string p = "dh[" + std::to_string(i) + "].";
    for (const auto& [key, e] : {std::pair<const char*, ex>{"a", r.a}, {"alpha", r.alpha}, {"d", r.d}, {"theta", r.theta},
                                 {"m", r.m.value_or(0)}})
      out.push_back({p + key, e});
    for (int k = 0; k < 3; ++k) out.push_back({p + "com[" + std::to_string(k) + "]", r.com[k]});
    for (const auto& line : r.inertia)
      for (const ex& e : line) out.push_back({p + "inertia", e});
  }
  if (robot.gravity)
    for (int k = 0; k < 3; ++k) out.push_back({"gravity[" + std::to_string(k) + "]", (*robot.gravity)[k]});
  return out;
}

}  // namespace robosolve::model
