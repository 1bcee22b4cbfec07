// pdgain: without limits, ||dg/dq|| <= alpha + sum_p beta_p |q_p| (alpha_affine), checked against dg/dq by
// central differences of the numeric gravity vector (model/numeric_dynamics), an independent route.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "robosolve/io/format.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "support/random_robot.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

const io::Item* find(const io::Report& r, const std::string& pointer, bool numeric) {
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (it.pointer == pointer && it.numeric == numeric) return &it;
  return nullptr;
}

double number(const io::Report& r, const std::string& pointer) {
  const io::Item* it = find(r, pointer, true);
  INFO(pointer);
  REQUIRE(it != nullptr);
  return it->value.numbers(0, 0);
}

/// The random chain as a pdgain case in numbers (no limits).
json caseOf(const model::NumericRobot& robot) {
  json j = {{"problem", "pdgain"},
            {"robot", {{"gravity", {robot.gravity[0], robot.gravity[1]}}, {"joints", json::array()}}}};
  for (const auto& nj : robot.joints)
    j["robot"]["joints"].push_back({{"type", nj.type == model::JointType::Prismatic ? "P" : "R"},
                                    {"l", nj.l},
                                    {"dc", nj.dc},
                                    {"dcy", nj.dcy},
                                    {"m", nj.m},
                                    {"I", nj.I},
                                    {"offset", nj.offset}});
  j["robot"]["payload"] = {{"m", robot.payloadM}, {"I", robot.payloadI}};
  return j;
}

/// dg/dq by central differences of the numeric g(q).
Eigen::MatrixXd gravityHessian(const model::NumericRobot& robot, const Eigen::VectorXd& q) {
  model::NumericWorkspace ws(robot);
  const int n = static_cast<int>(q.size());
  Eigen::MatrixXd H(n, n);
  Eigen::VectorXd gp, gm;
  for (int j = 0; j < n; ++j) {
    const double h = 1e-5 * std::max(1.0, std::fabs(q[j]));
    Eigen::VectorXd a = q, b = q;
    a[j] += h;
    b[j] -= h;
    model::gravityVector(robot, a, ws, gp);
    model::gravityVector(robot, b, ws, gm);
    H.col(j) = (gp - gm) / (2 * h);
  }
  return H;
}

double norm(const Eigen::MatrixXd& H) {
  const Eigen::VectorXd ev = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(0.5 * (H + H.transpose())).eigenvalues();
  return std::max(std::fabs(ev.minCoeff()), std::fabs(ev.maxCoeff()));
}

}  // namespace

TEST_CASE("alpha + beta |q_p| bounds dg/dq of random R/P chains everywhere, and neither can be smaller",
          "[pdgain][alpha_affine]") {
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> angle(-3.14159, 3.14159), ext(-6.0, 6.0);
  int chains = 0;
  for (int trial = 0; chains < 25 && trial < 400; ++trial) {
    const int n = 2 + trial % 2;
    auto rc = testing::randomChain(rng, n, /*allowPrismatic=*/true, /*absolute=*/false);
    std::vector<int> P;
    for (int i = 0; i < n; ++i)
      if (rc.numeric.joints[i].type == model::JointType::Prismatic) P.push_back(i);
    if (P.empty() || P.size() == static_cast<size_t>(n)) continue;
    const io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(caseOf(rc.numeric), "")), {}).report;
    if (!find(r, "/alpha_affine/alpha", true)) continue;  // no prismatic position in dg/dq (a P joint before every R)
    ++chains;
    INFO("chain " << caseOf(rc.numeric).dump());
    const double alpha = number(r, "/alpha_affine/alpha"), alphaUpper = number(r, "/alpha_affine/alpha_upper");
    std::map<int, double> beta, betaUpper;
    for (int p : P)
      if (find(r, "/alpha_affine/beta/q" + std::to_string(p + 1), true)) {
        beta[p] = number(r, "/alpha_affine/beta/q" + std::to_string(p + 1));
        betaUpper[p] = number(r, "/alpha_affine/beta_upper/q" + std::to_string(p + 1));
      }
    REQUIRE(!beta.empty());
    // the bound holds at random q, the prismatic positions far out too
    for (int s = 0; s < 300; ++s) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q[i] = rc.numeric.joints[i].type == model::JointType::Prismatic ? ext(rng) * (s % 3 ? 1 : 100) : angle(rng);
      double bound = alphaUpper;
      for (const auto& [p, b] : betaUpper) bound += b * std::fabs(q[p]);
      INFO("q = " << q.transpose());
      CHECK(norm(gravityHessian(rc.numeric, q)) <= bound * (1 + 1e-6) + 1e-6);
    }
    // alpha is attained with every prismatic position at 0, each beta as the slope far out along its joint
    double best0 = 0;
    std::map<int, double> slope;
    const double far = 1e4;
    for (int s = 0; s < 3000; ++s) {
      Eigen::VectorXd q = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < n; ++i)
        if (rc.numeric.joints[i].type == model::JointType::Revolute) q[i] = angle(rng);
      best0 = std::max(best0, norm(gravityHessian(rc.numeric, q)));
      for (const auto& [p, b] : beta) {
        Eigen::VectorXd qf = q;
        qf[p] = far;
        slope[p] = std::max(slope[p], norm(gravityHessian(rc.numeric, qf)) / far);
      }
    }
    CHECK(best0 >= 0.99 * alpha - 1e-9);
    CHECK(best0 <= alpha * (1 + 1e-6) + 1e-9);
    for (const auto& [p, b] : beta) {
      INFO("joint " << p + 1);
      CHECK(slope[p] >= 0.99 * b - 1e-9);
      CHECK(slope[p] <= b + (alphaUpper + 1e-6) / far);
    }
  }
  CHECK(chains >= 20);
}

TEST_CASE("the RP arm's affine bound is beta = m2 g0 symbolically, and the gain note uses the certified numbers",
          "[pdgain][alpha_affine]") {
  const json j = json::parse(R"({
    "problem": "pdgain",
    "robot": {"joints": [{"type": "R", "l": 0, "dc": "dc1", "m": "m1", "I": "I1"},
                         {"type": "P", "dc": "dc2", "m": "m2", "I": "I2"}],
              "gravity": [0, "-g0"]},
    "values": {"dc1": 0.3, "dc2": -0.25, "m1": 8, "m2": 4, "I1": 0.5, "I2": 0.2, "g0": 9.81}})");
  const io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(j, "")), {}).report;
  const io::Item* beta = find(r, "/alpha_affine/beta/q2", false);
  REQUIRE(beta != nullptr);
  CHECK((beta->value.exprs.at(0) - core::sym("m2") * core::sym("g0")).expand().is_zero());
  CHECK(number(r, "/alpha_affine/beta/q2") == Approx(4 * 9.81).epsilon(1e-9));
  bool noted = false;
  for (const auto& s : r.sections)
    for (const auto& n : s.notes) noted = noted || io::withNumbers(n, -1).find("K_P,min > 39.855 + 39.24 L_2") != std::string::npos;
  CHECK(noted);
}
