// `acceleration` end to end against independent computations: J_dot qdot against finite differences of the
// numeric point Jacobian, J qddot + J_dot qdot = a for every request, the torque objectives against the KKT
// system of the torque problem and the closed forms of the spec, null-space damping against its formula,
// SNS within the induced bounds, and the acceleration-level errors.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/run.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solve(const json& j) {
  io::Node root(j, "");
  return io::toJson(problems::solveCase(root, "acceleration", {}).report);
}

std::string errorOf(const json& j) { return testing::solveError(j, "acceleration"); }

Eigen::VectorXd vec(const json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return v;
}

Eigen::MatrixXd mat(const json& j) {
  Eigen::MatrixXd m(static_cast<Eigen::Index>(j.size()), static_cast<Eigen::Index>(j[0].size()));
  for (std::size_t i = 0; i < j.size(); ++i)
    for (std::size_t k = 0; k < j[0].size(); ++k) m(static_cast<Eigen::Index>(i), static_cast<Eigen::Index>(k)) = j[i][k].get<double>();
  return m;
}

const double kL[4] = {1.0, 0.8, 0.6, 0.4}, kM[4] = {3, 2, 1.5, 1}, kI[4] = {0.3, 0.2, 0.1, 0.05};

model::NumericRobot numeric4R() {
  model::NumericRobot r;
  for (int i = 0; i < 4; ++i) {
    model::NumericJoint j;
    j.l = kL[i], j.m = kM[i], j.dc = kL[i] / 2, j.I = kI[i];
    r.joints.push_back(j);
  }
  r.gravity = {0, -9.81};
  return r;
}

/// A 4R arm with masses and gravity; the tip task e (2 rows) and the angle task phi.
json fourR(const Eigen::Vector4d& q, const Eigen::Vector4d& qdot, const json& requests, bool masses = true) {
  json joints = json::array();
  for (int i = 0; i < 4; ++i) {
    json jt = {{"l", kL[i]}, {"dc", kL[i] / 2}, {"I", kI[i]}};
    if (masses) jt["m"] = kM[i];
    joints.push_back(jt);
  }
  return json{{"problem", "acceleration"},
              {"robot", {{"joints", joints}, {"gravity", {0, -9.81}}}},
              {"q", {q[0], q[1], q[2], q[3]}},
              {"qdot", {qdot[0], qdot[1], qdot[2], qdot[3]}},
              {"tasks", json::array({{{"name", "e"}, {"link", 4}, {"a", {0.5, -1.0}}}, {{"name", "phi"}, {"angle", 4}, {"a", {0.2}}}})},
              {"redundancy", requests}};
}

Eigen::Vector4d randomVector(std::mt19937& rng, double scale) {
  std::uniform_real_distribution<double> u(-scale, scale);
  return Eigen::Vector4d(u(rng), u(rng), u(rng), u(rng));
}

const json kAllRequests = json::array(
    {{{"name", "min"}, {"task", "e"}},
     {{"name", "damp"}, {"task", "e"}, {"null", {{"damping", 2}}}},
     {{"name", "kin"}, {"task", "e+phi"}, {"weights", "M"}, {"null", {{"damping", {1, 2, 3, 4}}}}},
     {{"name", "grad"}, {"task", "e"}, {"null", {{"objective", {{"type", "expression"}, {"H", "q2^2"}}}, {"goal", "min"}, {"step", 0.5}}}},
     {{"name", "tq"}, {"task", "e"}, {"minimize", "torque"}},
     {{"name", "tqM"}, {"task", "e"}, {"minimize", "torque_Minv"}},
     {{"name", "tqM2"}, {"task", "e"}, {"minimize", "torque_Minv2"}},
     {{"name", "sns"}, {"task", "e"}, {"method", "sns"}, {"qddot_max", 1.5}, {"qdot_max", 2}, {"sample_time", 0.1}}});

}  // namespace

TEST_CASE("J_dot qdot of a link point agrees with the finite-difference derivative of its numeric Jacobian", "[acceleration]") {
  std::mt19937 rng(1);
  const model::NumericRobot nr = numeric4R();
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d q = randomVector(rng, 2), qdot = randomVector(rng, 1.5);
    const json out = solve(fourR(q, qdot, json::array({{{"name", "min"}, {"task", "e"}}})));
    const double h = 1e-6;
    const Eigen::MatrixXd Jp = model::pointJacobian(nr, q + h * qdot, 3, kL[3]), Jm = model::pointJacobian(nr, q - h * qdot, 3, kL[3]);
    const Eigen::VectorXd fd = (Jp - Jm) / (2 * h) * qdot;
    CHECK((vec(out["numeric"]["jdot_qdot"]["e"]) - fd).norm() < 1e-7);
    CHECK(vec(out["numeric"]["jdot_qdot"]["phi"]).norm() == 0);
    CHECK((mat(out["numeric"]["jacobians"]["e"]) - model::pointJacobian(nr, q, 3, kL[3])).norm() < 1e-12);
  }
}

TEST_CASE("Every acceleration request satisfies J qddot + J_dot qdot = a and tau = M qddot + c + g", "[acceleration]") {
  std::mt19937 rng(2);
  const model::NumericRobot nr = numeric4R();
  model::NumericWorkspace ws(nr);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d q = randomVector(rng, 2), qdot = randomVector(rng, 0.5);
    const json out = solve(fourR(q, qdot, kAllRequests));
    Eigen::MatrixXd M;
    Eigen::VectorXd c, g;
    model::inertiaMatrix(nr, q, ws, M);
    model::coriolisVector(nr, q, qdot, ws, c);
    model::gravityVector(nr, q, ws, g);
    CHECK((mat(out["numeric"]["M"]) - M).norm() < 1e-10);
    for (const auto& [name, r] : out["numeric"]["redundancy"].items()) {
      INFO(name);
      const Eigen::VectorXd qdd = vec(r["qddot"]);
      CHECK((vec(r["tau"]) - (M * qdd + c + g)).norm() < 1e-9);
      if (name == "sns" && r["scale"].get<double>() < 1) continue;  // a scaled task
      CHECK(vec(r["errors"]["e"]).norm() < 1e-9);
    }
  }
}

TEST_CASE("The torque objectives are the minimizers of their torque norms (KKT) and match the closed forms", "[acceleration]") {
  std::mt19937 rng(3);
  const model::NumericRobot nr = numeric4R();
  model::NumericWorkspace ws(nr);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d q = randomVector(rng, 2), qdot = randomVector(rng, 0.8);
    const json out = solve(fourR(q, qdot, kAllRequests));
    Eigen::MatrixXd M;
    Eigen::VectorXd c, g;
    model::inertiaMatrix(nr, q, ws, M);
    model::coriolisVector(nr, q, qdot, ws, c);
    model::gravityVector(nr, q, ws, g);
    const Eigen::MatrixXd J = mat(out["numeric"]["jacobians"]["e"]);
    const Eigen::VectorXd b = Eigen::Vector2d(0.5, -1.0) - vec(out["numeric"]["jdot_qdot"]["e"]);
    const Eigen::VectorXd n = c + g;
    const Eigen::MatrixXd Mi = M.inverse(), A = J * Mi;
    // min 1/2 tau^T Q tau s.t. A tau = b + A n: [Q A^T; A 0] (tau; lambda) = (0; b + A n)
    auto kkt = [&](const Eigen::MatrixXd& Q) {
      Eigen::MatrixXd K = Eigen::MatrixXd::Zero(6, 6);
      K.topLeftCorner(4, 4) = Q;
      K.topRightCorner(4, 2) = A.transpose();
      K.bottomLeftCorner(2, 4) = A;
      Eigen::VectorXd rhs(6);
      rhs << Eigen::Vector4d::Zero(), b + A * n;
      return Eigen::VectorXd(Eigen::FullPivLU<Eigen::MatrixXd>(K).solve(rhs).head(4));
    };
    const json& R = out["numeric"]["redundancy"];
    CHECK((vec(R["tq"]["tau"]) - kkt(Eigen::MatrixXd::Identity(4, 4))).norm() < 1e-8);
    CHECK((vec(R["tqM"]["tau"]) - kkt(Mi)).norm() < 1e-8);
    CHECK((vec(R["tqM2"]["tau"]) - kkt(Mi * Mi)).norm() < 1e-8);
    const Eigen::MatrixXd Ap = A.completeOrthogonalDecomposition().pseudoInverse();
    const Eigen::MatrixXd Jp = J.completeOrthogonalDecomposition().pseudoInverse();
    CHECK((vec(R["tq"]["tau"]) - Ap * (b + A * n)).norm() < 1e-8);
    CHECK((vec(R["tqM"]["tau"]) - J.transpose() * (J * Mi * J.transpose()).inverse() * (b + A * n)).norm() < 1e-8);
    CHECK((vec(R["tqM2"]["tau"]) - M * Jp * (b + A * n)).norm() < 1e-8);
    CHECK(R["tq"]["minimize"] == "torque");
    CHECK_FALSE(R["tq"].contains("qddot_null"));
  }
}

TEST_CASE("Null-space damping gives qddot = qddot0 + J_W# (a - h - J qddot0) with qddot0 = -Kv qdot", "[acceleration]") {
  const Eigen::Vector4d q(0.2, 0.7, -0.4, 0.9), qdot(0.3, -0.5, 0.2, 0.4);
  const json out = solve(fourR(q, qdot, kAllRequests));
  const json& R = out["numeric"]["redundancy"];
  const Eigen::MatrixXd J = mat(out["numeric"]["jacobians"]["e"]);
  const Eigen::VectorXd b = Eigen::Vector2d(0.5, -1.0) - vec(out["numeric"]["jdot_qdot"]["e"]);
  const Eigen::VectorXd x0 = -2 * qdot;
  const Eigen::MatrixXd Jp = J.transpose() * (J * J.transpose()).inverse();
  CHECK((vec(R["damp"]["qddot0"]) - x0).norm() < 1e-14);
  CHECK((vec(R["damp"]["qddot"]) - (x0 + Jp * (b - J * x0))).norm() < 1e-10);
  CHECK((J * vec(R["damp"]["qddot_null"])).norm() < 1e-10);
  // W = M with a diagonal Kv: the KKT minimizer of |qddot - qddot0|_M
  const Eigen::MatrixXd M = mat(out["numeric"]["M"]);
  Eigen::MatrixXd Js(3, 4);
  Js << J, mat(out["numeric"]["jacobians"]["phi"]);
  Eigen::VectorXd bs(3);
  bs << b, 0.2;
  const Eigen::VectorXd x0k = -(Eigen::Vector4d(1, 2, 3, 4).asDiagonal() * qdot);
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(7, 7);
  K.topLeftCorner(4, 4) = M, K.topRightCorner(4, 3) = Js.transpose(), K.bottomLeftCorner(3, 4) = Js;
  Eigen::VectorXd rhs(7);
  rhs << M * x0k, bs;
  CHECK((vec(R["kin"]["qddot"]) - Eigen::FullPivLU<Eigen::MatrixXd>(K).solve(rhs).head(4)).norm() < 1e-9);
  // a gradient term: qddot0 = -0.5 grad(q2^2) = (0, -q2, 0, 0)
  CHECK((vec(R["grad"]["qddot0"]) - Eigen::Vector4d(0, -0.7, 0, 0)).norm() < 1e-12);
}

TEST_CASE("Acceleration SNS keeps qddot within the acceleration and velocity-induced bounds", "[acceleration]") {
  std::mt19937 rng(4);
  for (int trial = 0; trial < 10; ++trial) {
    const Eigen::Vector4d q = randomVector(rng, 2), qdot = randomVector(rng, 1.5);
    const json out = solve(fourR(q, qdot, kAllRequests));
    const json& r = out["numeric"]["redundancy"]["sns"];
    const Eigen::VectorXd qdd = vec(r["qddot"]);
    const Eigen::VectorXd hi = ((Eigen::Vector4d::Constant(2) - qdot) / 0.1).cwiseMin(1.5);
    const Eigen::VectorXd lo = ((Eigen::Vector4d::Constant(-2) - qdot) / 0.1).cwiseMax(-1.5);
    CHECK((vec(r["bounds"]["max"]) - hi).norm() < 1e-12);
    CHECK((vec(r["bounds"]["min"]) - lo).norm() < 1e-12);
    if (!r["feasible"].get<bool>()) continue;
    CHECK((qdd - hi).maxCoeff() <= 1e-9);
    CHECK((lo - qdd).maxCoeff() <= 1e-9);
    // the achieved task acceleration is s a (the drift is never scaled)
    const Eigen::MatrixXd J = mat(out["numeric"]["jacobians"]["e"]);
    const Eigen::VectorXd h = vec(out["numeric"]["jdot_qdot"]["e"]);
    CHECK((J * qdd + h - r["scale"].get<double>() * Eigen::Vector2d(0.5, -1.0)).norm() < 1e-9);
  }
}

TEST_CASE("Explicit J with a given Jdot uses h = Jdot qdot", "[acceleration]") {
  const json j = {{"problem", "acceleration"},
                  {"q", {0.5, 1}},
                  {"qdot", {2, 3}},
                  {"tasks", json::array({{{"name", "t"}, {"J", json::array({json::array({"cos(q1)", 1})})},
                                          {"Jdot", json::array({json::array({"-sin(q1)*dq1", 0})})}, {"a", {1}}}})},
                  {"redundancy", json::array({{{"name", "r"}}})}};
  const json out = solve(j);
  CHECK(out["numeric"]["jdot_qdot"]["t"][0].get<double>() == Approx(-std::sin(0.5) * 2 * 2));
  json k = j;
  k["tasks"][0].erase("Jdot");
  CHECK(solve(k)["numeric"]["jdot_qdot"]["t"][0].get<double>() == Approx(-std::sin(0.5) * 2 * 2));
  CHECK_FALSE(solve(k)["numeric"].contains("M"));
}

TEST_CASE("Acceleration-level errors name the path and say what is wrong", "[acceleration][errors]") {
  const Eigen::Vector4d q(0.2, 0.7, -0.4, 0.9), qdot(0.3, -0.5, 0.2, 0.4);
  auto err = [&](const json& req, bool masses = true) { return errorOf(fourR(q, qdot, json::array({req}), masses)); };
  CHECK(err({{"name", "a"}, {"task", "e"}, {"minimize", "torque"}}, false) ==
        "redundancy[0].minimize: a torque objective needs the robot's masses");
  CHECK_THAT(err({{"name", "a"}, {"task", "e"}, {"minimize", "torque"}, {"weights", "M"}}),
             Catch::StartsWith("redundancy[0].weights: not allowed with minimize \"torque\" ("));
  CHECK(err({{"name", "a"}, {"task", "e"}, {"qddot_max", 1}}) == "redundancy[0]: acceleration bounds are used by method \"sns\" only");
  CHECK(err({{"name", "a"}, {"task", "e"}, {"method", "sns"}}) == "redundancy[0].qddot_max: SNS needs joint acceleration bounds");
  CHECK(err({{"name", "a"}, {"task", "e"}, {"weights", "M"}}, false) ==
        "redundancy[0].weights: needs the robot's masses (every joint needs \"m\")");
  json noQdot = fourR(q, qdot, json::array({{{"name", "a"}, {"task", "e"}}}));
  noQdot.erase("qdot");
  CHECK(errorOf(noQdot) == "qdot: missing field (the acceleration level needs qdot)");
  CHECK(err({{"name", "a"}, {"task", "e"}, {"method", "pg"}}) == "redundancy[0].method: expected \"pinv\" or \"sns\", got \"pg\"");
}

TEST_CASE("a negative mass is refused naming the field, never weighed into a minimum-torque solution",
          "[acceleration][hardening]") {
  const json j = json::parse(R"({"problem": "acceleration",
      "robot": {"joints": [{"l": 1, "m": -2, "dc": 0.5, "I": 0.2}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1},
                           {"l": 0.5, "m": 1, "dc": 0.25, "I": 0.05}], "gravity": [0, -9.81]},
      "q": [0.3, 0.5, -0.4], "qdot": [0.2, -0.3, 0.1], "tasks": [{"name": "e", "link": 3, "a": [0.5, -0.2]}],
      "redundancy": [{"name": "t", "task": "e", "minimize": "torque"}]})");
  CHECK(errorOf(j) == "robot.joints[0].m: expected a nonnegative finite mass, got -2");
  json inertia = j;
  inertia["robot"]["joints"][0]["m"] = 2;
  inertia["robot"]["joints"][1]["I"] = "-a";
  inertia["values"] = {{"a", 0.5}};
  CHECK(errorOf(inertia) == "robot.joints[1].I: expected a nonnegative finite inertia, got -0.5");
}

TEST_CASE("weights M and the torque objectives need M(q) positive definite: a massless robot is refused naming the request",
          "[acceleration][hardening]") {
  json j = json::parse(R"({"problem": "acceleration",
      "robot": {"joints": [{"l": 1, "m": 0, "I": 0}, {"l": 1, "m": 0, "I": 0}, {"l": 0.5, "m": 0, "I": 0}], "gravity": [0, -9.81]},
      "q": [0.3, 0.5, -0.4], "qdot": [0.2, -0.3, 0.1], "tasks": [{"name": "e", "link": 3, "a": [0.5, -0.2]}]})");
  const std::string why = "needs M(q) positive definite, but at q it has the eigenvalue 0 (a link without mass or inertia: give the "
                          "robot's m and I)";
  j["redundancy"] = json::array({{{"name", "k"}, {"task", "e"}, {"weights", "M"}}});
  CHECK(errorOf(j) == "redundancy[0].weights: " + why);
  for (const char* objective : {"torque", "torque_Minv", "torque_Minv2"}) {
    INFO(objective);
    j["redundancy"] = json::array({{{"name", "t"}, {"task", "e"}, {"minimize", objective}}});
    CHECK(errorOf(j) == "redundancy[0].minimize: " + why);
  }
  j["robot"]["joints"][2]["m"] = 1;  // the last link alone has mass: M is singular still (a rank-one inertia)
  CHECK_THAT(errorOf(j), Catch::StartsWith("redundancy[0].minimize: needs M(q) positive definite"));
}

TEST_CASE("a mass of 1e20 beside 1 is said to leave double precision, not to be missing", "[acceleration][hardening]") {
  json j = json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/redundancy/3r-acceleration.json"));
  j["robot"]["joints"][0]["m"] = "1e20";
  j["redundancy"] = json::array({{{"name", "k"}, {"task", "e"}, {"weights", "M"}}});
  CHECK_THAT(errorOf(j), Catch::StartsWith("redundancy[0].weights: needs M(q) positive definite, but at q its eigenvalues span ") &&
                             Catch::EndsWith("more than double precision resolves (at most 1e12 apart): rescale the masses"));
}
