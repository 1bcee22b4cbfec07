// The global maximisation of ||dg/dq||: against brute force on fine grids (with dg/dq from finite
// differences of the numeric dynamics' g, an independent path), against lambda_max of the hand-derived
// C = sum_k R_k a_k a_k^T for random 2R / 3R (DH) and RRR (absolute) vertical arms, and on synthetic
// functions whose maximum a grid misses.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>
#include <string>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/io/case.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/pdgain/alpha.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

struct Arm {
  std::string text;                 // the case
  model::NumericRobot robot;        // the same robot, numeric
  double exact = 0;                 // lambda_max(C) derived by hand
};

/// A random vertical nR arm (DH or absolute), with offsets, lateral CoM offsets and a payload.
Arm randomArm(std::mt19937& rng, int n, bool absolute) {
  std::uniform_real_distribution<double> u(0.0, 1.0);
  auto in = [&](double lo, double hi) { return lo + (hi - lo) * u(rng); };
  Arm arm;
  arm.robot.coordinates = absolute ? model::Coordinates::Absolute : model::Coordinates::DH;
  arm.robot.gravity = {0.0, -9.81};
  arm.robot.payloadM = in(0.0, 2.0);
  json joints = json::array();
  for (int i = 0; i < n; ++i) {
    model::NumericJoint J;
    J.l = in(0.3, 1.2);
    J.dc = in(0.05, 0.9) * J.l;
    J.dcy = in(-0.1, 0.1);
    J.m = in(0.5, 12.0);
    J.I = in(0.01, 0.5);
    J.offset = in(-0.5, 0.5);
    arm.robot.joints.push_back(J);
    joints.push_back({{"type", "R"}, {"l", J.l}, {"dc", J.dc}, {"dcy", J.dcy}, {"m", J.m}, {"I", J.I}, {"offset", J.offset}});
  }
  json c = {{"problem", "pdgain"},
            {"coordinates", absolute ? "absolute" : "dh"},
            {"robot", {{"gravity", {0, -9.81}}, {"payload", {{"m", arm.robot.payloadM}}}, {"joints", joints}}}};
  arm.text = c.dump();
  // U = sum_k g0 (m_k dc_k + M_{>k} l_k) sin(phi_k) + g0 m_k dcy_k cos(phi_k) (+ const), phi_k = a_k . q:
  // R_k = g0 |(m_k dc_k + M_{>k} l_k, m_k dcy_k)|, a_k = e_k (absolute) or (1, ..., 1, 0, ...) (DH).
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int k = 0; k < n; ++k) {
    double beyond = arm.robot.payloadM;
    for (int j = k + 1; j < n; ++j) beyond += arm.robot.joints[j].m;
    const auto& J = arm.robot.joints[k];
    const double R = 9.81 * std::hypot(J.m * J.dc + beyond * J.l, J.m * J.dcy);
    Eigen::VectorXd a = Eigen::VectorXd::Zero(n);
    if (absolute)
      a(k) = 1;
    else
      a.head(k + 1).setOnes();
    C += R * a * a.transpose();
  }
  arm.exact = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C).eigenvalues().maxCoeff();
  return arm;
}

/// ||dg/dq|| at q with dg/dq from central differences of the numeric dynamics' g(q).
double fdNorm(const model::NumericRobot& robot, model::NumericWorkspace& ws, const Eigen::VectorXd& q) {
  const int n = robot.dof();
  const double h = 1e-5;
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd gp(n), gm(n), y = q;
  for (int j = 0; j < n; ++j) {
    y(j) = q(j) + h;
    model::gravityVector(robot, y, ws, gp);
    y(j) = q(j) - h;
    model::gravityVector(robot, y, ws, gm);
    y(j) = q(j);
    H.col(j) = (gp - gm) / (2 * h);
  }
  return pdgain::spectralNorm(0.5 * (H + H.transpose()), true);
}

struct Grid {
  double best = 0;
  Eigen::VectorXd at;
};

/// max over a grid of `points` per angle spanning [centre - half, centre + half]^n.
Grid gridMax(const model::NumericRobot& robot, const Eigen::VectorXd& centre, double half, int points) {
  const int n = robot.dof();
  model::NumericWorkspace ws(robot);
  Grid g;
  std::vector<int> idx(n, 0);
  Eigen::VectorXd q(n);
  for (;;) {
    for (int j = 0; j < n; ++j) q(j) = centre(j) - half + 2 * half * idx[j] / (points - 1);
    const double v = fdNorm(robot, ws, q);
    if (v > g.best) {
      g.best = v;
      g.at = q;
    }
    int j = 0;
    while (j < n && ++idx[j] == points) idx[j++] = 0;
    if (j == n) break;
  }
  return g;
}

const io::Item& numericItem(const io::Report& r, const std::string& pointer) {
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (it.pointer == pointer && it.numeric) return it;
  FAIL("no numeric item " << pointer);
  throw;
}

void checkArm(const Arm& arm, int gridPoints) {
  json j = json::parse(arm.text);
  io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(j, "")), {}).report;
  const double alpha = numericItem(r, "/alpha").value.numbers(0, 0);
  const double upper = numericItem(r, "/alpha_upper").value.numbers(0, 0);
  const Eigen::VectorXd at = numericItem(r, "/alpha_at").value.numbers.col(0);
  const int n = arm.robot.dof();
  INFO(arm.text);
  // exact: the hand-derived lambda_max(C)
  CHECK(alpha == Approx(arm.exact).epsilon(1e-9));
  CHECK(upper >= arm.exact * (1 - 1e-12));
  CHECK(upper <= arm.exact * (1 + 1e-9));
  // attained: the reported maximiser gives alpha through the numeric dynamics
  model::NumericWorkspace ws(arm.robot);
  CHECK(fdNorm(arm.robot, ws, at) == Approx(alpha).epsilon(1e-8));
  // brute force: a coarse grid over the torus never beats alpha; a fine grid around its best comes close
  Grid coarse = gridMax(arm.robot, Eigen::VectorXd::Zero(n), M_PI, gridPoints);
  CHECK(coarse.best <= alpha * (1 + 1e-8));
  CHECK(coarse.best >= alpha * (1 - 0.05));
  Grid fine = gridMax(arm.robot, coarse.at, 2 * M_PI / (gridPoints - 1), n == 2 ? 81 : 25);
  CHECK(fine.best <= alpha * (1 + 1e-8));
  CHECK(fine.best >= alpha * (1 - 1e-4));
}

}  // namespace

TEST_CASE("numeric alpha of random 2R vertical arms is the exact maximum, never below brute force", "[pdgain][alpha]") {
  std::mt19937 rng(20230612);
  for (int trial = 0; trial < 6; ++trial) checkArm(randomArm(rng, 2, false), 181);
}

TEST_CASE("numeric alpha of random 3R vertical arms (DH) is the exact maximum, never below brute force", "[pdgain][alpha]") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 3; ++trial) checkArm(randomArm(rng, 3, false), 41);
}

TEST_CASE("numeric alpha of random RRR arms in absolute coordinates is the exact maximum", "[pdgain][alpha]") {
  std::mt19937 rng(33);
  for (int trial = 0; trial < 3; ++trial) checkArm(randomArm(rng, 3, true), 41);
}

TEST_CASE("numeric alpha of 4R..6R vertical arms equals lambda_max of C to 1e-9", "[pdgain][alpha]") {
  std::mt19937 rng(456);
  for (int n = 4; n <= 6; ++n) {
    Arm arm = randomArm(rng, n, false);
    json j = json::parse(arm.text);
    io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(j, "")), {}).report;
    INFO(n << "R: " << arm.text);
    CHECK(numericItem(r, "/alpha").value.numbers(0, 0) == Approx(arm.exact).epsilon(1e-9));
  }
}

TEST_CASE("the branch and bound finds a narrow peak that every initial grid point misses", "[pdgain][alpha]") {
  // ||H(x)|| = 1 + 5 exp(-((x - x0)/w)^2): w = 0.004 is far below the initial grid spacing 2 pi / 64.
  const double x0 = 1.2345678, w = 0.004;
  pdgain::MatrixFunction H = [&](const Eigen::VectorXd& x, Eigen::MatrixXd& out) {
    out.resize(1, 1);
    out(0, 0) = 1 + 5 * std::exp(-std::pow((x(0) - x0) / w, 2));
  };
  // |d^2/dx^2 5 exp(-(x/w)^2)| <= 10 / w^2
  std::vector<pdgain::SearchCoordinate> c = {{pdgain::SearchCoordinate::Kind::Periodic, -M_PI, M_PI, 10 / (w * w)}};
  pdgain::AlphaOptions opt;
  opt.initialCellsLog2 = 6;
  auto r = pdgain::maximizeSpectralNorm(H, c, opt);
  CHECK(r.alpha == Approx(6.0).epsilon(1e-10));
  CHECK(r.at(0) == Approx(x0).margin(1e-5));
  CHECK(r.converged);
  CHECK(r.upperBound >= 6.0);
  double grid = 0;  // what the initial 65 grid points see
  for (int i = 0; i <= 64; ++i) grid = std::max(grid, 1 + 5 * std::exp(-std::pow((-M_PI + 2 * M_PI * i / 64 - x0) / w, 2)));
  CHECK(grid < 1.01);
}

TEST_CASE("the search of a 2 x 2 matrix with a known maximum is exact and certified", "[pdgain][alpha]") {
  // H = [[cos x, sin y], [sin y, -cos x]]: eigenvalues +-sqrt(cos^2 x + sin^2 y), max sqrt(2).
  pdgain::MatrixFunction H = [](const Eigen::VectorXd& x, Eigen::MatrixXd& out) {
    out.resize(2, 2);
    out << std::cos(x(0)), std::sin(x(1)), std::sin(x(1)), -std::cos(x(0));
  };
  std::vector<pdgain::SearchCoordinate> c(2);
  c[0].curvature = c[1].curvature = 1.0;
  auto r = pdgain::maximizeSpectralNorm(H, c);
  CHECK(r.alpha == Approx(std::sqrt(2.0)).epsilon(1e-12));
  CHECK(r.upperBound >= std::sqrt(2.0) * (1 - 1e-15));
  CHECK(r.upperBound <= std::sqrt(2.0) * (1 + 1e-9));
  CHECK(r.converged);
  CHECK(r.evaluations > 0);
}

TEST_CASE("a too small evaluation budget is reported as not converged, with a valid upper bound", "[pdgain][alpha]") {
  pdgain::MatrixFunction H = [](const Eigen::VectorXd& x, Eigen::MatrixXd& out) {
    out.resize(1, 1);
    out(0, 0) = std::sin(x(0)) + 0.5 * std::sin(3 * x(1) + 0.3) * std::cos(x(0));
  };
  std::vector<pdgain::SearchCoordinate> c(2);
  c[0].curvature = 1.5;
  c[1].curvature = 4.5;
  pdgain::AlphaOptions opt;
  opt.maxEvaluations = 50;
  opt.polish = false;
  opt.initialCellsLog2 = 2;
  auto r = pdgain::maximizeSpectralNorm(H, c, opt);
  CHECK(!r.converged);
  const double truth = std::hypot(1.0, 0.5);  // max of sin x + 0.5 cos x
  CHECK(r.upperBound >= truth);
  CHECK(r.alpha <= truth + 1e-12);
}

TEST_CASE("maximizeSpectralNorm refuses empty intervals and negative curvature", "[pdgain][alpha]") {
  pdgain::MatrixFunction H = [](const Eigen::VectorXd&, Eigen::MatrixXd& out) { out = Eigen::MatrixXd::Identity(1, 1); };
  std::vector<pdgain::SearchCoordinate> c(1);
  c[0].lo = c[0].hi = 0.0;
  CHECK_THROWS_AS(pdgain::maximizeSpectralNorm(H, c), std::invalid_argument);
  c[0].hi = 1.0;
  c[0].curvature = -1.0;
  CHECK_THROWS_AS(pdgain::maximizeSpectralNorm(H, c), std::invalid_argument);
}

TEST_CASE("a trigonometric matrix with a polynomial variable needs its range", "[pdgain][alpha]") {
  pdgain::NumericTrigMatrix H;
  H.variables = 2;
  H.rows = H.cols = 1;
  H.terms.push_back({{1, 0}, true, {0, 1}, Eigen::MatrixXd::Constant(1, 1, 2.0)});  // 2 q2 sin q1
  CHECK_THROWS_AS(pdgain::maximizeTrigNorm(H, {std::nullopt, std::nullopt}), std::invalid_argument);
  auto r = pdgain::maximizeTrigNorm(H, {std::nullopt, std::array<double, 2>{-3.0, 1.0}});
  CHECK(r.search.alpha == Approx(6.0).epsilon(1e-12));
  CHECK(r.q(1) == Approx(-3.0));
}
