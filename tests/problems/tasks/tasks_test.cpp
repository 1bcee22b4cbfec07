// `tasks` cases end to end: the June 2023 exam (Exercise 2) number by number, symbolic Jacobians against
// the numeric kinematics on random chains, the bundled 3-level, damped and weighted cases, input errors
// with their exact messages, and the SVG picture.
#include <catch2/catch.hpp>

#include <cmath>
#include <filesystem>
#include <random>
#include <regex>
#include <sstream>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/problems/robot_picture.hpp"
#include "robosolve/problems/tasks/tasks.hpp"
#include "support/random_robot.hpp"
#include "support/run.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

constexpr double kPrinted = 5e-5;  // the exam prints 4 decimals (and its inputs are rounded)

std::string casePath(const std::string& rel) { return std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/" + rel; }

struct Solved {
  tasks::TasksCase c;
  json j;        // the JSON report
  std::string text;
};

Solved solveFile(const std::string& rel, const problems::CommonOptions& opt = {}) {
  io::CaseFile f = io::loadCaseFile(casePath(rel));
  io::Node root(f.json, "");
  Solved s;
  s.c = tasks::readTasksCase(root);
  io::Report rep = problems::solveCase(root, "tasks", opt).report;
  s.j = io::toJson(rep);
  s.text = io::toText(rep, {});
  return s;
}

const Solved& exam() {
  static const Solved s = solveFile("june-2023/ex2-tasks.json");
  return s;
}

void checkVector(const json& got, const std::vector<double>& want, double tol = kPrinted) {
  REQUIRE(got.is_array());
  REQUIRE(got.size() == want.size());
  for (std::size_t i = 0; i < want.size(); ++i) {
    INFO("entry " << i << " of " << got.dump());
    CHECK(got[i].get<double>() == Approx(want[i]).margin(tol));
  }
}

/// The exam solution of one scheme: qdot, e_e, e_t, ||e_e||, ||e_t|| and ||e||.
void checkSolution(std::size_t i, const std::string& scheme, const std::vector<double>& qdot, const std::vector<double>& ee,
                   const std::vector<double>& et, double total) {
  const json& s = exam().j["numeric"]["solutions"][i];
  CHECK(s["scheme"] == scheme);
  checkVector(s["qdot"], qdot);
  checkVector(s["errors"]["e"], ee);
  checkVector(s["errors"]["t"], et);
  CHECK(s["error_norms"]["e"].get<double>() == Approx(std::hypot(ee[0], ee[1])).margin(kPrinted));
  CHECK(s["error_norms"]["t"].get<double>() == Approx(std::hypot(et[0], et[1])).margin(kPrinted));
  CHECK(s["total_error_norm"].get<double>() == Approx(total).margin(kPrinted));
}

std::string errorOf(const std::string& text) { return testing::solveError(json::parse(text), "tasks"); }

/// A 4R case (unit links, absolute angles) with the given tasks and extra top-level fields.
std::string fourR(const std::string& tasksJson, const std::string& extra = "", const std::string& q = R"([0, "pi/6", "-pi/3", "-pi/3"])") {
  return R"({"problem": "tasks", "coordinates": "absolute", "robot": {"joints": [{"l": 1}, {"l": 1}, {"l": 1}, {"l": 1}]},
             "q": )" + q + R"(, "tasks": )" + tasksJson + (extra.empty() ? "" : ", " + extra) + "}";
}

const char* kExamTasks = R"([{"name": "e", "link": 4, "v": [0.4330, -0.75]}, {"name": "t", "link": 2, "v": [-0.5, 0.8660]}])";

bool sameExpression(const core::ex& a, const core::ex& b) { return (a - b).expand().is_zero(); }

std::size_t count(const std::string& hay, const std::string& needle) {
  std::size_t n = 0;
  for (auto p = hay.find(needle); p != std::string::npos; p = hay.find(needle, p + 1)) ++n;
  return n;
}

}  // namespace

// ------------------------------------------------------------------------------------ the exam
TEST_CASE("ex2-tasks.json gives J_e(q) = (-s1 -s2 -s3 -s4 | c1 c2 c3 c4) and J_t(q) = (-s1 -s2 0 0 | c1 c2 0 0)",
          "[tasks][exam]") {
  const auto& c = exam().c;
  REQUIRE(c.tasks.size() == 2);
  auto Je = tasks::symbolicJacobian(c, c.tasks[0]), Jt = tasks::symbolicJacobian(c, c.tasks[1]);
  REQUIRE(Je.rows == 2);
  REQUIRE(Je.cols == 4);
  for (int j = 0; j < 4; ++j) {
    CHECK(sameExpression(Je.entries[j], -GiNaC::sin(core::q(j))));
    CHECK(sameExpression(Je.entries[4 + j], GiNaC::cos(core::q(j))));
    CHECK(sameExpression(Jt.entries[j], j < 2 ? -GiNaC::sin(core::q(j)) : core::ex(0)));
    CHECK(sameExpression(Jt.entries[4 + j], j < 2 ? GiNaC::cos(core::q(j)) : core::ex(0)));
  }
  const json& sym = exam().j["symbolic"]["jacobians"];
  CHECK(sym["e"] == json::parse(R"J([["-sin(q1)", "-sin(q2)", "-sin(q3)", "-sin(q4)"], ["cos(q1)", "cos(q2)", "cos(q3)", "cos(q4)"]])J"));
  CHECK(sym["t"] == json::parse(R"J([["-sin(q1)", "-sin(q2)", "0", "0"], ["cos(q1)", "cos(q2)", "0", "0"]])J"));
  CHECK_THAT(exam().text, Catch::Contains("[ -s1  -s2  -s3  -s4 ]"));
  CHECK_THAT(exam().text, Catch::Contains("[ c1   c2   c3   c4  ]"));
}

TEST_CASE("ex2-tasks.json has J_e(q0) = (0 -0.5 0.8660 0.8660 | 1 0.8660 0.5 0.5) and J_t(q0) = (0 -0.5 0 0 | 1 0.8660 0 0)",
          "[tasks][exam]") {
  const json& num = exam().j["numeric"]["jacobians"];
  checkVector(num["e"][0], {0, -0.5, 0.8660, 0.8660});
  checkVector(num["e"][1], {1, 0.8660, 0.5, 0.5});
  checkVector(num["t"][0], {0, -0.5, 0, 0});
  checkVector(num["t"][1], {1, 0.8660, 0, 0});
}

TEST_CASE("ex2-tasks.json has ranks 2 and 2, stacked rank 3 < 4 and reports the algorithmic singularity", "[tasks][exam]") {
  const json& num = exam().j["numeric"];
  CHECK(num["ranks"]["e"] == 2);
  CHECK(num["ranks"]["t"] == 2);
  CHECK(num["ranks"]["stacked"] == 3);
  CHECK(exam().j["descriptions"]["singularities"] == json::array({"rank of the stacked Jacobian = 3 < 4: algorithmic singularity"}));
  // the verdicts scripts read: each task of full row rank, the stack not
  CHECK(exam().j["checks"]["full_rank"] == json({{"e", "holds"}, {"t", "holds"}, {"stacked", "fails"}}));
  CHECK_THAT(exam().text, Catch::Contains("  - rank of the stacked Jacobian = 3 < 4: algorithmic singularity"));
}

TEST_CASE("ex2-tasks.json solves the default schemes e, t, e+t, e>t, t>e in the exam's order a to e", "[tasks][exam]") {
  const json& s = exam().j["numeric"]["solutions"];
  REQUIRE(s.size() == 5);
  std::vector<std::string> schemes;
  for (const auto& x : s) schemes.push_back(x["scheme"]);
  CHECK(schemes == std::vector<std::string>{"e", "t", "e+t", "e>t", "t>e"});
  CHECK_THAT(exam().text, Catch::Contains("a. Scheme e: task e alone, minimum-norm qdot"));
  CHECK_THAT(exam().text, Catch::Contains("e. Scheme t>e: priority t, then e"));
}

TEST_CASE("ex2 case a: qdot = (-0.4, -0.5196, 0.1, 0.1), e_e = 0, e_t = (-0.7598, 1.7160), ||e_t|| = 1.8767",
          "[tasks][exam]") {
  checkSolution(0, "e", {-0.4, -0.5196, 0.1, 0.1}, {0, 0}, {-0.7598, 1.7160}, 1.8767);
  CHECK(exam().j["numeric"]["solutions"][0]["error_norms"]["t"].get<double>() == Approx(1.8767).margin(kPrinted));
}

TEST_CASE("ex2 case b: qdot = (0, 1, 0, 0), e_t = 0, e_e = (0.9330, -1.6160), ||e_e|| = 1.8660", "[tasks][exam]") {
  checkSolution(1, "t", {0, 1, 0, 0}, {0.9330, -1.6160}, {0, 0}, 1.8660);
  CHECK(exam().j["numeric"]["solutions"][1]["error_norms"]["e"].get<double>() == Approx(1.8660).margin(kPrinted));
}

TEST_CASE("ex2 case c: qdot = (0, 0.0670, 0, 0), e = (0.4665, -0.8080, -0.4665, 0.8080), ||e|| = 1.3195", "[tasks][exam]") {
  checkSolution(2, "e+t", {0, 0.0670, 0, 0}, {0.4665, -0.8080}, {-0.4665, 0.8080}, 1.3195);
}

TEST_CASE("ex2 case d: qdot = (0, -0.8660, 0, 0), e_e = 0, e_t = (-0.9330, 1.6160), ||e|| = 1.8660", "[tasks][exam]") {
  checkSolution(3, "e>t", {0, -0.8660, 0, 0}, {0, 0}, {-0.9330, 1.6160}, 1.8660);
}

TEST_CASE("ex2 case e: qdot = (0, 1, 0, 0), e_t = 0, e_e = (0.9330, -1.6160), ||e|| = 1.8660", "[tasks][exam]") {
  checkSolution(4, "t>e", {0, 1, 0, 0}, {0.9330, -1.6160}, {0, 0}, 1.8660);
}

TEST_CASE("ex2 case d notes that J_t P_1 has rank 1 < 2: the tip task is only partially executable", "[tasks][exam]") {
  const json& notes = exam().j["notes"];
  bool found = false;
  for (const auto& n : notes) found = found || n == "level 2 (t): J_t P_1 has rank 1 < 2: task only partially executable";
  CHECK(found);
}

TEST_CASE("ex2 text output prints each scheme's qdot, errors and norms with four decimals", "[tasks][exam]") {
  const std::string& t = exam().text;
  CHECK_THAT(t, Catch::Contains("qdot = (-0.4000, -0.5196, 0.1000, 0.1000)"));
  CHECK_THAT(t, Catch::Contains("e_t = v_t - J_t qdot = (-0.7598, 1.7160)"));
  CHECK_THAT(t, Catch::Contains("||e_t|| = 1.8767"));
  CHECK_THAT(t, Catch::Contains("||e|| = 1.3195"));
  // the exam's 0: v_t = (-0.5, 0.8660) rounds sqrt(3)/2, so q1 moves by -2.5e-5, said rather than rounded away
  CHECK_THAT(t, Catch::Contains("qdot = (-2.5404e-05, -0.8660, 8.5087e-07, 8.5087e-07)"));
}

TEST_CASE("ex2 in absolute coordinates also gives the DH joint rates thetadot = T^-1 qdot", "[tasks][exam]") {
  // q = T theta with T lower-triangular ones: theta_i = q_i - q_{i-1}.
  checkVector(exam().j["numeric"]["solutions"][0]["thetadot"], {-0.4, -0.1196, 0.6196, 0});
}

TEST_CASE("The --steps option adds J_k, its pseudoinverse, J_k P_{k-1}, its pseudoinverse and P_k for every level", "[tasks][exam]") {
  problems::CommonOptions opt;
  opt.steps = true;
  Solved s = solveFile("june-2023/ex2-tasks.json", opt);
  const json& d = s.j["steps"]["solutions"][3]["levels"];  // scheme e>t
  REQUIRE(d.size() == 2);
  for (const char* key : {"J", "J_pinv", "P"}) CHECK(d[0].contains(key));
  for (const char* key : {"J", "J_pinv", "J_proj", "J_proj_pinv", "P", "qdot"}) CHECK(d[1].contains(key));
  // P_1 = I - J_e^# J_e annihilated by J_e; (J_t P_1)^# (v_t - J_t qdot_1) leads to qdot_d.
  Eigen::MatrixXd P(4, 4), Je(2, 4);
  for (int i = 0; i < 4; ++i)
    for (int k = 0; k < 4; ++k) P(i, k) = d[0]["P"][i][k];
  for (int i = 0; i < 2; ++i)
    for (int k = 0; k < 4; ++k) Je(i, k) = d[0]["J"][i][k];
  CHECK((Je * P).norm() < 1e-12);
  checkVector(d[1]["qdot"], {0, -0.8660, 0, 0});
  CHECK_THAT(s.text, Catch::Contains("pinv(J_t P_1) ="));
}

// --------------------------------------------------------------------- symbolic against numeric
TEST_CASE("Symbolic link-point and link-angle Jacobians agree with numeric_dynamics at random q on random R/P chains",
          "[tasks][property]") {
  std::mt19937 rng(20230612);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), frac(-0.2, 1.2);
  int checked = 0;
  for (bool absolute : {false, true}) {
    for (int trial = 0; trial < 12; ++trial) {
      const int n = 1 + trial % 5;
      auto rc = testing::randomChain(rng, n, /*allowPrismatic=*/true, absolute);
      tasks::TasksCase c;
      c.robot = rc.robot;
      c.dof = n;
      c.common.values = rc.values;
      c.q.resize(n);
      std::vector<core::ex> q;
      for (int i = 0; i < n; ++i) {
        c.q[i] = std::round(angle(rng) * 1000) / 1000;
        q.push_back(core::exactNumber(c.q[i]));
      }
      c.common.q = q;
      for (int k = 0; k < n; ++k) {
        INFO((absolute ? "absolute" : "DH") << " chain of " << n << " joints, link " << k + 1);
        const double l = rc.numeric.joints[k].l, at = std::round(frac(rng) * l * 1000) / 1000;
        tasks::TaskSpec tip{"p", tasks::TaskKind::LinkPoint, k, std::nullopt, {}, Eigen::Vector2d::Zero(), "tasks[0]", std::nullopt, {}, std::nullopt};
        tasks::TaskSpec mid = tip;
        mid.at = core::exactNumber(at);
        tasks::TaskSpec ang{"a", tasks::TaskKind::LinkAngle, k, std::nullopt, {}, Eigen::VectorXd::Zero(1), "tasks[1]", std::nullopt, {}, std::nullopt};
        const Eigen::MatrixXd Jtip = tasks::numericJacobian(c, tip, tasks::symbolicJacobian(c, tip));
        const Eigen::MatrixXd Jmid = tasks::numericJacobian(c, mid, tasks::symbolicJacobian(c, mid));
        const Eigen::MatrixXd Jang = tasks::numericJacobian(c, ang, tasks::symbolicJacobian(c, ang));
        CHECK((Jtip - Eigen::MatrixXd(model::pointJacobian(rc.numeric, c.q, k, l))).norm() < 1e-9);
        CHECK((Jmid - Eigen::MatrixXd(model::pointJacobian(rc.numeric, c.q, k, at))).norm() < 1e-9);
        CHECK((Jang - Eigen::MatrixXd(model::linkAngleJacobian(rc.numeric, k))).norm() < 1e-12);
        ++checked;
      }
    }
  }
  CHECK(checked == 2 * (1 + 2 + 3 + 4 + 5 + 1 + 2 + 3 + 4 + 5 + 1 + 2));
}

TEST_CASE("An explicit Jacobian keeps the case's symbols in its formula and is evaluated at q with their values",
          "[tasks]") {
  json j = json::parse(R"J({"problem": "tasks", "values": {"k": 2}, "q": ["pi/2", 0],
                           "tasks": [{"name": "x", "J": [["-k*sin(q1)", "cos(q2)"]], "v": [1]}]})J");
  io::Node root(j, "");
  auto c = tasks::readTasksCase(root);
  CHECK(c.dof == 2);
  auto ts = tasks::numericTasks(c);
  REQUIRE(ts.size() == 1);
  CHECK(ts[0].J(0, 0) == Approx(-2.0));
  CHECK(ts[0].J(0, 1) == Approx(1.0));
  json r = io::toJson(problems::solveCase(root, "tasks", {}).report);
  // as expressions: the term order of the strings differs between the static and the sanitized build
  const auto read = [](const json& e) { return core::parseExpression(e.get<std::string>(), "x"); };
  CHECK(read(r["symbolic"]["jacobians"]["x"][0][0]).is_equal(-core::sym("k") * GiNaC::sin(core::q(0))));
  CHECK(read(r["symbolic"]["jacobians"]["x"][0][1]).is_equal(GiNaC::cos(core::q(1))));
  CHECK(r["numeric"]["jacobians"]["x"][0][0].get<double>() == Approx(-2.0));
  CHECK(r["symbols"] == json::parse(R"J(["k", "q1", "q2"])J"));
  checkVector(r["numeric"]["solutions"][0]["qdot"], {-0.4, 0.2}, 1e-12);
}

TEST_CASE("A task that loses rank at q fails its full-rank check and is named in the singularities", "[tasks]") {
  // J_x = [-sin(q1), 0] has rank 1; J_y = [0, 0] at q2 = 0 has rank 0 < 1 row
  json j = json::parse(R"J({"problem": "tasks", "q": [0.3, 0],
                           "tasks": [{"name": "x", "J": [["-sin(q1)", "0"]], "v": [1]},
                                     {"name": "y", "J": [["0", "sin(q2)"]], "v": [0]}]})J");
  io::Node root(j, "");
  json r = io::toJson(problems::solveCase(root, "tasks", {}).report);
  CHECK(r["checks"]["full_rank"] == json({{"x", "holds"}, {"y", "fails"}, {"stacked", "fails"}}));
  CHECK(r["descriptions"]["singularities"] == json::array({"task 'y': rank J_y = 0 < 1 row: kinematic singularity"}));
}

// --------------------------------------------------------------------------- the bundled cases
TEST_CASE("The 3-level case executes the position task exactly and reports every level", "[tasks][cases]") {
  Solved s = solveFile("tasks/4r-three-levels.json");
  const json& sol = s.j["numeric"]["solutions"];
  REQUIRE(sol.size() >= 1);
  CHECK(sol[0]["scheme"] == "p>phi>elbow");
  CHECK(sol[0]["error_norms"]["p"].get<double>() < 1e-12);
  // Every lower level keeps the higher ones: p is exact in every priority scheme starting with p.
  for (const auto& x : sol)
    if (x["scheme"].get<std::string>().rfind("p>", 0) == 0) CHECK(x["error_norms"]["p"].get<double>() < 1e-12);
  CHECK(s.j["symbolic"]["jacobians"]["phi"] == json::parse(R"J([["1", "1", "1", "1"]])J"));
}

TEST_CASE("The damped case's qdot is J^T (J J^T + lambda^2 I)^-1 v for a single task", "[tasks][cases]") {
  Solved s = solveFile("tasks/3r-damped-near-singular.json");
  REQUIRE(s.c.options.damping);
  const double lambda = *s.c.options.damping;
  auto ts = tasks::numericTasks(s.c);
  const json& sol = s.j["numeric"]["solutions"];
  for (std::size_t i = 0; i < sol.size(); ++i) {
    if (sol[i]["scheme"] != ts[0].name) continue;
    const Eigen::MatrixXd& J = ts[0].J;
    Eigen::MatrixXd A = J * J.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(J.rows(), J.rows());
    Eigen::VectorXd want = J.transpose() * A.ldlt().solve(ts[0].v);
    checkVector(sol[i]["qdot"], std::vector<double>(want.data(), want.data() + want.size()), 1e-10);
    return;
  }
  FAIL("the single-task scheme is not in the case");
}

TEST_CASE("The weighted case moves the heavily weighted joint less than the unweighted solution", "[tasks][cases]") {
  Solved s = solveFile("tasks/rpr-weighted.json");
  REQUIRE(s.c.options.weights);
  auto ts = tasks::numericTasks(s.c);
  const json& sol = s.j["numeric"]["solutions"][0];
  Eigen::VectorXd qdot(3);
  for (int i = 0; i < 3; ++i) qdot[i] = sol["qdot"][i];
  const Eigen::MatrixXd& J = ts[0].J;
  Eigen::VectorXd plain = J.transpose() * (J * J.transpose()).ldlt().solve(ts[0].v);
  CHECK((J * qdot - ts[0].v).norm() < 1e-10);
  const Eigen::MatrixXd& W = *s.c.options.weights;
  CHECK(qdot.dot(W * qdot) <= plain.dot(W * plain) + 1e-12);
  CHECK(std::fabs(qdot[1]) < std::fabs(plain[1]));  // the prismatic joint has weight 10
}

// ----------------------------------------------------------------------------------- bad input
TEST_CASE("An unknown task in a scheme is an error at solve[i]", "[tasks][errors]") {
  CHECK(errorOf(fourR(kExamTasks, R"("solve": ["e", "e>x"])")) == "solve[1]: unknown task 'x' in scheme 'e>x'");
  CHECK(errorOf(fourR(kExamTasks, R"("solve": ["e>"])")) == "solve[0]: empty level in scheme 'e>'");
  CHECK(errorOf(fourR(kExamTasks, R"("solve": ["e>t", "e > t"])")) == "solve[1]: scheme 'e>t' is listed twice (also solve[0])");
}

TEST_CASE("J, v and q of different sizes are errors naming tasks[i].J or tasks[i].v", "[tasks][errors]") {
  CHECK(errorOf(fourR(R"([{"name": "a", "J": [[1, 0, 0]], "v": [1]}])")) ==
        "tasks[0].J: expected 4 columns (one per joint), got 3");
  CHECK(errorOf(fourR(R"([{"name": "a", "J": [[1, 0, 0, 0], [0, 1, 0, 0]], "v": [1, 2, 3]}])")) ==
        "tasks[0].v: expected 2 entries (one per row of J), got 3");
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 4, "v": [1, 2]}, {"name": "t", "link": 2, "v": [1, 2, 3]}])")) ==
        "tasks[1].v: expected 2 entries (the point's velocity in the base frame), got 3");
  CHECK(errorOf(fourR(R"([{"name": "a", "angle": 3, "v": [1, 2]}])")) ==
        "tasks[0].v: expected 1 entry (the angular velocity of link 3), got 2");
  CHECK(errorOf(fourR(kExamTasks, "", "[0, 1, 2]")) == "q: expected 4 entries (one per joint), got 3");
  CHECK(errorOf(R"({"problem": "tasks", "q": [0, 0], "tasks": [{"name": "a", "J": [[1, 0], [0]], "v": [1, 1]}]})") ==
        "tasks[0].J[1]: expected 2 entries like row 0, got 1");
}

TEST_CASE("A link number out of range is an error at tasks[i].link", "[tasks][errors]") {
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 5, "v": [1, 0]}])")) ==
        "tasks[0].link: expected a link number from 1 to 4, got 5");
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 0, "v": [1, 0]}])")) ==
        "tasks[0].link: expected a link number from 1 to 4, got 0");
  CHECK(errorOf(fourR(R"([{"name": "e", "angle": 7, "v": [1]}])")) ==
        "tasks[0].angle: expected a link number from 1 to 4, got 7");
  CHECK(errorOf(R"({"problem": "tasks", "q": [0, 0], "tasks": [{"name": "e", "link": 1, "v": [1, 0]}]})") ==
        "tasks[0].link: a \"link\" task needs the case's \"robot\"");
}

TEST_CASE("A q entry that is neither a number nor the joint's own symbol is an error naming it", "[tasks][errors]") {
  CHECK(errorOf(fourR(kExamTasks, "", R"([0, "a", 0, 0])")) ==
        "q[1]: expected a number, or the joint's own symbol q2 to keep it symbolic, got \"a\" (no value for a in \"values\")");
  CHECK(errorOf(fourR(kExamTasks, "", R"([0, "q1", 0, 0])")) ==
        "q[1]: q1 is a joint variable here: entry 1 is a number, an expression of the parameters and t, or q2 itself (kept "
        "symbolic)");
  CHECK(errorOf(fourR(kExamTasks, R"("values": {"a": "pi/4"})", R"([0, "a", 0, 0])")) == "(no error)");
}

TEST_CASE("A case whose tasks are all constant explicit Jacobians needs no q", "[tasks]") {
  json j = json::parse(R"({"problem": "tasks", "values": {"k": 2}, "solve": ["a>b"],
    "tasks": [{"name": "a", "J": [[1, 0, 1]], "v": [1]}, {"name": "b", "J": [[0, "k", 1]], "v": [2]}]})");
  json r = io::toJson(problems::solveCase(io::Node(j, ""), "tasks", {}).report);
  // priority a > b by the closed form: qdot = J_a^# v_a + (J_b P_a)^# (v_b - J_b J_a^# v_a)
  Eigen::MatrixXd Ja(1, 3), Jb(1, 3);
  Ja << 1, 0, 1;
  Jb << 0, 2, 1;
  Eigen::MatrixXd Jap = Ja.transpose() / Ja.squaredNorm(), Pa = Eigen::MatrixXd::Identity(3, 3) - Jap * Ja;
  Eigen::MatrixXd JbP = Jb * Pa;
  Eigen::VectorXd q1 = Jap * Eigen::VectorXd::Constant(1, 1.0);
  Eigen::VectorXd want = q1 + JbP.transpose() / JbP.squaredNorm() * (2.0 - (Jb * q1)(0));
  const json& got = r["numeric"]["solutions"][0]["qdot"];
  REQUIRE(got.size() == 3);
  for (int i = 0; i < 3; ++i) CHECK(got[i].get<double>() == Approx(want[i]).margin(1e-12));
  CHECK(r["notes"].dump().find("no q: every task Jacobian is constant") != std::string::npos);
}

TEST_CASE("Task names must be unique identifiers and each task has exactly one of link, angle, J", "[tasks][errors]") {
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 4, "v": [1, 0]}, {"name": "e", "link": 2, "v": [1, 0]}])")) ==
        "tasks[1].name: task 'e' is given twice (also tasks[0])");
  CHECK(errorOf(fourR(R"([{"name": "stacked", "link": 4, "v": [1, 0]}])")) ==
        "tasks[0].name: 'stacked' names the stacked Jacobian of all tasks: give the task another name");
  CHECK(errorOf(fourR(R"([{"name": "a b", "link": 4, "v": [1, 0]}])")) ==
        "tasks[0].name: expected a name made of letters, digits and '_' (not starting with a digit), got \"a b\"");
  CHECK(errorOf(fourR(R"([{"name": "e", "v": [1, 0]}])")) == "tasks[0]: a task needs one of \"link\", \"angle\" or \"J\"");
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 4, "angle": 4, "v": [1, 0]}])")) ==
        "tasks[0].angle: give only one of \"link\", \"angle\" and \"J\" (this task already has \"link\")");
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 4, "v": [1, 0], "vel": 1}])")) ==
        "tasks[0].vel: unknown field (expected one of: name, v, link, at, J, angle, angular, axis, distance_to)");
  CHECK(errorOf(fourR(kExamTasks, R"("qdot": [0, 0, 0, 0])")).rfind("qdot: unknown field", 0) == 0);
}

TEST_CASE("Bad weights, damping, tolerance and unevaluable Jacobians are errors naming the field", "[tasks][errors]") {
  CHECK(errorOf(fourR(kExamTasks, R"("weights": [1, 2, 3])")) == "weights: expected 4 entries (one per joint), got 3");
  CHECK(errorOf(fourR(kExamTasks, R"("weights": [1, 0, 3, 4])")) == "weights[1]: expected a positive weight, got 0");
  CHECK(errorOf(fourR(kExamTasks, R"("weights": [[1, 2, 0, 0], [0, 1, 0, 0], [0, 0, 1, 0], [0, 0, 0, 1]])")) ==
        "weights: expected a symmetric positive definite matrix: the matrix is not symmetric");
  CHECK(errorOf(fourR(kExamTasks, R"("damping": -0.1)")) == "damping: expected a non-negative damping factor, got -0.1");
  CHECK(errorOf(fourR(kExamTasks, R"("tolerance": "x")")) == "tolerance: expected a number, got \"x\" (no value for x in \"values\")");
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 4, "at": "zz", "v": [1, 0]}])")) ==
        "tasks[0].at: expected a number, got \"zz\" (no value for zz in \"values\")");
  CHECK(errorOf(fourR(R"([{"name": "e", "angle": 4, "at": 1, "v": [1]}])")) ==
        "tasks[0].at: \"at\" is the distance along a \"link\"");
  CHECK(errorOf(fourR(R"([{"name": "a", "J": [[1, "k*q2", 0, 0]], "v": [1]}])")) ==
        "tasks[0].J[0][1]: the entry is not a number at q: no value for k (give it in \"values\")");
  CHECK(errorOf(R"({"problem": "tasks", "robot": {"joints": [{"l": "l1"}]}, "q": [0], "tasks": [{"name": "e", "link": 1, "v": [0, 1]}]})") ==
        "tasks[0]: J_e is not a number at q: no value for l1 (give it in \"values\")");
}

TEST_CASE("The CLI prints one line FILE: path: message and exits 1 for a bad tasks case", "[tasks][errors][cli]") {
  std::string path = testing::tempCase("tasks_bad_scheme", fourR(kExamTasks, R"("solve": ["e>x"])"));
  auto r = testing::runRobosolve("tasks " + path);
  CHECK(r.status == 1);
  CHECK(r.err == path + ": solve[0]: unknown task 'x' in scheme 'e>x'\n");
  auto p = testing::runRobosolve("tasks --plot-scheme e " + casePath("june-2023/ex2-tasks.json"));
  CHECK(p.status == 2);  // a command-line error
  CHECK_THAT(p.err, Catch::StartsWith("--plot-scheme requires --plot"));
}

// ---------------------------------------------------------------------------------------- plot
TEST_CASE("The --plot option writes an SVG with the robot and one desired-velocity arrow per task", "[tasks][plot]") {
  const std::string svg = "/tmp/robosolve_tasks_test_" + std::to_string(::getpid()) + ".svg";
  std::remove(svg.c_str());
  auto r = testing::runRobosolve("tasks --plot " + svg + " " + casePath("june-2023/ex2-tasks.json"));
  REQUIRE(r.status == 0);
  REQUIRE(std::filesystem::exists(svg));
  std::string doc = testing::slurp(svg);
  CHECK_THAT(doc, Catch::StartsWith("<?xml"));
  CHECK_THAT(doc, Catch::Contains("</svg>"));
  CHECK(count(doc, "class=\"task-arrow desired\"") == 2);
  CHECK(count(doc, "class=\"task-arrow desired\" data-task=\"e\"") == 1);
  CHECK(count(doc, "class=\"task-arrow desired\" data-task=\"t\"") == 1);
  CHECK(count(doc, "class=\"task-arrow achieved\"") == 0);
  CHECK(count(doc, "<circle") >= 4);  // the joints
  std::remove(svg.c_str());
}

TEST_CASE("The --plot-scheme option adds one achieved-velocity arrow per task, J_i qdot of that scheme", "[tasks][plot]") {
  const std::string svg = "/tmp/robosolve_tasks_test_scheme_" + std::to_string(::getpid()) + ".svg";
  auto r = testing::runRobosolve("tasks --plot " + svg + " --plot-scheme 'e>t' " + casePath("june-2023/ex2-tasks.json"));
  REQUIRE(r.status == 0);
  std::string doc = testing::slurp(svg);
  CHECK(count(doc, "class=\"task-arrow desired\"") == 2);
  CHECK(count(doc, "class=\"task-arrow achieved\"") == 2);
  CHECK_THAT(doc, Catch::Contains("scheme e&gt;t"));
  auto bad = testing::runRobosolve("tasks --plot " + svg + " --plot-scheme 'e>z' " + casePath("june-2023/ex2-tasks.json"));
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Catch::EndsWith(": --plot-scheme: unknown task 'z' in scheme 'e>z'\n"));
  std::remove(svg.c_str());
}

TEST_CASE("An angle task is drawn as an arc arrow and an explicit-J task only in the legend", "[tasks][plot]") {
  const std::string svg = "/tmp/robosolve_tasks_test_levels_" + std::to_string(::getpid()) + ".svg";
  auto r = testing::runRobosolve("tasks --plot " + svg + " --plot-scheme 'p>phi>elbow' " + casePath("tasks/4r-three-levels.json"));
  REQUIRE(r.status == 0);
  std::string doc = testing::slurp(svg);
  CHECK(count(doc, "class=\"task-arrow desired\"") == 2);  // p (point) and phi (arc)
  CHECK(count(doc, "data-task=\"phi\"") == 2);
  CHECK_THAT(doc, Catch::Contains("elbow: explicit Jacobian (no point)"));
  std::remove(svg.c_str());
}

// ------------------------------------------------------------------ review: ranks, odd input, plot
TEST_CASE("Every scheme reports the rank of J_k P_{k-1} at each of its levels, deficient or not", "[tasks][exam]") {
  const json& sols = exam().j["numeric"]["solutions"];
  REQUIRE(sols.size() == 5);
  CHECK(sols[0]["projected_ranks"] == json::array({2}));     // e
  CHECK(sols[1]["projected_ranks"] == json::array({2}));     // t
  CHECK(sols[2]["projected_ranks"] == json::array({3}));     // e+t: the algorithmic singularity
  CHECK(sols[3]["projected_ranks"] == json::array({2, 1}));  // e>t: J_t P_1 has rank 1
  CHECK(sols[4]["projected_ranks"] == json::array({2, 1}));  // t>e: J_e P_1 has rank 1
  CHECK_THAT(exam().text, Catch::Contains("rank per level (J_e, J_t P_1) = (2, 1)"));
  CHECK_THAT(exam().text, Catch::Contains("rank per level (J_e) = (2)"));
}

TEST_CASE("An explicit Jacobian entry that cannot be evaluated at q (1/0, log 0) is an error at its entry", "[tasks][errors]") {
  CHECK(errorOf(fourR(R"x([{"name": "a", "J": [[1, 0, 0, "1/sin(q1)"]], "v": [1]}])x")) ==
        "tasks[0].J[0][3]: the entry cannot be evaluated at q: power::eval(): division by zero");
  CHECK_THAT(errorOf(fourR(R"x([{"name": "a", "J": [["log(q1)", 0, 0, 0]], "v": [1]}])x")),
             Catch::StartsWith("tasks[0].J[0][0]: the entry cannot be evaluated at q: "));
}

TEST_CASE("Jacobians or velocities too large for floating point are errors, never inf or nan results", "[tasks][errors]") {
  CHECK(errorOf(fourR(R"([{"name": "a", "J": [[1e308, 1e308, 1e308, 1e308]], "v": [1]}])")) ==
        "tasks[0].J: J_a at q is too large for floating point (its largest singular value overflows)");
  // qdot = v / 1e-8 = 1e309 overflows.
  CHECK_THAT(errorOf(fourR(R"([{"name": "a", "J": [[1e-8, 0, 0, 0]], "v": [1e301]}])")),
             Catch::StartsWith("tasks: scheme 'a': the solution is not finite (overflow)"));
}

TEST_CASE("Large but finite errors have finite norms", "[tasks]") {
  // e_b = -2e200: its square overflows, its norm does not.
  std::vector<tasks::Task> ts = {{"a", Eigen::MatrixXd::Identity(1, 2), Eigen::VectorXd::Constant(1, 1e200)},
                                 {"b", Eigen::MatrixXd::Identity(1, 2), Eigen::VectorXd::Constant(1, -1e200)}};
  tasks::Solution s = tasks::taskPrioritySolve(ts, tasks::parseScheme("a", {"a", "b"}));
  CHECK(s.errorNorms.at("b") == Approx(2e200));
  CHECK(s.totalErrorNorm == Approx(2e200));
}

TEST_CASE("A scheme with a control or non-ASCII character gets a one-line message with it escaped", "[tasks][errors]") {
  CHECK(errorOf(fourR(kExamTasks, R"("solve": ["e\u0000t"])")) == "solve[0]: unexpected character '\\x00' in scheme 'e\\x00t'");
  CHECK(errorOf(fourR(kExamTasks, R"("solve": ["e\u2192t"])")) == "solve[0]: unexpected character '\u2192' in scheme 'e\u2192t'");
  CHECK(errorOf(fourR(kExamTasks, R"("solve": ["e\nt"])")) == "solve[0]: missing '+' or '>' between 'e' and 't' in scheme 'e\\nt'");
  CHECK(errorOf(fourR(kExamTasks, R"("solve": ["e\n>\tt"])")) == "(no error)");  // white space between names is fine
}

TEST_CASE("A task name with a newline is quoted JSON-escaped on one line", "[tasks][errors]") {
  CHECK(errorOf(fourR(R"([{"name": "a\nb", "link": 4, "v": [1, 0]}])")) ==
        "tasks[0].name: expected a name made of letters, digits and '_' (not starting with a digit), got \"a\\nb\"");
}

TEST_CASE("A link number beyond the range of long is out of range as it was written", "[tasks][errors]") {
  CHECK(errorOf(fourR(R"([{"name": "e", "link": 18446744073709551615, "v": [1, 0]}])")) ==
        "tasks[0].link: expected a link number from 1 to 4, got 18446744073709551615");
}

namespace {

/// The polygons (arrow heads) inside the arrow group of one task: their largest extent in pixels.
double largestHeadPx(const std::string& doc, const std::string& group) {
  const auto g = doc.find(group);
  REQUIRE(g != std::string::npos);
  const auto end = doc.find("</g>", g);
  const std::string body = doc.substr(g, end - g);
  const std::regex poly(R"re(<polygon points="([^"]*)")re");
  double largest = 0;
  for (auto it = std::sregex_iterator(body.begin(), body.end(), poly); it != std::sregex_iterator(); ++it) {
    std::vector<double> xs, ys;
    std::string pts = (*it)[1];
    for (auto& c : pts)
      if (c == ',') c = ' ';
    std::istringstream in(pts);
    double x, y;
    while (in >> x >> y) xs.push_back(x), ys.push_back(y);
    REQUIRE(xs.size() == 3);
    for (int i = 0; i < 3; ++i)
      for (int j = 0; j < 3; ++j) largest = std::max(largest, std::hypot(xs[i] - xs[j], ys[i] - ys[j]));
  }
  return largest;
}

}  // namespace

TEST_CASE("An angle task's arc arrows end in a full-size head however short the arc's last segment", "[tasks][plot]") {
  const std::string svg = "/tmp/robosolve_tasks_test_arc_" + std::to_string(::getpid()) + ".svg";
  auto r = testing::runRobosolve("tasks --plot " + svg + " --plot-scheme e " + casePath("tasks/3r-damped-near-singular.json"));
  REQUIRE(r.status == 0);
  const std::string doc = testing::slurp(svg);
  // The achieved arc of phi (-1.35 rad/s): before, its head was scaled to its last 1.3 px segment.
  CHECK(largestHeadPx(doc, "class=\"task-arrow achieved\" data-task=\"phi\"") >= 8.0);
  std::remove(svg.c_str());
  auto q = testing::runRobosolve("tasks --plot " + svg + " --plot-scheme 'p>phi>elbow' " + casePath("tasks/4r-three-levels.json"));
  REQUIRE(q.status == 0);
  const std::string levels = testing::slurp(svg);
  CHECK(largestHeadPx(levels, "class=\"task-arrow desired\" data-task=\"phi\"") >= 8.0);
  std::remove(svg.c_str());
}

TEST_CASE("A task point's name is drawn away from its velocity arrow and from the link it sits on", "[tasks][plot]") {
  // One link along x0 with a tip velocity up and to the right: the old fixed place of the name (up-right
  // of the point) was on the arrow.
  problems::PlotInput in;
  model::NumericJoint j;
  j.l = 1.0;
  in.robot.joints.push_back(j);
  in.q = Eigen::VectorXd::Zero(1);
  problems::PlotTask t;
  t.name = "e";
  t.kind = problems::PictureMark::Point;
  t.link = 0;
  t.at = 1.0;
  t.v = Eigen::Vector2d(0.3, 0.3);
  in.tasks.push_back(t);
  const std::string doc = problems::robotPictureSvg(in);
  std::smatch c, l;
  REQUIRE(std::regex_search(doc, c, std::regex(R"re(<circle cx="([-0-9.]+)" cy="([-0-9.]+)" r="5")re")));
  REQUIRE(std::regex_search(doc, l, std::regex(R"re(<text x="([-0-9.]+)" y="([-0-9.]+)" [^>]*>e</text>)re")));
  const double dx = std::stod(l[1]) - std::stod(c[1]), dy = -(std::stod(l[2]) - std::stod(c[2]));  // y up
  const double a = std::atan2(dy, dx);
  const auto gap = [&](double b) { return std::fabs(std::remainder(a - b, 2 * M_PI)); };
  CHECK(gap(M_PI / 4) > M_PI / 6);  // the arrow
  CHECK(gap(0.0) > M_PI / 6);       // the link beyond the tip would be x0 too
  CHECK(gap(M_PI) > M_PI / 6);      // the link itself
}

TEST_CASE("A given tolerance below the round-off of the Jacobians comes with a warning, a sensible one without", "[tasks]") {
  auto notesOf = [](const std::string& text) {
    json j = json::parse(text);
    return io::toJson(problems::solveCase(io::Node(j, ""), "tasks", {}).report)["notes"].dump();
  };
  CHECK_THAT(notesOf(fourR(kExamTasks, R"("tolerance": 0)")), Catch::Contains("WARNING: the given tolerance is below the round-off"));
  CHECK_THAT(notesOf(fourR(kExamTasks, R"("tolerance": 1e-6)")), !Catch::Contains("WARNING"));
}
