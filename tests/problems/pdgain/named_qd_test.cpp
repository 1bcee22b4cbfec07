// pdgain: "qd" given as the names qd1..qdn with their numbers in "values". The numbers (g(qd), alpha,
// kp_min, the simulation) must be those of the same case with numeric qd, g(qd) must agree with the
// numeric dynamics' g at qd, and the symbolic g(qd) must be g(q) with q -> qd1..qdn. Every other use of a
// joint-variable name stays refused.
#include <catch2/catch.hpp>

#include <cmath>
#include <string>

#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"

using namespace robosolve;
using core::ex;
using nlohmann::json;

namespace {

// The 2R arm of cases/pdgain/2r-vertical.json, with the desired configuration left to the caller.
const std::string k2R = R"("robot": {"joints": [
      {"type": "R", "l": "l1", "dc": "dc1", "m": "m1", "I": "I1"},
      {"type": "R", "l": "l2", "dc": "dc2", "m": "m2", "I": "I2"}], "gravity": [0, "-g0"]},
    "kp": [250, 200], "kd": [60, 40], "q0": [-1.2, 0.8], "duration": 2)";
const std::string k2RValues = R"("l1": 1, "l2": 0.8, "dc1": 0.5, "dc2": 0.4, "m1": 10, "m2": 6, "I1": 0.8, "I2": 0.4, "g0": 9.81)";

// The RP arm of cases/pdgain/rp-limits.json: g depends on the prismatic position q2 (so g(qd) on qd2).
const std::string kRP = R"("robot": {"joints": [
      {"type": "R", "l": 0, "dc": "dc1", "m": "m1", "I": "I1"},
      {"type": "P", "dc": "dc2", "m": "m2", "I": "I2"}], "gravity": [0, "-g0"]},
    "limits": {"q2": [0.2, 1.2]}, "kp": [150, 150], "kd": [40, 40], "q0": [0, 0.4], "duration": 2)";
const std::string kRPValues = R"("dc1": 0.3, "dc2": -0.25, "m1": 8, "m2": 4, "I1": 0.5, "I2": 0.2, "g0": 9.81)";

std::string caseText(const std::string& robot, const std::string& values, const std::string& qd) {
  return R"({"problem": "pdgain", )" + robot + R"(, "values": {)" + values + R"(}, "qd": )" + qd + "}";
}

pdgain::PdgainCase readText(const std::string& text) {
  json j = json::parse(text);
  return pdgain::readPdgainCase(io::Node(j, ""));
}

io::Report solveText(const std::string& text, bool simulate = false) {
  pdgain::PdgainOptions opt;
  opt.simulate = simulate;
  return pdgain::solvePdgain(readText(text), opt).report;
}

const io::Item& item(const io::Report& r, const std::string& pointer, bool numeric) {
  const io::Item* found = nullptr;
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (it.pointer == pointer && it.numeric == numeric) found = &it;
  INFO("item " << pointer << (numeric ? " (numeric)" : " (symbolic)"));
  REQUIRE(found != nullptr);
  return *found;
}

std::string readError(const std::string& text) {
  try {
    readText(text);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

/// g(qd) of the numeric dynamics (model/numeric_dynamics), independent of the symbolic U.
Eigen::VectorXd numericGravity(const std::string& text, const Eigen::VectorXd& qd) {
  const pdgain::PdgainCase c = readText(text);
  auto nr = io::numericRobot(c.robot, c.common.values);
  REQUIRE(nr.has_value());
  model::NumericWorkspace ws(*nr);
  Eigen::VectorXd g;
  model::gravityVector(*nr, qd, ws, g);
  return g;
}

/// The numeric results of a named-qd case equal those of the numeric-qd case, and g(qd) is the dynamics'.
void checkSameNumbers(const std::string& numeric, const std::string& named, const Eigen::VectorXd& qd) {
  const io::Report a = solveText(numeric, true), b = solveText(named, true);
  const Eigen::MatrixXd ga = item(a, "/g_qd", true).value.numbers, gb = item(b, "/g_qd", true).value.numbers;
  CHECK((ga - gb).norm() <= 1e-12 * (1 + ga.norm()));
  const Eigen::VectorXd gDyn = numericGravity(named, qd);
  CHECK((Eigen::Map<const Eigen::VectorXd>(gb.data(), gb.size()) - gDyn).norm() <= 1e-9 * (1 + gDyn.norm()));
  for (const char* key : {"/alpha", "/kp_min", "/alpha_upper", "/simulation/final_error", "/simulation/max_error"}) {
    INFO(key);
    CHECK(item(a, key, true).value.numbers(0) == Approx(item(b, key, true).value.numbers(0)).epsilon(1e-12));
  }
  CHECK(item(a, "/kp_conditions", true).value.numbers.isApprox(item(b, "/kp_conditions", true).value.numbers, 1e-12));
  CHECK(item(a, "/checks/kp", false).value.texts == item(b, "/checks/kp", false).value.texts);
  CHECK((item(a, "/alpha", false).value.exprs[0] - item(b, "/alpha", false).value.exprs[0]).expand().is_zero());
}

/// The symbolic g(qd) is g(q) with q_i -> qd_i, in qd1..qdn (no q_i), and gives the numeric g(qd) at the values.
void checkSymbolicInNames(const std::string& named, int n) {
  const io::Report r = solveText(named);
  const pdgain::PdgainCase c = readText(named);
  const auto& gqd = item(r, "/g_qd", false).value.exprs;
  const auto& gq = item(r, "/g", false).value.exprs;
  const Eigen::MatrixXd num = item(r, "/g_qd", true).value.numbers;
  REQUIRE(static_cast<int>(gqd.size()) == n);
  GiNaC::exmap qToQd;
  for (int i = 0; i < n; ++i) qToQd[core::q(i)] = core::qd(i);
  bool anyQd = false;
  for (int i = 0; i < n; ++i) {
    INFO("g_" << i + 1 << "(qd) = " << gqd[i]);
    for (int j = 0; j < n; ++j) CHECK(!gqd[i].has(core::q(j)));
    for (int j = 0; j < n; ++j) anyQd = anyQd || gqd[i].has(core::qd(j));
    CHECK((gqd[i] - gq[i].subs(qToQd)).expand().is_zero());
    double x;
    REQUIRE(core::toDouble(GiNaC::evalf(c.common.values.subs(gqd[i])), x));
    CHECK(x == Approx(num(i)).epsilon(1e-12));
  }
  CHECK(anyQd);
}

}  // namespace

TEST_CASE("qd given as the names qd1, qd2 with values gives the numeric case's g(qd), alpha and kp_min",
          "[pdgain][named-qd]") {
  Eigen::VectorXd qd(2);
  qd << M_PI / 4, -M_PI / 6;
  const std::string numeric = caseText(k2R, k2RValues, R"(["pi/4", "-pi/6"])");
  const std::string named = caseText(k2R, k2RValues + R"(, "qd1": "pi/4", "qd2": "-pi/6")", R"(["qd1", "qd2"])");
  checkSameNumbers(numeric, named, qd);
  // one entry by name, the other a number: the same numbers again
  checkSameNumbers(numeric, caseText(k2R, k2RValues + R"(, "qd1": "pi/4")", R"(["qd1", "-pi/6"])"), qd);
}

TEST_CASE("a prismatic joint's qd given by name gives the numeric case's numbers", "[pdgain][named-qd]") {
  Eigen::VectorXd qd(2);
  qd << M_PI / 3, 0.8;
  checkSameNumbers(caseText(kRP, kRPValues, R"(["pi/3", 0.8])"),
                   caseText(kRP, kRPValues + R"(, "qd1": "pi/3", "qd2": 0.8)", R"(["qd1", "qd2"])"), qd);
}

TEST_CASE("the symbolic g(qd) of named desired values is g(q) in qd1, qd2", "[pdgain][named-qd]") {
  checkSymbolicInNames(caseText(k2R, k2RValues + R"(, "qd1": "pi/4", "qd2": "-pi/6")", R"(["qd1", "qd2"])"), 2);
  checkSymbolicInNames(caseText(kRP, kRPValues + R"(, "qd1": "pi/3", "qd2": 0.8)", R"(["qd1", "qd2"])"), 2);
}

TEST_CASE("named desired values without numbers stay symbolic and have no numeric g(qd)", "[pdgain][named-qd]") {
  const io::Report r = solveText(caseText(k2R, k2RValues, R"(["qd1", "qd2"])"));
  const auto& gqd = item(r, "/g_qd", false).value.exprs;
  CHECK(gqd[1].has(core::qd(0)));
  CHECK(gqd[1].has(core::qd(1)));
  for (const auto& s : r.sections)
    for (const auto& it : s.items) CHECK(!(it.pointer == "/g_qd" && it.numeric));
}

TEST_CASE("joint-variable names stay refused everywhere but as qd entries and their values", "[pdgain][named-qd]") {
  const std::string qd12 = R"(["qd1", "qd2"])";
  // a value for qd1 without qd naming it
  CHECK(readError(caseText(k2R, k2RValues + R"(, "qd1": 0.5)", "[0.5, 0.2]")) ==
        "values.qd1: qd1 is a joint variable: give it in \"q\" (or \"qdot\", \"qd\")");
  CHECK(readError(R"({"problem": "pdgain", )" + k2R + R"(, "values": {"qd1": 0.5}})") ==
        "values.qd1: qd1 is a joint variable: give it in \"q\" (or \"qdot\", \"qd\")");
  // qd names one entry only: the other name is still no parameter
  CHECK(readError(caseText(k2R, k2RValues + R"(, "qd1": 0.5, "qd2": 0.1)", R"(["qd1", 0.1])")) ==
        "values.qd2: qd2 is a joint variable: give it in \"q\" (or \"qdot\", \"qd\")");
  // q1, dq1, th1 are never values, even with named qd
  for (const char* name : {"q1", "dq1", "th1"})
    CHECK(readError(caseText(k2R, k2RValues + R"(, ")" + name + R"(": 0.5)", qd12)) ==
          std::string("values.") + name + ": " + name + " is a joint variable: give it in \"q\" (or \"qdot\", \"qd\")");
  // a value or a robot parameter in terms of qd1 is refused
  CHECK(readError(caseText(k2R, k2RValues + R"(, "qd1": 0.5, "a": "qd1")", qd12)) ==
        "values.a: qd1 is a joint variable, not a parameter");
  CHECK(readError(R"({"problem": "pdgain", "robot": {"joints": [{"type": "R", "l": "qd1", "m": 1}], "gravity": [0, -9.81]},
                      "values": {"qd1": 0.5}, "qd": ["qd1"]})") == "robot.joints[0].l: qd1 is a joint variable, not a parameter");
  // an entry of qd is its own name qd<i>, a number or an expression in parameters
  CHECK(readError(caseText(k2R, k2RValues, R"(["qd2", "qd1"])")) ==
        "qd[0]: qd2 is a joint variable: entry 0 of qd is a number, an expression in parameters or the name qd1 "
        "(its number in \"values\")");
  CHECK(readError(caseText(k2R, k2RValues, R"(["q1", 0])")) ==
        "qd[0]: q1 is a joint variable: entry 0 of qd is a number, an expression in parameters or the name qd1 "
        "(its number in \"values\")");
  CHECK(readError(caseText(k2R, k2RValues + R"(, "qd2": 0.5)", R"([0, "2*qd2"])")) ==
        "values.qd2: qd2 is a joint variable: give it in \"q\" (or \"qdot\", \"qd\")");
  CHECK(readError(caseText(k2R, k2RValues, R"([0, "2*qd2"])")) ==
        "qd[1]: qd2 is a joint variable: entry 1 of qd is a number, an expression in parameters or the name qd2 "
        "(its number in \"values\")");
}
