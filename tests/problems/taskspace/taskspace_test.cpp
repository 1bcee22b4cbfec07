// taskspace against independent routes: the kinetic energy of the point's motion, finite differences of a
// motion, the CAS-free forward dynamics, and the Cartesian law substituted into the dynamics.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "robosolve/model/numeric_dynamics.hpp"
#include "support/planar_case.hpp"
#include "support/random_robot.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using testing::matrixOf;

namespace {

using testing::randomVector;
using testing::relativeError;

nlohmann::json caseOf(const model::NumericRobot& r, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  nlohmann::json c = testing::chainCase("taskspace", r, q, qdot);
  return c;
}

}  // namespace

TEST_CASE("M_p gives the kinetic energy of the point's motion: pdot^T M_p pdot = qdot^T M qdot", "[taskspace]") {
  std::mt19937 rng(11);
  int checked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 2 + trial % 2;  // 2R tip (2 rows), 3 joints with the angle (3 rows): square J
    const auto chain = testing::randomChain(rng, n, /*allowPrismatic=*/trial % 5 == 0, /*absolute=*/trial % 3 == 0);
    const Eigen::VectorXd q = randomVector(rng, n, -3, 3), qdot = randomVector(rng, n, -2, 2);
    nlohmann::json c = caseOf(chain.numeric, q, qdot);
    if (n == 3) c["point"] = {{"link", 3}, {"angle", true}};
    nlohmann::json out;
    try {
      out = testing::solvedJson(c);
    } catch (const InputError& e) {  // a singular J at this q
      CHECK(std::string(e.what()).find("q: J is singular at q") == 0);
      continue;
    }
    const Eigen::MatrixXd Mp = matrixOf(out["numeric"]["M_p"]), J = matrixOf(out["numeric"]["J"]);
    Eigen::MatrixXd M;
    model::NumericWorkspace ws(chain.numeric);
    model::inertiaMatrix(chain.numeric, q, ws, M);  // the CAS-free M
    const Eigen::VectorXd pdot = J * qdot;
    const double T = (qdot.transpose() * M * qdot).value(), Tp = (pdot.transpose() * Mp * pdot).value();
    if (std::fabs(J.determinant()) < 1e-3) continue;  // near a singularity M_p is ill-conditioned
    CHECK(std::fabs(T - Tp) <= 1e-7 * std::max(1.0, std::fabs(T)));
    // the eigen-pairs belong to M_p, ascending, unit length
    const Eigen::VectorXd lambda = matrixOf(out["numeric"]["M_p_eigenvalues"]);
    for (int i = 1; i < lambda.size(); ++i) CHECK(lambda[i] >= lambda[i - 1]);
    if (out["numeric"].contains("M_p_eigenvectors")) {
      const Eigen::MatrixXd V = matrixOf(out["numeric"]["M_p_eigenvectors"]);
      for (int i = 0; i < V.rows(); ++i) {
        const Eigen::VectorXd v = V.row(i).transpose();
        CHECK(std::fabs(v.norm() - 1) < 1e-9);
        CHECK(relativeError(Mp * v, lambda[i] * v) < 1e-7);
      }
    }
    ++checked;
  }
  CHECK(checked > 40);
}

TEST_CASE("p_ddot is the second derivative of p(q(t)) along the motion, qddot the CAS-free forward dynamics", "[taskspace]") {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 3;
    auto chain = testing::randomChain(rng, n, /*allowPrismatic=*/false, /*absolute=*/trial % 2 == 0);
    const Eigen::VectorXd q = randomVector(rng, n, -3, 3), qdot = randomVector(rng, n, -2, 2);
    const Eigen::VectorXd tau = randomVector(rng, n, -5, 5), F = randomVector(rng, 2, -5, 5);
    nlohmann::json c = caseOf(chain.numeric, q, qdot);
    const int link = trial % n;
    const double at = 0.3;
    c["point"] = {{"link", link + 1}, {"at", at}};
    c["acceleration"] = {{"tau", testing::vectorJson(tau)}, {"force", testing::vectorJson(F)}};
    nlohmann::json out;
    INFO(c.dump());
    try {
      out = testing::solvedJson(c);
    } catch (const InputError& e) {  // J of a point on link 1 of a 3R arm: rank 1 < 2 is singular for M_p
      CHECK(std::string(e.what()).find("q: J is singular at q") == 0);
      continue;
    }
    const Eigen::VectorXd qdd = matrixOf(out["numeric"]["qddot"]), pdd = matrixOf(out["numeric"]["p_ddot"]);
    // the forward dynamics of the Eigen model with tau + J^T F (J of the numeric kinematics)
    const Eigen::Matrix2Xd J = model::pointJacobian(chain.numeric, q, link, at);
    model::NumericWorkspace ws(chain.numeric);
    Eigen::VectorXd expected;
    model::forwardDynamics(chain.numeric, q, qdot, tau + J.transpose() * F, ws, expected);
    CHECK(relativeError(qdd, expected) < 1e-8);
    // p(q(t)) with q(t) = q + qdot t + qdd t^2 / 2: its second derivative at t = 0 by central differences
    const double h = 1e-4;
    const auto p = [&](double t) { return model::linkPoint(chain.numeric, q + qdot * t + 0.5 * qdd * t * t, link, at); };
    const Eigen::Vector2d fd = (p(h) - 2 * p(0) + p(-h)) / (h * h);
    CHECK(relativeError(pdd, fd) < 1e-5);
    CHECK(std::fabs(matrixOf(out["numeric"]["p_ddot_norm2"])(0, 0) - pdd.squaredNorm()) < 1e-9 * std::max(1.0, pdd.squaredNorm()));
  }
}

TEST_CASE("the symbolic Cartesian law substituted into the dynamics gives p_ddot = a at random points", "[taskspace]") {
  // 2R with symbolic parameters: qddot_command = J^-1 (a - J_dot qdot) and tau = M qddot + c + g as formulas
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "taskspace",
    "robot": {"joints": [{"l": "l1", "m": "m1", "dc": "d1", "I": "I1"}, {"l": "l2", "m": "m2", "dc": "d2", "I": "I2"}],
              "gravity": [0, "-g0"]},
    "control": {"kp": ["kp1", "kp2"], "kd": ["kd1", "kd2"], "pdot_d": ["vx", "vy"], "pddot_d": ["ax", "ay"]}})J");
  const nlohmann::json out = testing::solvedJson(c);
  const nlohmann::json& s = out["symbolic"];
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(0.2, 2.0), angle(-3, 3);
  for (int trial = 0; trial < 50; ++trial) {
    std::map<std::string, double> at;
    for (const char* name : {"l1", "l2", "m1", "m2", "d1", "d2", "I1", "I2", "g0", "kp1", "kp2", "kd1", "kd2", "vx", "vy", "ax",
                             "ay", "pd1", "pd2", "dq1", "dq2"})
      at[name] = u(rng);
    at["q1"] = angle(rng);
    at["q2"] = angle(rng);
    if (std::fabs(std::sin(at["q2"])) < 0.05) continue;
    const Eigen::MatrixXd J = testing::evaluateStrings(s["J"], at), Jdot = testing::evaluateStrings(s["J_dot"], at);
    const Eigen::MatrixXd M = testing::evaluateStrings(s["M"], at);
    const Eigen::VectorXd qdot = Eigen::Vector2d(at["dq1"], at["dq2"]);
    const Eigen::VectorXd a = testing::evaluateStrings(s["a"], at), qdd = testing::evaluateStrings(s["qddot_command"], at);
    const Eigen::VectorXd tau = testing::evaluateStrings(s["tau"], at);
    CHECK(relativeError(J * qdd + Jdot * qdot, a) < 1e-9);
    // M qdd + c + g = tau, with c + g of the CAS-free model of the same numbers
    model::NumericRobot r;
    r.gravity = {0, -at["g0"]};
    r.joints = {{model::JointType::Revolute, at["l1"], 0, at["m1"], at["d1"], 0, at["I1"]},
                {model::JointType::Revolute, at["l2"], 0, at["m2"], at["d2"], 0, at["I2"]}};
    model::NumericWorkspace ws(r);
    Eigen::VectorXd cv, g, qddFromTau;
    const Eigen::Vector2d q(at["q1"], at["q2"]);
    model::forwardDynamics(r, q, qdot, tau, ws, qddFromTau);
    CHECK(relativeError(qddFromTau, qdd) < 1e-8);
    // the error dynamics: with e = p_d - p, e_dd + K_D e_d + K_P e = 0 is a = pddot_d + K_D (pdot_d - J qdot) + K_P (p_d - p)
    const Eigen::VectorXd p = testing::evaluateStrings(s["p"], at);
    const Eigen::VectorXd pdot = J * qdot;
    for (int i = 0; i < 2; ++i) {
      const std::string k = std::to_string(i + 1);
      const double e = at["pd" + k] - p[i], ed = (i ? at["vy"] : at["vx"]) - pdot[i], edd = (i ? at["ay"] : at["ax"]) - a[i];
      CHECK(std::fabs(edd + at["kd" + k] * ed + at["kp" + k] * e) < 1e-9 * std::max(1.0, std::fabs(a[i])));
    }
    (void)M;
  }
}

TEST_CASE("symbolic M_p and accelerations at the case's numbers equal the numeric route", "[taskspace]") {
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "taskspace",
    "robot": {"joints": [{"l": "l1", "m": "m1", "dc": "d1", "I": "I1"}, {"l": "l2", "m": "m2", "dc": "d2", "I": "I2"}],
              "gravity": [0, "-g0"]},
    "values": {"l1": 1.1, "l2": 0.7, "m1": 3, "m2": 2, "d1": 0.5, "d2": 0.3, "I1": 0.2, "I2": 0.1, "g0": 9.81},
    "q": [0.4, 1.2], "qdot": [0.3, -0.5], "acceleration": {"tau": [1, 2], "force": [3, -1]}})J");
  const nlohmann::json out = testing::solvedJson(c);
  const std::map<std::string, double> at = {{"l1", 1.1}, {"l2", 0.7}, {"m1", 3}, {"m2", 2}, {"d1", 0.5}, {"d2", 0.3}, {"I1", 0.2},
                                            {"I2", 0.1}, {"g0", 9.81}, {"q1", 0.4}, {"q2", 1.2}, {"dq1", 0.3}, {"dq2", -0.5}};
  for (const char* key : {"M_p", "qddot", "p_ddot", "p_ddot_norm2", "J_dot"})
    CHECK(relativeError(testing::evaluateStrings(out["symbolic"][key], at), matrixOf(out["numeric"][key])) < 1e-9);
}

TEST_CASE("the prescribed error poles, oscillation and damping ratio per axis", "[taskspace]") {
  const nlohmann::json out = testing::solvedJson(nlohmann::json::parse(R"J({"problem": "taskspace",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]},
    "control": {"kp": [4, 9], "kd": [5, 3]}})J"));
  const nlohmann::json& n = out["numeric"];
  CHECK(matrixOf(n["error_poles"][0]).isApprox((Eigen::Matrix2d() << -4, 0, -1, 0).finished()));
  CHECK(matrixOf(n["error_poles"][1]).isApprox((Eigen::Matrix2d() << -1.5, -std::sqrt(27.0) / 2, -1.5, std::sqrt(27.0) / 2).finished()));
  CHECK(n["oscillatory"] == nlohmann::json({"no", "yes"}));
  CHECK(matrixOf(n["damping_ratio"]).isApprox(Eigen::Vector2d(1.25, 0.5)));
}

TEST_CASE("taskspace errors name the field", "[taskspace]") {
  const std::string robot = R"J("robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]})J";
  const auto err = [&](const std::string& body) {
    return testing::solveError<Error>(nlohmann::json::parse("{\"problem\": \"taskspace\", " + body + "}"));
  };
  CHECK(err(robot + R"J(, "q": [0, 0])J") == "q: J is singular at q (rank 1 < 2): the Cartesian inertia is not defined");
  CHECK(err(robot + R"J(, "point": {"link": 2, "axis": "x"}, "control": {"kp": 1, "kd": 1})J") ==
        "control: Cartesian feedback linearization needs a square Jacobian (task of 1 rows, 2 joints)");
  CHECK(err(robot + R"J(, "control": {"kp": 1})J") == "control.kd: missing field");
  CHECK(err(R"J("model": {"M": [["a", 0], [0, "b"]]})J") ==
        "point: missing field (without a robot the point is given as \"p\": [expressions in q])");
  CHECK(err(R"J("robot": {"joints": [{"l": 1}, {"l": 1, "m": 1}]})J").find("robot.joints[0].m: missing") == 0);
  CHECK(err(robot + R"J(, "point": {"link": 2, "axis": "z"})J") == "point.axis: expected \"x\" or \"y\", got \"z\"");
  CHECK(err(robot + R"J(, "point": {"link": 3})J") == "point.link: expected a link number from 1 to 2, got 3");
  CHECK(err(robot + R"J(, "acceleration": {"force": [1, 2, 3]})J") == "acceleration.force: expected 2 entries (one per task row), got 3");
  CHECK(err(robot + R"J(, "values": {"q1": 1})J").find("values.q1: ") == 0);
  CHECK(err(robot + R"J(, "foo": 1)J").find("foo: unknown field") == 0);
  const std::string dh = R"J("robot": {"dh": [{"a": 1, "alpha": 0, "d": 0, "theta": "q1", "m": 1}, {"a": 1, "alpha": 0, "d": 0, "theta": "q2", "m": 1}]})J";
  CHECK(err(dh + R"J(, "point": {"link": 2, "at": 0.5})J") == "point.at: expected 3 entries [x, y, z] in frame 2 (a DH robot), got 0.5");
  CHECK(err(dh + R"J(, "point": {"link": 2, "angle": true})J").find("point.angle: a planar chain's link angle") == 0);
  CHECK(err(robot + R"J(, "point": {"link": 2, "axis": "z"}, "q": [0, 1])J") == "point.axis: expected \"x\" or \"y\", got \"z\"");
  CHECK(err(dh + R"J(, "point": {"link": 2, "axis": "z"}, "q": [0, 1])J").find("q: J is singular at q (rank 0 < 1)") == 0);  // planar DH arm: z = 0
  // a given p(q) without a robot
  CHECK(err(R"J("model": {"M": [["a", 0], [0, "b"]]}, "point": {"p": ["cos(q1) + cos(q1 + q2)", "sin(q1) + sin(q1 + q2)"]}, "values": {"a": 1, "b": 2}, "q": [0.1, 0.2])J") ==
        "(no error)");
}

TEST_CASE("a massless link: M_p = J^-T M J^-1 without M^-1, accelerations refused, and an overflow is an error", "[taskspace]") {
  const std::string massless = R"J("robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 0}]}, "q": [0.3, 1.1])J";
  const nlohmann::json out = testing::solvedJson(nlohmann::json::parse("{\"problem\": \"taskspace\", " + massless + "}"));
  const Eigen::MatrixXd J = matrixOf(out["numeric"]["J"]), M = matrixOf(out["numeric"]["M"]);
  CHECK(relativeError(matrixOf(out["numeric"]["M_p"]), J.transpose().inverse() * M * J.inverse()) < 1e-12);
  CHECK_FALSE(out["numeric"].contains("M_p_inverse"));
  const auto err = [](const std::string& body) {
    return testing::solveError<Error>(nlohmann::json::parse("{\"problem\": \"taskspace\", " + body + "}"));
  };
  CHECK(err(massless + R"J(, "acceleration": {"force": [1, 0]})J").find("acceleration: M(q) is singular for every q") == 0);
  const std::string robot = R"J("robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]})J";
  CHECK(err(robot + R"J(, "point": {"link": 1}, "control": {"kp": 1, "kd": 1})J") ==
        "control: J is singular for every q (det J = 0): the Cartesian law tau = M J^-1 (a - J_dot qdot) + c + g needs J^-1");
  CHECK(err(robot + R"J(, "q": [0.3, 1.1], "acceleration": {"force": [1e308, 1e308], "at_rest": true})J").find("acceleration.force") == 0);
  // a parameter that makes det J = 0 at the state: the formula is given, its value said to be undefined
  const nlohmann::json l0 = testing::solvedJson(nlohmann::json::parse(R"J({"problem": "taskspace",
    "robot": {"joints": [{"l": "l1", "m": 1}, {"l": "l2", "m": 1}]}, "values": {"l2": 0}, "q": [0.3, 1.1], "control": {"kp": 1, "kd": 1}})J"));
  CHECK(l0["symbolic"].contains("tau"));
  CHECK_FALSE(l0["symbolic"].contains("tau_at_state"));
}

TEST_CASE("error poles of huge gains stay finite and negative; negative gains are said to be unstable", "[taskspace]") {
  const std::string robot = R"J("robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]})J";
  const nlohmann::json big = testing::solvedJson(nlohmann::json::parse("{\"problem\": \"taskspace\", " + robot +
                                                                       R"J(, "control": {"kp": 1e300, "kd": 1e300}})J"));
  const Eigen::MatrixXd p = matrixOf(big["numeric"]["error_poles"][0]);
  CHECK(p(0, 0) == Approx(-1e300));
  CHECK(p(1, 0) == Approx(-1.0));
  const nlohmann::json neg = testing::solvedJson(nlohmann::json::parse("{\"problem\": \"taskspace\", " + robot +
                                                                       R"J(, "control": {"kp": -4, "kd": 1}})J"));
  CHECK(matrixOf(neg["numeric"]["error_poles"][0])(1, 0) > 0);
  CHECK(neg["notes"].dump().find("a pole with real part >= 0") != std::string::npos);
}

TEST_CASE("the law at the state with p_d symbolic equals the law with p_d given, without a closed-form J^-1", "[taskspace]") {
  nlohmann::json c = nlohmann::json::parse(R"J({"problem": "taskspace",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 0.8, "m": 1, "dc": 0.4, "I": 0.1}, {"l": 0.5, "m": 1, "dc": 0.25, "I": 0.05}],
              "gravity": [0, -9.81]},
    "q": [0.2, 0.9, -0.4], "qdot": [0.1, -0.2, 0.3], "point": {"link": 3, "angle": true}, "control": {"kp": [4, 9, 16], "kd": [4, 6, 8]}})J");
  const nlohmann::json symbolic = testing::solvedJson(c);
  c["control"]["p_d"] = {1.1, 0.7, 0.3};
  const nlohmann::json numeric = testing::solvedJson(c);
  const std::map<std::string, double> pd = {{"pd1", 1.1}, {"pd2", 0.7}, {"pd3", 0.3}};
  for (const char* key : {"qddot_command", "tau"})
    CHECK(relativeError(testing::evaluateStrings(symbolic["symbolic"][std::string(key) + "_at_state"], pd),
                        matrixOf(numeric["numeric"][key])) < 1e-9);
}
