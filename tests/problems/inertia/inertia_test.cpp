#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/core/trig.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/inertia/inertia.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/run.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

inertia::InertiaOptions withSteps() {
  inertia::InertiaOptions o;
  o.steps = true;
  return o;
}

json solve(const std::string& text, inertia::InertiaOptions opt = {}) {
  json j = json::parse(text);
  io::Node root(j, "");
  return io::toJson(inertia::solveInertia(inertia::readInertiaCase(root), opt).report);
}

const char* kTwoR = R"({"problem": "inertia", "values": {"l1": 1, "l2": 0.8, "m1": 2, "m2": 1.5, "g0": 9.81},
  "q": ["pi/4", "-pi/6"], "qdot": [0.5, -1], "dynamics": true,
  "robot": {"joints": [{"l": "l1", "dc": "l1/2", "m": "m1", "I": "m1*l1^2/12"},
                       {"l": "l2", "dc": "l2/2", "m": "m2", "I": "m2*l2^2/12"}], "gravity": [0, "-g0"]}})";

}  // namespace

TEST_CASE("numeric results of a fully valued case agree with the CAS-free path", "[inertia]") {
  json out = solve(kTwoR);
  model::NumericRobot r;
  r.joints = {{model::JointType::Revolute, 1.0, 0, 2.0, 0.5, 0, 2.0 / 12},
              {model::JointType::Revolute, 0.8, 0, 1.5, 0.4, 0, 1.5 * 0.64 / 12}};
  r.gravity = {0, -9.81};
  Eigen::VectorXd q(2), qd(2);
  q << M_PI / 4, -M_PI / 6;
  qd << 0.5, -1;
  model::NumericWorkspace ws(r);
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
  model::inertiaMatrix(r, q, ws, M);
  model::coriolisVector(r, q, qd, ws, c);
  model::gravityVector(r, q, ws, g);
  for (int i = 0; i < 2; ++i) {
    for (int j = 0; j < 2; ++j) CHECK(out["numeric"]["M"][i][j].get<double>() == Approx(M(i, j)).epsilon(1e-12));
    CHECK(out["numeric"]["c"][i].get<double>() == Approx(c[i]).margin(1e-12));
    CHECK(out["numeric"]["g"][i].get<double>() == Approx(g[i]).epsilon(1e-12));
  }
  CHECK(out["numeric"]["kinetic_energy"]["total"].get<double>() == Approx(0.5 * qd.dot(M * qd)).epsilon(1e-12));
}

TEST_CASE("M at a numeric q stays symbolic in parameters without values", "[inertia]") {
  json out = solve(R"({"problem": "inertia", "q": [0, "pi/2"],
    "robot": {"joints": [{"l": "l1", "dc": "dc1", "m": "m1"}, {"l": "l2", "dc": "dc2", "m": "m2"}]}})");
  CHECK(out["numeric"].empty());
  REQUIRE(out["symbolic"].contains("M_at_q"));
  // cos(pi/2) = 0: the coupling term vanishes, M12 = m2 dc2^2
  auto m12 = out["symbolic"]["M_at_q"][0][1].get<std::string>();
  CHECK((m12 == "m2*dc2**2" || m12 == "dc2**2*m2"));
}

TEST_CASE("the derivation lists p_c, v_c, omega and T for every link", "[inertia]") {
  json out = solve(kTwoR, withSteps());
  auto& links = out["steps"]["links"];
  REQUIRE(links.size() == 2);
  for (const auto& l : links) {
    CHECK(l["p_c"].size() == 2);
    CHECK(l["v_c"].size() == 2);
    CHECK(l.contains("omega"));
    CHECK(l.contains("T"));
  }
  auto w = links[1]["omega"].get<std::string>();
  CHECK((w == "dq1+dq2" || w == "dq2+dq1"));
}

TEST_CASE("a payload is part of the last link's kinetic energy and the output says so", "[inertia]") {
  json out = solve(R"({"problem": "inertia", "robot": {"joints": [{"l": 1, "m": "m1"}], "payload": {"m": "mp"}}})");
  CHECK(out["symbolic"]["M"][0][0] == "mp");
  bool said = false;
  for (const auto& n : out["notes"]) said = said || n.get<std::string>().find("payload") != std::string::npos;
  CHECK(said);
}

TEST_CASE("absolute coordinates give T, its inverse and M_dh evaluated at theta = T^-1 q", "[inertia]") {
  json out = solve(R"({"problem": "inertia", "coordinates": "absolute", "q": [0.3, 0.5],
    "robot": {"joints": [{"l": 1, "dc": 0.5, "m": 1, "I": 0.1}, {"l": 1, "dc": 0.5, "m": 1, "I": 0.1}]}})");
  CHECK(out["symbolic"]["T"] == json::parse(R"([["1","0"],["1","1"]])"));
  CHECK(out["numeric"]["theta"][1].get<double>() == Approx(0.2));
  // M_dh = T^T M T at the same configuration
  Eigen::Matrix2d M, T;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) M(i, j) = out["numeric"]["M"][i][j].get<double>();
  T << 1, 0, 1, 1;
  Eigen::Matrix2d Mdh = T.transpose() * M * T;
  for (int i = 0; i < 2; ++i)
    for (int j = 0; j < 2; ++j) CHECK(out["numeric"]["M_dh"][i][j].get<double>() == Approx(Mdh(i, j)).epsilon(1e-12));
}

namespace {

core::TrigPoly trigOf(const std::string& sympy, int n) {
  std::string s = sympy;
  for (size_t p; (p = s.find("**")) != std::string::npos;) s.replace(p, 2, "^");
  return core::TrigPoly::fromEx(core::parseExpression(s, ""), core::qSymbols(n));
}

std::string errorOf(const std::string& text) {
  try {
    solve(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "(no error)";
}

}  // namespace

TEST_CASE("the exam's Exercise 4 c(q, qdot) follows from the parametrized M alone", "[inertia][seed]") {
  json out = solve(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex4-model.json"));
  auto c1 = trigOf(out["symbolic"]["c"][0], 2), c2 = trigOf(out["symbolic"]["c"][1], 2);
  // exam: c = (-a2 s2 (2 dq1 + dq2) dq2, a2 s2 dq1^2); rates are ordinary symbols in the strings
  auto expected1 = trigOf("-a2*sin(q2)*(2*dq1+dq2)*dq2", 2), expected2 = trigOf("a2*sin(q2)*dq1**2", 2);
  CHECK((c1 - expected1).isZero());
  CHECK((c2 - expected2).isZero());
}

TEST_CASE("the exam's Exercise 4 robot gives g = (a4 c1 + a5 c12, a5 c12)", "[inertia][seed]") {
  json out = solve(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex4-2r-guide.json"));
  auto g1 = trigOf(out["symbolic"]["g"][0], 2), g2 = trigOf(out["symbolic"]["g"][1], 2);
  CHECK((g1 - trigOf("g0*(m1*dc1 + m2 + mp)*cos(q1) + g0*(m2*dc2 + mp)*cos(q1+q2)", 2)).isZero());
  CHECK((g2 - trigOf("g0*(m2*dc2 + mp)*cos(q1+q2)", 2)).isZero());
  // and its M has the exam's shape: M11 - 2 M12 = a1 - 2 a3 is constant
  auto m11 = trigOf(out["symbolic"]["M"][0][0], 2), m12 = trigOf(out["symbolic"]["M"][0][1], 2);
  CHECK((m11 - m12.scaled(2) - trigOf("I1 + m1*dc1^2 + m2 - I2 - m2*dc2^2", 2)).isZero());
}

TEST_CASE("a given model with a prismatic joint keeps its position in the coefficients", "[inertia]") {
  json out = solve(R"({"problem": "inertia", "dynamics": true,
    "model": {"M": [["m2*q2^2 + I1", 0], [0, "m2"]], "joints": "RP"}})");
  // no angle appears in this M: the results are plain polynomials (angle variable q1 only)
  auto q1 = std::vector<core::symbol>{core::q(0)};
  auto poly = [&](std::string s) {
    for (size_t p; (p = s.find("**")) != std::string::npos;) s.replace(p, 2, "^");
    return core::TrigPoly::fromEx(core::parseExpression(s, ""), q1);
  };
  CHECK((poly(out["symbolic"]["c"][0]) - poly("2*m2*q2*dq1*dq2")).isZero());
  CHECK((poly(out["symbolic"]["c"][1]) - poly("-m2*q2*dq1^2")).isZero());
}

TEST_CASE("a given model that is not a symmetric trigonometric polynomial is refused", "[inertia]") {
  CHECK(errorOf(R"x({"problem": "inertia", "model": {"M": [["a1", "a2*cos(q2)"], ["a3", "a3"]]}})x") ==
        "model.M: an inertia matrix is symmetric, but M[0][1] != M[1][0]");
  CHECK_THAT(errorOf(R"x({"problem": "inertia", "model": {"M": [["a1*q2", 0], [0, 1]]}})x"),
             Catch::StartsWith("model.M[0][0]: "));
  CHECK(errorOf(R"x({"problem": "inertia", "model": {"M": [["a1", 0], [0, 1]], "joints": "RX"}})x") ==
        "model.joints: expected 2 letters R or P (one per joint), got \"RX\"");
  CHECK(errorOf(R"x({"problem": "inertia", "model": {"M": [["a1", 0]]}})x") ==
        "model.M: expected a square matrix, got 1 x 2");
  CHECK(errorOf(R"x({"problem": "inertia"})x") == "robot: missing field (or give a \"model\")");
}

TEST_CASE("M at q uses the case's values and evaluates constants without exact values", "[inertia]") {
  json out = solve(R"({"problem": "inertia", "values": {"m2": 3}, "q": [0, 0.7],
    "robot": {"joints": [{"l": 1, "m": 1}, {"l": 1, "dc": "d", "m": "m2"}]}})");
  std::string m22 = out["symbolic"]["M_at_q"][1][1];
  CHECK((m22 == "3*d**2"));
  std::string m12 = out["symbolic"]["M_at_q"][0][1];
  CHECK(m12.find("m2") == std::string::npos);
  CHECK(m12.find("cos") == std::string::npos);  // cos(7/10) evaluated
}

TEST_CASE("the derivation comes before the assembled inertia matrix", "[inertia]") {
  json j = json::parse(kTwoR);
  io::Node root(j, "");
  io::Report rep = inertia::solveInertia(inertia::readInertiaCase(root), withSteps()).report;
  REQUIRE(rep.sections.size() > 1);
  CHECK(rep.sections[0].title.find("Derivation") == 0);
}

TEST_CASE("inertia --plot draws the robot at q and refuses a robot without numbers", "[inertia]") {
  std::string svg = "/tmp/robosolve_inertia_plot.svg";
  std::remove(svg.c_str());
  json j = json::parse(kTwoR);
  io::Node root(j, "");
  inertia::InertiaOptions opt;
  opt.plot = svg;
  problems::Solution s = inertia::solveInertia(inertia::readInertiaCase(root), opt);
  REQUIRE(s.files.size() == 1);
  CHECK(s.files[0].path == svg);
  problems::writeFiles(s);
  CHECK(s.report.notes.back() == "plot written to " + svg);
  std::string doc = testing::slurp(svg);
  CHECK(doc.find("<svg") != std::string::npos);
  CHECK(doc.find("robot at q") != std::string::npos);
  json sym = json::parse(R"({"problem": "inertia", "robot": {"joints": [{"l": "l1", "m": 1}]}, "q": [0]})");
  io::Node r2(sym, "");
  CHECK_THROWS_WITH(inertia::solveInertia(inertia::readInertiaCase(r2), opt),
                    "robot: --plot: every length, offset and mass needs a value to draw the robot (missing: l1)");
}
