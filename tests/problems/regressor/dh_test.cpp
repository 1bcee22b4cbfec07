// The regressor of DH robots against an independent rank count: the standard 10 parameters per link
// (m, m c, the inertia about the link frame's origin) enter Newton-Euler linearly, so the base-parameter
// count p is the rank of the observation matrix stacked from Newton-Euler at random states.
#include <catch2/catch.hpp>

#include <random>

#include <Eigen/SVD>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/io/report.hpp"
#include "robosolve/problems/regressor/regressor.hpp"
#include "support/random_dh_robot.hpp"
#include "support/dh_case.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

using testing::caseText;

// Standard parameters of link i: m, h = m c (frame i), J = inertia about the origin of frame i (6 entries).
struct Standard {
  double m = 0;
  Eigen::Vector3d h = Eigen::Vector3d::Zero();
  Eigen::Matrix3d J = Eigen::Matrix3d::Zero();
};

// Newton-Euler with the standard parameters (linear in them): f = m a_O + wd x h0 + w x (w x h0),
// moment about O_i: J0 wd + w x J0 w + h0 x a_O.
Eigen::VectorXd newtonEulerStandard(const std::vector<testing::NumericDHRow>& rows, const std::vector<Standard>& par,
                                    const Eigen::Vector3d& gravity, const Eigen::VectorXd& q, const Eigen::VectorXd& qd,
                                    const Eigen::VectorXd& qdd) {
  const int n = static_cast<int>(rows.size());
  const auto T = testing::forwardKinematics(rows, q);
  Eigen::Vector3d w = Eigen::Vector3d::Zero(), wd = Eigen::Vector3d::Zero(), a = -gravity;
  std::vector<Eigen::Vector3d> fl(n), ml(n);
  for (int i = 1; i <= n; ++i) {
    const Eigen::Vector3d z = T[i - 1].block<3, 1>(0, 2), r = T[i].block<3, 1>(0, 3) - T[i - 1].block<3, 1>(0, 3);
    const Eigen::Vector3d wPrev = w;
    if (rows[i - 1].prismatic) {
      a = a + wd.cross(r) + w.cross(w.cross(r)) + 2 * qd[i - 1] * w.cross(z) + qdd[i - 1] * z;
    } else {
      w = w + qd[i - 1] * z;
      wd = wd + qdd[i - 1] * z + qd[i - 1] * wPrev.cross(z);
      a = a + wd.cross(r) + w.cross(w.cross(r));
    }
    const Eigen::Matrix3d R = T[i].block<3, 3>(0, 0);
    const Eigen::Vector3d h0 = R * par[i - 1].h;
    const Eigen::Matrix3d J0 = R * par[i - 1].J * R.transpose();
    fl[i - 1] = par[i - 1].m * a + wd.cross(h0) + w.cross(w.cross(h0));
    ml[i - 1] = J0 * wd + w.cross(J0 * w) + h0.cross(a);
  }
  Eigen::VectorXd tau(n);
  Eigen::Vector3d f = Eigen::Vector3d::Zero(), mu = Eigen::Vector3d::Zero();
  for (int i = n; i >= 1; --i) {
    const Eigen::Vector3d r = T[i].block<3, 1>(0, 3) - T[i - 1].block<3, 1>(0, 3), z = T[i - 1].block<3, 1>(0, 2);
    const Eigen::Vector3d fi = f + fl[i - 1];
    mu = mu + r.cross(f) + ml[i - 1] + r.cross(fl[i - 1]);
    f = fi;
    tau[i - 1] = rows[i - 1].prismatic ? z.dot(f) : z.dot(mu);
  }
  return tau;
}

// The rank of the observation matrix: columns tau(e_k) for the 10 n standard parameters, rows at random states.
int baseParameterCount(const testing::RandomDH& r, std::mt19937& rng) {
  const int n = static_cast<int>(r.numeric.size());
  std::uniform_real_distribution<double> u(-2, 2);
  const int states = 12;
  Eigen::MatrixXd W(states * n, 10 * n);
  for (int s = 0; s < states; ++s) {
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
    for (int k = 0; k < 10 * n; ++k) {
      std::vector<Standard> par(n);
      Standard& p = par[k / 10];
      const int e = k % 10;
      if (e == 0) p.m = 1;
      else if (e <= 3) p.h[e - 1] = 1;
      else {
        static const int idx[6][2] = {{0, 0}, {0, 1}, {0, 2}, {1, 1}, {1, 2}, {2, 2}};
        p.J(idx[e - 4][0], idx[e - 4][1]) = p.J(idx[e - 4][1], idx[e - 4][0]) = 1;
      }
      W.block(s * n, k, n, 1) = newtonEulerStandard(r.numeric, par, r.gravity, q, qd, qdd);
    }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(W);
  const auto& sv = svd.singularValues();
  int rank = 0;
  for (int i = 0; i < sv.size(); ++i) rank += sv[i] > 1e-9 * std::max(1.0, sv[0]);
  return rank;
}

// The random robot's geometry with every dynamic parameter a symbol (m1, cx1, .., I1xx, I1xy, ...).
json symbolicDynamicsCase(const testing::RandomDH& r) {
  json rows = json::array();
  for (size_t i = 0; i < r.robot.rows.size(); ++i) {
    const auto& x = r.robot.rows[i];
    const std::string k = std::to_string(i + 1);
    auto I = [&](const char* ab) { return "I" + k + ab; };
    json row = testing::dhGeometryRow(x, i);
    row["m"] = "m" + k;
    row["com"] = {"cx" + k, "cy" + k, "cz" + k};
    row["inertia"] = {{I("xx"), I("xy"), I("xz")}, {I("xy"), I("yy"), I("yz")}, {I("xz"), I("yz"), I("zz")}};
    rows.push_back(row);
  }
  const auto& g = *r.robot.gravity;
  return {{"problem", "regressor"}, {"robot", {{"dh", rows}, {"gravity", {caseText(g[0]), caseText(g[1]), caseText(g[2])}}}}};
}

json solve(const json& j) {
  io::Node root(j, "");
  return io::toJson(regressor::solveRegressor(regressor::readRegressorCase(root), {}).report);
}

}  // namespace

TEST_CASE("the DH regressor's p equals the rank of the standard-parameter observation matrix", "[regressor][dh]") {
  std::mt19937 rng(41);
  for (int trial = 0; trial < 8; ++trial) {
    const int n = 1 + trial % 3;
    auto r = testing::randomDH(rng, n, 0.35);
    json out = solve(symbolicDynamicsCase(r));
    INFO("trial " << trial << ", n = " << n);
    CHECK(out["checks"]["identity"] == "holds");
    CHECK(out["checks"]["rank"] == out["symbolic"]["rank"]);
    CHECK(out["symbolic"]["rank"].get<int>() == baseParameterCount(r, rng));
  }
}

TEST_CASE("the DH regressor's tau at a state equals Newton-Euler with the values", "[regressor][dh]") {
  std::mt19937 rng(42);
  for (int trial = 0; trial < 6; ++trial) {
    const int n = 1 + trial % 3;
    auto r = testing::randomDH(rng, n, 0.35);
    json j = symbolicDynamicsCase(r);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    for (int i = 0; i < n; ++i) {
      const std::string k = std::to_string(i + 1);
      const auto& x = r.numeric[i];
      j["values"]["m" + k] = x.m;
      for (int c = 0; c < 3; ++c) j["values"][std::string(1, "xyz"[c]) == "x" ? "cx" + k : (c == 1 ? "cy" + k : "cz" + k)] = x.com[c];
      const char* names[3] = {"x", "y", "z"};
      for (int a = 0; a < 3; ++a)
        for (int b = a; b < 3; ++b) j["values"]["I" + k + names[a] + names[b]] = x.inertia(a, b);
    }
    Eigen::VectorXd q(n), qd(n), qdd(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng), qd[i] = u(rng), qdd[i] = u(rng);
    for (int i = 0; i < n; ++i)
      j["q"].push_back(fmt::format("{:.17g}", q[i])), j["qdot"].push_back(fmt::format("{:.17g}", qd[i])),
          j["qddot"].push_back(fmt::format("{:.17g}", qdd[i]));
    json out = solve(j);
    const Eigen::VectorXd rnea = testing::newtonEuler(r.numeric, r.gravity, q, qd, qdd);
    REQUIRE(out["numeric"].contains("tau"));
    for (int i = 0; i < n; ++i) CHECK(out["numeric"]["tau"][i].get<double>() == Approx(rnea[i]).margin(1e-9));
  }
}

TEST_CASE("terms inertia and gravity parametrize M qdd and g alone, as the exams ask", "[regressor][dh]") {
  json j = json::parse(R"({"problem": "regressor", "terms": "inertia", "robot": {"dh": [
   {"alpha": "pi/2", "d": "L1", "theta": "q1", "m": "m1", "com": ["rA", "-rF", 0], "inertia": ["Ixx1", "Iyy1", "Izz1"]},
   {"a": "L2", "theta": "q2", "m": "m2", "com": ["-rC", 0, 0], "inertia": ["Ixx2", "Iyy2", "Izz2"]},
   {"a": "L3", "theta": "q3", "m": "m3", "com": ["-rD", 0, "rE"], "inertia": ["Ixx3", "Iyy3", "Izz3"]}]}})");
  CHECK(solve(j)["symbolic"]["rank"] == 8);  // the official eq. (10) of the 29.03.2017 midterm
  j["terms"] = "gravity";
  CHECK(testing::solveError(j) == "robot.gravity: missing field (terms \"gravity\" parametrizes g(q))");
  j["robot"]["gravity"] = {0, 0, "-g0"};
  json g = solve(j);
  // g of the elbow 3R: joint 1 is vertical (no gravity torque) and rE lies along the horizontal axes z2, z3:
  // g = (0, a1 c2 + a2 c23, a2 c23) with a1 = m2 (L2 - rC) + m3 L2, a2 = m3 (L3 - rD), p = 2
  CHECK(g["symbolic"]["rank"] == 2);
  CHECK(g["symbolic"]["tau"][0] == "0");
  j["terms"] = "x";
  CHECK(testing::solveError(j) == "terms: expected \"all\", \"inertia\" or \"gravity\", got \"x\"");
  j["terms"] = "gravity";
  j["reference"] = true;
  CHECK(testing::solveError(j) == "reference: the Slotine-Li regressor needs terms \"all\"");
  j.erase("reference");
  j["friction"] = {{"viscous", {"fv1", "fv2", "fv3"}}};
  CHECK(testing::solveError(j) == "friction: friction is part of terms \"all\" only (got terms \"gravity\")");
}
