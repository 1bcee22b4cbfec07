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

}  // namespace

double wrapAngle(double x) {
  double y = wrapInto(x, -kPi, kPi);
  return y == -kPi ? kPi : y;
}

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

}  // namespace robosolve::pdgain
