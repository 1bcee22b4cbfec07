// Properties of the constrained model on random planar chains and random constraints: the adjugate inverse,
// A F = 0, time derivatives against finite differences, a positive reduced inertia, and the closed loop's
// lambda = lambda_d, vdot = vdot_d.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "robosolve/problems/constrained/reduced_model.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "support/random_robot.hpp"

using namespace robosolve;
using namespace robosolve::constrained;
using Eigen::MatrixXd;
using Eigen::VectorXd;

namespace {

// A random revolute chain with its tip on the line x = value (or a random expression constraint for k = 2),
// completed by the tip's y row (and joint rates).
struct RandomConstrained {
  testing::RandomChain chain;
  ConstrainedModel model;
};

RandomConstrained randomConstrained(std::mt19937& rng, int n, int k) {
  RandomConstrained r{testing::randomChain(rng, n, false, std::bernoulli_distribution(0.5)(rng)), {}};
  const model::Robot& robot = r.chain.robot;
  const auto angles = model::linkAngles(robot);
  const auto tip = model::linkTip(robot, n - 1);
  const auto xy = model::components(tip, angles);
  std::vector<core::TrigPoly> h = {xy[0] - core::TrigPoly::constant(n, core::sym("x0"))};
  if (k == 2) h.push_back(core::TrigPoly::wave(core::AngleCoeffs(n, 1), core::Wave::Sin, 1));  // sin of a sum
  const core::TrigMatrix J = model::pointJacobian(tip, angles);
  core::TrigMatrix D(n - k, n, n);
  for (int j = 0; j < n; ++j) D(0, j) = J(1, j);
  for (int i = 1; i < n - k; ++i) D(i, i - 1) = core::TrigPoly::constant(n, 1);
  const std::vector<bool> prismatic(n, false);
  const core::TrigMatrix M = model::sumMatrices(model::linkInertiaMatrices(robot));
  const auto cs = model::coriolisTerms(M, prismatic);
  const auto g = model::gradient(model::potentialEnergy(robot), prismatic);
  r.model = constrainedModel(M, cs.c, g, h, D, prismatic);
  return r;
}

core::Values withX0(const core::Values& v) {
  core::Values out = v;
  out.map[core::sym("x0")] = 0.7;
  return out;
}

VectorXd randomVector(std::mt19937& rng, int n, double a) {
  std::uniform_real_distribution<double> U(-a, a);
  VectorXd v(n);
  for (int i = 0; i < n; ++i) v[i] = U(rng);
  return v;
}

}  // namespace

TEST_CASE("[A; D] adj[A; D] = det [A; D] I and A adj_F = 0 exactly, for random chains and constraints", "[constrained]") {
  std::mt19937 rng(11);
  for (int n : {2, 3, 4})
    for (int k = 1; k <= std::min(2, n - 1); ++k) {
      RandomConstrained r = randomConstrained(rng, n, k);
      const ConstrainedModel& m = r.model;
      const core::TrigMatrix P = multiply(stackRows(m.A, m.D), m.adj);
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < n; ++j) CHECK((P(i, j) - (i == j ? m.det : core::TrigPoly(n))).isZero());
      CHECK(isZero(multiply(m.A, m.adjF)));
      // and numerically, [A; D] [E F] = I at a random q
      const VectorXd q = randomVector(rng, n, 2.0), z = VectorXd::Zero(n);
      const core::Values values = withX0(r.chain.values);
      MatrixXd AD(n, n);
      AD << (*compile(m.A, values))(q, z), (*compile(m.D, values))(q, z);
      const double det = (*compile(m.det, values))(q, z);
      const MatrixXd EF = (*compile(m.adj, values))(q, z) / det;
      CHECK((AD * EF - MatrixXd::Identity(n, n)).cwiseAbs().maxCoeff() < 1e-9);
      CHECK(det == Approx(AD.determinant()).epsilon(1e-10).margin(1e-12));
    }
}

TEST_CASE("A_dot and D_dot are the time derivatives of A and D along qdot (central differences)", "[constrained]") {
  std::mt19937 rng(12);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 2 + trial % 3, k = 1 + (trial % 2) * (n > 2);
    RandomConstrained r = randomConstrained(rng, n, k);
    const core::Values values = withX0(r.chain.values);
    const VectorXd q = randomVector(rng, n, 2.0), qd = randomVector(rng, n, 1.5), z = VectorXd::Zero(n);
    const double eps = 1e-6;
    for (auto [X, Xdot] : {std::pair{&r.model.A, &r.model.Adot}, std::pair{&r.model.D, &r.model.Ddot}}) {
      auto f = *compile(*X, values), fd = *compile(*Xdot, values);
      const MatrixXd fdiff = (f(q + eps * qd, z) - f(q - eps * qd, z)) / (2 * eps);
      CHECK((fdiff - fd(q, qd)).cwiseAbs().maxCoeff() < 1e-7);
    }
  }
}

TEST_CASE("F^T M F is positive definite and equals the numeric F^T M F of the Eigen path", "[constrained]") {
  std::mt19937 rng(13);
  for (int trial = 0; trial < 8; ++trial) {
    const int n = 2 + trial % 3, k = 1 + (trial % 2) * (n > 2);
    RandomConstrained r = randomConstrained(rng, n, k);
    const core::Values values = withX0(r.chain.values);
    const VectorXd q = randomVector(rng, n, 2.0), z = VectorXd::Zero(n);
    MatrixXd AD(n, n);
    AD << (*compile(r.model.A, values))(q, z), (*compile(r.model.D, values))(q, z);
    if (std::fabs(AD.determinant()) < 1e-2) continue;
    const MatrixXd F = AD.inverse().rightCols(n - k);
    model::NumericWorkspace ws(r.chain.numeric);
    MatrixXd M;
    model::inertiaMatrix(r.chain.numeric, q, ws, M);
    const double det = (*compile(r.model.det, values))(q, z);
    const MatrixXd R = (*compile(r.model.reducedNumerator, values))(q, z) / (det * det);
    CHECK((R - F.transpose() * M * F).cwiseAbs().maxCoeff() < 1e-8 * std::max(1.0, R.norm()));
    CHECK(Eigen::LLT<MatrixXd>(R).info() == Eigen::Success);
  }
}

TEST_CASE("in the closed loop of random 2R and 3R robots on a guide, lambda = lambda_d and vdot = vdot_d", "[constrained]") {
  std::mt19937 rng(14);
  std::uniform_real_distribution<double> L(0.6, 1.2), Mass(0.5, 3), Q(0.4, 1.0), Lam(-5, 5);
  int simulated = 0;
  for (int trial = 0; trial < 12 && simulated < 4; ++trial) {
    const int n = 2 + trial % 2;
    std::string joints;
    model::NumericRobot nr;
    for (int i = 0; i < n; ++i) {
      const double l = L(rng), m = Mass(rng);
      joints += fmt::format("{}{{\"l\": {}, \"dc\": {}, \"m\": {}, \"I\": {}}}", i ? ", " : "", l, l / 2, m, m * l * l / 12);
      nr.joints.push_back({model::JointType::Revolute, l, 0, m, l / 2, 0, m * l * l / 12});
    }
    VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = (i == 0 ? 1 : -1) * Q(rng);
    const Eigen::Vector2d tip = model::linkPoint(nr, q, n - 1, nr.joints[n - 1].l);
    const double lambda = Lam(rng);
    const std::string text = fmt::format(
        R"J({{"problem": "constrained", "robot": {{"joints": [{}], "gravity": [0, -9.81]}},
            "constraint": {{"link": {}, "axis": "x", "value": {}}}, "lambda_d": {},
            "trajectory": {{"type": "quintic", "axis": "y", "from": {}, "to": {}, "duration": 0.6}},
            "q": [{}], "simulate": {{"duration": 0.8, "dt": 0.01}}}})J",
        joints, n, tip.x(), lambda, tip.y(), tip.y() + 0.08, fmt::join(q.data(), q.data() + n, ", "));
    nlohmann::json j = nlohmann::json::parse(text);
    io::Node root(j, "");
    nlohmann::json out;
    try {
      out = io::toJson(solveConstrained(readConstrainedCase(root), {}).report);
    } catch (const UnsolvableError& e) {  // a random motion may cross a singularity of [A; D]: said, not integrated
      INFO(e.what());
      CHECK(std::string(e.what()).find("singular") != std::string::npos);
      continue;
    }
    ++simulated;
    const auto& sim = out["numeric"]["simulation"];
    INFO(text);
    CHECK(sim["max_lambda_error"].get<double>() < 1e-6);
    CHECK(sim["max_vdot_error"].get<double>() < 1e-6);
    CHECK(sim["max_tracking_error"].get<double>() < 1e-6);
    CHECK(std::fabs(sim["max_abs_lambda"].get<double>() - std::fabs(lambda)) < 1e-6);
  }
  CHECK(simulated >= 3);
}
