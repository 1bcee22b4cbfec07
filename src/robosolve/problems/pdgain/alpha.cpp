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
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr int kMaxCoordinates = kMaxSearchCoordinates;  // every box has 2^d vertices

/// ||H||_2 with a reusable eigen solver (no allocation once the size is known).
class NormEvaluator {
 public:
  explicit NormEvaluator(bool symmetric) : symmetric_(symmetric) {}
  double operator()(const Eigen::MatrixXd& H) {
    if (H.size() == 0) return 0.0;
    if (!symmetric_) return Eigen::JacobiSVD<Eigen::MatrixXd>(H).singularValues()(0);
    if (H.rows() == 1) return std::fabs(H(0, 0));
    if (H.rows() == 2) {
      const double m = 0.5 * (H(0, 0) + H(1, 1)), d = 0.5 * (H(0, 0) - H(1, 1)), b = 0.5 * (H(0, 1) + H(1, 0));
      return std::fabs(m) + std::hypot(d, b);
    }
    es_.compute(H, Eigen::EigenvaluesOnly);
    const auto& ev = es_.eigenvalues();
    return std::max(std::fabs(ev(0)), std::fabs(ev(ev.size() - 1)));
  }

 private:
  bool symmetric_;
  Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> es_;
};

using Key = unsigned __int128;
struct KeyHash {
  size_t operator()(const Key& k) const {
    const auto lo = static_cast<unsigned long long>(k), hi = static_cast<unsigned long long>(k >> 64);
    unsigned long long h = lo * 0x9E3779B97F4A7C15ULL ^ (hi + 0x7F4A7C159E3779B9ULL + (lo << 6) + (lo >> 2));
    h ^= h >> 31;
    h *= 0xBF58476D1CE4E5B9ULL;
    h ^= h >> 29;
    return static_cast<size_t>(h);
  }
};

struct Box {
  std::array<uint32_t, kMaxCoordinates> lo{};    // lattice index of the lower corner
  std::array<uint8_t, kMaxCoordinates> level{};  // width 2^(bits - level) lattice units
  double ub = 0.0;
  bool operator<(const Box& o) const { return ub < o.ub; }
};

double wrapInto(double x, double lo, double hi) {
  const double period = hi - lo;
  double y = std::fmod(x - lo, period);
  if (y < 0) y += period;
  return lo + y;
}

/// The search state: lattice, vertex cache, best point, evaluation counter.
class Search {
 public:
  Search(const MatrixFunction& H, const std::vector<SearchCoordinate>& coords, const AlphaOptions& opt)
      : H_(H), c_(coords), opt_(opt), d_(static_cast<int>(coords.size())), norm_(opt.symmetric) {
    bits_ = std::min(30, 128 / std::max(d_, 1) - 1);
    x_.resize(d_);
    idx_.resize(d_);
  }

  double f(const Eigen::VectorXd& x) {
    H_(x, Hm_);
    ++res.evaluations;
    return norm_(Hm_);
  }

  double coordinate(int j, uint32_t idx) const {
    return c_[j].lo + (c_[j].hi - c_[j].lo) * std::ldexp(static_cast<double>(idx), -bits_);
  }
  double halfWidth(int j, int level) const { return 0.5 * (c_[j].hi - c_[j].lo) * std::ldexp(1.0, -level); }

  double vertex(const std::vector<uint32_t>& idx) {
    Key k = 0;
    for (int j = 0; j < d_; ++j) k = (k << (bits_ + 1)) | static_cast<Key>(idx[j]);
    auto it = cache_.find(k);
    if (it != cache_.end()) return it->second;
    for (int j = 0; j < d_; ++j) x_[j] = coordinate(j, idx[j]);
    double v = f(x_);
    cache_.emplace(k, v);
    if (v > res.alpha) {
      res.alpha = v;
      res.at = x_;
      vertexImproved_ = true;
    }
    return v;
  }

  void bound(Box& b) {
    std::vector<uint32_t>& idx = idx_;
    double maxv = -std::numeric_limits<double>::infinity();
    for (unsigned long mask = 0; mask < (1UL << d_); ++mask) {
      for (int j = 0; j < d_; ++j)
        idx[j] = b.lo[j] + (((mask >> j) & 1UL) ? (uint32_t{1} << (bits_ - b.level[j])) : 0U);
      maxv = std::max(maxv, vertex(idx));
    }
    double err = 0.0;
    for (int j = 0; j < d_; ++j) {
      const double h = halfWidth(j, b.level[j]);
      err += 0.5 * c_[j].curvature * h * h;
    }
    b.ub = maxv + err;
    ++res.boxes;
  }

  double tolerance() const { return opt_.relTol * std::fabs(res.alpha) + opt_.absTol; }

  // ---- local refinement: quasi-Newton (BFGS, central differences) then a compass search ----
  Eigen::VectorXd clamp(Eigen::VectorXd x) const {
    for (int j = 0; j < d_; ++j)
      if (c_[j].kind == SearchCoordinate::Kind::Interval) x[j] = std::min(std::max(x[j], c_[j].lo), c_[j].hi);
    return x;
  }

  Eigen::VectorXd gradient(const Eigen::VectorXd& x, double fx) {
    Eigen::VectorXd g(d_), y = x;
    for (int j = 0; j < d_; ++j) {
      const double range = c_[j].hi - c_[j].lo, s = 1e-6 * range;
      const bool interval = c_[j].kind == SearchCoordinate::Kind::Interval;
      const double up = interval ? std::min(x[j] + s, c_[j].hi) : x[j] + s;
      const double dn = interval ? std::max(x[j] - s, c_[j].lo) : x[j] - s;
      double fu = fx, fd = fx;
      if (up > x[j]) {
        y[j] = up;
        fu = f(y);
      }
      if (dn < x[j]) {
        y[j] = dn;
        fd = f(y);
      }
      y[j] = x[j];
      g[j] = up > dn ? (fu - fd) / (up - dn) : 0.0;
    }
    return g;
  }

  void polish(Eigen::VectorXd x) {
    ++res.polishes;
    double fx = f(x);
    Eigen::VectorXd scale(d_);
    for (int j = 0; j < d_; ++j) scale[j] = c_[j].hi - c_[j].lo;
    Eigen::MatrixXd Hinv = Eigen::MatrixXd::Zero(d_, d_);
    Eigen::VectorXd g = gradient(x, fx);
    {
      const double gn = g.norm();
      const double s0 = gn > 0 ? 1e-2 * scale.maxCoeff() / gn : 1.0;
      Hinv = s0 * Eigen::MatrixXd::Identity(d_, d_);
    }
    for (int it = 0; it < 100 && g.norm() > 0; ++it) {
      Eigen::VectorXd p = Hinv * g;  // ascent direction
      if (p.dot(g) <= 0) {
        Hinv = (1e-2 * scale.maxCoeff() / g.norm()) * Eigen::MatrixXd::Identity(d_, d_);
        p = Hinv * g;
      }
      double t = 1.0, fnew = fx;
      Eigen::VectorXd xnew = x;
      bool moved = false;
      for (int k = 0; k < 40; ++k, t *= 0.5) {
        xnew = clamp(x + t * p);
        fnew = f(xnew);
        if (fnew > fx) {
          moved = true;
          break;
        }
      }
      if (!moved) break;
      Eigen::VectorXd s = xnew - x;
      Eigen::VectorXd gnew = gradient(xnew, fnew);
      Eigen::VectorXd yv = g - gnew;  // gradient change of -f
      const double improvement = fnew - fx;
      x = xnew;
      fx = fnew;
      const double sy = s.dot(yv);
      if (sy > 1e-18 * s.norm() * yv.norm() && sy > 0) {
        const double rho = 1.0 / sy;
        Eigen::MatrixXd I = Eigen::MatrixXd::Identity(d_, d_);
        Hinv = (I - rho * s * yv.transpose()) * Hinv * (I - rho * yv * s.transpose()) + rho * s * s.transpose();
      }
      g = gnew;
      if (s.cwiseAbs().cwiseQuotient(scale).maxCoeff() < 1e-13 || improvement <= 1e-16 * std::fabs(fx)) break;
    }
    // Compass search: robust where the norm is not differentiable (two eigenvalues of equal modulus).
    double step = 1e-3;
    while (step > 1e-13) {
      bool improved = false;
      for (int j = 0; j < d_ && !improved; ++j) {
        for (int sgn : {1, -1}) {
          Eigen::VectorXd y = x;
          y[j] += sgn * step * scale[j];
          y = clamp(y);
          if (y[j] == x[j]) continue;
          const double fy = f(y);
          if (fy > fx) {
            x = y;
            fx = fy;
            improved = true;
            break;
          }
        }
      }
      if (!improved) step *= 0.5;
    }
    if (fx > res.alpha) {
      res.alpha = fx;
      res.at = x;
    }
  }

  /// The initial grid: 2^k0 cells per coordinate, k0 <= 6 and at most ~1000 vertices (or as asked).
  int initialLevel() const {
    int k0 = opt_.initialCellsLog2;
    if (k0 < 0) {
      k0 = 0;
      for (int k = 1; k <= 6; ++k)
        if (std::pow(std::ldexp(1.0, k) + 1.0, d_) <= 1000.0) k0 = k;
    }
    return std::min(k0, bits_);
  }

  /// Every cell of the initial grid, bounded.
  std::vector<Box> initialBoxes(int k0) {
    const uint32_t cells = uint32_t{1} << k0;
    const double nCells = std::pow(static_cast<double>(cells), d_);
    cache_.reserve(static_cast<size_t>(4.0 * std::pow(cells + 1.0, d_)));
    std::vector<Box> initial;
    initial.reserve(static_cast<size_t>(nCells));
    std::vector<uint32_t> cell(d_, 0);
    for (;;) {
      Box b;
      for (int j = 0; j < d_; ++j) {
        b.level[j] = static_cast<uint8_t>(k0);
        b.lo[j] = cell[j] << (bits_ - k0);
      }
      bound(b);
      initial.push_back(b);
      int j = 0;
      while (j < d_ && ++cell[j] == cells) cell[j++] = 0;
      if (j == d_) break;
    }
    return initial;
  }

  /// The coordinate to bisect: the largest c_j h_j^2 (the box's share of the bound); -1 at the lattice resolution.
  int splitCoordinate(const Box& b) const {
    int split = -1;
    double best = -1.0;
    for (int j = 0; j < d_; ++j) {
      if (b.level[j] >= bits_) continue;
      const double h = halfWidth(j, b.level[j]);
      const double score = c_[j].curvature * h * h + 1e-300 * h;
      if (score > best) {
        best = score;
        split = j;
      }
    }
    return split;
  }

  /// Bisects the box with the largest bound until none can beat the best value by more than the tolerance
  /// (or the budget is spent: returns true). `discarded` and `floor` keep the largest bound dropped.
  bool branchAndBound(std::priority_queue<Box>& heap, double& discarded, double& floor) {
    while (!heap.empty()) {
      if (heap.top().ub <= res.alpha + tolerance()) break;
      if (res.evaluations >= opt_.maxEvaluations) return true;
      Box b = heap.top();
      heap.pop();
      const int split = splitCoordinate(b);
      if (split < 0) {  // at the lattice resolution: its bound stays part of the certificate
        floor = std::max(floor, b.ub);
        continue;
      }
      Box lo = b, hi = b;
      lo.level[split] = hi.level[split] = static_cast<uint8_t>(b.level[split] + 1);
      hi.lo[split] = b.lo[split] + (uint32_t{1} << (bits_ - lo.level[split]));
      for (Box* child : {&lo, &hi}) {
        bound(*child);
        if (child->ub > res.alpha + tolerance())
          heap.push(std::move(*child));
        else
          discarded = std::max(discarded, child->ub);
      }
      if (vertexImproved_ && opt_.polish && res.polishes < opt_.maxPolish) {
        vertexImproved_ = false;
        polish(res.at);
      }
    }
    return false;
  }

  AlphaResult run() {
    res.alpha = -std::numeric_limits<double>::infinity();
    std::vector<Box> initial = initialBoxes(initialLevel());
    vertexImproved_ = false;
    if (opt_.polish) polish(res.at);
    // Only the cells that may hold a larger value enter the queue.
    std::vector<Box> live;
    live.reserve(initial.size());
    double discarded = -std::numeric_limits<double>::infinity(), floor = discarded;
    for (const Box& b : initial) {
      if (b.ub > res.alpha + tolerance())
        live.push_back(b);
      else
        discarded = std::max(discarded, b.ub);
    }
    initial = std::vector<Box>();
    std::priority_queue<Box> heap(std::less<Box>(), std::move(live));
    const bool budget = branchAndBound(heap, discarded, floor);
    double upper = std::max({res.alpha, discarded, floor});
    if (!heap.empty()) upper = std::max(upper, heap.top().ub);
    res.upperBound = upper;
    res.converged = !budget && upper - res.alpha <= tolerance();
    for (int j = 0; j < d_; ++j)
      if (c_[j].kind == SearchCoordinate::Kind::Periodic) res.at[j] = wrapInto(res.at[j], c_[j].lo, c_[j].hi);
    return res;
  }

  AlphaResult res;

 private:
  const MatrixFunction& H_;
  const std::vector<SearchCoordinate>& c_;
  const AlphaOptions& opt_;
  int d_;
  int bits_ = 30;
  NormEvaluator norm_;
  Eigen::MatrixXd Hm_;
  Eigen::VectorXd x_;
  std::vector<uint32_t> idx_;
  std::unordered_map<Key, double, KeyHash> cache_;
  bool vertexImproved_ = false;
};

double wrapAngle(double x) {
  double y = wrapInto(x, -kPi, kPi);
  return y == -kPi ? kPi : y;
}

}  // namespace

double spectralNorm(const Eigen::MatrixXd& H, bool symmetric) {
  NormEvaluator n(symmetric);
  return n(H);
}

AlphaResult maximizeSpectralNorm(const MatrixFunction& H, const std::vector<SearchCoordinate>& coords,
                                 const AlphaOptions& opt) {
  if (static_cast<int>(coords.size()) > kMaxCoordinates)
    throw TooManyCoordinatesError("maximizeSpectralNorm: at most " + std::to_string(kMaxCoordinates) + " coordinates, got " +
                                  std::to_string(coords.size()));
  for (size_t j = 0; j < coords.size(); ++j) {
    const auto& c = coords[j];
    if (!std::isfinite(c.lo) || !std::isfinite(c.hi) || !(c.hi > c.lo))
      throw std::invalid_argument("maximizeSpectralNorm: coordinate " + std::to_string(j) + " needs lo < hi (finite)");
    if (!std::isfinite(c.curvature) || c.curvature < 0)
      throw std::invalid_argument("maximizeSpectralNorm: coordinate " + std::to_string(j) +
                                  " needs a finite nonnegative curvature bound");
  }
  if (coords.empty()) {
    AlphaResult r;
    Eigen::MatrixXd Hm;
    H(Eigen::VectorXd(), Hm);
    r.evaluations = 1;
    r.alpha = r.upperBound = spectralNorm(Hm, opt.symmetric);
    r.at = Eigen::VectorXd();
    r.converged = true;
    return r;
  }
  Search s(H, coords, opt);
  return s.run();
}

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
