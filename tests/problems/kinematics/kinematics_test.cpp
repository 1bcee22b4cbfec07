#include <catch2/catch.hpp>

#include <random>

#include <nlohmann/json.hpp>

#include "robosolve/io/report.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/problems/kinematics/kinematics.hpp"
#include "support/random_dh_robot.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solve(const json& j) { return testing::solvedReport(j); }

json calibrationCase() {
  return json::parse(R"({"problem": "kinematics",
    "robot": {"dh": [{"alpha": "pi/2", "d": "L1", "theta": "q1"}, {"a": "L2", "theta": "q2"}, {"a": "L3", "theta": "q3"}]},
    "values": {"L1": 0.4, "L2": 0.5, "L3": 0.4}, "q": [0.3, 1.1, -0.7]})");
}

Eigen::Vector3d tip(const std::vector<testing::NumericDHRow>& rows, const Eigen::VectorXd& q) {
  return testing::forwardKinematics(rows, q).back().block<3, 1>(0, 3);
}

}  // namespace

TEST_CASE("the calibration matrix Phi equals finite differences of the tip in each DH parameter", "[kinematics]") {
  std::mt19937 rng(21);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 1 + trial % 4;
    auto r = testing::randomDH(rng, n, 0.4);
    auto kin = model::dhKinematics(r.robot);
    std::uniform_real_distribution<double> u(-1.5, 1.5);
    Eigen::VectorXd q(n);
    for (int i = 0; i < n; ++i) q[i] = u(rng);
    GiNaC::exmap at;
    for (int i = 0; i < n; ++i) at[core::q(i)] = q[i];
    for (int row = 0; row < n; ++row)
      for (auto which : {kinematics::DHParameter::A, kinematics::DHParameter::Alpha, kinematics::DHParameter::D,
                         kinematics::DHParameter::Theta}) {
        kinematics::DHParameter par{"", which, row};
        auto col = kinematics::calibrationColumn(r.robot, kin, par);
        auto moved = [&](double h) {
          auto rows = r.numeric;
          double& x = which == kinematics::DHParameter::A ? rows[row].a : which == kinematics::DHParameter::Alpha ? rows[row].alpha
                      : which == kinematics::DHParameter::D ? rows[row].d : rows[row].theta;
          x += h;
          return tip(rows, q);
        };
        const Eigen::Vector3d fd = (moved(1e-6) - moved(-1e-6)) / 2e-6;
        for (int k = 0; k < 3; ++k) {
          double v = 0;
          REQUIRE(core::toDouble(col[k].toEx(core::qSymbols(n)).subs(at), v));
          CHECK(v == Approx(fd[k]).margin(1e-7));
        }
      }
  }
}

TEST_CASE("the calibration column of theta_i of an R joint is column i of the linear Jacobian", "[kinematics]") {
  json j = calibrationCase();
  j["calibration"] = {"theta1", "theta2", "theta3"};
  json out = solve(j);
  const auto& Phi = out["numeric"]["calibration"];
  const auto& J = out["numeric"]["J"];
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) CHECK(Phi[r][c].get<double>() == Approx(J[r][c].get<double>()).margin(1e-12));
}

TEST_CASE("kinematics gives A, 0T, p, R, J, link points and rank J with the spec's keys", "[kinematics]") {
  json j = calibrationCase();
  j["points"] = json::parse(R"([{"name": "elbow", "link": 2}, {"name": "base", "link": 0, "at": [0, 0, "L1"]}])");
  json out = solve(j);
  for (const char* key : {"A", "T0", "p", "R", "J", "points"}) CHECK(out["symbolic"].contains(key));
  CHECK(out["symbolic"]["A"].size() == 3);
  CHECK(out["symbolic"]["J"].size() == 6);
  CHECK(out["numeric"]["rank_J"] == 3);
  // the elbow is the origin of frame 2 = tip of link 2: L2 along x2 from the shoulder at height L1
  const auto& pe = out["numeric"]["points"]["elbow"]["p"];
  CHECK(pe[0].get<double>() == Approx(0.5 * std::cos(1.1) * std::cos(0.3)));
  CHECK(pe[2].get<double>() == Approx(0.4 + 0.5 * std::sin(1.1)));
  // a point of the base frame does not move
  for (const auto& row : out["numeric"]["points"]["base"]["J"])
    for (const auto& e : row) CHECK(e.get<double>() == 0);
  // two joints on one axis (a1 = d1 = alpha1 = 0): equal columns, rank 1
  json twin = json::parse(R"({"problem": "kinematics", "robot": {"dh": [{"theta": "q1"}, {"a": 1, "theta": "q2"}]}, "q": [0.2, 0.4]})");
  CHECK(solve(twin)["numeric"]["rank_J"] == 1);
}

TEST_CASE("kinematics refuses bad DH tables, points and calibration names naming the field", "[kinematics][errors]") {
  auto err = [](const char* patch) {
    json j = calibrationCase();
    j.merge_patch(json::parse(patch));
    return testing::solveError(j);
  };
  CHECK(err(R"({"robot": {"joints": [{"l": 1}], "dh": null}})") == "robot.dh: missing field (the kinematics kind needs a DH robot)");
  CHECK(err(R"({"points": [{"name": "p", "link": 4}]})") == "points[0].link: expected a link number from 0 to 3, got 4");
  CHECK(err(R"({"points": [{"name": "p", "link": 1}, {"name": "p", "link": 2}]})") ==
        "points[1].name: the name \"p\" is used twice");
  CHECK(err(R"({"calibration": ["beta2"]})") ==
        "calibration[0]: expected a, alpha, d or theta followed by a row number 1..3, got \"beta2\"");
  CHECK(err(R"({"calibration": ["a4"]})") ==
        "calibration[0]: expected a, alpha, d or theta followed by a row number 1..3, got \"a4\"");
  CHECK(err(R"({"calibration": ["a2", "a2"]})") == "calibration[1]: the parameter \"a2\" is listed twice");
  CHECK(err(R"({"q": ["q2", 0, 0]})") ==
        "q[0]: q2 is a joint variable here: entry 0 is a number, an expression of the parameters and t, or q1 itself (kept symbolic)");
  json rows = json::array();
  for (int i = 0; i < 17; ++i) rows.push_back({{"a", 1}, {"theta", "q" + std::to_string(i + 1)}});
  json big = {{"problem", "kinematics"}, {"robot", {{"dh", rows}}}};
  CHECK(testing::solveError(big).rfind("robot.dh: 17 joints: kinematics is solved for chains of at most 16 joints", 0) == 0);
  json j = calibrationCase();
  j.erase("robot");
  CHECK(testing::solveError(j) == "robot: missing field (the kinematics kind needs a DH robot)");
}

TEST_CASE("the DH reader gives the spec's errors with their paths", "[kinematics][errors][dh]") {
  auto err = [](const std::string& rows, const std::string& extra = "") {
    return testing::solveError(json::parse(R"({"problem": "inertia", "robot": {"dh": )" + rows + extra + "}}"));
  };
  const std::string ok1 = R"({"theta": "q1", "m": 1})", ok2 = R"({"theta": "q2", "m": 1})";
  CHECK(err("[" + ok1 + "]", R"(, "joints": [])") == "robot: give either \"joints\" (planar chain) or \"dh\" (DH table), not both");
  CHECK(err(R"([{"type": "X", "m": 1}])") == "robot.dh[0].type: expected \"R\" or \"P\", got \"X\"");
  CHECK(err(R"([{"theta": "2*q1", "m": 1}])") == "robot.dh[0].theta: expected q1 + constant (coefficient 1), got '2*q1'");
  CHECK(err(R"([{"a": "q2", "m": 1}, )" + ok2 + "]") ==
        "robot.dh[0].a: q2 is not allowed here (the joint variable q1 may appear only in theta of row 1, as q1 + constant)");
  CHECK(err(R"([)" + ok1 + R"(, {"type": "P", "theta": "q2", "m": 1}])") ==
        "robot.dh[1].theta: q2 is not allowed here (the joint variable q2 may appear only in d of row 2, as q2 + constant)");
  CHECK(err("[" + ok1 + R"(, {"theta": "q2"}])") == "robot.dh[1].m: missing field (the link mass is needed by this problem)");
  CHECK(err(R"([{"m": -1}])") == "robot.dh[0].m: expected a nonnegative finite mass, got -1");
  CHECK(err(R"([{"m": 1, "com": [1, 2]}])") == "robot.dh[0].com: expected 3 entries, got 2");
  CHECK(err(R"([{"m": 1, "inertia": [["A", "B", 0], ["C", "D", 0], [0, 0, "F"]]}])") ==
        "robot.dh[0].inertia[0][1]: the inertia matrix is not symmetric (B != C)");
  CHECK(err(R"([{"m": 1, "inertia": {"rod": "x"}}])") == "robot.dh[0].inertia.length: missing field (the rod's length)");
  CHECK(err(R"([{"m": 1, "inertia": {"rod": "w", "length": 1}}])") ==
        "robot.dh[0].inertia.rod: expected \"x\", \"y\" or \"z\" (the rod's axis in the link frame)");
  CHECK(err(R"([{"m": 1, "offset": 1}])").rfind("robot.dh[0].offset: unknown field", 0) == 0);
  CHECK(err("[" + ok1 + "]", R"(, "gravity": [0, 1])") == "robot.gravity: expected 3 entries, got 2");
  CHECK(err("[" + ok1 + "]", R"(, "payload": {"m": 1})") ==
        "robot.payload: not available with a DH table (add the load to the last row's m, com and inertia)");
  CHECK(testing::solveError(json::parse(R"({"problem": "inertia", "coordinates": "absolute", "robot": {"dh": [{"m": 1}]}})")) ==
        "coordinates: a DH robot has DH coordinates only (\"absolute\" is for planar chains)");
  CHECK(testing::solveError(json::parse(R"({"problem": "inertia", "q": [0], "qddot": [1], "robot": {"dh": [{"m": 1}]}})")) ==
        "qdot: missing field (tau = M qddot + c + g is evaluated at q, qdot, qddot)");
  CHECK(testing::solveError(json::parse(R"({"problem": "inertia", "values": {"q1": 1}, "robot": {"dh": [{"m": 1}]}})"))
            .rfind("values.q1: q1 is a joint variable", 0) == 0);
  const json dh = json::parse(R"({"dh": [{"m": 1}]})");
  CHECK_THROWS_WITH(io::readRobot(io::Node(dh, "robot"), model::Coordinates::DH, false),
                    "robot.dh: a DH table where a planar chain (\"joints\") is expected");
}

TEST_CASE("a numeric inertia tensor must be positive semidefinite and a rod's length nonnegative", "[kinematics][errors][dh]") {
  auto err = [](const char* inertia) {
    return testing::solveError(json::parse(std::string(R"({"problem": "inertia", "robot": {"dh": [{"m": 1, "inertia": )") +
                                           inertia + "}]}}"));
  };
  CHECK(err("[[1, 2, 3], [2, 1, 0], [3, 0, 1]]").rfind("robot.dh[0].inertia: not the inertia of a body: its principal moments (-2.60555", 0) == 0);
  CHECK(err(R"({"rod": "x", "length": -1})") == "robot.dh[0].inertia.length: expected a nonnegative finite rod length, got -1");
  CHECK(err("[0, 0, 2]") == "(no error)");  // only the moment that enters the model
}
