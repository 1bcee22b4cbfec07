// The trigonometric layer of the alpha search: dg/dq as a sum of harmonics with numeric matrix coefficients,
// its evaluation, the search coordinates (independent angles or joint variables, blocks of coupled
// variables) and maximizeTrigNorm on top of maximizeSpectralNorm (alpha.cpp).
#include "robosolve/problems/pdgain/alpha.hpp"

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>
#include <stdexcept>
#include <string>
#include <unordered_map>

#include <Eigen/Eigenvalues>
#include <Eigen/LU>
#include <Eigen/QR>
#include <Eigen/SVD>

namespace robosolve::pdgain {

// ---------------------------------------------------------------------------------- NumericTrigMatrix
void NumericTrigMatrix::evaluate(const Eigen::VectorXd& q, Eigen::MatrixXd& H) const {
  if (q.size() != variables) throw std::invalid_argument("NumericTrigMatrix: q has the wrong size");
  H.setZero(rows, cols);
  for (const auto& t : terms) {
    double arg = 0.0, factor = 1.0;
    for (int j = 0; j < variables; ++j) {
      if (t.angle[j]) arg += t.angle[j] * q[j];
      if (t.powers[j]) factor *= std::pow(q[j], t.powers[j]);
    }
    H += (factor * (t.sine ? std::sin(arg) : std::cos(arg))) * t.C;
  }
}

Eigen::MatrixXd NumericTrigMatrix::operator()(const Eigen::VectorXd& q) const {
  Eigen::MatrixXd H;
  evaluate(q, H);
  return H;
}

namespace {

/// Which variables the terms of H use (as angles, as polynomial factors) and which rows and columns.
struct TermUsage {
  std::vector<bool> isAngle, isPoly, rowUsed, colUsed;
};

/// The usage of the (nonzero) terms; a term of the wrong size is an error.
TermUsage usageOf(const NumericTrigMatrix& Hq) {
  const int n = Hq.variables;
  TermUsage u{std::vector<bool>(n, false), std::vector<bool>(n, false), std::vector<bool>(Hq.rows, false),
              std::vector<bool>(Hq.cols, false)};
  for (const auto& t : Hq.terms) {
    if (static_cast<int>(t.angle.size()) != n || static_cast<int>(t.powers.size()) != n || t.C.rows() != Hq.rows ||
        t.C.cols() != Hq.cols)
      throw std::invalid_argument("maximizeTrigNorm: a term has the wrong size");
    if (t.C.isZero(0.0)) continue;
    for (int j = 0; j < n; ++j) {
      u.isAngle[j] = u.isAngle[j] || t.angle[j] != 0;
      u.isPoly[j] = u.isPoly[j] || t.powers[j] != 0;
    }
    for (int i = 0; i < Hq.rows; ++i)
      for (int k = 0; k < Hq.cols; ++k)
        if (t.C(i, k) != 0.0) u.rowUsed[i] = u.colUsed[k] = true;
  }
  return u;
}

/// q_j enters H; a variable both an angle and a polynomial one, or polynomial without a (nonempty) range,
/// is an error.
std::vector<bool> relevantVariables(const TermUsage& u, const std::vector<std::optional<std::array<double, 2>>>& ranges) {
  const int n = static_cast<int>(u.isAngle.size());
  std::vector<bool> relevant(n, false);
  for (int j = 0; j < n; ++j) {
    if (u.isAngle[j] && u.isPoly[j])
      throw std::invalid_argument("maximizeTrigNorm: q" + std::to_string(j + 1) + " is both an angle and a polynomial variable");
    if (u.isPoly[j] && !ranges[j])
      throw std::invalid_argument("maximizeTrigNorm: q" + std::to_string(j + 1) + " enters H polynomially and has no range");
    if (u.isPoly[j] && !((*ranges[j])[1] >= (*ranges[j])[0]))
      throw std::invalid_argument("maximizeTrigNorm: the range of q" + std::to_string(j + 1) + " is empty");
    relevant[j] = u.isAngle[j] || u.isPoly[j];
  }
  return relevant;
}

std::vector<int> usedIndices(const std::vector<bool>& used) {
  std::vector<int> idx;
  for (size_t i = 0; i < used.size(); ++i)
    if (used[i]) idx.push_back(static_cast<int>(i));
  return idx;
}

/// A term of H in the search coordinates: sign * fixedFactor * C * wave(theta) * prod x_k^e.
struct Compiled {
  int trig = -1;             // theta index (angle mode) or -1 (no trigonometric factor)
  std::vector<int> angleX;   // q mode: the angle over the search coordinates
  bool sine = false;
  double sign = 1.0;
  std::vector<std::pair<int, int>> powersX;  // (search coordinate, exponent)
  double fixedFactor = 1.0;                   // powers of polynomial variables with a one-point range
  Eigen::MatrixXd C;                          // restricted to the used rows and columns
};

/// One block of H prepared for the search.
struct CompiledBlock {
  std::vector<int> rowsIdx, colsIdx;      // the rows and columns used
  std::vector<std::vector<int>> angles;   // the distinct angles a_t (canonical: last nonzero entry positive)
  std::vector<int> termAngle;             // per term: its angle's index, or -1
  std::vector<Compiled> terms;
  std::vector<int> angleVars;             // the variables that are angles
  Eigen::MatrixXd A;                      // a_t over angleVars (theta = A q)
  bool angleMode = false;                 // search over theta_t (the a_t independent), else over q
  std::vector<SearchCoordinate> coords;
  std::vector<int> angleCoord, polyCoord;  // q mode: variable -> search coordinate (or -1)
  bool halved = false;                     // theta_1 over half a period
  bool symmetric = true;
};

/// The distinct angles (sin(-x) = -sin x, cos(-x) = cos x give the canonical sign) and each term's C on the
/// used rows and columns.
void compileTerms(const NumericTrigMatrix& Hq, CompiledBlock& b) {
  const int n = Hq.variables;
  for (const auto& t : Hq.terms) {
    std::vector<int> a = t.angle;
    double sign = 1.0;
    for (int j = n - 1; j >= 0; --j) {
      if (a[j] == 0) continue;
      if (a[j] < 0) {
        for (int& v : a) v = -v;
        if (t.sine) sign = -1.0;
      }
      break;
    }
    int idx = -1;
    if (std::any_of(a.begin(), a.end(), [](int v) { return v != 0; })) {
      auto it = std::find(b.angles.begin(), b.angles.end(), a);
      idx = static_cast<int>(it - b.angles.begin());
      if (it == b.angles.end()) b.angles.push_back(a);
    }
    b.termAngle.push_back(idx);
    Compiled c;
    c.sine = t.sine;
    c.sign = sign;
    c.C.resize(static_cast<Eigen::Index>(b.rowsIdx.size()), static_cast<Eigen::Index>(b.colsIdx.size()));
    for (size_t i = 0; i < b.rowsIdx.size(); ++i)
      for (size_t k = 0; k < b.colsIdx.size(); ++k) c.C(i, k) = t.C(b.rowsIdx[i], b.colsIdx[k]);
    b.terms.push_back(std::move(c));
  }
}

/// Angle mode when the a_t are linearly independent: H is then a function of each theta_t = a_t.q alone.
void chooseAngleCoordinates(const TermUsage& u, CompiledBlock& b) {
  const int K = static_cast<int>(b.angles.size());
  b.angleVars = usedIndices(u.isAngle);
  b.A.resize(K, static_cast<Eigen::Index>(b.angleVars.size()));
  for (int t = 0; t < K; ++t)
    for (size_t j = 0; j < b.angleVars.size(); ++j) b.A(t, j) = b.angles[t][b.angleVars[j]];
  b.angleMode = K > 0 && Eigen::FullPivLU<Eigen::MatrixXd>(b.A).rank() == K;
}

/// Search coordinates: the angles (theta_t or q_j) over a period, then the polynomial variables with a proper
/// range. Returns P_j = max |q_j| over the range of each polynomial variable.
Eigen::VectorXd addSearchCoordinates(const TermUsage& u, const std::vector<std::optional<std::array<double, 2>>>& ranges,
                                     CompiledBlock& b) {
  const int n = static_cast<int>(u.isAngle.size());
  b.angleCoord.assign(n, -1);
  b.polyCoord.assign(n, -1);
  if (b.angleMode) {
    for (size_t t = 0; t < b.angles.size(); ++t) b.coords.push_back({SearchCoordinate::Kind::Periodic, -kPi, kPi, 0.0});
  } else {
    for (int j : b.angleVars) {
      b.angleCoord[j] = static_cast<int>(b.coords.size());
      b.coords.push_back({SearchCoordinate::Kind::Periodic, -kPi, kPi, 0.0});
    }
  }
  Eigen::VectorXd polyBound = Eigen::VectorXd::Zero(n);
  for (int j = 0; j < n; ++j) {
    if (!u.isPoly[j]) continue;
    const auto& r = *ranges[j];
    polyBound[j] = std::max(std::fabs(r[0]), std::fabs(r[1]));
    if (r[1] > r[0]) {
      b.polyCoord[j] = static_cast<int>(b.coords.size());
      b.coords.push_back({SearchCoordinate::Kind::Interval, r[0], r[1], 0.0});
    }
  }
  return polyBound;
}

/// Curvature bounds: d^2/dx^2 of C prod q^e wave(a.q) is bounded by ||C|| times the derivative factors
/// (a_j^2 prod P^e for an angle, e (e-1) P_j^(e-2) prod_k P_k^e_k for a polynomial variable).
void addCurvatureBounds(const NumericTrigMatrix& Hq, const std::vector<std::optional<std::array<double, 2>>>& ranges,
                        const Eigen::VectorXd& polyBound, CompiledBlock& b) {
  const int n = Hq.variables;
  for (size_t ti = 0; ti < Hq.terms.size(); ++ti) {
    const auto& t = Hq.terms[ti];
    Compiled& c = b.terms[ti];
    const double normC = t.C.size() ? Eigen::JacobiSVD<Eigen::MatrixXd>(t.C).singularValues()(0) : 0.0;
    double polyMax = 1.0;
    for (int j = 0; j < n; ++j)
      if (t.powers[j]) polyMax *= std::pow(polyBound[j], t.powers[j]);
    if (b.termAngle[ti] >= 0) {
      if (b.angleMode) {
        c.trig = b.termAngle[ti];
        b.coords[c.trig].curvature += normC * polyMax;
      } else {
        c.trig = 0;
        c.angleX.assign(b.coords.size(), 0);
        const auto& a = b.angles[b.termAngle[ti]];
        for (int j : b.angleVars) {
          c.angleX[b.angleCoord[j]] = a[j];
          b.coords[b.angleCoord[j]].curvature += normC * polyMax * a[j] * a[j];
        }
      }
    }
    for (int j = 0; j < n; ++j) {
      const int e = t.powers[j];
      if (!e) continue;
      if (b.polyCoord[j] < 0) {
        c.fixedFactor *= std::pow((*ranges[j])[0], e);
        continue;
      }
      c.powersX.emplace_back(b.polyCoord[j], e);
      if (e >= 2) {
        double rest = e * (e - 1.0) * std::pow(polyBound[j], e - 2);
        for (int k = 0; k < n; ++k)
          if (k != j && t.powers[k]) rest *= std::pow(polyBound[k], t.powers[k]);
        b.coords[b.polyCoord[j]].curvature += normC * rest;
      }
    }
  }
  for (auto& c : b.coords) c.curvature *= 1.0 + 1e-12;  // rounding in the norms
}

/// H over the search coordinates (the hot loop of the search).
MatrixFunction blockFunction(const CompiledBlock& b) {
  return [&compiled = b.terms, angleMode = b.angleMode, rs = b.rowsIdx.size(), cs = b.colsIdx.size()](
             const Eigen::VectorXd& x, Eigen::MatrixXd& H) {
    H.setZero(static_cast<Eigen::Index>(rs), static_cast<Eigen::Index>(cs));
    for (const auto& c : compiled) {
      double s = c.sign * c.fixedFactor;
      if (c.trig >= 0) {
        double arg;
        if (angleMode) {
          arg = x[c.trig];
        } else {
          arg = 0.0;
          for (size_t j = 0; j < c.angleX.size(); ++j)
            if (c.angleX[j]) arg += c.angleX[j] * x[static_cast<Eigen::Index>(j)];
        }
        s *= c.sine ? std::sin(arg) : std::cos(arg);
      } else if (c.sine) {
        s = 0.0;
      }
      for (const auto& [k, e] : c.powersX) s *= std::pow(x[k], e);
      if (s != 0.0) H.noalias() += s * c.C;
    }
  };
}

/// Of the two points theta and theta + pi (1, ..., 1) (halved search) report the one where H is negative
/// semidefinite in its dominant direction (as U has a maximum there: the configuration "up", like the exam's).
void preferUpConfiguration(const CompiledBlock& b, const MatrixFunction& f, AlphaResult& search) {
  if (!b.halved || !search.at.size()) return;
  Eigen::MatrixXd Hx;
  f(search.at, Hx);
  if (!b.symmetric || !Hx.size()) return;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es(Hx, Eigen::EigenvaluesOnly);
  const auto& ev = es.eigenvalues();
  if (ev(ev.size() - 1) > 0 && ev(ev.size() - 1) >= -ev(0))
    for (size_t t = 0; t < b.angles.size(); ++t) search.at[t] = wrapAngle(search.at[t] + kPi);
}

/// The search point in q: angle mode solves A q = theta (least squares, minimum norm); the polynomial
/// variables with a one-point range take it; variables not in H are 0.
Eigen::VectorXd toJointSpace(const CompiledBlock& b, const TermUsage& u,
                             const std::vector<std::optional<std::array<double, 2>>>& ranges, const Eigen::VectorXd& x) {
  const int n = static_cast<int>(u.isAngle.size());
  Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
  if (b.angleMode) {
    Eigen::VectorXd theta = x.head(static_cast<Eigen::Index>(b.angles.size()));
    Eigen::VectorXd qa = b.A.completeOrthogonalDecomposition().solve(theta);
    for (size_t j = 0; j < b.angleVars.size(); ++j) q[b.angleVars[j]] = wrapAngle(qa[j]);
  } else {
    for (int j : b.angleVars) q[j] = wrapAngle(x[b.angleCoord[j]]);
  }
  for (int j = 0; j < n; ++j)
    if (u.isPoly[j]) q[j] = b.polyCoord[j] >= 0 ? x[b.polyCoord[j]] : (*ranges[j])[0];
  return q;
}

/// One block of H (no further decomposition): compile, bound the curvatures, search, map back to q.
TrigAlphaResult maximizeBlock(const NumericTrigMatrix& Hfull, const std::vector<std::optional<std::array<double, 2>>>& ranges,
                              const AlphaOptions& optIn) {
  NumericTrigMatrix Hq = Hfull;  // the terms that contribute (a zero C adds no angle and no variable)
  Hq.terms.erase(std::remove_if(Hq.terms.begin(), Hq.terms.end(), [](const TrigTerm& t) { return t.C.isZero(0.0); }),
                 Hq.terms.end());
  if (static_cast<int>(ranges.size()) != Hq.variables)
    throw std::invalid_argument("maximizeTrigNorm: one range entry per variable");
  const TermUsage u = usageOf(Hq);
  TrigAlphaResult out;
  out.relevant = relevantVariables(u, ranges);
  CompiledBlock b;
  b.rowsIdx = usedIndices(u.rowUsed);
  b.colsIdx = usedIndices(u.colUsed);
  compileTerms(Hq, b);
  chooseAngleCoordinates(u, b);
  out.angleCoordinates = b.angleMode;
  const Eigen::VectorXd polyBound = addSearchCoordinates(u, ranges, b);
  addCurvatureBounds(Hq, ranges, polyBound, b);
  // Every term oscillating: shifting every theta_t by pi negates H, so theta_1 in [-pi, 0] suffices.
  b.halved = b.angleMode && std::all_of(b.terms.begin(), b.terms.end(), [](const Compiled& c) { return c.trig >= 0; });
  if (b.halved) {
    b.coords[0].kind = SearchCoordinate::Kind::Interval;
    b.coords[0].hi = 0.0;
  }
  out.dimension = static_cast<int>(b.coords.size());
  b.symmetric = b.rowsIdx == b.colsIdx;
  for (const auto& t : Hq.terms) b.symmetric = b.symmetric && t.C.isApprox(t.C.transpose(), 1e-14);
  AlphaOptions opt = optIn;
  opt.symmetric = b.symmetric;
  const MatrixFunction f = blockFunction(b);
  out.search = maximizeSpectralNorm(f, b.coords, opt);
  preferUpConfiguration(b, f, out.search);
  out.q = toJointSpace(b, u, ranges, out.search.at);
  const double check = spectralNorm(Hq(out.q), b.symmetric);
  if (std::fabs(check - out.search.alpha) > 1e-8 * std::max(1.0, std::fabs(out.search.alpha)))
    throw std::logic_error("maximizeTrigNorm: the maximiser does not map back to q (" + std::to_string(check) +
                           " vs " + std::to_string(out.search.alpha) + ")");
  out.blocks = 1;
  return out;
}

int findRoot(std::vector<int>& parent, int i) {
  while (parent[i] != i) i = parent[i] = parent[parent[i]];
  return i;
}

}  // namespace

TrigAlphaResult maximizeTrigNorm(const NumericTrigMatrix& Hq,
                                 const std::vector<std::optional<std::array<double, 2>>>& ranges,
                                 const AlphaOptions& opt) {
  // Independent blocks: H is block diagonal (after a permutation) with blocks on disjoint variables, so
  // ||H|| = max over the blocks and each block is maximised on its own variables (no flat directions).
  const int n = Hq.variables;
  if (Hq.rows != Hq.cols || Hq.rows <= 1) return maximizeBlock(Hq, ranges, opt);
  const int m = Hq.rows;
  std::vector<int> parent(m);
  for (int i = 0; i < m; ++i) parent[i] = i;
  auto unite = [&](int a, int b) { parent[findRoot(parent, a)] = findRoot(parent, b); };
  std::vector<int> varOwner(n, -1);
  std::vector<bool> used(m, false);
  for (const auto& t : Hq.terms) {
    int first = -1;
    for (int i = 0; i < m; ++i)
      for (int k = 0; k < m; ++k) {
        if (i >= t.C.rows() || k >= t.C.cols() || t.C(i, k) == 0.0) continue;
        used[i] = used[k] = true;
        unite(i, k);
        if (first < 0) first = i;
      }
    if (first < 0) continue;
    for (int j = 0; j < n && j < static_cast<int>(t.angle.size()) && j < static_cast<int>(t.powers.size()); ++j) {
      if (t.angle[j] == 0 && t.powers[j] == 0) continue;
      if (varOwner[j] < 0)
        varOwner[j] = first;
      else
        unite(varOwner[j], first);
    }
  }
  std::vector<int> roots;
  for (int i = 0; i < m; ++i)
    if (used[i] && std::find(roots.begin(), roots.end(), findRoot(parent, i)) == roots.end()) roots.push_back(findRoot(parent, i));
  if (roots.size() <= 1) return maximizeBlock(Hq, ranges, opt);
  TrigAlphaResult out;
  out.q = Eigen::VectorXd::Zero(n);
  out.relevant.assign(n, false);
  out.angleCoordinates = true;
  out.search.alpha = -1.0;
  out.search.converged = true;
  out.blocks = static_cast<int>(roots.size());
  for (int r : roots) {
    NumericTrigMatrix sub = Hq;
    for (auto& t : sub.terms)
      for (int i = 0; i < m; ++i)
        for (int k = 0; k < m; ++k)
          if (findRoot(parent, i) != r || findRoot(parent, k) != r) t.C(i, k) = 0.0;
    TrigAlphaResult b = maximizeBlock(sub, ranges, opt);
    out.search.evaluations += b.search.evaluations;
    out.search.boxes += b.search.boxes;
    out.search.polishes += b.search.polishes;
    out.search.converged = out.search.converged && b.search.converged;
    out.search.upperBound = std::max(out.search.upperBound, b.search.upperBound);
    out.dimension += b.dimension;
    out.angleCoordinates = out.angleCoordinates && b.angleCoordinates;
    for (int j = 0; j < n; ++j) out.relevant[j] = out.relevant[j] || b.relevant[j];
    if (b.search.alpha > out.search.alpha) {
      out.search.alpha = b.search.alpha;
      out.search.at = b.search.at;
      out.q = b.q;
    }
  }
  // The other blocks' variables are 0 in q: their norms there are at most their maxima <= alpha.
  return out;
}

}  // namespace robosolve::pdgain
