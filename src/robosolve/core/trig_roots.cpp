#include "robosolve/core/trig_roots.hpp"

#include <algorithm>
#include <cmath>
#include <deque>
#include <stdexcept>

#include <Eigen/LU>
#include <Eigen/QR>

namespace robosolve::core {
namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kWiden = 1e-13;  // relative widening of every term's enclosure (rounding)

struct Iv {
  double lo = 0, hi = 0;
  double mid() const { return 0.5 * (lo + hi); }
  double rad() const { return 0.5 * (hi - lo); }
  double mag() const { return std::max(std::fabs(lo), std::fabs(hi)); }
  bool has(double x) const { return lo <= x && x <= hi; }
};

Iv operator+(Iv a, Iv b) { return {a.lo + b.lo, a.hi + b.hi}; }
Iv operator-(Iv a, Iv b) { return {a.lo - b.hi, a.hi - b.lo}; }
Iv operator*(double c, Iv a) { return c >= 0 ? Iv{c * a.lo, c * a.hi} : Iv{c * a.hi, c * a.lo}; }
Iv operator*(Iv a, Iv b) {
  const double p[4] = {a.lo * b.lo, a.lo * b.hi, a.hi * b.lo, a.hi * b.hi};
  return {*std::min_element(p, p + 4), *std::max_element(p, p + 4)};
}
Iv widen(Iv a) {
  const double w = kWiden * a.mag() + 1e-300;
  return {a.lo - w, a.hi + w};
}

Iv power(Iv a, int e) {
  if (e == 0) return {1, 1};
  const double l = std::pow(a.lo, e), h = std::pow(a.hi, e);
  if (e % 2 == 1) return {l, h};
  if (a.lo >= 0) return {l, h};
  if (a.hi <= 0) return {h, l};
  return {0, std::max(l, h)};
}

/// cos over an interval: the ends, and 1 / -1 where a multiple of 2 pi / an odd multiple of pi lies inside.
Iv cosOf(Iv x) {
  if (x.hi - x.lo >= 2 * kPi) return {-1, 1};
  double lo = std::min(std::cos(x.lo), std::cos(x.hi)), hi = std::max(std::cos(x.lo), std::cos(x.hi));
  if (std::floor(x.hi / (2 * kPi)) > std::floor(x.lo / (2 * kPi)) || std::fmod(x.lo, 2 * kPi) == 0) hi = 1;
  if (std::floor((x.hi - kPi) / (2 * kPi)) > std::floor((x.lo - kPi) / (2 * kPi))) lo = -1;
  return {lo, hi};
}
Iv sinOf(Iv x) { return cosOf(Iv{x.lo - kPi / 2, x.hi - kPi / 2}); }

using Box = std::vector<Iv>;  // one interval per joint variable (degenerate for the fixed ones)

Iv angleOf(const CompiledTerm& t, const Box& X) {
  Iv a{0, 0};
  for (const auto& [j, c] : t.angle) a = a + c * X[static_cast<std::size_t>(j)];
  return a;
}

Iv monomial(const CompiledTerm& t, const Box& X, int skip = -1) {
  Iv m{1, 1};
  for (const auto& [j, e] : t.qPowers)
    if (j != skip) m = m * power(X[static_cast<std::size_t>(j)], e);
  return m;
}

Iv waveOf(int wave, Iv angle) { return wave == 0 ? Iv{1, 1} : wave == 1 ? cosOf(angle) : sinOf(angle); }

/// An enclosure of p over X.
Iv enclose(const CompiledPoly& p, const Box& X) {
  Iv sum{0, 0};
  for (const auto& t : p.terms) sum = sum + widen(t.c * (monomial(t, X) * waveOf(t.wave, angleOf(t, X))));
  return sum;
}

/// An enclosure of dp/dq_j over X.
Iv encloseDerivative(const CompiledPoly& p, int j, const Box& X) {
  Iv sum{0, 0};
  for (const auto& t : p.terms) {
    const Iv angle = angleOf(t, X);
    double a = 0;
    for (const auto& [k, c] : t.angle)
      if (k == j) a = c;
    int e = 0;
    for (const auto& [k, ek] : t.qPowers)
      if (k == j) e = ek;
    Iv d{0, 0};
    if (a != 0 && t.wave != 0)  // d cos = -a sin, d sin = a cos
      d = d + (t.wave == 1 ? -a : a) * (monomial(t, X) * (t.wave == 1 ? sinOf(angle) : cosOf(angle)));
    if (e != 0)
      d = d + static_cast<double>(e) * (monomial(t, X, j) * power(X[static_cast<std::size_t>(j)], e - 1) * waveOf(t.wave, angle));
    sum = sum + widen(t.c * d);
  }
  return sum;
}

double derivativeAt(const CompiledPoly& p, int j, const Eigen::VectorXd& q) {
  Box X(static_cast<std::size_t>(q.size()));
  for (Eigen::Index i = 0; i < q.size(); ++i) X[static_cast<std::size_t>(i)] = {q[i], q[i]};
  return encloseDerivative(p, j, X).mid();
}

class Search {
 public:
  Search(const std::vector<CompiledPoly>& f, const std::vector<int>& vars, const Eigen::VectorXd& base, const RootSearchOptions& opt)
      : f_(f), v_(vars), base_(base), opt_(opt), k_(static_cast<int>(vars.size())) {
    for (const auto& p : f)
      for (const auto& t : p.terms)
        if (!t.rates.empty()) throw std::invalid_argument("isolateRoots: the polynomials must not hold joint rates");
  }

  Box full(const std::vector<Iv>& x) const {
    Box X(static_cast<std::size_t>(base_.size()));
    for (Eigen::Index i = 0; i < base_.size(); ++i) X[static_cast<std::size_t>(i)] = {base_[i], base_[i]};
    for (int i = 0; i < k_; ++i) X[static_cast<std::size_t>(v_[static_cast<std::size_t>(i)])] = x[static_cast<std::size_t>(i)];
    return X;
  }
  Eigen::VectorXd point(const Eigen::VectorXd& y) const {
    Eigen::VectorXd q = base_;
    for (int i = 0; i < k_; ++i) q[v_[static_cast<std::size_t>(i)]] = y[i];
    return q;
  }

  /// Rows of the square subsystem: the best conditioned k of the Jacobian's rows at y (QR with column pivoting on J^T).
  std::vector<int> squareRows(const Eigen::VectorXd& q) const {
    const int m = static_cast<int>(f_.size());
    if (m == k_) {
      std::vector<int> all(static_cast<std::size_t>(m));
      for (int i = 0; i < m; ++i) all[static_cast<std::size_t>(i)] = i;
      return all;
    }
    Eigen::MatrixXd Jt(k_, m);
    for (int i = 0; i < m; ++i)
      for (int c = 0; c < k_; ++c) Jt(c, i) = derivativeAt(f_[static_cast<std::size_t>(i)], v_[static_cast<std::size_t>(c)], q);
    Eigen::ColPivHouseholderQR<Eigen::MatrixXd> qr(Jt);
    std::vector<int> rows;
    for (int i = 0; i < k_; ++i) rows.push_back(qr.colsPermutation().indices()[i]);
    return rows;
  }

  enum class Verdict { None, One, Split };

  /// The Krawczyk test on x (the variables' intervals); x is narrowed to x and K(x) where that helps.
  Verdict test(std::vector<Iv>& x) {
    const Box X = full(x);
    for (const auto& p : f_)
      if (!enclose(p, X).has(0)) return Verdict::None;
    Eigen::VectorXd y(k_);
    for (int i = 0; i < k_; ++i) y[i] = x[static_cast<std::size_t>(i)].mid();
    const Eigen::VectorXd qy = point(y);
    const std::vector<int> rows = squareRows(qy);
    Eigen::MatrixXd J(k_, k_);
    for (int r = 0; r < k_; ++r)
      for (int c = 0; c < k_; ++c) J(r, c) = derivativeAt(f_[static_cast<std::size_t>(rows[r])], v_[static_cast<std::size_t>(c)], qy);
    Eigen::FullPivLU<Eigen::MatrixXd> lu(J);
    if (!lu.isInvertible()) return Verdict::Split;
    const Eigen::MatrixXd Y = lu.inverse();
    if (!Y.allFinite()) return Verdict::Split;
    std::vector<Iv> yi;
    for (int i = 0; i < k_; ++i) yi.push_back({y[i], y[i]});
    const Box Y0 = full(yi);  // degenerate at y
    std::vector<Iv> Fy(static_cast<std::size_t>(k_));
    std::vector<std::vector<Iv>> D(static_cast<std::size_t>(k_), std::vector<Iv>(static_cast<std::size_t>(k_)));
    for (int r = 0; r < k_; ++r) {
      Fy[static_cast<std::size_t>(r)] = enclose(f_[static_cast<std::size_t>(rows[r])], Y0);
      for (int c = 0; c < k_; ++c)
        D[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)] =
            encloseDerivative(f_[static_cast<std::size_t>(rows[r])], v_[static_cast<std::size_t>(c)], X);
    }
    bool inside = true;
    std::vector<Iv> K(static_cast<std::size_t>(k_));
    for (int i = 0; i < k_; ++i) {
      Iv Ki{y[i], y[i]};
      for (int r = 0; r < k_; ++r) Ki = Ki - Y(i, r) * Fy[static_cast<std::size_t>(r)];
      for (int c = 0; c < k_; ++c) {
        Iv m{c == i ? 1.0 : 0.0, c == i ? 1.0 : 0.0};  // (I - Y F'(X))_ic
        for (int r = 0; r < k_; ++r) m = m - Y(i, r) * D[static_cast<std::size_t>(r)][static_cast<std::size_t>(c)];
        Ki = Ki + widen(m * Iv{x[static_cast<std::size_t>(c)].lo - y[c], x[static_cast<std::size_t>(c)].hi - y[c]});
      }
      K[static_cast<std::size_t>(i)] = Ki;
      const Iv& xi = x[static_cast<std::size_t>(i)];
      if (Ki.hi < xi.lo || Ki.lo > xi.hi) return Verdict::None;
      inside = inside && Ki.lo > xi.lo && Ki.hi < xi.hi;
    }
    if (inside && static_cast<int>(f_.size()) == k_) return Verdict::One;
    if (inside) {  // one zero of the square subsystem: a zero of the system when the other equations vanish there
      std::vector<Iv> z = x;
      const Eigen::VectorXd r = newton(z, rows);
      const Box at = full([&] {
        std::vector<Iv> p;
        for (int i = 0; i < k_; ++i) p.push_back({r[i] - 1e-9 * (1 + std::fabs(r[i])), r[i] + 1e-9 * (1 + std::fabs(r[i]))});
        return p;
      }());
      for (const auto& p : f_)
        if (!enclose(p, at).has(0)) return Verdict::None;
      return Verdict::One;
    }
    for (int i = 0; i < k_; ++i) {  // x := x and K(x)
      Iv& xi = x[static_cast<std::size_t>(i)];
      xi = {std::max(xi.lo, K[static_cast<std::size_t>(i)].lo), std::min(xi.hi, K[static_cast<std::size_t>(i)].hi)};
    }
    return Verdict::Split;
  }

  /// Newton's method on the square subsystem from the midpoint of x (where a unique zero is proven).
  Eigen::VectorXd newton(const std::vector<Iv>& x, const std::vector<int>& rows) const {
    Eigen::VectorXd y(k_);
    for (int i = 0; i < k_; ++i) y[i] = x[static_cast<std::size_t>(i)].mid();
    for (int it = 0; it < 60; ++it) {
      const Eigen::VectorXd q = point(y);
      Eigen::VectorXd F(k_);
      Eigen::MatrixXd J(k_, k_);
      for (int r = 0; r < k_; ++r) {
        F[r] = f_[static_cast<std::size_t>(rows[r])](q, Eigen::VectorXd());
        for (int c = 0; c < k_; ++c) J(r, c) = derivativeAt(f_[static_cast<std::size_t>(rows[r])], v_[static_cast<std::size_t>(c)], q);
      }
      const Eigen::VectorXd step = J.fullPivLu().solve(F);
      if (!step.allFinite()) break;
      y -= step;
      for (int i = 0; i < k_; ++i)  // the zero is in x: stay there
        y[i] = std::clamp(y[i], x[static_cast<std::size_t>(i)].lo, x[static_cast<std::size_t>(i)].hi);
      if (step.norm() <= 1e-15 * (1 + y.norm())) break;
    }
    return y;
  }

  RootSearchResult run(const Eigen::VectorXd& lo, const Eigen::VectorXd& hi) {
    RootSearchResult out;
    std::deque<std::vector<Iv>> work;
    std::vector<Iv> start;
    for (int i = 0; i < k_; ++i) start.push_back({lo[i], hi[i]});
    work.push_back(start);
    while (!work.empty()) {
      if (out.boxes >= opt_.maxBoxes) {
        out.complete = false;
        for (const auto& x : work) out.undecided.push_back(point(midpoint(x)));
        break;
      }
      std::vector<Iv> x = work.front();
      work.pop_front();
      ++out.boxes;
      const Verdict v = test(x);
      if (v == Verdict::None) continue;
      if (v == Verdict::One) {
        const Eigen::VectorXd q = point(newton(x, squareRows(point(midpoint(x)))));
        out.roots.push_back(q);
        continue;
      }
      int widest = 0;
      for (int i = 1; i < k_; ++i)
        if (x[static_cast<std::size_t>(i)].rad() > x[static_cast<std::size_t>(widest)].rad()) widest = i;
      if (x[static_cast<std::size_t>(widest)].hi - x[static_cast<std::size_t>(widest)].lo < opt_.minWidth) {
        out.undecided.push_back(point(midpoint(x)));
        continue;
      }
      std::vector<Iv> a = x, b = x;
      // off the middle: a zero at a round number (0, pi/2) would sit on the face of both halves, where no test decides
      const Iv& w = x[static_cast<std::size_t>(widest)];
      const double m = w.lo + (0.5 + 0.0123456789) * (w.hi - w.lo);
      a[static_cast<std::size_t>(widest)].hi = m;
      b[static_cast<std::size_t>(widest)].lo = m;
      work.push_back(a);
      work.push_back(b);
    }
    return out;
  }

 private:
  Eigen::VectorXd midpoint(const std::vector<Iv>& x) const {
    Eigen::VectorXd y(k_);
    for (int i = 0; i < k_; ++i) y[i] = x[static_cast<std::size_t>(i)].mid();
    return y;
  }

  const std::vector<CompiledPoly>& f_;
  const std::vector<int>& v_;
  Eigen::VectorXd base_;
  RootSearchOptions opt_;
  int k_;
};

}  // namespace

RootSearchResult isolateRoots(const std::vector<CompiledPoly>& f, const std::vector<int>& vars, const Eigen::VectorXd& base,
                              const Eigen::VectorXd& lo, const Eigen::VectorXd& hi, const RootSearchOptions& opt) {
  if (vars.empty() || f.size() < vars.size()) throw std::invalid_argument("isolateRoots: needs as many equations as variables, at least one");
  if (lo.size() != static_cast<Eigen::Index>(vars.size()) || hi.size() != lo.size())
    throw std::invalid_argument("isolateRoots: one interval per variable");
  for (Eigen::Index i = 0; i < lo.size(); ++i)
    if (!(std::isfinite(lo[i]) && std::isfinite(hi[i]) && lo[i] <= hi[i])) throw std::invalid_argument("isolateRoots: empty or infinite interval");
  Search s(f, vars, base, opt);
  RootSearchResult r = s.run(lo, hi);
  // zeros on a shared face of two boxes are found twice; undecided boxes of one cluster are one place
  auto dedupe = [](std::vector<Eigen::VectorXd>& v, double tol) {
    std::vector<Eigen::VectorXd> out;
    for (const auto& p : v) {
      bool seen = false;
      for (const auto& o : out) seen = seen || (o - p).lpNorm<Eigen::Infinity>() <= tol * (1 + p.lpNorm<Eigen::Infinity>());
      if (!seen) out.push_back(p);
    }
    v = std::move(out);
  };
  dedupe(r.roots, 1e-9);
  dedupe(r.undecided, 1e-4);
  return r;
}

}  // namespace robosolve::core
