// Null-space methods (problems/task_space/redundancy.hpp) against independent computations: the KKT system of the
// constrained least-distance problem, brute-force scans of the scale factor, determinants of every column
// subset; and the velocity-level requests of `tasks` end to end (objective gradients against finite
// differences, the section-6 error messages).
#include <catch2/catch.hpp>

#include <cmath>
#include <limits>
#include <random>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/registry.hpp"
#include "robosolve/problems/task_space/objectives.hpp"
#include "robosolve/problems/task_space/redundancy.hpp"
#include "robosolve/problems/tasks/tasks.hpp"
#include "support/run.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

Eigen::MatrixXd randomMatrix(std::mt19937& rng, int r, int c) {
  std::uniform_real_distribution<double> u(-1, 1);
  Eigen::MatrixXd m(r, c);
  for (int i = 0; i < r; ++i)
    for (int j = 0; j < c; ++j) m(i, j) = u(rng);
  return m;
}

Eigen::MatrixXd randomSpd(std::mt19937& rng, int n) {
  const Eigen::MatrixXd A = randomMatrix(rng, n, n);
  return A * A.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
}

/// argmin 1/2 |x - x0|_W^2 s.t. J x = b, from the KKT system [W J^T; J 0] (x; lambda) = (W x0; b).
Eigen::VectorXd kktMinimizer(const Eigen::MatrixXd& J, const Eigen::VectorXd& b, const Eigen::VectorXd& x0,
                             const Eigen::MatrixXd& W) {
  const Eigen::Index n = J.cols(), m = J.rows();
  Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + m, n + m);
  K.topLeftCorner(n, n) = W;
  K.topRightCorner(n, m) = J.transpose();
  K.bottomLeftCorner(m, n) = J;
  Eigen::VectorXd rhs(n + m);
  rhs << W * x0, b;
  return Eigen::FullPivLU<Eigen::MatrixXd>(K).solve(rhs).head(n);
}

json solve(const json& j, const std::string& kind = "tasks", bool steps = false) {
  io::Node root(j, "");
  problems::CommonOptions opt;
  opt.steps = steps;
  return io::toJson(problems::solveCase(root, kind, opt).report);
}

std::string errorOf(const json& j, const std::string& kind = "tasks") { return testing::solveError(j, kind); }

Eigen::VectorXd vec(const json& j) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(j.size()));
  for (std::size_t i = 0; i < j.size(); ++i) v[static_cast<Eigen::Index>(i)] = j[i].get<double>();
  return v;
}

/// A 3R arm (links 1, 1, 0.5, masses) with the tip task e and extra request fields.
json threeR(const json& requests, const json& q = json::array({0.3, 0.9, -0.6})) {
  return json{{"problem", "tasks"},
              {"robot",
               {{"joints", json::array({{{"l", 1}, {"m", 2}, {"dc", 0.5}, {"I", 0.2}},
                                        {{"l", 1}, {"m", 1.5}, {"dc", 0.5}, {"I", 0.1}},
                                        {{"l", 0.5}, {"m", 1}, {"dc", 0.25}, {"I", 0.05}}})},
                {"gravity", json::array({0, -9.81})}}},
              {"q", q},
              {"tasks", json::array({{{"name", "e"}, {"link", 3}, {"v", json::array({0.4, -0.3})}},
                                     {{"name", "x"}, {"link", 3}, {"axis", "x"}, {"v", json::array({0.4})}},
                                     {{"name", "phi"}, {"angle", 3}, {"v", json::array({0.1})}}})},
              {"redundancy", requests}};
}

}  // namespace

TEST_CASE("The projected-gradient null-space velocity is in ker J, weighted or not", "[redundancy]") {
  std::mt19937 rng(7);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 3 + trial % 5, m = 1 + trial % 3;
    const Eigen::MatrixXd J = randomMatrix(rng, m, n);
    const Eigen::VectorXd v = randomMatrix(rng, m, 1), x0 = randomMatrix(rng, n, 1);
    const std::optional<Eigen::MatrixXd> W = trial % 2 ? std::optional<Eigen::MatrixXd>(randomSpd(rng, n)) : std::nullopt;
    const auto pg = tasks::projectedGradient(J, v, x0, W, 0, 1e-9);
    CHECK((J * pg.xNull).norm() < 1e-10);
    CHECK((J * pg.x - v).norm() < 1e-10);
    CHECK((pg.P * pg.P - pg.P).norm() < 1e-10);  // a projector
    if (W) CHECK((*W * pg.P - (*W * pg.P).transpose()).norm() < 1e-9);  // W-orthogonal
  }
}

TEST_CASE("Undamped PG is the minimizer of |qdot - qdot0|_W subject to J qdot = v (KKT solved directly)", "[redundancy]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 50; ++trial) {
    const int n = 3 + trial % 6, m = 1 + trial % 3;
    const Eigen::MatrixXd J = randomMatrix(rng, m, n), W = randomSpd(rng, n);
    const Eigen::VectorXd v = randomMatrix(rng, m, 1), x0 = randomMatrix(rng, n, 1);
    const auto pg = tasks::projectedGradient(J, v, x0, W, 0, 1e-9);
    CHECK((pg.x - kktMinimizer(J, v, x0, W)).norm() < 1e-8);
    // the closed form qdot0 + J_W# (v - J qdot0), J_W# = W^-1 J^T (J W^-1 J^T)^-1
    const Eigen::MatrixXd Wi = W.inverse();
    const Eigen::MatrixXd JWp = Wi * J.transpose() * (J * Wi * J.transpose()).inverse();
    CHECK((pg.x - (x0 + JWp * (v - J * x0))).norm() < 1e-8);
  }
}

TEST_CASE("Damping changes only the task term of PG; the projector stays exact", "[redundancy]") {
  std::mt19937 rng(3);
  const Eigen::MatrixXd J = randomMatrix(rng, 2, 4);
  const Eigen::VectorXd v = randomMatrix(rng, 2, 1), x0 = randomMatrix(rng, 4, 1);
  const auto exact = tasks::projectedGradient(J, v, x0, std::nullopt, 0, 1e-9);
  const auto damped = tasks::projectedGradient(J, v, x0, std::nullopt, 0.3, 1e-9);
  CHECK((damped.P - exact.P).norm() < 1e-14);
  CHECK((damped.xNull - exact.xNull).norm() < 1e-14);
  const Eigen::VectorXd dls = J.transpose() * (J * J.transpose() + 0.09 * Eigen::MatrixXd::Identity(2, 2)).inverse() * v;
  CHECK((damped.xTask - dls).norm() < 1e-12);
}

TEST_CASE("Task scaling returns the largest feasible s in [0, 1] (brute-force scan of s)", "[redundancy]") {
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(0.05, 1.0);
  int scaled = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const int n = 4;
    const Eigen::VectorXd a = 2 * randomMatrix(rng, n, 1), b = 0.3 * randomMatrix(rng, n, 1);
    tasks::Bounds B{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) B.hi[i] = u(rng), B.lo[i] = -u(rng);
    const double eps = tasks::boundsEpsilon(B);
    const auto s = tasks::taskScaling(a, b, B, eps);
    double best = -1;
    for (int k = 0; k <= 100000; ++k) {
      const double sk = k / 100000.0;
      if (tasks::withinBounds(sk * a + b, B, eps)) best = sk;
    }
    if (best < 0) {
      CHECK_FALSE(s.feasible);
      CHECK(s.scale == 0);
    } else {
      CHECK(s.feasible);
      CHECK(s.scale >= best - 1e-12);
      CHECK(s.scale <= best + 1e-5);
      CHECK(tasks::withinBounds(s.scale * a + b, B, 1e-9));
      scaled += s.scale < 1;
    }
  }
  CHECK(scaled > 20);  // the scan exercised real scaling
}

TEST_CASE("SNS respects every bound and never scales more than needed (brute-force scan of s)", "[redundancy]") {
  std::mt19937 rng(17);
  std::uniform_real_distribution<double> u(0.2, 1.0);
  int saturatedCases = 0, scaledCases = 0;
  for (int trial = 0; trial < 300; ++trial) {
    const int n = 3 + trial % 5, m = 1 + trial % 2;
    const Eigen::MatrixXd J = randomMatrix(rng, m, n);
    const Eigen::VectorXd t = 2.5 * randomMatrix(rng, m, 1);
    const Eigen::VectorXd h = trial % 3 == 0 ? Eigen::VectorXd(0.2 * randomMatrix(rng, m, 1)) : Eigen::VectorXd::Zero(m);
    tasks::Bounds B{Eigen::VectorXd(n), Eigen::VectorXd(n)};
    for (int i = 0; i < n; ++i) B.hi[i] = u(rng), B.lo[i] = -u(rng);
    const auto r = tasks::saturationInNullSpace(J, t, h, B, 1e-9);
    if (!r.feasible) continue;
    CHECK(tasks::withinBounds(r.x, B, 1e-9));
    CHECK((J * r.x - (r.scale * t - h)).norm() < 1e-8);  // the task, scaled by s (never the drift)
    saturatedCases += !r.saturated.empty();
    // With the saturated set of the solution, no larger s is feasible: x(s) = xN + (J W)# (s t - h - J xN).
    Eigen::MatrixXd JW = J;
    Eigen::VectorXd xN = Eigen::VectorXd::Zero(n);
    for (int j : r.saturated) JW.col(j).setZero(), xN[j] = r.x[j];
    const Eigen::MatrixXd JWp = JW.completeOrthogonalDecomposition().pseudoInverse();
    if (r.scale < 1) {
      ++scaledCases;
      for (int k = 1; k <= 1000; ++k) {
        const double s = r.scale + (1 - r.scale) * k / 1000.0;
        if (s - r.scale < 1e-6) continue;
        const Eigen::VectorXd x = xN + JWp * (s * t - h - J * xN);
        CHECK_FALSE(tasks::withinBounds(x, B, 1e-9));
      }
    }
  }
  CHECK(saturatedCases > 30);
  CHECK(scaledCases > 10);
}

TEST_CASE("SNS returns the plain pseudoinverse solution when it is within the bounds", "[redundancy]") {
  const Eigen::MatrixXd J = (Eigen::MatrixXd(1, 3) << 1, 1, 1).finished();
  const Eigen::VectorXd t = Eigen::VectorXd::Constant(1, 0.3);
  tasks::Bounds B{Eigen::VectorXd::Constant(3, -1), Eigen::VectorXd::Constant(3, 1)};
  const auto r = tasks::saturationInNullSpace(J, t, Eigen::VectorXd::Zero(1), B, 1e-9);
  CHECK(r.scale == 1);
  CHECK(r.saturated.empty());
  CHECK((r.x - Eigen::VectorXd::Constant(3, 0.1)).norm() < 1e-14);
}

TEST_CASE("SNS saturates the overdriven joint and redistributes the motion (1x3 example by hand)", "[redundancy]") {
  // J = (1 2 1), v = 3: pinv gives (0.5, 1, 0.5); joint 2 limited to 0.5 -> saturate it at 0.5,
  // the rest J_13 x_13 = 3 - 2*0.5 = 2 with minimum norm: x1 = x3 = 1 (within |x| <= 1.2).
  const Eigen::MatrixXd J = (Eigen::MatrixXd(1, 3) << 1, 2, 1).finished();
  tasks::Bounds B{Eigen::Vector3d(-1.2, -0.5, -1.2), Eigen::Vector3d(1.2, 0.5, 1.2)};
  const auto r = tasks::saturationInNullSpace(J, Eigen::VectorXd::Constant(1, 3), Eigen::VectorXd::Zero(1), B, 1e-9);
  CHECK(r.scale == 1);
  CHECK(r.saturated == std::vector<int>{1});
  CHECK((r.x - Eigen::Vector3d(1, 0.5, 1)).norm() < 1e-12);
}

TEST_CASE("The automatic RG split is the column subset with the largest |det J_a|", "[redundancy]") {
  std::mt19937 rng(23);
  for (int trial = 0; trial < 30; ++trial) {
    const int n = 4, m = 2;
    const Eigen::MatrixXd J = randomMatrix(rng, m, n);
    const auto a = tasks::automaticSplit(J);
    double best = 0;
    for (int i = 0; i < n; ++i)
      for (int j = i + 1; j < n; ++j) {
        Eigen::Matrix2d Ja;
        Ja << J.col(i), J.col(j);
        best = std::max(best, std::fabs(Ja.determinant()));
      }
    Eigen::Matrix2d Ja;
    Ja << J.col(a[0]), J.col(a[1]);
    CHECK(std::fabs(Ja.determinant()) == Approx(best).epsilon(1e-12));
    const Eigen::VectorXd v = randomMatrix(rng, m, 1), x0 = randomMatrix(rng, n, 1);
    const auto rg = tasks::reducedGradient(J, v, x0, a);
    CHECK((J * rg.x - v).norm() < 1e-10);
    CHECK((J * rg.xNull).norm() < 1e-10);
    // qdot_b = F^T qdot0 with F = [-J_a^-1 J_b; I], written out for the split
    Eigen::MatrixXd Jb(m, n - m);
    for (int k = 0; k < n - m; ++k) Jb.col(k) = J.col(rg.b[static_cast<std::size_t>(k)]);
    const Eigen::MatrixXd G = -(Ja.inverse() * Jb);
    Eigen::VectorXd x0a(m), x0b(n - m);
    for (int k = 0; k < m; ++k) x0a[k] = x0[a[static_cast<std::size_t>(k)]];
    for (int k = 0; k < n - m; ++k) x0b[k] = x0[rg.b[static_cast<std::size_t>(k)]];
    CHECK((rg.xb - (G.transpose() * x0a + x0b)).norm() < 1e-10);
  }
}

TEST_CASE("Every objective gradient agrees with central finite differences of H", "[redundancy]") {
  const json requests = json::array(
      {{{"name", "range"}, {"task", "e"},
        {"null", {{"objective", {{"type", "joint_range"}, {"q_min", {-1, -2, nullptr}}, {"q_max", {1.5, 2, nullptr}}}}, {"goal", "min"}}}},
       {{"name", "manip"}, {"task", "e"}, {"null", {{"objective", {{"type", "manipulability"}}}, {"goal", "max"}}}},
       {{"name", "obst"}, {"task", "e"},
        {"null", {{"objective", {{"type", "obstacle"}, {"link", 2}, {"at", 0.5}, {"point", {1.2, 1.1}}, {"radius", 0.1}}}, {"goal", "max"}}}},
       {{"name", "pot"}, {"task", "e"}, {"null", {{"objective", {{"type", "potential"}}}, {"goal", "min"}}}},
       {{"name", "expr"}, {"task", "e"}, {"null", {{"objective", {{"type", "expression"}, {"H", "sin(q1)*q2^2 + cos(q3 - q1)"}}}, {"goal", "min"}}}}});
  const Eigen::Vector3d q(0.3, 0.9, -0.6);
  io::Node dummy(json::object(), "");
  auto caseAt = [&](const Eigen::Vector3d& qq) {
    const json j = threeR(requests, json::array({qq[0], qq[1], qq[2]}));
    io::Node root(j, "");
    return tasks::readTasksCase(root);
  };
  const tasks::TasksCase c0 = caseAt(q);
  for (const auto& r : c0.requests) {
    INFO(r.name);
    const auto& spec = *r.null->objective;
    const auto g = tasks::evaluateObjective(spec, c0, r.task, 1e-9);
    const double h = 1e-6;
    for (int i = 0; i < 3; ++i) {
      Eigen::Vector3d qp = q, qm = q;
      qp[i] += h, qm[i] -= h;
      const double fd = (tasks::evaluateObjective(spec, caseAt(qp), r.task, 1e-9).value -
                         tasks::evaluateObjective(spec, caseAt(qm), r.task, 1e-9).value) / (2 * h);
      CHECK(g.gradient[i] == Approx(fd).margin(1e-6));
    }
  }
}

TEST_CASE("The potential objective's gradient is the gravity vector g(q) of the numeric model", "[redundancy]") {
  const json j = threeR(json::array({{{"name", "pot"}, {"task", "e"}, {"null", {{"objective", {{"type", "potential"}}}, {"goal", "min"}, {"step", 2}}}}}));
  const json out = solve(j);
  model::NumericRobot nr;
  for (auto [l, m, dc, I] : {std::array<double, 4>{1, 2, 0.5, 0.2}, {1, 1.5, 0.5, 0.1}, {0.5, 1, 0.25, 0.05}}) {
    model::NumericJoint nj;
    nj.l = l, nj.m = m, nj.dc = dc, nj.I = I;
    nr.joints.push_back(nj);
  }
  nr.gravity = {0, -9.81};
  model::NumericWorkspace ws(nr);
  Eigen::VectorXd g;
  model::gravityVector(nr, Eigen::Vector3d(0.3, 0.9, -0.6), ws, g);
  const json& r = out["numeric"]["redundancy"]["pot"];
  CHECK((vec(r["grad_H"]) - g).norm() < 1e-9);
  CHECK((vec(r["qdot0"]) + 2 * g).norm() < 1e-9);  // goal min, step 2: qdot0 = -2 g(q)
}

TEST_CASE("tasks requests report pg, rg and sns under numeric.redundancy.<name>", "[redundancy]") {
  const json j = threeR(json::array(
      {{{"name", "pg"}, {"task", "e"}, {"weights", "M"}, {"null", {{"vector", {1, 0, -1}}}}},
       {{"name", "rg"}, {"task", "e"}, {"method", "rg"}, {"null", {{"objective", {{"type", "expression"}, {"H", "q2^2/2"}}}, {"goal", "min"}}}},
       {{"name", "sns"}, {"task", "e"}, {"method", "sns"}, {"qdot_max", 0.3}},
       {{"name", "ax"}, {"task", "x"}, {"qdot_max", {0.1, nullptr, 0.2}}}}));
  const json out = solve(j);
  const json& R = out["numeric"]["redundancy"];
  const Eigen::Vector2d v(0.4, -0.3);
  CHECK(R["pg"]["method"] == "pg");
  CHECK(R["pg"]["task"] == "e");
  CHECK(R["pg"]["weights"].size() == 3);
  CHECK(vec(R["pg"]["errors"]["e"]).norm() < 1e-10);
  // rg: qdot_b = F^T qdot0 and qdot0 = -grad(q2^2/2) = (0, -q2, 0)
  CHECK(R["rg"]["split"]["a"].size() == 2);
  CHECK(R["rg"]["reduced_gradient"].size() == 1);
  CHECK(vec(R["rg"]["errors"]["e"]).norm() < 1e-10);
  CHECK((vec(R["rg"]["qdot0"]) - Eigen::Vector3d(0, -0.9, 0)).norm() < 1e-12);
  CHECK_THAT(out["symbolic"]["redundancy"]["rg"]["H"].get<std::string>(), Catch::Contains("q2**2"));
  // sns: within |qdot_i| <= 0.3
  CHECK(vec(R["sns"]["qdot"]).cwiseAbs().maxCoeff() <= 0.3 + 1e-9);
  CHECK(R["sns"]["feasible"].is_boolean());
  // the task check is a verdict: holds where the error vanishes, fails (the note says why) where it does not
  for (const char* name : {"pg", "rg", "sns", "ax"}) {
    INFO(name);
    const std::string verdict = out["checks"]["redundancy"][name]["task"];
    const double err = vec(R[name]["errors"][R[name]["task"].get<std::string>()]).norm();
    CHECK(verdict == (err < 1e-9 ? "holds" : "fails"));
  }
  // the axis task is one row; null = no bound
  CHECK(json::parse(out.dump())["numeric"]["redundancy"]["ax"]["bounds"]["max"][1].is_null());  // no bound
  CHECK(vec(R["ax"]["qdot"]).cwiseAbs().maxCoeff() <= 0.2 + 1e-9);
  CHECK(out["numeric"]["jacobians"]["x"].size() == 1);
}

TEST_CASE("Section 6 errors of the velocity level name the path and say what is wrong", "[redundancy][errors]") {
  auto err = [](const json& req) { return errorOf(threeR(json::array({req}))); };
  CHECK(err({{"name", "a"}, {"task", "e>x"}}) == "redundancy[0].task: expected one level (tasks joined by '+'), got a priority scheme");
  CHECK(err({{"name", "a"}, {"task", "e+y"}}) == "redundancy[0].task: unknown task 'y' in 'e+y'");
  CHECK(errorOf(threeR(json::array({{{"name", "pg"}, {"task", "e"}}, {{"name", "pg"}, {"task", "e"}}}))) ==
        "redundancy[1].name: 'pg' is given twice");
  CHECK(err({{"name", "a"}, {"task", "e"}, {"null", {{"objective", {{"type", "manipulability"}}}, {"goal", "up"}}}}) ==
        "redundancy[0].null.goal: expected \"min\" or \"max\"");
  CHECK(errorOf(threeR(json::array({{{"name", "a"}, {"task", "e"}, {"null", {{"objective", {{"type", "manipulability"}}}, {"goal", "max"}}}}}),
                       json::array({0.3, 0, 0}))) ==
        "redundancy[0].null.objective: the manipulability gradient is undefined at a singular configuration (det(J J^T) = 0)");
  CHECK(err({{"name", "a"}, {"task", "e"},
             {"null", {{"objective", {{"type", "obstacle"}, {"link", 1}, {"point", {"cos(0.3)", "sin(0.3)"}}}}, {"goal", "max"}}}}) ==
        "redundancy[0].null.objective: the robot point coincides with the obstacle point (gradient undefined)");
  CHECK(err({{"name", "a"}, {"task", "e"}, {"null", {{"damping", 2}}}}) ==
        "redundancy[0].null.damping: null-space damping -Kv qdot is an acceleration-level term");
  CHECK(err({{"name", "a"}, {"task", "e+x"}, {"method", "rg"}}) == "redundancy[0].task: RG needs a full-row-rank task Jacobian");
  CHECK(errorOf(threeR(json::array({{{"name", "a"}, {"task", "e"}, {"method", "rg"}, {"split", {2, 3}}}}), json::array({0.3, 0.9, 0}))) ==
        "redundancy[0].split: J_a (joints [2, 3]) is singular");
  CHECK(err({{"name", "a"}, {"task", "e"}, {"method", "sns"}}) == "redundancy[0].qdot_max: SNS needs joint velocity bounds");
  json noMass = threeR(json::array({{{"name", "a"}, {"task", "e"}, {"weights", "M"}}}));
  noMass["robot"]["joints"][1].erase("m");
  CHECK(errorOf(noMass) == "redundancy[0].weights: needs the robot's masses (every joint needs \"m\")");
  CHECK(err({{"name", "a"}}) == "redundancy[0].task: missing field (the case has several tasks: name the primary task, e.g. \"e+x\")");
  CHECK(err({{"name", "a"}, {"task", "e"}, {"method", "rg"}, {"qdot_max", 1}}) ==
        "redundancy[0]: joint bounds are used by methods \"pg\" (task scaling) and \"sns\" only");
}

TEST_CASE("The CLI reports a bad redundancy request as FILE: path: message with exit status 1", "[redundancy][errors][cli]") {
  const std::string path = testing::tempCase("redundancy_bad", threeR(json::array({{{"name", "a"}, {"task", "e>x"}}})).dump());
  const auto r = testing::runRobosolve("tasks " + path);
  CHECK(r.status == 1);
  CHECK(r.err == path + ": redundancy[0].task: expected one level (tasks joined by '+'), got a priority scheme\n");
}

TEST_CASE("tasks --plot draws a redundancy request: its obstacle and the null-space velocities of the link tips", "[redundancy][plot][cli]") {
  const std::string svg = "/tmp/robosolve_redundancy_plot_" + std::to_string(::getpid()) + ".svg";
  const auto r = testing::runRobosolve("tasks --plot " + svg + " --plot-request obstacle " + std::string(ROBOSOLVE_SOURCE_DIR) +
                                       "/cases/redundancy/3r-pg-objectives.json");
  REQUIRE(r.status == 0);
  const std::string text = testing::slurp(svg);
  CHECK(text.find("class=\"obstacle\"") != std::string::npos);
  CHECK(text.find("data-task=\"n1\"") != std::string::npos);  // tip of link 1 moved by qdot_null
  CHECK(text.find("task-arrow achieved") != std::string::npos);
  std::remove(svg.c_str());
  const auto bad = testing::runRobosolve("tasks --plot " + svg + " --plot-request nope " + std::string(ROBOSOLVE_SOURCE_DIR) +
                                         "/cases/redundancy/3r-pg-objectives.json");
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Catch::Contains("--plot-request: no redundancy request named 'nope'"));
}

TEST_CASE("acceleration --plot names the desired accelerations a, in m/s^2, and never a velocity v", "[redundancy][plot][cli]") {
  const std::string svg = "/tmp/robosolve_acceleration_plot_" + std::to_string(::getpid()) + ".svg";
  const auto r = testing::runRobosolve("solve --plot " + svg + " " + std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/redundancy/3r-acceleration.json");
  REQUIRE(r.status == 0);
  const std::string text = testing::slurp(svg);
  CHECK_THAT(text, Catch::Contains("desired a = (0.500, -0.200) m/s^2"));
  CHECK_THAT(text, !Catch::Contains("desired v"));
  std::remove(svg.c_str());
}
