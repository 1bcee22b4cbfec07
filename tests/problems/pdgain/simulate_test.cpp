// The closed loop tau = K_P (qd - q) - K_D qdot + g(qd) on the numeric dynamics: with K_P above alpha it
// converges to qd from far away; with K_P below alpha a pendulum can settle at another equilibrium (the
// condition is not vacuous); energy-like checks; the CSV and the SVG writer.
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <string>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "robosolve/io/case.hpp"
#include "robosolve/io/svg.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "robosolve/problems/pdgain/simulate.hpp"

using namespace robosolve;

namespace {

model::NumericRobot pendulum(double m, double dc) {
  model::NumericRobot r;
  r.gravity = {0.0, -9.81};
  model::NumericJoint J;
  J.l = 1.0;
  J.dc = dc;
  J.m = m;
  J.I = 0.1;
  r.joints.push_back(J);
  return r;
}

model::NumericRobot arm3R() {
  model::NumericRobot r;
  r.gravity = {0.0, -9.81};
  for (double m : {8.0, 5.0, 2.0}) {
    model::NumericJoint J;
    J.l = 0.7;
    J.dc = 0.3;
    J.m = m;
    J.I = 0.2;
    r.joints.push_back(J);
  }
  return r;
}

}  // namespace

TEST_CASE("PD + gravity compensation with K_P above alpha brings a 3R arm to qd from far away", "[pdgain][simulate]") {
  const model::NumericRobot robot = arm3R();
  // alpha = lambda_max(sum_k A_k 1_k 1_k^T), A_k = g0 (m_k dc_k + M_{>k} l_k)
  const double g0 = 9.81, A1 = g0 * (8 * 0.3 + 7 * 0.7), A2 = g0 * (5 * 0.3 + 2 * 0.7), A3 = g0 * 2 * 0.3;
  Eigen::Matrix3d C;
  C << A1 + A2 + A3, A2 + A3, A3, A2 + A3, A2 + A3, A3, A3, A3, A3;
  const double alpha = C.eigenvalues().real().maxCoeff();
  pdgain::SimulationSpec s;
  s.qd = Eigen::Vector3d(0.9, -0.6, 1.4);
  s.q0 = Eigen::Vector3d(-2.5, 2.0, -1.0);
  s.kp = Eigen::Vector3d::Constant(1.3 * alpha);
  s.kd = Eigen::Vector3d(60, 30, 10);
  s.duration = 15;
  s.samples = 301;
  auto sim = pdgain::simulatePdGravity(robot, s);
  REQUIRE(sim.t.size() == 301);
  CHECK(sim.t.front() == 0.0);
  CHECK(sim.t.back() == Approx(15.0));
  CHECK(sim.q.front().isApprox(s.q0));
  CHECK(sim.finalError < 1e-6);
  CHECK(sim.finalSpeed < 1e-6);
  CHECK(sim.maxError >= (s.q0 - s.qd).norm() - 1e-12);
  // the feedforward is g(qd) of the numeric dynamics
  model::NumericWorkspace ws(robot);
  Eigen::VectorXd g(3);
  model::gravityVector(robot, s.qd, ws, g);
  CHECK(sim.gqd.isApprox(g));
}

TEST_CASE("a pendulum with K_P below alpha can settle away from qd", "[pdgain][simulate]") {
  // alpha = m dc g0 = 10 * 0.5 * 9.81; equilibria of kp (qd - q) + g(qd) - g(q) = 0 other than qd exist
  // for kp < alpha: with qd = 0, kp = 4 and q0 = 4.4 the pendulum stays near q = 4.4 rad.
  const model::NumericRobot robot = pendulum(10, 0.5);
  pdgain::SimulationSpec s;
  s.qd = Eigen::VectorXd::Zero(1);
  s.q0 = Eigen::VectorXd::Constant(1, 4.4);
  s.kp = Eigen::VectorXd::Constant(1, 4.0);
  s.kd = Eigen::VectorXd::Constant(1, 5.0);
  s.duration = 30;
  auto low = pdgain::simulatePdGravity(robot, s);
  CHECK(low.finalError > 1.0);
  // the final q is an equilibrium: kp (qd - q) + A cos(qd) - A cos(q) = 0 with A = m dc g0
  const double q = low.q.back()(0), A = 10 * 0.5 * 9.81;
  CHECK(4.0 * (0 - q) + A * 1.0 - A * std::cos(q) == Approx(0.0).margin(1e-6));
  s.kp = Eigen::VectorXd::Constant(1, 1.2 * A);  // above alpha
  auto high = pdgain::simulatePdGravity(robot, s);
  CHECK(high.finalError < 1e-6);
}

TEST_CASE("the simulation refuses wrong sizes and a zero duration", "[pdgain][simulate]") {
  const model::NumericRobot robot = pendulum(1, 0.5);
  pdgain::SimulationSpec s;
  s.qd = s.q0 = s.kp = s.kd = Eigen::VectorXd::Zero(1);
  s.kp(0) = s.kd(0) = 1;
  s.q0 = Eigen::VectorXd::Zero(2);
  CHECK_THROWS_AS(pdgain::simulatePdGravity(robot, s), std::invalid_argument);
  s.q0 = Eigen::VectorXd::Zero(1);
  s.duration = 0;
  CHECK_THROWS_AS(pdgain::simulatePdGravity(robot, s), std::invalid_argument);
}

TEST_CASE("the bundled 2R case converges under --simulate and reports it", "[pdgain][simulate]") {
  io::CaseFile f = io::loadCaseFile(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/pdgain/2r-vertical.json");
  pdgain::PdgainOptions opt;
  opt.simulate = true;
  io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::casesOf(f).front()), opt).report;
  nlohmann::json j = io::toJson(r);
  CHECK(j["numeric"]["simulation"]["final_error"].get<double>() < 1e-6);
  CHECK(j["numeric"]["simulation"]["final_q"][0].get<double>() == Approx(M_PI / 4).epsilon(1e-6));
  CHECK(j["numeric"]["simulation"]["final_q"][1].get<double>() == Approx(-M_PI / 6).epsilon(1e-6));
}

TEST_CASE("the CSV has a header and one line per sample", "[pdgain][simulate]") {
  pdgain::Simulation sim;
  sim.t = {0.0, 0.5};
  sim.q = {Eigen::Vector2d(1, 2), Eigen::Vector2d(1.5, 2.5)};
  sim.qdot = {Eigen::Vector2d(0, 0), Eigen::Vector2d(1, -1)};
  CHECK(pdgain::trajectoryCsv(sim) == "t,q1,q2,dq1,dq2\n0,1,2,0,0\n0.5,1.5,2.5,1,-1\n");
}

TEST_CASE("the SVG canvas maps the world window with y up and escapes text", "[pdgain][svg]") {
  io::svg::Canvas c(200, 100);
  io::svg::Margins m;
  m.left = m.right = m.top = m.bottom = 0;
  c.setView(0, 2, 0, 1, m);
  CHECK(c.toPixel(0, 0).isApprox(Eigen::Vector2d(0, 100)));
  CHECK(c.toPixel(2, 1).isApprox(Eigen::Vector2d(200, 0)));
  c.text(1, 0.5, "a < b & c");
  c.arrow(0, 0, 1, 1);
  c.circle(1, 1, 3);
  std::string s = c.str();
  CHECK_THAT(s, Catch::Contains("a &lt; b &amp; c"));
  CHECK_THAT(s, Catch::Contains("<polygon"));
  CHECK_THAT(s, Catch::Contains("<circle cx=\"100\" cy=\"0\" r=\"3\""));
  CHECK_THAT(s, Catch::EndsWith("</svg>\n"));
  auto t = io::svg::niceTicks(0, 1, 5);
  REQUIRE(t.size() == 6);
  CHECK(t[1] == Approx(0.2));
}

TEST_CASE("the simulation stops at its budget of forward-dynamics evaluations", "[pdgain][simulate]") {
  const model::NumericRobot robot = pendulum(1, 0.5);
  pdgain::SimulationSpec s;
  s.qd = Eigen::VectorXd::Constant(1, 0.5);
  s.q0 = Eigen::VectorXd::Zero(1);
  s.kp = Eigen::VectorXd::Constant(1, 50);
  s.kd = Eigen::VectorXd::Constant(1, 5);
  s.maxEvaluations = 1000;
  CHECK_THROWS_AS(pdgain::simulatePdGravity(robot, s), pdgain::SimulationBudgetError);
  s.maxEvaluations = 4000000;
  CHECK(pdgain::simulatePdGravity(robot, s).rhsEvaluations <= 4000000);
  s.kp(0) = std::numeric_limits<double>::infinity();
  CHECK_THROWS_AS(pdgain::simulatePdGravity(robot, s), std::invalid_argument);
}
