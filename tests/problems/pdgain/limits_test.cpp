// pdgain: the exact structured alpha (lambda_max(C)) is used before the search and equals it on small robots,
// a 16R arm is solved at once with every result a number (the exact form in --steps), the derivation in the
// exam's order, the condition as a sentence, and messages that say what is wrong (gains, too long a simulation).
#include <catch2/catch.hpp>

#include <Eigen/Eigenvalues>
#include <nlohmann/json.hpp>

#include "robosolve/io/format.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "support/run.hpp"

using namespace robosolve;
using core::ex;
using core::sym;
using nlohmann::json;

namespace {

const std::string kSeed = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex3-pdgain.json";

io::Report solve(const json& j, const pdgain::PdgainOptions& opt = {}) {
  return pdgain::solvePdgain(pdgain::readPdgainCase(io::Node(j, "")), opt).report;
}

pdgain::PdgainOptions withSteps() {
  pdgain::PdgainOptions o;
  o.steps = true;
  return o;
}

const io::Item* find(const io::Report& r, const std::string& pointer, bool numeric) {
  for (const auto& s : r.sections)
    for (const auto& it : s.items)
      if (it.pointer == pointer && it.numeric == numeric) return &it;
  return nullptr;
}

const io::Item& item(const io::Report& r, const std::string& pointer, bool numeric = false) {
  const io::Item* it = find(r, pointer, numeric);
  INFO("item " << pointer << (numeric ? " (numeric)" : " (symbolic)"));
  REQUIRE(it != nullptr);
  return *it;
}

/// An nR vertical arm in numbers (links of different lengths and masses).
json numericArm(int n) {
  json j = {{"problem", "pdgain"}, {"robot", {{"gravity", {0, -9.81}}, {"joints", json::array()}}}};
  for (int i = 1; i <= n; ++i)
    j["robot"]["joints"].push_back({{"l", 1 + 0.01 * i}, {"dc", 0.5 - 0.01 * i}, {"m", 1 + 0.1 * i}, {"I", 0.1}});
  return j;
}

bool sameEx(const ex& a, const ex& b) { return (a - b).expand().is_zero(); }

std::string simulateError(const std::string& extra) {
  pdgain::PdgainOptions o;
  o.simulate = true;
  json j = json::parse(R"({"problem": "pdgain", "robot": {"gravity": [0, -9.81], "joints": [{"m": 1, "l": 1, "dc": 0.5, "I": 0.1}]},
                            "qd": [0.5], "q0": [0], "kp": 50, "kd": 5})");
  j.update(json::parse(extra));
  try {
    solve(j, o);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST_CASE("the structured alpha lambda_max(C) equals the branch and bound's maximum on 2R and 3R arms", "[pdgain][limits]") {
  for (int n : {2, 3}) {
    INFO(n << "R");
    const io::Report r = solve(numericArm(n));  // up to 3 joints both run: the search's value is reported
    const io::Item& C = item(r, "/alpha_matrix", true);
    const double lam = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(C.value.numbers).eigenvalues().maxCoeff();
    CHECK(item(r, "/alpha", true).value.numbers(0, 0) == Approx(lam).epsilon(1e-9));
    CHECK(find(r, "/alpha_upper", true) != nullptr);  // the search ran
  }
}

TEST_CASE("from 4 joints on the structured alpha is used without a search, equal to lambda_max(C)", "[pdgain][limits]") {
  const io::Report r = solve(numericArm(5));
  const double lam =
      Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(item(r, "/alpha_matrix", true).value.numbers).eigenvalues().maxCoeff();
  CHECK(item(r, "/alpha", true).value.numbers(0, 0) == Approx(lam).epsilon(1e-12));
  CHECK(find(r, "/alpha_upper", true) == nullptr);
  CHECK_THAT(item(r, "/alpha", true).note, Catch::StartsWith("lambda_max(C) with the case's numbers: the exact maximum"));
}

TEST_CASE("a 16R arm in numbers is solved with alpha, kp_min and every condition printed as numbers", "[pdgain][limits]") {
  const io::Report r = solve(numericArm(16));  // runs in milliseconds (was 44 s): not timed here
  const double alpha = item(r, "/alpha", true).value.numbers(0, 0);
  CHECK(alpha > 0);
  CHECK(item(r, "/kp_min", true).value.numbers(0, 0) == alpha);
  CHECK(item(r, "/kp_conditions", true).value.numbers.size() == 16);
  CHECK(find(r, "/alpha", false) == nullptr);  // no long sqrt(...) of numbers in the results
  CHECK(find(r, "/kp_min", false) == nullptr);
  CHECK(find(r, "/kp_conditions", false) == nullptr);
  const std::string text = io::toText(r, {});
  CHECK(text.find("sqrt(") == std::string::npos);
}

TEST_CASE("with --steps a robot in numbers keeps the exact form of alpha in the derivation", "[pdgain][limits]") {
  const io::Report r = solve(numericArm(3), withSteps());
  double exact = 0;
  REQUIRE(core::toDouble(item(r, "/steps/alpha/exact").value.exprs[0], exact));
  // the 3R closed form is the bound ||C||_F >= lambda_max(C) = alpha
  CHECK(exact >= item(r, "/alpha", true).value.numbers(0, 0) * (1 - 1e-12));
  const json j = io::toJson(r);
  CHECK(j["steps"]["alpha"]["exact"].is_string());
  CHECK(j["numeric"]["alpha"].is_number());
}

TEST_CASE("pdgain --steps derives U_i, U, g, g(qd), dg/dq, alpha and the conditions in the exam's order", "[pdgain][steps]") {
  io::CaseFile f = io::loadCaseFile(kSeed);
  const io::Report r = pdgain::solvePdgain(pdgain::readPdgainCase(io::casesOf(f).front()), withSteps()).report;
  REQUIRE(!r.sections.empty());
  std::vector<std::string> order;
  for (const auto& s : r.sections)
    if (s.title == "Derivation")
      for (const auto& it : s.items) order.push_back(it.pointer);
  const std::vector<std::string> want = {"/steps/U_links/0", "/steps/U_links/1", "/steps/U_links/2", "/steps/U", "/steps/g",
                                         "/steps/g_qd", "/steps/dg_dq", "/steps/alpha/definition", "/steps/alpha/argument",
                                         "/steps/alpha/C", "/steps/alpha/exact", "/steps/conditions"};
  CHECK(order == want);
  CHECK(r.sections.front().title == "Derivation");
  // the exam: U1 = m1 g0 q1, U2 = m2 g0 (q1 + dc2 sin q2), U3 = m3 g0 (q1 + l2 sin q2); alpha = g0 (m2 dc2 + m3 l2)
  const ex g0 = sym("g0"), q1 = core::q(0), q2 = core::q(1);
  CHECK(sameEx(item(r, "/steps/U_links/0").value.exprs[0], sym("m1") * g0 * q1));
  CHECK(sameEx(item(r, "/steps/U_links/1").value.exprs[0], sym("m2") * g0 * (q1 + sym("dc2") * sin(q2))));
  CHECK(sameEx(item(r, "/steps/U_links/2").value.exprs[0], sym("m3") * g0 * (q1 + sym("l2") * sin(q2))));
  CHECK(sameEx(item(r, "/steps/alpha/exact").value.exprs[0], g0 * (sym("m2") * sym("dc2") + sym("m3") * sym("l2"))));
  const auto& cond = item(r, "/steps/conditions").value.texts;
  CHECK(std::find(cond.begin(), cond.end(), "K_P,2 > alpha") != cond.end());
  CHECK(std::find(cond.begin(), cond.end(), "K_P,1 > 0: row and column 1 of dg/dq vanish identically") != cond.end());
}

TEST_CASE("robosolve pdgain --steps is accepted and prints the derivation", "[pdgain][steps][cli]") {
  auto r = testing::runRobosolve("pdgain --steps '" + kSeed + "'");
  CHECK(r.status == 0);
  CHECK(r.out.find("Derivation") != std::string::npos);
  CHECK(r.out.find("U1 = ") != std::string::npos);
}

TEST_CASE("the K_P condition is a sentence with the numbers it compares", "[pdgain][limits]") {
  json j = numericArm(2);
  j["kp"] = {400, 300};
  const io::Report r = solve(j);
  const io::Item& chk = item(r, "/checks/kp");
  CHECK(chk.value.texts[0] == "holds");
  CHECK_THAT(io::withNumbers(chk.note, -1), Catch::StartsWith("K_P > alpha I holds: kp_min = "));
  CHECK_THAT(io::withNumbers(chk.note, -1), Catch::EndsWith("< K_P,min = 300"));
}

TEST_CASE("a negative kp fails the check because K_P is not positive definite, and --simulate refuses it", "[pdgain][limits]") {
  json j = numericArm(2);
  j["kp"] = {-100, 300};
  const io::Report r = solve(j);
  const io::Item& chk = item(r, "/checks/kp");
  CHECK(chk.value.texts[0] == "fails");
  CHECK_THAT(io::withNumbers(chk.note, -1), Catch::Contains("K_P,1 = -100 is not positive (K_P must be positive definite"));
  CHECK(simulateError(R"({"kp": -100})") ==
        "kp: kp must be positive: K_P,1 = -100 makes K_P not positive definite, so the closed loop is unstable (qd is "
        "not an asymptotically stable equilibrium)");
  CHECK_THAT(simulateError(R"({"kd": [0]})"), Catch::StartsWith("kd[0]: kd must be positive: K_D,1 = 0"));
}

TEST_CASE("a stable loop simulated for 1e8 s is too long (with the limit), not an overflow", "[pdgain][limits]") {
  const std::string e = simulateError(R"({"duration": 1e8})");
  CHECK_THAT(e, Catch::StartsWith("duration: the simulation is too long: 1e+08 s at these gains needs at least"));
  CHECK_THAT(e, Catch::Contains("above the limit of 4000000"));
  CHECK(simulateError(R"({"duration": 10})").empty());
}

TEST_CASE("a pdgain chain above 16 joints is refused at once, naming robot.joints", "[pdgain][limits]") {
  try {
    solve(numericArm(17));
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "robot.joints: 17 joints: pdgain is solved for chains of at most 16 joints (dg/dq has "
                                   "about n^3 terms); use at most 16 joints");
  }
}
