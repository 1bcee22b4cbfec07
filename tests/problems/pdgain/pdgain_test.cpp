// pdgain: the exam's Exercise 3 (June 2023) term by term against its printed solution, the symbolic g
// against finite differences of U (and the numeric dynamics), dg/dq against finite differences of g,
// prismatic positions in dg/dq (unbounded / limits), the gain check, the JSON contract and bad input.
#include <catch2/catch.hpp>

#include <cmath>
#include <regex>
#include <string>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "robosolve/io/format.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "robosolve/problems/pdgain/structure.hpp"
#include "support/run.hpp"

using namespace robosolve;
using core::ex;
using core::sym;
using nlohmann::json;

namespace {

const std::string kSeed = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex3-pdgain.json";

io::Report solveText(const std::string& text, const pdgain::PdgainOptions& opt = {}) {
  json j = json::parse(text);
  return pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(j, "")), opt).report;
}

io::Report solveFile(const std::string& path, const pdgain::PdgainOptions& opt = {}) {
  io::CaseFile f = io::loadCaseFile(path);
  return pdgain::solvePdgain(pdgain::readPdgainCase(io::casesOf(f).front()), opt).report;
}

const io::Item* findItem(const io::Report& r, const std::string& pointer, bool numeric) {
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (it.pointer == pointer && it.numeric == numeric) return &it;
  return nullptr;
}

const io::Item& item(const io::Report& r, const std::string& pointer, bool numeric = false) {
  const io::Item* it = findItem(r, pointer, numeric);
  INFO("item " << pointer << (numeric ? " (numeric)" : " (symbolic)"));
  REQUIRE(it != nullptr);
  return *it;
}

bool sameEx(const ex& a, const ex& b) { return (a - b).expand().is_zero(); }

std::string readError(const std::string& text) {
  try {
    json j = json::parse(text);
    pdgain::readPdgainCase(io::Node(j, ""));
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// A SymPy string from --json back to an expression.
ex fromSympy(const std::string& s) { return core::parseExpression(std::regex_replace(s, std::regex("\\*\\*"), "^"), ""); }

}  // namespace

TEST_CASE("the seed's potential is the exam's U1 + U2 + U3 exactly", "[pdgain][exam]") {
  io::Report r = solveFile(kSeed);
  const ex g0 = sym("g0"), m1 = sym("m1"), m2 = sym("m2"), m3 = sym("m3"), dc2 = sym("dc2"), l2 = sym("l2");
  const ex q1 = core::q(0), q2 = core::q(1);
  ex U = m1 * g0 * q1 + m2 * g0 * (q1 + dc2 * sin(q2)) + m3 * g0 * (q1 + l2 * sin(q2));
  CHECK(sameEx(item(r, "/U").value.exprs[0], U));
}

TEST_CASE("with l1 and dc1 the seed's potential differs from the exam's by a constant only", "[pdgain][exam]") {
  io::Report r = solveText(R"({"problem": "pdgain", "robot": {"gravity": [0, "-g0"], "joints": [
      {"type": "P", "offset": "pi/2", "l": "l1", "dc": "dc1", "m": "m1"},
      {"type": "R", "offset": "-pi/2", "l": "l2", "dc": "dc2", "m": "m2"}, {"type": "R", "m": "m3"}]}})");
  const ex g0 = sym("g0"), m1 = sym("m1"), m2 = sym("m2"), m3 = sym("m3"), dc2 = sym("dc2"), l2 = sym("l2");
  const ex q1 = core::q(0), q2 = core::q(1), q3 = core::q(2);
  ex exam = m1 * g0 * q1 + m2 * g0 * (q1 + dc2 * sin(q2)) + m3 * g0 * (q1 + l2 * sin(q2));
  ex d = (item(r, "/U").value.exprs[0] - exam).expand();
  CHECK(!d.is_zero());  // l1, dc1 add m g0 l1, m1 g0 dc1
  CHECK(!d.has(q1));
  CHECK(!d.has(q2));
  CHECK(!d.has(q3));
}

TEST_CASE("the seed's g(q), g(qd) and dg/dq are the exam's printed solution", "[pdgain][exam]") {
  io::Report r = solveFile(kSeed);
  const ex g0 = sym("g0"), m1 = sym("m1"), m2 = sym("m2"), m3 = sym("m3"), dc2 = sym("dc2"), l2 = sym("l2");
  const ex q2 = core::q(1), qd2 = core::qd(1);
  const auto& g = item(r, "/g").value;
  REQUIRE(g.exprs.size() == 3);
  CHECK(sameEx(g.exprs[0], g0 * (m1 + m2 + m3)));
  CHECK(sameEx(g.exprs[1], g0 * cos(q2) * (m2 * dc2 + m3 * l2)));
  CHECK(sameEx(g.exprs[2], 0));
  const auto& gqd = item(r, "/g_qd").value;
  REQUIRE(gqd.exprs.size() == 3);
  CHECK(sameEx(gqd.exprs[0], g0 * (m1 + m2 + m3)));
  CHECK(sameEx(gqd.exprs[1], g0 * cos(qd2) * (m2 * dc2 + m3 * l2)));
  CHECK(sameEx(gqd.exprs[2], 0));
  const auto& H = item(r, "/dg_dq").value;
  REQUIRE(H.rows == 3);
  REQUIRE(H.cols == 3);
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) {
      INFO("dg/dq(" << i + 1 << "," << j + 1 << ")");
      ex want = (i == 1 && j == 1) ? ex(-g0 * sin(q2) * (m2 * dc2 + m3 * l2)) : ex(0);
      CHECK(sameEx(H.exprs[i * 3 + j], want));
    }
}

TEST_CASE("the seed's alpha is g0 (m2 dc2 + m3 l2) exactly, with K_P,2 > alpha and K_P,1, K_P,3 > 0", "[pdgain][exam]") {
  io::Report r = solveFile(kSeed);
  const ex alpha = sym("g0") * (sym("m2") * sym("dc2") + sym("m3") * sym("l2"));
  CHECK(item(r, "/alpha_kind").value.texts[0] == "exact");
  CHECK(sameEx(item(r, "/alpha").value.exprs[0], alpha));
  CHECK(sameEx(item(r, "/kp_min").value.exprs[0], alpha));
  const auto& cond = item(r, "/kp_conditions").value;
  REQUIRE(cond.exprs.size() == 3);
  CHECK(sameEx(cond.exprs[0], 0));
  CHECK(sameEx(cond.exprs[1], alpha));
  CHECK(sameEx(cond.exprs[2], 0));
  // the maximiser: sin q2 = 1
  const auto& at = item(r, "/alpha_at").value;
  REQUIRE(at.exprs.size() == 3);
  CHECK(sameEx(at.exprs[1], GiNaC::Pi / 2));
  // no numbers for the masses: no numeric alpha
  CHECK(findItem(r, "/alpha", true) == nullptr);
}

TEST_CASE("with numbers the seed's numeric alpha equals g0 (m2 dc2 + m3 l2) to 1e-9", "[pdgain][exam][numeric]") {
  io::Report r = solveText(R"({"problem": "pdgain", "values": {"g0": 9.81, "m1": 5, "m2": 3.2, "m3": 1.7, "dc2": 0.35, "l2": 0.8},
      "robot": {"gravity": [0, "-g0"], "joints": [{"type": "P", "offset": "pi/2", "m": "m1"},
      {"type": "R", "offset": "-pi/2", "l": "l2", "dc": "dc2", "m": "m2"}, {"type": "R", "m": "m3"}]}})");
  const double alpha = 9.81 * (3.2 * 0.35 + 1.7 * 0.8);
  CHECK(item(r, "/alpha", true).value.numbers(0, 0) == Approx(alpha).epsilon(1e-9));
  CHECK(item(r, "/alpha_upper", true).value.numbers(0, 0) >= alpha * (1 - 1e-12));
  CHECK(item(r, "/alpha_upper", true).value.numbers(0, 0) == Approx(alpha).epsilon(1e-9));
  const auto& at = item(r, "/alpha_at", true).value.numbers;
  CHECK(std::fabs(std::sin(at(1))) == Approx(1.0).epsilon(1e-12));
  const auto& cond = item(r, "/kp_conditions", true).value.numbers;
  CHECK(cond(0) == 0.0);
  CHECK(cond(1) == Approx(alpha).epsilon(1e-9));
  CHECK(cond(2) == 0.0);
}

TEST_CASE("the symbolic g equals finite differences of U, the numeric dynamics' g, and dg/dq those of g", "[pdgain]") {
  // An RPR arm with offsets, lateral CoM offsets and a payload, every parameter a number; q given.
  const std::string text = R"({"problem": "pdgain", "q": [0.7, 0.45, -1.1],
      "robot": {"gravity": [0.8, -9.7], "payload": {"m": 0.6},
        "joints": [{"type": "R", "l": 0.9, "dc": 0.4, "dcy": 0.05, "m": 6, "offset": 0.2},
                   {"type": "P", "dc": -0.1, "m": 2.5, "offset": "pi/2"},
                   {"type": "R", "l": 0.5, "dc": 0.2, "dcy": -0.04, "m": 1.5}]}})";
  io::Report r = solveText(text);
  const auto qs = core::qSymbols(3);
  const ex U = item(r, "/U").value.exprs[0];
  const std::vector<ex> g = item(r, "/g").value.exprs;
  const std::vector<double> q0 = {0.7, 0.45, -1.1};
  auto at = [&](const ex& e, const std::vector<double>& q) {
    GiNaC::exmap m;
    for (int i = 0; i < 3; ++i) m[qs[i]] = q[i];
    double x = 0;
    REQUIRE(core::toDouble(e.subs(m), x));
    return x;
  };
  const double h = 1e-5;
  Eigen::VectorXd gNum = item(r, "/g", true).value.numbers.col(0);
  Eigen::MatrixXd HNum = item(r, "/dg_dq", true).value.numbers;
  for (int j = 0; j < 3; ++j) {
    auto qp = q0, qm = q0;
    qp[j] += h;
    qm[j] -= h;
    const double dU = (at(U, qp) - at(U, qm)) / (2 * h);
    INFO("joint " << j + 1);
    CHECK(at(g[j], q0) == Approx(dU).epsilon(1e-8).margin(1e-8));
    CHECK(gNum(j) == Approx(dU).epsilon(1e-8).margin(1e-8));
    for (int i = 0; i < 3; ++i) CHECK(HNum(i, j) == Approx((at(g[i], qp) - at(g[i], qm)) / (2 * h)).epsilon(1e-7).margin(1e-7));
  }
  // The numeric dynamics (a separate implementation of the same convention) gives the same g.
  json j = json::parse(text);
  auto c = pdgain::readPdgainCase(io::Node(j, ""));
  auto nr = io::numericRobot(c.robot, c.common.values);
  REQUIRE(nr);
  model::NumericWorkspace ws(*nr);
  Eigen::VectorXd gd(3);
  model::gravityVector(*nr, Eigen::Vector3d(0.7, 0.45, -1.1), ws, gd);
  for (int i = 0; i < 3; ++i) CHECK(gd(i) == Approx(gNum(i)).epsilon(1e-12).margin(1e-12));
}

TEST_CASE("an RP arm has no global alpha: alpha, kp_min and its kp_conditions are unbounded", "[pdgain][prismatic]") {
  io::Report r = solveText(R"({"problem": "pdgain", "robot": {"gravity": [0, "-g0"], "joints": [
      {"type": "R", "dc": "dc1", "m": "m1"}, {"type": "P", "dc": "dc2", "m": "m2"}]}, "values": {"g0": 9.81}})");
  json j = io::toJson(r);
  CHECK(j["symbolic"]["alpha_kind"] == "unbounded");
  CHECK(j["symbolic"]["alpha"] == "unbounded");
  CHECK(j["symbolic"]["kp_min"] == "unbounded");
  CHECK(j["symbolic"]["kp_conditions"] == json({"unbounded", "unbounded"}));
  CHECK(j["numeric"]["alpha"] == "unbounded");
  CHECK(j["numeric"]["kp_min"] == "unbounded");
  CHECK(j["numeric"]["kp_conditions"] == json({"unbounded", "unbounded"}));
  bool mentioned = false;
  for (const auto& n : j["notes"]) mentioned = mentioned || n.get<std::string>().find("q2") != std::string::npos;
  CHECK(mentioned);
}

TEST_CASE("a prismatic joint after the angles leaves the other joints' conditions at 0 and bounds the rest", "[pdgain][prismatic]") {
  // PRP: q1 vertical slide (out of dg/dq), q2 angle, q3 slide along link 2 (in dg/dq): unbounded for 2 and 3.
  io::Report r = solveText(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [
      {"type": "P", "offset": "pi/2", "m": 3}, {"type": "R", "offset": "-pi/2", "dc": 0.2, "m": 2},
      {"type": "P", "dc": 0.1, "m": 1}]}})");
  json j = io::toJson(r);
  CHECK(j["symbolic"]["alpha_kind"] == "unbounded");
  CHECK(j["symbolic"]["kp_conditions"] == json({"0", "unbounded", "unbounded"}));
}

TEST_CASE("RP limits give a bound and the true maximum over the box, never below a brute-force grid", "[pdgain][prismatic]") {
  pdgain::PdgainOptions steps;
  steps.steps = true;  // a robot in numbers: the exact closed form is in the derivation, the number in the results
  io::Report r = solveText(R"({"problem": "pdgain", "limits": {"q2": [0.2, 1.2]},
      "robot": {"gravity": [0, -9.81], "joints": [{"type": "R", "dc": 0.3, "m": 8}, {"type": "P", "dc": -0.25, "m": 4}]}})",
                           steps);
  CHECK(item(r, "/alpha_kind").value.texts[0] == "bound");
  const double alpha = item(r, "/alpha", true).value.numbers(0, 0);
  double bound = 0;
  REQUIRE(core::toDouble(item(r, "/steps/alpha/exact").value.exprs[0], bound));
  // dg/dq = [[-(m1 dc1 + m2 (dc2 + q2)) g0 s1, m2 g0 c1], [m2 g0 c1, 0]] written out here.
  auto norm = [](double q1, double q2) {
    const double g0 = 9.81, a = -(8 * 0.3 + 4 * (-0.25 + q2)) * g0 * std::sin(q1), b = 4 * g0 * std::cos(q1);
    return std::fabs(0.5 * a) + std::hypot(0.5 * a, b);
  };
  double grid = 0;
  for (int i = 0; i <= 2000; ++i)
    for (int k = 0; k <= 100; ++k) grid = std::max(grid, norm(-M_PI + 2 * M_PI * i / 2000, 0.2 + 1.0 * k / 100));
  CHECK(alpha >= grid * (1 - 1e-12));
  CHECK(alpha == Approx(grid).epsilon(1e-5));
  CHECK(bound >= alpha);
  const auto& at = item(r, "/alpha_at", true).value.numbers;
  CHECK(at(1) >= 0.2);
  CHECK(at(1) <= 1.2);
  CHECK(norm(at(0), at(1)) == Approx(alpha).epsilon(1e-12));
}

TEST_CASE("a 2R arm's exact symbolic alpha is the 2 x 2 closed form and matches the search", "[pdgain][numeric]") {
  io::Report r = solveFile(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/pdgain/2r-vertical.json");
  CHECK(item(r, "/alpha_kind").value.texts[0] == "exact");
  const double g0 = 9.81, A1 = g0 * (10 * 0.5 + 6 * 1.0), A2 = g0 * 6 * 0.4;
  const double exact = 0.5 * (A1 + 2 * A2 + std::sqrt(A1 * A1 + 4 * A2 * A2));
  double sym = 0;
  core::Values v = core::resolveValues({{"l1", 1}, {"l2", ex(4) / 5}, {"dc1", ex(1) / 2}, {"dc2", ex(2) / 5}, {"m1", 10},
                                        {"m2", 6}, {"g0", ex(981) / 100}},
                                       "values");
  REQUIRE(core::toDouble(v.subs(item(r, "/alpha").value.exprs[0]), sym));
  CHECK(sym == Approx(exact).epsilon(1e-12));
  CHECK(item(r, "/alpha", true).value.numbers(0, 0) == Approx(exact).epsilon(1e-9));
  CHECK(item(r, "/checks/kp").value.texts[0] == "holds");
}

TEST_CASE("gains below alpha fail the check and say which joint", "[pdgain]") {
  io::Report r = solveText(R"({"problem": "pdgain", "kp": [500, 20], "kd": [10, 0],
      "robot": {"gravity": [0, -9.81], "joints": [{"type": "R", "l": 1, "dc": 0.5, "m": 10}, {"type": "R", "dc": 0.4, "m": 6}]}})");
  const auto& check = item(r, "/checks/kp");
  CHECK(check.value.texts[0] == "fails");
  CHECK_THAT(io::withNumbers(check.note, -1), Catch::Contains("K_P,2 = 20"));
  CHECK(item(r, "/checks/kd").value.texts[0] == "fails");
}

TEST_CASE("absolute coordinates make C diagonal: alpha is the largest R_i, exactly", "[pdgain][numeric]") {
  io::Report r = solveFile(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/pdgain/3r-absolute-payload.json");
  CHECK(item(r, "/alpha_kind").value.texts[0] == "exact");
  // R_1 = g0 |(m1 dc1 + (m2 + m3 + mp) l1, m1 dcy1)| is the largest of the three link terms.
  const double g0 = 9.81, R1 = g0 * std::hypot(12 * 0.45 + (7 + 3 + 1.5) * 0.9, 12 * 0.05);
  double sym = 0;
  REQUIRE(core::toDouble(core::resolveValues({{"g0", ex(981) / 100}}, "values").subs(item(r, "/alpha").value.exprs[0]), sym));
  CHECK(sym == Approx(R1).epsilon(1e-12));
  CHECK(item(r, "/alpha", true).value.numbers(0, 0) == Approx(R1).epsilon(1e-9));
}

TEST_CASE("definiteSign decides signs assuming nonnegative symbols, or with their values", "[pdgain]") {
  const ex a = sym("a"), b = sym("b");
  CHECK(pdgain::definiteSign(a * b + 2 * a) == 1);
  CHECK(pdgain::definiteSign(-a - b) == -1);
  CHECK(pdgain::definiteSign(a - b) == 0);
  core::Values v = core::resolveValues({{"b", ex(-1) / 4}}, "values");
  CHECK(pdgain::definiteSign(a - b, &v) == 1);
  CHECK(pdgain::definiteSign(a * (GiNaC::sqrt(ex(5)) - 2)) == 1);
  CHECK(sameEx(pdgain::sqrtNonneg(pow(a, 2) * pow(b, 2) * (a + b)), a * b * sqrt(a + b)));
}

// ------------------------------------------------------------------------------------------ bad input
TEST_CASE("a pdgain case without gravity is refused naming robot.gravity", "[pdgain][errors]") {
  std::string e = readError(R"({"problem": "pdgain", "robot": {"joints": [{"m": 1, "l": 1}]}})");
  CHECK_THAT(e, Catch::StartsWith("robot.gravity: missing field"));
  CHECK_THAT(e, Catch::Contains("gravity"));
}

TEST_CASE("a pdgain case with a missing mass is refused naming the joint", "[pdgain][errors]") {
  std::string e = readError(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1}, {"l": 1}]}})");
  CHECK_THAT(e, Catch::StartsWith("robot.joints[1].m: missing mass"));
}

TEST_CASE("pdgain refuses unknown fields, wrong sizes, revolute limits and empty limits", "[pdgain][errors]") {
  const std::string robot = R"("robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1}, {"type": "P", "m": 1}]})";
  CHECK_THAT(readError(R"({"problem": "pdgain", "kpp": [1, 2], )" + robot + "}"), Catch::StartsWith("kpp: unknown field"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "qd": [1, 2, 3], )" + robot + "}"),
             Catch::StartsWith("qd: expected 2 entries (one per joint), got 3"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "kp": [1], )" + robot + "}"), Catch::StartsWith("kp: expected 2 entries"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "limits": {"q1": [0, 1]}, )" + robot + "}"),
             Catch::StartsWith("limits.q1: joint 1 is revolute"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "limits": {"q2": [1, 0.5]}, )" + robot + "}"),
             Catch::StartsWith("limits.q2: expected lo < hi"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "limits": {"x2": [0, 1]}, )" + robot + "}"),
             Catch::StartsWith("limits.x2: expected a joint variable name"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "limits": {"q3": [0, 1]}, )" + robot + "}"),
             Catch::StartsWith("limits.q3: the robot has 2 joints"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "limits": {"q2": [0]}, )" + robot + "}"), Catch::StartsWith("limits.q2: expected [lo, hi]"));
  CHECK_THAT(readError(R"({"problem": "pdgain", "duration": -1, )" + robot + "}"),
             Catch::StartsWith("duration: expected a positive duration"));
}

TEST_CASE("a simulation without gains or with symbolic parameters is refused naming the field", "[pdgain][errors]") {
  pdgain::PdgainOptions sim;
  sim.simulate = true;
  auto err = [&](const std::string& text) {
    try {
      solveText(text, sim);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  const std::string robot = R"("robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1, "dc": 0.5}]})";
  CHECK_THAT(err(R"({"problem": "pdgain", "qd": [0], "q0": [1], "kd": 1, )" + robot + "}"),
             Catch::StartsWith("kp: missing field: --simulate needs the gains kp and kd"));
  CHECK_THAT(err(R"({"problem": "pdgain", "kp": 50, "kd": 5, "q0": [1], )" + robot + "}"),
             Catch::StartsWith("qd: missing field"));
  CHECK_THAT(err(R"({"problem": "pdgain", "kp": 50, "kd": 5, "qd": [0], "q0": [1],
                     "robot": {"gravity": [0, "-g0"], "joints": [{"m": "m1", "l": 1, "dc": 0.5}]}})"),
             Catch::StartsWith("values: --simulate needs a value for every parameter (missing: g0, m1)"));
}

// ------------------------------------------------------------------------------------------------ CLI
TEST_CASE("robosolve pdgain --json has the contract's keys for the seed", "[pdgain][cli]") {
  auto r = testing::runRobosolve("pdgain --json " + kSeed);
  REQUIRE(r.status == 0);
  json j = json::parse(r.out);
  CHECK(j["problem"] == "pdgain");
  for (const char* k : {"U", "g", "g_qd", "dg_dq", "alpha", "alpha_at", "alpha_kind", "kp_min", "kp_conditions"}) {
    INFO(k);
    CHECK(j["symbolic"].contains(k));
  }
  CHECK(j["symbolic"]["alpha_kind"] == "exact");
  CHECK(sameEx(fromSympy(j["symbolic"]["alpha"]), sym("g0") * (sym("m2") * sym("dc2") + sym("m3") * sym("l2"))));
  CHECK(sameEx(fromSympy(j["symbolic"]["dg_dq"][1][1]),
               -sym("g0") * sin(sym("q2")) * (sym("m2") * sym("dc2") + sym("m3") * sym("l2"))));
  CHECK(j["symbolic"]["kp_conditions"][0] == "0");
  CHECK(j["symbolic"]["kp_conditions"][2] == "0");
}

TEST_CASE("robosolve pdgain --simulate writes the CSV and the SVG plot", "[pdgain][cli]") {
  const std::string svg = "/tmp/robosolve_pdgain_test_" + std::to_string(::getpid()) + ".svg";
  const std::string csv = "/tmp/robosolve_pdgain_test_" + std::to_string(::getpid()) + ".csv";
  auto r = testing::runRobosolve("pdgain --json --simulate --plot " + svg + " --csv " + csv + " " +
                                 std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/pdgain/2r-vertical.json");
  REQUIRE(r.status == 0);
  json j = json::parse(r.out);
  CHECK(j["numeric"]["simulation"]["final_error"].get<double>() < 1e-6);
  std::string s = testing::slurp(svg), c = testing::slurp(csv);
  CHECK_THAT(s, Catch::Contains("<svg"));
  CHECK_THAT(s, Catch::Contains("<polyline"));
  CHECK_THAT(s, Catch::Contains("qd2"));
  CHECK_THAT(c, Catch::StartsWith("t,q1,q2,dq1,dq2\n0,-1.2"));
  std::remove(svg.c_str());
  std::remove(csv.c_str());
}

TEST_CASE("robosolve pdgain --latex and text print the seed, and bad cases exit 1 naming the path", "[pdgain][cli]") {
  auto t = testing::runRobosolve("pdgain " + kSeed);
  REQUIRE(t.status == 0);
  CHECK_THAT(t.out, Catch::Contains("K_P,2 > alpha"));
  CHECK(testing::runRobosolve("pdgain --latex " + kSeed).status == 0);
  std::string path = testing::tempCase("pdgain_nograv", R"({"problem": "pdgain", "robot": {"joints": [{"m": 1}]}})");
  auto b = testing::runRobosolve("pdgain " + path);
  CHECK(b.status == 1);
  CHECK_THAT(b.err, Catch::StartsWith(path + ": robot.gravity: missing field"));
}

// ------------------------------------------------------------------- review: odd and huge input
TEST_CASE("negative masses and inertias are refused naming the joint, the payload too", "[pdgain][errors]") {
  CHECK(readError(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1}, {"m": -5, "l": 1}]}})") ==
        "robot.joints[1].m: expected a nonnegative finite mass, got -5");
  CHECK(readError(R"({"problem": "pdgain", "values": {"m2": -2}, "robot": {"gravity": [0, -9.81],
                      "joints": [{"m": 1, "l": 1}, {"m": "m2", "l": 1}]}})") ==
        "robot.joints[1].m: expected a nonnegative finite mass, got -2");
  CHECK(readError(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1, "I": -1}]}})") ==
        "robot.joints[0].I: expected a nonnegative finite inertia, got -1");
  CHECK(readError(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1}],
                      "payload": {"m": -1}}})") == "robot.payload.m: expected a nonnegative finite mass, got -1");
  CHECK(readError(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": "m1", "l": 1}]}})").empty());
}

TEST_CASE("odd limits keys get one-line errors naming them: a huge joint number, a newline", "[pdgain][errors]") {
  const std::string robot = R"("robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1}, {"type": "P", "m": 1}]})";
  CHECK(readError(R"({"problem": "pdgain", "limits": {"q99999999999999999999": [0, 1]}, )" + robot + "}") ==
        "limits.q99999999999999999999: the robot has 2 joints");
  CHECK(readError(R"({"problem": "pdgain", "limits": {"q\n2": [0, 1]}, )" + robot + "}") ==
        "limits[\"q\\n2\"]: expected a joint variable name q1..q2");
  CHECK(readError(R"({"problem": "pdgain", "limits": {"q2": [0, "1e400"]}, )" + robot + "}") ==
        "limits.q2[1]: '1e400': it is too large for floating point (about 1e400)");
}

TEST_CASE("gains, qd and q0 that are not finite numbers are refused naming the entry", "[pdgain][errors]") {
  const std::string robot = R"("robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1}, {"m": 1, "l": 1}]})";
  CHECK(readError(R"({"problem": "pdgain", "kp": ["1e400", 1], )" + robot + "}") ==
        "kp[0]: '1e400': it is too large for floating point (about 1e400)");
  CHECK_THAT(readError(R"({"problem": "pdgain", "kd": "1e999", )" + robot + "}"), Catch::StartsWith("kd: "));  // refused as it is read, or here
  CHECK(readError(R"x({"problem": "pdgain", "qd": [0, "exp(10000)"], )x" + robot + "}") ==
        R"x(qd[1]: 'exp(10000)': it is too large for floating point (about 1e4342))x");
  CHECK(readError(R"({"problem": "pdgain", "kp": ["k", 1], )" + robot + "}").empty());  // symbolic: undecided, no error
}

TEST_CASE("numbers too large for floating point stop the numeric alpha with an error, not a broken note", "[pdgain][errors]") {
  auto err = [](const std::string& text) {
    try {
      solveText(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  CHECK(err(R"({"problem": "pdgain", "robot": {"gravity": [0, -1e308], "joints": [{"m": 10, "l": 1, "dc": 0.5}]}})") ==
        "robot: the coefficients of dg/dq are not finite real numbers with the case's values (too large or too small for "
        "floating point, "
        "or not real)");
  CHECK_THAT(err(R"({"problem": "pdgain", "limits": {"q2": [0, 1e308]}, "robot": {"gravity": [0, -9.81],
                     "joints": [{"m": 1, "l": 0, "dc": 0.3}, {"type": "P", "m": 1}]}})"),
             Catch::StartsWith("limits: the numeric search for alpha fails with these numbers"));
}

TEST_CASE("kp_min is stated as sufficient, naming the joints that need only K_P,i > 0", "[pdgain][exam]") {
  io::Report r = solveFile(kSeed);
  CHECK(item(r, "/kp_min").note ==
        "sufficient: K_P,min > kp_min (K_P,min the smallest diagonal element of K_P); by the per-joint conditions "
        "below, joints 1, 3 need only K_P,i > 0");
}

TEST_CASE("a simulation that needs too many steps stops with an error naming duration, quickly", "[pdgain][errors][simulate]") {
  pdgain::PdgainOptions sim;
  sim.simulate = true;
  std::string e;
  try {
    solveText(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1, "dc": 0.5, "I": 0.1}]},
                  "qd": [0.5], "q0": [0], "kp": 50, "kd": 5, "duration": 1e9})",
              sim);
  } catch (const InputError& err) {
    e = err.what();
  }
  CHECK_THAT(e, Catch::StartsWith("duration: the simulation is too long: 1e+09 s at these gains needs at least"));
  CHECK_THAT(e, Catch::Contains("above the limit of 4000000"));
}

TEST_CASE("a simulation that blows up numerically is an error, not nan results", "[pdgain][simulate]") {
  pdgain::PdgainOptions sim;
  sim.simulate = true;
  CHECK_THROWS_WITH(solveText(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1, "dc": 0.5, "I": 0.1}]},
                                  "qd": [1e308], "q0": [0], "kp": 50, "kd": 5})",
                              sim),
                    Catch::StartsWith("simulation: the state is not finite at t = "));
}

TEST_CASE("a 16R arm (the largest pdgain solves) gets the exact alpha = lambda_max(C) of the hand-derived C",
          "[pdgain][numeric]") {
  const int n = 16;
  json j = {{"problem", "pdgain"}, {"robot", {{"gravity", {0, -9.81}}, {"joints", json::array()}}}};
  for (int i = 0; i < n; ++i) j["robot"]["joints"].push_back({{"l", 1}, {"dc", 0.5}, {"m", 1}});
  io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(j, "")), {}).report;
  // DH chain: theta_t = q1 + ... + qt with R_t = g0 (dc + (n - t) l) m, C = sum_t R_t a_t a_t^T.
  Eigen::MatrixXd C = Eigen::MatrixXd::Zero(n, n);
  for (int t = 1; t <= n; ++t) C.topLeftCorner(t, t).array() += 9.81 * (0.5 + (n - t));
  const double lam = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C).eigenvalues().maxCoeff();
  const io::Item& a = item(r, "/alpha", true);
  CHECK(a.value.numbers(0, 0) == Approx(lam).epsilon(1e-12));
  CHECK_THAT(a.note, Catch::Contains("lambda_max(C)"));
  CHECK(item(r, "/kp_min", true).value.numbers(0, 0) == Approx(lam).epsilon(1e-12));
}

TEST_CASE("with limits a prismatic position in dg/dq is still said to have no global bound", "[pdgain][prismatic]") {
  io::Report r = solveFile(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/pdgain/rp-limits.json");
  CHECK(item(r, "/alpha_kind").value.texts[0] == "bound");
  CHECK_THAT(item(r, "/alpha").note, Catch::StartsWith("dg/dq depends on the prismatic position q2: no global bound exists"));
  CHECK_THAT(item(r, "/alpha").note, Catch::Contains("bound valid within the limits"));
}

TEST_CASE("symbolic limits bound |q_p| by max(|lo|, |hi|) with no sign assumed for an end: d for [-d, d], Max(abs(a), abs(b)) for [a, b]", "[pdgain][prismatic]") {
  const std::string robot = R"(, "robot": {"gravity": [0, "-g0"], "joints": [{"type": "R", "dc": "dc1", "m": "m1"},
      {"type": "P", "dc": "-e2", "m": "m2"}]}})";
  auto alphaOf = [&](const std::string& limits) {
    return io::toJson(solveText(R"({"problem": "pdgain", "limits": {"q2": )" + limits + "}" + robot))["symbolic"]["alpha"].get<std::string>();
  };
  const GiNaC::lst params{core::sym("g0") == ex(981) / 100, core::sym("dc1") == ex(3) / 10, core::sym("m1") == 8,
                          core::sym("m2") == 4, core::sym("e2") == ex(1) / 4};
  // the bound written with symbols, at numbers, equals the bound computed from numeric limits
  auto at = [&](const std::string& alpha, const GiNaC::lst& ends) {
    double x = 0;
    REQUIRE(core::toDouble(core::parseExpression(alpha, "alpha").subs(params).subs(ends), x));
    return x;
  };
  auto numeric = [&](const std::string& limits) { return at(alphaOf(limits), GiNaC::lst{}); };
  const std::string symmetric = alphaOf(R"(["-d", "d"])"), general = alphaOf(R"(["a", "b"])");
  CHECK(symmetric.find("Max") == std::string::npos);
  CHECK(symmetric.find("abs") == std::string::npos);
  CHECK(general.find("Max(abs(a), abs(b))") != std::string::npos);
  CHECK(at(symmetric, {core::sym("d") == ex(6) / 5}) == Approx(numeric("[-1.2, 1.2]")).epsilon(1e-12));
  // a negative lower end larger in magnitude than the upper one: the bound follows it (|q2| reaches 1.5)
  CHECK(at(general, {core::sym("a") == ex(-3) / 2, core::sym("b") == ex(6) / 5}) == Approx(numeric("[-1.5, 1.2]")).epsilon(1e-12));
  CHECK(at(general, {core::sym("a") == ex(-1) / 5, core::sym("b") == ex(6) / 5}) == Approx(numeric("[-0.2, 1.2]")).epsilon(1e-12));
  CHECK(numeric("[-1.5, 1.2]") > numeric("[-0.2, 1.2]"));
  // one end zero: the other, with no abs (lo <= hi decides its sign)
  CHECK(alphaOf(R"([0, "L"])").find("abs") == std::string::npos);
}
