#include "robosolve/model/dynamics.hpp"

#include <stdexcept>

namespace robosolve::model {

using core::TrigPoly;

std::vector<TrigMatrix> linkInertiaMatrices(const Robot& robot) {
  const int n = robot.dof();
  const auto angles = linkAngles(robot);
  std::vector<TrigMatrix> out;
  out.reserve(n);
  // m Jc^T Jc + I Jw^T Jw for one body attached to link k.
  auto addBody = [&](TrigMatrix& Mi, const PlanarVector& p, const ex& m, const ex& I, int k) {
    std::vector<PlanarVector> cols = jacobianColumns(p, angles);
    const auto& w = angles[k].coeffs;
    for (int a = 0; a < n; ++a) {
      for (int b = a; b < n; ++b) {
        TrigPoly::Builder acc(n);
        if (!m.is_zero() && !cols[a].terms.empty() && !cols[b].terms.empty())
          acc.add(dot(cols[a], cols[b], angles), m);
        if (!I.is_zero() && w[a] * w[b] != 0) acc.add(TrigPoly::constant(n, I * (w[a] * w[b])));
        acc.add(Mi(a, b));
        Mi(a, b) = acc.build();
        if (a != b) Mi(b, a) = Mi(a, b);
      }
    }
  };
  for (int k = 0; k < n; ++k) {
    const Joint& j = robot.joints[k];
    TrigMatrix Mi(n, n, n);
    addBody(Mi, comPosition(robot, k), j.m.value(), j.I, k);
    if (k == n - 1 && robot.payload) addBody(Mi, linkTip(robot, k), robot.payload->m, robot.payload->I, k);
    out.push_back(std::move(Mi));
  }
  return out;
}

TrigMatrix sumMatrices(const std::vector<TrigMatrix>& parts) {
  if (parts.empty()) return {};
  TrigMatrix out(parts[0].rows, parts[0].cols, parts[0].data[0].angles());
  for (size_t e = 0; e < out.data.size(); ++e) {
    TrigPoly::Builder b(out.data[e].angles());
    for (const auto& p : parts) b.add(p.data[e]);
    out.data[e] = b.build();
  }
  return out;
}

TrigPoly quadraticForm(const TrigMatrix& A) {
  // 1/2 sum_ij A_ij dq_i dq_j = sum_i 1/2 A_ii dq_i^2 + sum_{i<j} A_ij dq_i dq_j  (A symmetric)
  const int n = A.rows;
  TrigPoly::Builder out(n);
  for (int i = 0; i < n; ++i) {
    out.add(A(i, i).timesRate(i).timesRate(i), GiNaC::numeric(1, 2));
    for (int j = i + 1; j < n; ++j) out.add(A(i, j).timesRate(i).timesRate(j));
  }
  return out.build();
}

std::vector<bool> coefficientVariables(const Robot& robot) {
  std::vector<bool> out;
  for (const auto& j : robot.joints) out.push_back(j.type == JointType::Prismatic);
  return out;
}

CoriolisTerms coriolisTerms(const TrigMatrix& M, const std::vector<bool>& inCoefficients) {
  const int n = M.rows;
  // H[k] = 1/2 dM/dq_k and N[k] = -H[k] (symmetric; upper half computed): the Christoffel symbols' 1/2
  // and sign ride on the one multiplication a derivative makes of each term, so S needs none.
  const GiNaC::numeric half(1, 2), minusHalf(-1, 2);
  std::vector<TrigMatrix> H(n, TrigMatrix(n, n, n)), N(n, TrigMatrix(n, n, n));
  for (int k = 0; k < n; ++k)
    for (int i = 0; i < n; ++i)
      for (int j = i; j < n; ++j) {
        H[k](i, j) = M(i, j).diff(k, core::q(k), inCoefficients[k], half);
        N[k](i, j) = M(i, j).diff(k, core::q(k), inCoefficients[k], minusHalf);
        if (i != j) {
          H[k](j, i) = H[k](i, j);
          N[k](j, i) = N[k](i, j);
        }
      }
  // S_ij = sum_k 1/2 (dM_ij/dq_k + dM_ik/dq_j - dM_jk/dq_i) qdot_k; for i = j the last two cancel.
  CoriolisTerms out{TrigMatrix(n, n, n), std::vector<TrigPoly>(n, TrigPoly(n))};
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      TrigPoly::Builder b(n);
      for (int k = 0; k < n; ++k) {
        b.addTimesRate(H[k](i, j), k);
        if (i == j) continue;
        b.addTimesRate(H[j](i, k), k);
        b.addTimesRate(N[i](j, k), k);
      }
      out.S(i, j) = b.build();
    }
  // c = S qdot: rates live in the keys, so no coefficient is multiplied again.
  for (int i = 0; i < n; ++i) {
    TrigPoly::Builder b(n);
    for (int j = 0; j < n; ++j) b.addTimesRate(out.S(i, j), j);
    out.c[i] = b.build();
  }
  return out;
}

TrigPoly potentialEnergy(const Robot& robot) {
  if (!robot.gravity) throw std::logic_error("potentialEnergy needs gravity");
  const int n = robot.dof();
  const auto angles = linkAngles(robot);
  const auto& g0 = *robot.gravity;
  TrigPoly::Builder U(n);
  auto addBody = [&](const PlanarVector& p, const ex& m) {
    if (m.is_zero()) return;
    auto xy = components(p, angles);
    U.add(xy[0], -m * g0[0]);
    U.add(xy[1], -m * g0[1]);
  };
  for (int k = 0; k < n; ++k) addBody(comPosition(robot, k), robot.joints[k].m.value());
  if (robot.payload) addBody(linkTip(robot, n - 1), robot.payload->m);
  return U.build();
}

std::vector<TrigPoly> gradient(const TrigPoly& U, const std::vector<bool>& inCoefficients) {
  std::vector<TrigPoly> g;
  for (int j = 0; j < U.angles(); ++j) g.push_back(U.diff(j, core::q(j), inCoefficients[j]));
  return g;
}

Eigen::MatrixXi absoluteFromDH(const Robot& robot) {
  const int n = robot.dof();
  Eigen::MatrixXi T = Eigen::MatrixXi::Zero(n, n);
  for (int i = 0; i < n; ++i) {
    if (robot.joints[i].type == JointType::Prismatic) {
      T(i, i) = 1;
      continue;
    }
    for (int j = 0; j <= i; ++j)
      if (robot.joints[j].type == JointType::Revolute) T(i, j) = 1;
  }
  return T;
}

TrigMatrix congruence(const TrigMatrix& M, const Eigen::MatrixXi& T, const Robot& robot) {
  const int n = M.rows;
  GiNaC::exmap rename;
  for (int j = 0; j < n; ++j)
    if (robot.joints[j].type == JointType::Prismatic) rename[core::q(j)] = core::th(j);
  TrigMatrix Mt(n, n, n);
  for (size_t e = 0; e < M.data.size(); ++e) {
    Mt.data[e] = M.data[e].changeAngles(T);
    if (!rename.empty()) Mt.data[e] = Mt.data[e].mapCoefficients([&](const ex& c) { return c.subs(rename).expand(); });
  }
  TrigMatrix out(n, n, n);
  for (int a = 0; a < n; ++a)
    for (int b = a; b < n; ++b) {
      TrigPoly::Builder acc(n);
      for (int i = 0; i < n; ++i) {
        if (T(i, a) == 0) continue;
        for (int j = 0; j < n; ++j)
          if (T(j, b) != 0) acc.add(Mt(i, j), T(i, a) * T(j, b));
      }
      out(a, b) = acc.build();
      if (a != b) out(b, a) = out(a, b);
    }
  return out;
}

}  // namespace robosolve::model
