// The seed exam's Exercise 4 (June 2023): every formula of the printed solution, term for term, the numbers
// at q against the exam's formulas typed in by hand, and the simulated zero-force motion.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "robosolve/problems/constrained/profile.hpp"
#include "support/run.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

const std::string kSeed = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex4-constrained.json";

json solveText(const std::string& text, constrained::ConstrainedOptions opt = {}) {
  json j = json::parse(text);
  io::Node root(j, "");
  return io::toJson(constrained::solveConstrained(constrained::readConstrainedCase(root), opt).report);
}

core::ex parse(std::string s) {
  for (size_t p; (p = s.find("**")) != std::string::npos;) s.replace(p, 2, "^");
  return core::parseExpression(s, "");
}

core::TrigPoly trig(const core::ex& e) { return core::TrigPoly::fromEx(e.expand(), core::qSymbols(2)); }
core::TrigPoly trig(const std::string& s) { return trig(parse(s)); }

// The JSON string equals the exam's expression (as canonical trigonometric polynomials).
bool same(const json& got, const std::string& exam) { return (trig(got.get<std::string>()) - trig(exam)).isZero(); }
// got * factor equals the exam's expression (for E, F and F^T M F, printed over det [A; D]).
bool sameTimes(const json& got, const std::string& factor, const std::string& exam) {
  return (trig(parse(got.get<std::string>()) * parse(factor)) - trig(exam)).isZero();
}

}  // namespace

TEST_CASE("the exam's Exercise 4: c, g, A, D and det [A; D] = s2 as printed", "[constrained][seed]") {
  json s = solveText(testing::slurp(kSeed))["symbolic"];
  CHECK(same(s["c"][0], "-a2*sin(q2)*(2*dq1 + dq2)*dq2"));
  CHECK(same(s["c"][1], "a2*sin(q2)*dq1^2"));
  CHECK(same(s["g"][0], "a4*cos(q1) + a5*cos(q1+q2)"));
  CHECK(same(s["g"][1], "a5*cos(q1+q2)"));
  CHECK(same(s["h"][0], "cos(q1) + cos(q1+q2)"));
  CHECK(same(s["A"][0][0], "-(sin(q1) + sin(q1+q2))"));
  CHECK(same(s["A"][0][1], "-sin(q1+q2)"));
  CHECK(same(s["D"][0][0], "cos(q1) + cos(q1+q2)"));
  CHECK(same(s["D"][0][1], "cos(q1+q2)"));
  CHECK(same(s["det_AD"], "sin(q2)"));
}

TEST_CASE("the exam's Exercise 4: [A; D]^-1 = 1/s2 (c12, s12; -(c1 + c12), -(s1 + s12)) = [E F]", "[constrained][seed]") {
  json s = solveText(testing::slurp(kSeed))["symbolic"];
  CHECK(same(s["adj_AD"][0][0], "cos(q1+q2)"));
  CHECK(same(s["adj_AD"][0][1], "sin(q1+q2)"));
  CHECK(same(s["adj_AD"][1][0], "-(cos(q1) + cos(q1+q2))"));
  CHECK(same(s["adj_AD"][1][1], "-(sin(q1) + sin(q1+q2))"));
  CHECK(sameTimes(s["E"][0][0], "sin(q2)", "cos(q1+q2)"));
  CHECK(sameTimes(s["E"][1][0], "sin(q2)", "-(cos(q1) + cos(q1+q2))"));
  CHECK(sameTimes(s["F"][0][0], "sin(q2)", "sin(q1+q2)"));
  CHECK(sameTimes(s["F"][1][0], "sin(q2)", "-(sin(q1) + sin(q1+q2))"));
}

TEST_CASE("the exam's Exercise 4: A_dot, D_dot, v = v_y and F^T M F as printed", "[constrained][seed]") {
  json out = solveText(testing::slurp(kSeed));
  json s = out["symbolic"];
  CHECK(same(s["A_dot"][0][0], "-cos(q1)*dq1 - cos(q1+q2)*(dq1 + dq2)"));
  CHECK(same(s["A_dot"][0][1], "-cos(q1+q2)*(dq1 + dq2)"));
  CHECK(same(s["D_dot"][0][0], "-sin(q1)*dq1 - sin(q1+q2)*(dq1 + dq2)"));
  CHECK(same(s["D_dot"][0][1], "-sin(q1+q2)*(dq1 + dq2)"));
  CHECK(same(s["v"][0], "cos(q1)*dq1 + cos(q1+q2)*(dq1 + dq2)"));
  CHECK(out["descriptions"]["v_meaning"] == "the velocity of the tip of link 2 along y");  // words, not under symbolic
  CHECK(sameTimes(s["reduced_inertia"], "sin(q2)^2",
                  "a3*sin(q1)^2 + (a1 - a3)*sin(q1+q2)^2 - 2*a2*sin(q1)*sin(q1+q2)*cos(q2)"));
}

TEST_CASE("the reduced inertia is printed in the exam's product form, over s2^2", "[constrained][seed]") {
  auto r = testing::runRobosolve("constrained " + kSeed);
  REQUIRE(r.status == 0);
  // the three product terms of the exam over s2^2 (GiNaC may carry the sign of a sum out of a product, as its
  // term order decides, so the signs inside are not compared here: the JSON test compares the value)
  const size_t at = r.out.find("F^T M F = ");
  REQUIRE(at != std::string::npos);
  const std::string line = r.out.substr(at, r.out.find('\n', at) - at);
  for (const char* part : {"a3*s1^2", "a1", "*s12^2", "2*a2*c2*s1*s12", ")/s2^2"}) CHECK(line.find(part) != std::string::npos);
  CHECK(line.find("cos(") == std::string::npos);
  CHECK(r.out.find("adj [A; D] = det [A; D] [E F] =") != std::string::npos);
}

TEST_CASE("the exam's control law (4) written out equals M (F vdot_d - (E A_dot + F D_dot) qdot) + c + g at random states",
          "[constrained][seed]") {
  json s = solveText(testing::slurp(kSeed))["symbolic"];
  std::mt19937 rng(4);
  std::uniform_real_distribution<double> U(-1.5, 1.5), P(0.5, 3.0);
  for (int trial = 0; trial < 20; ++trial) {
    const double q1 = U(rng), q2 = 0.4 + std::fabs(U(rng)), d1 = U(rng), d2 = U(rng), vd = U(rng);
    const double a[5] = {P(rng) + 2, P(rng) * 0.3, P(rng) * 0.3, P(rng) * 9, P(rng) * 5};
    GiNaC::exmap at{{core::q(0), q1}, {core::q(1), q2}, {core::dq(0), d1}, {core::dq(1), d2}, {core::sym("vdot_d"), vd}};
    for (int i = 0; i < 5; ++i) at[core::sym("a" + std::to_string(i + 1))] = a[i];
    // the exam's matrices, typed in
    const double s1 = std::sin(q1), c1 = std::cos(q1), s12 = std::sin(q1 + q2), c12 = std::cos(q1 + q2), s2 = std::sin(q2),
                 c2 = std::cos(q2);
    Eigen::Matrix2d M;
    M << a[0] + 2 * a[1] * c2, a[2] + a[1] * c2, a[2] + a[1] * c2, a[2];
    Eigen::Vector2d c(-a[1] * s2 * (2 * d1 + d2) * d2, a[1] * s2 * d1 * d1), g(a[3] * c1 + a[4] * c12, a[4] * c12), qd(d1, d2);
    Eigen::Matrix2d EF;
    EF << c12, s12, -(c1 + c12), -(s1 + s12);
    EF /= s2;
    Eigen::RowVector2d Adot(-c1 * d1 - c12 * (d1 + d2), -c12 * (d1 + d2)), Ddot(-s1 * d1 - s12 * (d1 + d2), -s12 * (d1 + d2));
    Eigen::Vector2d tau = M * (EF.col(1) * vd - (EF.col(0) * Adot + EF.col(1) * Ddot) * qd) + c + g;
    for (int i = 0; i < 2; ++i) {
      double x;
      REQUIRE(core::toDouble(parse(s["tau"][i].get<std::string>()).subs(at), x));
      CHECK(x == Approx(tau[i]).epsilon(1e-10).margin(1e-10));
    }
  }
}

TEST_CASE("the exam's Exercise 4 at q = (pi/6, 2 pi/3): M equals the physical robot's, det = s2, F^T M F > 0",
          "[constrained][seed]") {
  json n = solveText(testing::slurp(kSeed))["numeric"];
  model::NumericRobot r;
  r.joints = {{model::JointType::Revolute, 1, 0, 2, 0.5, 0, 2.0 / 12}, {model::JointType::Revolute, 1, 0, 1.5, 0.5, 0, 1.5 / 12}};
  r.payloadM = 0.5;
  r.gravity = {0, -9.81};
  Eigen::VectorXd q(2), qd(2);
  q << M_PI / 6, 2 * M_PI / 3;
  qd << 0.5, -1;
  model::NumericWorkspace ws(r);
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
  model::inertiaMatrix(r, q, ws, M);
  model::coriolisVector(r, q, qd, ws, c);
  model::gravityVector(r, q, ws, g);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) CHECK(n["M"][i][j].get<double>() == Approx(M(i, j)).epsilon(1e-12));
    CHECK(n["c"][i].get<double>() == Approx(c[i]).margin(1e-12));
    CHECK(n["g"][i].get<double>() == Approx(g[i]).epsilon(1e-12));
  }
  CHECK(n["h"][0].get<double>() == Approx(0).margin(1e-15));
  CHECK(n["det_AD"].get<double>() == Approx(std::sin(2 * M_PI / 3)));
  Eigen::Vector2d F(std::sin(5 * M_PI / 6), -(std::sin(M_PI / 6) + std::sin(5 * M_PI / 6)));
  F /= std::sin(2 * M_PI / 3);
  CHECK(n["reduced_inertia"].get<double>() == Approx(F.dot(M * F)).epsilon(1e-12));
  CHECK(n["v"][0].get<double>() == Approx(std::cos(M_PI / 6) * 0.5 + std::cos(5 * M_PI / 6) * (0.5 - 1)));
}

TEST_CASE("the command of the exam's cyclic motion is vdot_d = p_y,d'' = 60 (B_y - A_y)/(T/2)^2 (s - 3 s^2 + 2 s^3)",
          "[constrained][seed]") {
  json out = solveText(testing::slurp(kSeed));
  CHECK(out["descriptions"]["vdot_d_profile"]["command"] == "p_y,d''(t)");
  constrained::QuinticProfile p;
  p.from = 0.95;
  p.to = 1.45;
  p.segment = 0.5;
  for (double t = 0; t <= 2; t += 0.01) {
    const bool up = std::fmod(t, 1.0) < 0.5;
    const double s = std::fmod(t, 0.5) / 0.5;
    const double A = up ? 0.95 : 1.45, B = up ? 1.45 : 0.95;
    CHECK(p.at(t).y == Approx(A + (B - A) * (10 * std::pow(s, 3) - 15 * std::pow(s, 4) + 6 * std::pow(s, 5))));
    CHECK(p.at(t).ydd == Approx(60 * (B - A) / 0.25 * (s - 3 * s * s + 2 * s * s * s)).margin(1e-9));
  }
}

TEST_CASE("the exam's zero-force control keeps |lambda| < 1e-6 N and |p_y - p_y,d| < 1e-6 m over 2 s at 1 kHz",
          "[constrained][seed]") {
  json n = solveText(testing::slurp(kSeed))["numeric"];
  json sim = n["simulation"];
  CHECK(sim["max_abs_lambda"].get<double>() < 1e-6);
  CHECK(sim["max_tracking_error"].get<double>() < 1e-6);
  CHECK(sim["max_constraint_violation"].get<double>() < 1e-8);
  CHECK(sim["max_vdot_error"].get<double>() < 1e-6);
  CHECK(sim["qddot_continuous"] == "yes");
  CHECK(sim["samples"] == 2001);
  CHECK(n["min_abs_det"].get<double>() > 0.5);
}

TEST_CASE("the derivation of --steps gives dM/dq, [A; D], the drift, and the canonical det^2 F^T M F equal to the product form",
          "[constrained][seed]") {
  constrained::ConstrainedOptions opt;
  opt.steps = true;
  json out = solveText(testing::slurp(kSeed), opt);
  json st = out["steps"];
  REQUIRE(st["dM_dq"].size() == 2);
  CHECK(same(st["dM_dq"][1][0][0], "-2*a2*sin(q2)"));
  CHECK(same(st["AD"][1][0], "cos(q1) + cos(q1+q2)"));
  CHECK(sameTimes(out["symbolic"]["reduced_inertia"], "sin(q2)^2", st["reduced_inertia_canonical"].get<std::string>()));
  // det (E A_dot + F D_dot) qdot = -adj [A; D] [A_dot; D_dot] qdot, checked at a state
  CHECK(same(st["drift"][0], "-(2*dq1*dq2 + dq1^2 + dq2^2 + dq1^2*cos(q2))"));
}
