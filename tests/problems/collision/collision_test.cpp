// collision against independent routes: the Christoffel S of the model, the CAS-free kinematics, forces put on
// random links and recovered from r, and the simulated residual reaching tau_ext.
#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "support/evaluate_trig.hpp"
#include "support/planar_case.hpp"
#include "support/random_robot.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using testing::matrixOf;

namespace {

using testing::randomVector;
using testing::relativeError;

nlohmann::json caseOf(const model::NumericRobot& r, const Eigen::VectorXd& q, const Eigen::VectorXd& qdot) {
  nlohmann::json c = testing::chainCase("collision", r, q, qdot);
  c["gains"] = 20;
  return c;
}

}  // namespace

TEST_CASE("S^T qdot and beta = g - S^T qdot use an S with Mdot = S + S^T", "[collision]") {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 2 + trial % 3;
    const auto chain = testing::randomChain(rng, n, /*allowPrismatic=*/true, /*absolute=*/trial % 2 == 1);
    const Eigen::VectorXd q = randomVector(rng, n, -3, 3), qdot = randomVector(rng, n, -2, 2);
    const nlohmann::json out = testing::solvedJson(caseOf(chain.numeric, q, qdot));
    // the Christoffel S of the same robot, by the symbolic model, at the state
    const model::DynamicModel dm = model::DynamicModel::fromRobot(chain.robot);
    const Eigen::MatrixXd S = testing::evaluate(dm.terms.S, chain.values, q, &qdot);
    // Mdot by central differences of the CAS-free M along qdot
    model::NumericWorkspace ws(chain.numeric);
    Eigen::MatrixXd Mp, Mm;
    const double h = 1e-6;
    model::inertiaMatrix(chain.numeric, q + h * qdot, ws, Mp);
    model::inertiaMatrix(chain.numeric, q - h * qdot, ws, Mm);
    const Eigen::MatrixXd Mdot = (Mp - Mm) / (2 * h);
    CHECK(relativeError(S + S.transpose(), Mdot) < 1e-6);
    const Eigen::VectorXd ST = matrixOf(out["numeric"]["ST_qdot"]);
    CHECK(relativeError(ST, S.transpose() * qdot) < 1e-9);
    Eigen::VectorXd g;
    model::gravityVector(chain.numeric, q, ws, g);
    CHECK(relativeError(matrixOf(out["numeric"]["beta"]), g - S.transpose() * qdot) < 1e-9);
    Eigen::MatrixXd M;
    model::inertiaMatrix(chain.numeric, q, ws, M);
    CHECK(relativeError(matrixOf(out["numeric"]["momentum"]), M * qdot) < 1e-9);
  }
}

TEST_CASE("tau_ext = J_k^T F has the zero pattern of J_k^T, and isolation names link k", "[collision]") {
  std::mt19937 rng(8);
  int isolatedRight = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 3;
    const auto chain = testing::randomChain(rng, n, /*allowPrismatic=*/false, /*absolute=*/false);
    const Eigen::VectorXd q = randomVector(rng, n, -3, 3), qdot = randomVector(rng, n, -2, 2), F = randomVector(rng, 2, -10, 10);
    const int link = static_cast<int>(rng() % static_cast<unsigned>(n));
    const double at = std::round(chain.numeric.joints[static_cast<size_t>(link)].l * 0.7 * 1000) / 1000;
    nlohmann::json c = caseOf(chain.numeric, q, qdot);
    c["contacts"] = {{{"name", "hit"}, {"link", link + 1}, {"at", at}, {"F", testing::vectorJson(F)}}};
    const nlohmann::json out = testing::solvedJson(c);
    const nlohmann::json& hit = out["numeric"]["contacts"]["hit"];
    const Eigen::Matrix2Xd J = model::pointJacobian(chain.numeric, q, link, at);
    const Eigen::VectorXd tauExt = matrixOf(hit["r_steady"]);
    CHECK(relativeError(tauExt, J.transpose() * F) < 1e-9);
    for (int j = link + 1; j < n; ++j) CHECK(tauExt[j] == 0);
    CHECK(relativeError(matrixOf(hit["v_c"]), J * qdot) < 1e-9);
    CHECK(std::fabs(matrixOf(hit["power"])(0, 0) - (J * qdot).dot(F)) < 1e-9 * std::max(1.0, F.norm()));
    const int isolated = hit["isolated_link"].get<int>();
    CHECK(isolated <= link + 1);
    CHECK((hit["isolation_correct"] == "yes") == (isolated == link + 1));
    isolatedRight += isolated == link + 1;
    CHECK(relativeError(matrixOf(hit["r_dot"]), 20 * J.transpose() * F) < 1e-9);
  }
  CHECK(isolatedRight >= 38);  // only a force along a singular direction of J_k^T hides joint k
}

TEST_CASE("the force estimate recovers a random F on a random link, at a given or an unknown distance", "[collision]") {
  std::mt19937 rng(13);
  int unknownChecked = 0;
  for (int trial = 0; trial < 60; ++trial) {
    const int n = 3 + trial % 2;
    const auto chain = testing::randomChain(rng, n, /*allowPrismatic=*/false, /*absolute=*/false);
    const Eigen::VectorXd q = randomVector(rng, n, -3, 3), F = randomVector(rng, 2, -10, 10);
    const int link = static_cast<int>(rng() % static_cast<unsigned>(n));
    const double l = chain.numeric.joints[static_cast<size_t>(link)].l;
    const double s = l * std::uniform_real_distribution<double>(0.1, 0.9)(rng);
    const Eigen::VectorXd r = model::pointJacobian(chain.numeric, q, link, s).transpose() * F;
    nlohmann::json c = caseOf(chain.numeric, q, Eigen::VectorXd::Zero(n));
    c["r"] = testing::vectorJson(r);
    const bool unknown = link >= 2;
    c["estimate"] = unknown ? nlohmann::json{{"link", link + 1}, {"at", "unknown"}} : nlohmann::json{{"link", link + 1}, {"at", s}};
    const nlohmann::json out = testing::solvedJson(c);
    const nlohmann::json& e = out["numeric"]["estimate"];
    INFO(c.dump());
    REQUIRE(e.contains("F"));
    const double phi = model::linkAngles(chain.numeric, q)[link];
    CHECK(std::fabs(e["at"].get<double>() - s) < 1e-6 * std::max(1.0, s));
    CHECK(e["fit_error"].get<double>() < 1e-9 * std::max(1.0, r.norm()));
    CHECK(out["numeric"]["isolated_link"].get<int>() == link + 1);
    if (link == 0) {  // one equation: only the normal component n(phi_1) . F is seen (the minimum-norm F)
      const Eigen::Vector2d normal(-std::sin(phi), std::cos(phi));
      CHECK(e["identified"] == "partial");
      CHECK(relativeError(matrixOf(e["F"]), normal.dot(F) * normal) < 1e-6);
      continue;
    }
    CHECK(relativeError(matrixOf(e["F"]), F) < 1e-6);
    CHECK(e["identified"] == "complete");
    // F_link = R(phi_k)^T F
    const Eigen::Vector2d Flink(std::cos(phi) * F[0] + std::sin(phi) * F[1], -std::sin(phi) * F[0] + std::cos(phi) * F[1]);
    CHECK(relativeError(matrixOf(e["F_link"]), Flink) < 1e-6);
    if (unknown) {
      CHECK(e["candidates"].size() == 1);
      ++unknownChecked;
    }
  }
  CHECK(unknownChecked > 10);
}

TEST_CASE("a static equilibrium's residual is g(q) - tau, with tau of a Cartesian PD", "[collision]") {
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "collision",
    "robot": {"joints": [{"l": 1, "m": 10, "dc": 0.5, "I": 0.8}, {"l": 1, "m": 5, "dc": 0.5, "I": 0.4}], "gravity": [0, -9.81]},
    "q": [0.5, 1.0], "tau": {"cartesian_pd": {"p_d": [1.2, 0.9], "kp": [200, 100]}}, "estimate": {}})J");
  const nlohmann::json out = testing::solvedJson(c);
  model::NumericRobot r;
  r.gravity = {0, -9.81};
  r.joints = {{model::JointType::Revolute, 1, 0, 10, 0.5, 0, 0.8}, {model::JointType::Revolute, 1, 0, 5, 0.5, 0, 0.4}};
  const Eigen::Vector2d q(0.5, 1.0);
  model::NumericWorkspace ws(r);
  Eigen::VectorXd g;
  model::gravityVector(r, q, ws, g);
  const Eigen::Vector2d p = model::linkPoint(r, q, 1, 1);
  const Eigen::Vector2d Fc(200 * (1.2 - p[0]), 100 * (0.9 - p[1]));
  const Eigen::Matrix2Xd J = model::pointJacobian(r, q, 1, 1);
  const Eigen::VectorXd tau = J.transpose() * Fc + g;
  CHECK(relativeError(matrixOf(out["numeric"]["tau"]), tau) < 1e-9);
  CHECK(relativeError(matrixOf(out["numeric"]["r"]), g - tau) < 1e-9);
  CHECK(relativeError(matrixOf(out["numeric"]["estimate"]["F"]), -Fc) < 1e-9);  // the obstacle holds the tip
}

TEST_CASE("the simulated residual follows r_dot = K (tau_ext - r) and settles at tau_ext", "[collision]") {
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "collision",
    "robot": {"joints": [{"l": 1, "m": 4, "dc": 0.5, "I": 0.3}, {"l": 0.8, "m": 2, "dc": 0.4, "I": 0.1}], "gravity": [0, -9.81]},
    "q": [0.3, 0.8], "qdot": [0.4, -0.3], "gains": [40, 60],
    "contacts": [{"name": "tip", "link": 2, "F": [5, -8]}],
    "simulate": {"t_c": 0.1, "duration": 0.5, "kp": 400, "kd": 60}})J");
  problems::CommonOptions options;
  nlohmann::json out;
  {
    io::Node root(c, "");
    // the kind's own --simulate through its flags, as the CLI sets them
    problems::Kind* k = problems::findKind("collision");
    for (auto& f : k->flags())
      if (f.name == "--simulate") *std::get<bool*>(f.target) = true;
    out = io::toJson(k->solve(root, options).report);
    for (auto& f : k->flags())
      if (f.name == "--simulate") *std::get<bool*>(f.target) = false;
  }
  const nlohmann::json& s = out["numeric"]["simulation"];
  CHECK(s["max_r_before_contact"].get<double>() < 1e-6);
  const Eigen::VectorXd rT = matrixOf(s["final_r"]), extT = matrixOf(s["final_tau_ext"]);
  // after 0.4 s = 16 and 24 time constants, r equals tau_ext up to the lag behind a slowly varying tau_ext
  CHECK((rT - extT).norm() < 2e-2 * extT.norm());
  // one time constant after t_c: r_i = (1 - 1/e) tau_ext,i within the drift of tau_ext
  const Eigen::VectorXd r1 = matrixOf(s["r_at_time_constant"]), ext1 = matrixOf(s["tau_ext_at_time_constant"]);
  for (int i = 0; i < 2; ++i) CHECK(std::fabs(r1[i] / ext1[i] - (1 - std::exp(-1.0))) < 0.05);
}

TEST_CASE("collision errors name the field", "[collision]") {
  const std::string robot = R"J("robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]})J";
  const auto err = [&](const std::string& body) {
    return testing::solveError<Error>(nlohmann::json::parse("{\"problem\": \"collision\", " + robot + ", " + body + "}"));
  };
  CHECK(err(R"J("contacts": [{"link": 3, "F": [1, 0]}])J") == "contacts[0].link: expected a link number from 1 to 2, got 3");
  CHECK(err(R"J("contacts": [{"link": 1}])J") == "contacts[0].F: missing field (the contact force, 2 entries in the base frame)");
  CHECK(err(R"J("contacts": [{"name": "a", "link": 1, "F": [1, 0]}, {"name": "a", "link": 2, "F": [1, 0]}])J") ==
        "contacts[1].name: contact 'a' is given twice (also contacts[0])");
  CHECK(err(R"J("q": [0, 1], "r": [1, 2], "tau": [1, 2])J") ==
        "tau: give either r (the residual) or tau (the torque at a static equilibrium), not both");
  CHECK(err(R"J("q": [0, 1], "estimate": {})J") == "estimate: needs the residual: give r, or tau at a static equilibrium");
  CHECK(err(R"J("q": [0, 1], "r": [1, 2], "estimate": {"link": 2, "at": "unknown"})J") ==
        "estimate.at: the contact location cannot be determined from r: link 2 has 2 joints up to it (2 equations for 3 "
        "unknowns F_x, F_y, at); give the distance");
  CHECK(err(R"J("q": [0, 1], "qdot": [0.1, 0], "tau": [1, 2])J") == "qdot: a static equilibrium has qdot = 0");
  CHECK(err(R"J("fault": {"joint": 3})J") == "fault.joint: expected a joint number from 1 to 2, got 3");
  CHECK(err(R"J("values": {"q1": 1})J").find("values.q1: ") == 0);
  CHECK(err(R"J("contacts": [{"link": 1, "F": [1, 0]}], "simulate": {"contact": "z"})J") == "simulate.contact: no contact named 'z' in contacts");
  CHECK(err(R"J("foo": 1)J").find("foo: unknown field") == 0);
  CHECK(err(R"J("q": [0, 1], "r": [0, 0], "estimate": {})J") == "(no error)");  // nothing detected: identified none
}

TEST_CASE("gains must be positive, an overflow is an error, and a force that does not fit r is said", "[collision]") {
  const std::string robot = R"J("robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]})J";
  const auto err = [&](const std::string& body) {
    return testing::solveError<Error>(nlohmann::json::parse("{\"problem\": \"collision\", " + robot + ", " + body + "}"));
  };
  CHECK(err(R"J("gains": -1, "fault": {"joint": 1, "u_f": 2})J").find("gains: expected positive gains: k1 = -1") == 0);
  CHECK(err(R"J("gains": [1, 0])J").find("gains[1]: expected positive gains: k2 = 0") == 0);
  CHECK(err(R"J("q": [0.3, 1.1], "tau": [1.7e308, -1.7e308], "estimate": {})J").find("tau[0]: ") == 0);
  const nlohmann::json out = testing::solvedJson(nlohmann::json::parse(R"J({"problem": "collision",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]},
    "q": [0.3, 1.1, -0.5], "qdot": [0, 0, 0], "r": [1, 2, 3], "estimate": {"link": 3, "at": 0.5},
    "contacts": [{"name": "none", "link": 2, "F": [0, 0]}]})J"));
  CHECK(out["numeric"]["estimate"]["fit_error"].get<double>() > 0.1);
  CHECK(out["notes"].dump().find("no force at this point gives r") != std::string::npos);
  CHECK(out["numeric"]["contacts"]["none"]["detected_momentum"] == "no");
}
