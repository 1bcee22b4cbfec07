// core/trig_roots: every zero of random trigonometric systems in the box, certified, against a dense independent
// scan (sign changes of one equation on a grid, Newton from every grid point), and the undecided cases said.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/LU>

#include "robosolve/core/trig_roots.hpp"

using namespace robosolve;
using core::CompiledPoly;
using core::CompiledTerm;

namespace {

constexpr double kPi = 3.14159265358979323846;

CompiledTerm wave(double c, std::vector<std::pair<int, double>> angle, int w) {
  CompiledTerm t;
  t.c = c;
  t.angle = std::move(angle);
  t.wave = w;
  return t;
}

double value(const CompiledPoly& p, double q1) {
  Eigen::VectorXd q(1);
  q << q1;
  return p(q, Eigen::VectorXd());
}

}  // namespace

TEST_CASE("the zeros of random one-variable trigonometric polynomials are all found, each once", "[core][trig_roots]") {
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> coef(-1, 1);
  int total = 0;
  for (int trial = 0; trial < 200; ++trial) {
    CompiledPoly p;
    p.terms.push_back(wave(coef(rng), {}, 0));
    for (int h = 1; h <= 3; ++h) {
      p.terms.push_back(wave(coef(rng), {{0, h}}, 1));
      p.terms.push_back(wave(coef(rng), {{0, h}}, 2));
    }
    const double s = 0.01234567;
    const auto r = core::isolateRoots({p}, {0}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, -kPi + s),
                                      Eigen::VectorXd::Constant(1, kPi + s));
    REQUIRE(r.complete);
    // the independent count: sign changes on a fine grid of one period (simple zeros: a random polynomial has no other)
    int changes = 0;
    const int N = 20000;
    for (int i = 0; i < N; ++i) {
      const double a = -kPi + s + 2 * kPi * i / N, b = -kPi + s + 2 * kPi * (i + 1) / N;
      if ((value(p, a) < 0) != (value(p, b) < 0)) ++changes;
    }
    INFO("trial " << trial);
    CHECK(r.undecided.empty());
    CHECK(static_cast<int>(r.roots.size()) == changes);
    for (const auto& q : r.roots) CHECK(std::fabs(p(q, Eigen::VectorXd())) < 1e-12);
    total += changes;
  }
  CHECK(total > 300);
}

TEST_CASE("the zeros of random two-variable systems match Newton's method from a dense grid of starts", "[core][trig_roots]") {
  std::mt19937 rng(8);
  std::uniform_real_distribution<double> coef(-1, 1);
  const double s = 0.01234567;
  int total = 0;
  for (int trial = 0; trial < 40; ++trial) {
    std::vector<CompiledPoly> f(2);
    for (auto& p : f) {
      p.terms.push_back(wave(0.3 * coef(rng), {}, 0));
      for (const auto& a : std::vector<std::vector<std::pair<int, double>>>{{{0, 1}}, {{1, 1}}, {{0, 1}, {1, 1}}}) {
        p.terms.push_back(wave(coef(rng), a, 1));
        p.terms.push_back(wave(coef(rng), a, 2));
      }
    }
    const Eigen::Vector2d lo(-kPi + s, -kPi + s), hi(kPi + s, kPi + s);
    const auto r = core::isolateRoots(f, {0, 1}, Eigen::VectorXd::Zero(2), lo, hi);
    INFO("trial " << trial);
    REQUIRE(r.complete);
    CHECK(r.undecided.empty());
    for (const auto& q : r.roots) {
      CHECK(std::fabs(f[0](q, Eigen::VectorXd())) < 1e-11);
      CHECK(std::fabs(f[1](q, Eigen::VectorXd())) < 1e-11);
    }
    // Newton from 40 x 40 starts (numeric derivatives): every zero it reaches is among the roots found
    for (int i = 0; i < 40; ++i)
      for (int j = 0; j < 40; ++j) {
        Eigen::VectorXd q(2);
        q << -kPi + 2 * kPi * (i + 0.5) / 40, -kPi + 2 * kPi * (j + 0.5) / 40;
        bool converged = false;
        for (int it = 0; it < 50; ++it) {
          Eigen::Vector2d F(f[0](q, Eigen::VectorXd()), f[1](q, Eigen::VectorXd()));
          if (F.norm() < 1e-13) {
            converged = true;
            break;
          }
          Eigen::Matrix2d J;
          for (int c = 0; c < 2; ++c) {
            Eigen::VectorXd a = q, b = q;
            a[c] += 1e-7;
            b[c] -= 1e-7;
            J(0, c) = (f[0](a, Eigen::VectorXd()) - f[0](b, Eigen::VectorXd())) / 2e-7;
            J(1, c) = (f[1](a, Eigen::VectorXd()) - f[1](b, Eigen::VectorXd())) / 2e-7;
          }
          q -= J.fullPivLu().solve(F);
          if (!q.allFinite()) break;
        }
        if (!converged) continue;
        for (int c = 0; c < 2; ++c) q[c] = q[c] - 2 * kPi * std::floor((q[c] - lo[c]) / (2 * kPi));
        bool found = false;
        for (const auto& z : r.roots) found = found || (z - q).norm() < 1e-6;
        CHECK(found);
      }
    total += static_cast<int>(r.roots.size());
  }
  CHECK(total > 40);
}

TEST_CASE("a double zero is left undecided, never counted or dropped", "[core][trig_roots]") {
  CompiledPoly p;  // 1 - cos q: a double zero at q = 0
  p.terms.push_back(wave(1, {}, 0));
  p.terms.push_back(wave(-1, {{0, 1}}, 1));
  const auto r = core::isolateRoots({p}, {0}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, -kPi + 0.0123),
                                    Eigen::VectorXd::Constant(1, kPi + 0.0123));
  CHECK(r.roots.empty());
  REQUIRE(r.undecided.size() == 1);
  CHECK(std::fabs(r.undecided[0][0]) < 1e-6);
}

TEST_CASE("an overdetermined system keeps only the zeros where every equation vanishes", "[core][trig_roots]") {
  // sin q = 0 (q = 0, pi) and cos q - 1 + 0 sin: 1 - cos q has a double zero; use sin(2q) = 0 and sin q = 0 instead
  CompiledPoly a, b;
  a.terms.push_back(wave(1, {{0, 2}}, 2));  // zeros 0, +-pi/2, pi
  b.terms.push_back(wave(1, {{0, 1}}, 2));  // zeros 0, pi
  const auto r = core::isolateRoots({a, b}, {0}, Eigen::VectorXd::Zero(1), Eigen::VectorXd::Constant(1, -kPi + 0.0123),
                                    Eigen::VectorXd::Constant(1, kPi + 0.0123));
  REQUIRE(r.roots.size() == 2);
  CHECK(r.undecided.empty());
}
