// Task-priority redundancy resolution: the exam case number by number, the scheme grammar, the
// pseudoinverse toolbox, and properties on random robots/tasks (fixed seeds).
#include <catch2/catch.hpp>

#include <cmath>
#include <functional>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/LU>
#include <Eigen/QR>

#include "robosolve/core/linalg.hpp"
#include "robosolve/problems/task_space/priority.hpp"

using namespace robosolve;
using tasks::Options;
using tasks::parseScheme;
using tasks::Solution;
using tasks::Task;
using tasks::taskPrioritySolve;

namespace {

constexpr double kPrinted = 5e-5;  // the exam prints 4 decimals (and its inputs are rounded)

void checkNear(const Eigen::VectorXd& actual, const std::vector<double>& expected, double tol = kPrinted) {
  REQUIRE(actual.size() == static_cast<Eigen::Index>(expected.size()));
  for (std::size_t i = 0; i < expected.size(); ++i) {
    INFO("entry " << i << " of (" << actual.transpose() << ")");
    CHECK(actual(static_cast<Eigen::Index>(i)) == Approx(expected[i]).margin(tol));
  }
}

/// 4R planar arm, absolute link angles, unit links: J_e of the tip, J_t of the second joint's tip.
std::vector<Task> examTasks(const Eigen::Vector4d& q) {
  Eigen::MatrixXd Je(2, 4), Jt = Eigen::MatrixXd::Zero(2, 4);
  for (int i = 0; i < 4; ++i) {
    Je(0, i) = -std::sin(q(i));
    Je(1, i) = std::cos(q(i));
  }
  Jt.leftCols(2) = Je.leftCols(2);
  return {{"e", Je, Eigen::Vector2d(0.4330, -0.75)}, {"t", Jt, Eigen::Vector2d(-0.5, 0.8660)}};
}

std::vector<Task> examTasks() { return examTasks(Eigen::Vector4d(0, M_PI / 6, -M_PI / 3, -M_PI / 3)); }

Solution solve(const std::vector<Task>& ts, const std::string& scheme, const Options& options = {}) {
  std::vector<std::string> names;
  for (const Task& t : ts) names.push_back(t.name);
  return taskPrioritySolve(ts, parseScheme(scheme, names), options);
}

struct Random {
  std::mt19937 gen;
  explicit Random(unsigned seed) : gen(seed) {}
  Eigen::MatrixXd matrix(Eigen::Index r, Eigen::Index c) {
    std::normal_distribution<double> d;
    Eigen::MatrixXd m(r, c);
    for (Eigen::Index j = 0; j < c; ++j)
      for (Eigen::Index i = 0; i < r; ++i) m(i, j) = d(gen);
    return m;
  }
  Eigen::VectorXd vector(Eigen::Index r) { return matrix(r, 1); }
  Eigen::MatrixXd spd(Eigen::Index n) {
    const Eigen::MatrixXd A = matrix(n, n);
    return A * A.transpose() + 0.5 * Eigen::MatrixXd::Identity(n, n);
  }
  int integer(int lo, int hi) { return std::uniform_int_distribution<int>(lo, hi)(gen); }
  /// Tasks named a, b, c, ... with the given row counts on n joints.
  std::vector<Task> tasks(Eigen::Index n, const std::vector<int>& rows) {
    std::vector<Task> out;
    for (std::size_t i = 0; i < rows.size(); ++i)
      out.push_back({std::string(1, static_cast<char>('a' + i)), matrix(rows[i], n), vector(rows[i])});
    return out;
  }
};

std::string messageOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const std::invalid_argument& e) {
    return e.what();
  }
  return "<no exception>";
}

}  // namespace

// ---------------------------------------------------------------------------------------------------------
// The exam case: 4R planar arm at q0 = (0, pi/6, -pi/3, -pi/3), end-effector task e and tip-of-link-2 task t.

TEST_CASE("The exam arm has task ranks 2 and 2 and stacked rank 3 < 4: an algorithmic singularity",
          "[tasks][exam]") {
  const auto ts = examTasks();
  const auto a = tasks::analyzeTasks(ts, tasks::rankTolerance(ts, {}));
  CHECK(a.ranks.at("e") == 2);
  CHECK(a.ranks.at("t") == 2);
  CHECK(a.stackedRank == 3);
  REQUIRE(a.singularities.size() == 1);
  CHECK(a.singularities[0] == "rank of the stacked Jacobian = 3 < 4: algorithmic singularity");
}

TEST_CASE("The default schemes of the exam are e, t, e+t, e>t, t>e", "[tasks][exam]") {
  CHECK(tasks::defaultSchemes({"e", "t"}) == std::vector<std::string>{"e", "t", "e+t", "e>t", "t>e"});
}

TEST_CASE("Scheme e executes the end-effector task exactly and misses the tip task by 1.8767", "[tasks][exam]") {
  const auto s = solve(examTasks(), "e");
  checkNear(s.qdot, {-0.4, -0.5196, 0.1, 0.1});
  checkNear(s.errors.at("e"), {0, 0});
  checkNear(s.errors.at("t"), {-0.7598, 1.7160});
  CHECK(s.errorNorms.at("t") == Approx(1.8767).margin(kPrinted));
  CHECK(s.totalErrorNorm == Approx(1.8767).margin(kPrinted));
  CHECK(s.notes.empty());
}

TEST_CASE("Scheme t executes the tip task exactly and misses the end-effector task by 1.8660", "[tasks][exam]") {
  const auto s = solve(examTasks(), "t");
  checkNear(s.qdot, {0, 1, 0, 0});
  checkNear(s.errors.at("t"), {0, 0});
  checkNear(s.errors.at("e"), {0.9330, -1.6160});
  CHECK(s.errorNorms.at("e") == Approx(1.8660).margin(kPrinted));
  CHECK(s.totalErrorNorm == Approx(1.8660).margin(kPrinted));
}

TEST_CASE("Scheme e+t is the least-squares compromise with total error 1.3195", "[tasks][exam]") {
  const auto s = solve(examTasks(), "e+t");
  checkNear(s.qdot, {0, 0.0670, 0, 0});
  checkNear(s.errors.at("e"), {0.4665, -0.8080});
  checkNear(s.errors.at("t"), {-0.4665, 0.8080});
  CHECK(s.totalErrorNorm == Approx(1.3195).margin(kPrinted));
  REQUIRE(s.levels.size() == 1);
  CHECK(s.levels[0].rankJ == 3);
  CHECK(s.levels[0].rankProj == 3);
  CHECK_FALSE(s.levels[0].fullyExecutable);
  CHECK(s.notes == std::vector<std::string>{"level 1 (e+t): J_{e+t} has rank 3 < 4: tasks only partially executable"});
}

TEST_CASE("Scheme e>t keeps the end-effector task exact and executes the tip task only partially",
          "[tasks][exam]") {
  const auto s = solve(examTasks(), "e>t");
  checkNear(s.qdot, {0, -0.8660, 0, 0});
  checkNear(s.errors.at("e"), {0, 0});
  checkNear(s.errors.at("t"), {-0.9330, 1.6160});
  CHECK(s.totalErrorNorm == Approx(1.8660).margin(kPrinted));
  REQUIRE(s.levels.size() == 2);
  CHECK(s.levels[0].rankProj == 2);
  CHECK(s.levels[0].fullyExecutable);
  CHECK(s.levels[1].rankJ == 2);
  CHECK(s.levels[1].rankProj == 1);
  CHECK(s.levels[1].feasible);
  CHECK_FALSE(s.levels[1].fullyExecutable);
  CHECK(s.notes == std::vector<std::string>{"level 2 (t): J_t P_1 has rank 1 < 2: task only partially executable"});
}

TEST_CASE("Scheme t>e keeps the tip task exact and cannot improve the end-effector task", "[tasks][exam]") {
  const auto s = solve(examTasks(), "t>e");
  checkNear(s.qdot, {0, 1, 0, 0});
  checkNear(s.errors.at("t"), {0, 0});
  checkNear(s.errors.at("e"), {0.9330, -1.6160});
  CHECK(s.totalErrorNorm == Approx(1.8660).margin(kPrinted));
  CHECK(s.levels[1].rankProj == 1);
  CHECK(s.notes == std::vector<std::string>{"level 2 (e): J_e P_1 has rank 1 < 2: task only partially executable"});
}

TEST_CASE("In scheme e>t the singular value of J_t P_1 that is zero in exact arithmetic counts as zero",
          "[tasks][exam]") {
  const auto s = solve(examTasks(), "e>t");
  const auto& l2 = s.levels[1];
  const Eigen::VectorXd sv = core::pseudoInverse(l2.Jproj, 0.0).singularValues;
  CHECK(sv(1) < 1e-14);  // rounding level, not an exact zero
  CHECK(l2.rankProj == 1);
  CHECK(l2.JprojPinv.norm() < 10.0);  // 1 / sigma_1 only: no 1 / 1e-16
  CHECK(s.qdot.norm() < 2.0);
}

TEST_CASE("analyzeTasks reports a kinematic singularity naming the task", "[tasks]") {
  const auto ts = examTasks(Eigen::Vector4d::Zero());  // stretched arm: J_e has rank 1
  const auto a = tasks::analyzeTasks(ts, tasks::rankTolerance(ts, {}));
  CHECK(a.ranks.at("e") == 1);
  CHECK(a.ranks.at("t") == 1);
  CHECK(a.stackedRank == 2);  // rows (1,1,1,1) and (1,1,0,0)
  CHECK(a.singularities == std::vector<std::string>{"task 'e': rank J_e = 1 < 2 rows: kinematic singularity",
                                                    "task 't': rank J_t = 1 < 2 rows: kinematic singularity"});
}

TEST_CASE("A task left out of the scheme still has its error reported", "[tasks]") {
  Random rnd(7);
  const auto ts = rnd.tasks(6, {2, 3, 2});
  const auto s = solve(ts, "b");
  REQUIRE(s.errors.size() == 3);
  for (const Task& t : ts) {
    CHECK((s.errors.at(t.name) - (t.v - t.J * s.qdot)).norm() < 1e-12);
    CHECK(s.errorNorms.at(t.name) == Approx(s.errors.at(t.name).norm()));
  }
  const double total = std::sqrt(std::pow(s.errorNorms.at("a"), 2) + std::pow(s.errorNorms.at("b"), 2) +
                                 std::pow(s.errorNorms.at("c"), 2));
  CHECK(s.totalErrorNorm == Approx(total));
}

// ---------------------------------------------------------------------------------------------------------
// Scheme grammar.

TEST_CASE("parseScheme reads '>' as priority levels and '+' as tasks stacked in one level", "[tasks][scheme]") {
  const auto s = parseScheme("a>b+c>d", {"a", "b", "c", "d"});
  CHECK(s.text == "a>b+c>d");
  CHECK(s.levels == std::vector<std::vector<std::string>>{{"a"}, {"b", "c"}, {"d"}});
  CHECK(parseScheme("e", {"e", "t"}).levels == std::vector<std::vector<std::string>>{{"e"}});
}

TEST_CASE("parseScheme ignores spaces and gives the canonical text", "[tasks][scheme]") {
  const auto s = parseScheme("  ee_1 +t2 >  _x ", {"ee_1", "t2", "_x"});
  CHECK(s.text == "ee_1+t2>_x");
  CHECK(s.levels == std::vector<std::vector<std::string>>{{"ee_1", "t2"}, {"_x"}});
}

TEST_CASE("parseScheme rejects bad schemes with a one-line message", "[tasks][scheme]") {
  const std::vector<std::string> known{"e", "t"};
  const auto msg = [&](const std::string& s) { return messageOf([&] { parseScheme(s, known); }); };
  CHECK(msg("e>x") == "unknown task 'x' in scheme 'e>x'");
  CHECK(msg("e>>t") == "empty level in scheme 'e>>t'");
  CHECK(msg(">e") == "empty level in scheme '>e'");
  CHECK(msg("e>") == "empty level in scheme 'e>'");
  CHECK(msg("e>e") == "task 'e' appears twice in scheme 'e>e'");
  CHECK(msg("e+e") == "task 'e' appears twice in scheme 'e+e'");
  CHECK(msg("e++t") == "missing task name after '+' in scheme 'e++t'");
  CHECK(msg("+e") == "missing task name before '+' in scheme '+e'");
  CHECK(msg("e+>t") == "missing task name after '+' in scheme 'e+>t'");
  CHECK(msg("e t") == "missing '+' or '>' between 'e' and 't' in scheme 'e t'");
  CHECK(msg("e,t") == "unexpected character ',' in scheme 'e,t'");
  CHECK(msg("2e") == "unexpected character '2' in scheme '2e'");
  CHECK(msg("  ") == "empty scheme '  '");
}

TEST_CASE("defaultSchemes lists every task alone, the stack and every order of up to 4 tasks", "[tasks][scheme]") {
  CHECK(tasks::defaultSchemes({"e"}) == std::vector<std::string>{"e"});
  const auto three = tasks::defaultSchemes({"a", "b", "c"});
  CHECK(three == std::vector<std::string>{"a", "b", "c", "a+b+c", "a>b>c", "a>c>b", "b>a>c", "b>c>a", "c>a>b",
                                          "c>b>a"});
  CHECK(tasks::defaultSchemes({"a", "b", "c", "d"}).size() == 4 + 1 + 24);
}

TEST_CASE("defaultSchemes beyond 4 tasks keeps only the given order and its reverse", "[tasks][scheme]") {
  CHECK(tasks::defaultSchemes({"a", "b", "c", "d", "e"}) ==
        std::vector<std::string>{"a", "b", "c", "d", "e", "a+b+c+d+e", "a>b>c>d>e", "e>d>c>b>a"});
  CHECK_THROWS_AS(tasks::defaultSchemes({"a", "a"}), std::invalid_argument);
  CHECK_THROWS_AS(tasks::defaultSchemes({"a", "1b"}), std::invalid_argument);
}

TEST_CASE("Every default scheme parses back with the same text", "[tasks][scheme]") {
  const std::vector<std::string> names{"e", "t", "o"};
  for (const auto& s : tasks::defaultSchemes(names)) CHECK(parseScheme(s, names).text == s);
}

// ---------------------------------------------------------------------------------------------------------
// The pseudoinverse toolbox.

TEST_CASE("pseudoInverse satisfies the Penrose conditions and drops singular values at or below the tolerance",
          "[linalg]") {
  Random rnd(1);
  const Eigen::MatrixXd A = rnd.matrix(5, 3) * rnd.matrix(3, 7);  // 5 x 7 of rank 3
  const core::Pinv p = core::pseudoInverse(A, core::defaultRankTolerance(core::largestSingularValue(A)));
  CHECK(p.rank == 3);
  CHECK(p.singularValues.size() == 5);
  const Eigen::MatrixXd& X = p.pinv;
  CHECK((A * X * A - A).norm() < 1e-10);
  CHECK((X * A * X - X).norm() < 1e-10);
  CHECK(((A * X).transpose() - A * X).norm() < 1e-10);
  CHECK(((X * A).transpose() - X * A).norm() < 1e-10);
  // A singular value equal to the tolerance is zero.
  const Eigen::MatrixXd D = Eigen::Vector3d(2.0, 1.0, 0.5).asDiagonal();
  CHECK(core::pseudoInverse(D, 0.5).rank == 2);
  CHECK(core::pseudoInverse(D, 0.5).pinv(2, 2) == 0.0);
  CHECK(core::numericalRank(D, 0.5) == 2);
  CHECK(core::numericalRank(D, 0.49) == 3);
}

TEST_CASE("defaultRankTolerance is 1e-9 times the largest singular value and at least 1e-9", "[linalg]") {
  CHECK(core::defaultRankTolerance(0.01) == Approx(1e-9));
  CHECK(core::defaultRankTolerance(250.0) == Approx(2.5e-7));
}

TEST_CASE("dampedPseudoInverse is A^T (A A^T + lambda^2 I)^-1 and tends to the pseudoinverse", "[linalg]") {
  Random rnd(2);
  const Eigen::MatrixXd A = rnd.matrix(3, 6);
  const double lambda = 0.3;
  const Eigen::MatrixXd ref =
      A.transpose() * (A * A.transpose() + lambda * lambda * Eigen::MatrixXd::Identity(3, 3)).inverse();
  CHECK((core::dampedPseudoInverse(A, lambda) - ref).norm() < 1e-12);
  CHECK((core::truncatedDampedPseudoInverse(A, lambda, 1e-9).pinv - ref).norm() < 1e-12);
  CHECK((core::dampedPseudoInverse(A, 1e-7) - core::pseudoInverse(A, 1e-9).pinv).norm() < 1e-10);
  CHECK_THROWS_AS(core::dampedPseudoInverse(A, -1.0), std::invalid_argument);
}

TEST_CASE("nullSpaceProjector is idempotent, symmetric and annihilated by A", "[linalg]") {
  Random rnd(3);
  const Eigen::MatrixXd A = rnd.matrix(3, 7);
  const Eigen::MatrixXd P = core::nullSpaceProjector(A, core::pseudoInverse(A, 1e-9));
  CHECK((A * P).norm() < 1e-12);
  CHECK((P * P - P).norm() < 1e-12);
  CHECK((P - P.transpose()).norm() < 1e-12);
  CHECK(std::abs(P.trace() - 4.0) < 1e-12);
}

TEST_CASE("weightedPseudoInverse is W^-1 J^T (J W^-1 J^T)^-1 for a full-row-rank J", "[linalg]") {
  Random rnd(4);
  const Eigen::MatrixXd J = rnd.matrix(3, 6), W = rnd.spd(6);
  const Eigen::MatrixXd Wi = W.inverse();
  const Eigen::MatrixXd ref = Wi * J.transpose() * (J * Wi * J.transpose()).inverse();
  const core::Pinv p = core::weightedPseudoInverse(J, W, 1e-9);
  CHECK(p.rank == 3);
  CHECK((p.pinv - ref).norm() < 1e-9 * ref.norm());
}

TEST_CASE("weightedPseudoInverse rejects a weight matrix that is not symmetric positive definite", "[linalg]") {
  const Eigen::MatrixXd J = Eigen::MatrixXd::Identity(2, 3);
  const Eigen::MatrixXd indefinite = Eigen::Vector3d(1.0, -1.0, 2.0).asDiagonal();
  Eigen::MatrixXd unsymmetric = Eigen::MatrixXd::Identity(3, 3);
  unsymmetric(0, 1) = 0.5;
  CHECK(messageOf([&] { core::weightedPseudoInverse(J, indefinite, 1e-9); }) ==
        "weight matrix is not positive definite");
  CHECK(messageOf([&] { core::weightedPseudoInverse(J, unsymmetric, 1e-9); }) == "weight matrix is not symmetric");
  CHECK_THROWS_AS(core::weightedPseudoInverse(J, Eigen::MatrixXd::Identity(2, 2), 1e-9), std::invalid_argument);
}

// ---------------------------------------------------------------------------------------------------------
// Properties on random robots and tasks.

TEST_CASE("The minimum-norm solution of a full-row-rank task executes it and has no null-space component",
          "[tasks][property]") {
  for (unsigned seed = 0; seed < 25; ++seed) {
    Random rnd(100 + seed);
    const int n = rnd.integer(2, 12), m = rnd.integer(1, n);
    const auto ts = rnd.tasks(n, {m});
    const auto s = solve(ts, "a");
    INFO("seed " << seed << ", n = " << n << ", m = " << m);
    CHECK(s.levels[0].fullyExecutable);
    CHECK((ts[0].J * s.qdot - ts[0].v).norm() < 1e-10 * (1 + ts[0].v.norm()));
    CHECK((s.levels[0].P * s.qdot).norm() < 1e-10 * (1 + s.qdot.norm()));
    CHECK(s.totalErrorNorm < 1e-10 * (1 + ts[0].v.norm()));
  }
}

TEST_CASE("The top-priority task is executed exactly whenever it is feasible", "[tasks][property]") {
  for (unsigned seed = 0; seed < 25; ++seed) {
    Random rnd(200 + seed);
    const int n = rnd.integer(3, 10);
    const int m1 = rnd.integer(1, n);
    const auto ts = rnd.tasks(n, {m1, rnd.integer(1, n), rnd.integer(1, n)});  // rows together exceed n
    INFO("seed " << seed << ", n = " << n);
    for (const std::string scheme : {"a>b>c", "a>c>b", "a>b+c"}) {
      const auto s = solve(ts, scheme);
      CHECK(s.levels[0].fullyExecutable);
      CHECK(s.errorNorms.at("a") < 1e-9 * (1 + ts[0].v.norm()));
    }
    const Eigen::MatrixXd W = rnd.spd(n);
    CHECK(solve(ts, "a>b>c", {std::nullopt, W, std::nullopt}).errorNorms.at("a") < 1e-9 * (1 + ts[0].v.norm()));
  }
}

TEST_CASE("A lower priority level never changes the errors of the higher levels", "[tasks][property]") {
  for (unsigned seed = 0; seed < 25; ++seed) {
    Random rnd(300 + seed);
    const int n = rnd.integer(4, 12);
    const auto ts = rnd.tasks(n, {rnd.integer(1, 3), rnd.integer(1, 3), rnd.integer(1, 4), rnd.integer(1, n)});
    std::vector<Options> variants(3);
    variants[1].damping = 0.1;
    variants[2].weights = rnd.spd(n);
    INFO("seed " << seed << ", n = " << n);
    for (const Options& o : variants) {
      const auto top = solve(ts, "a>b+c", o);
      const auto all = solve(ts, "a>b+c>d", o);
      for (const std::string name : {"a", "b", "c"})
        CHECK((top.errors.at(name) - all.errors.at(name)).norm() < 1e-9 * (1 + top.errors.at(name).norm()));
      const auto one = solve(ts, "a", o);
      CHECK((one.errors.at("a") - all.errors.at("a")).norm() < 1e-9 * (1 + one.errors.at("a").norm()));
    }
  }
}

TEST_CASE("The damped solution tends to the pseudoinverse solution as the damping goes to zero",
          "[tasks][property]") {
  for (unsigned seed = 0; seed < 10; ++seed) {
    Random rnd(400 + seed);
    const int n = rnd.integer(3, 9);
    const auto ts = rnd.tasks(n, {rnd.integer(1, n), rnd.integer(1, n)});
    const Eigen::VectorXd exact = solve(ts, "a>b").qdot;
    double previous = INFINITY;
    for (const double lambda : {1e-1, 1e-2, 1e-3, 1e-4, 1e-5}) {
      const double gap = (solve(ts, "a>b", {lambda, std::nullopt, std::nullopt}).qdot - exact).norm();
      CHECK(gap <= previous * 1.000001);
      previous = gap;
    }
    CHECK(previous < 1e-6 * (1 + exact.norm()));
  }
  // Also through a level with a rounding-level singular value (exam e>t), down to tiny damping.
  const auto exam = examTasks();
  const Eigen::VectorXd exact = solve(exam, "e>t").qdot;
  for (const double lambda : {1e-6, 1e-9, 1e-12})
    CHECK((solve(exam, "e>t", {lambda, std::nullopt, std::nullopt}).qdot - exact).norm() < 1e-5);
}

TEST_CASE("Stacking all tasks in one level gives the minimum-norm least-squares solution", "[tasks][property]") {
  for (unsigned seed = 0; seed < 25; ++seed) {
    Random rnd(500 + seed);
    const int n = rnd.integer(2, 10);
    const auto ts = rnd.tasks(n, {rnd.integer(1, 5), rnd.integer(1, 5)});  // under- or over-determined
    Eigen::MatrixXd J(ts[0].J.rows() + ts[1].J.rows(), n);
    J << ts[0].J, ts[1].J;
    Eigen::VectorXd v(J.rows());
    v << ts[0].v, ts[1].v;
    const Eigen::VectorXd ref = J.completeOrthogonalDecomposition().solve(v);
    INFO("seed " << seed << ", J is " << J.rows() << "x" << n);
    CHECK((solve(ts, "a+b").qdot - ref).norm() < 1e-9 * (1 + ref.norm()));
  }
  // Rank-deficient stack (the exam's e+t, rank 3 of 4).
  const auto exam = examTasks();
  Eigen::MatrixXd J(4, 4);
  J << exam[0].J, exam[1].J;
  Eigen::VectorXd v(4);
  v << exam[0].v, exam[1].v;
  Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> cod(J.rows(), J.cols());
  cod.setThreshold(1e-9);
  cod.compute(J);
  CHECK(cod.rank() == 3);
  CHECK((solve(exam, "e+t").qdot - cod.solve(v)).norm() < 1e-9);
}

TEST_CASE("A projected Jacobian that is zero in exact arithmetic has rank 0 and adds no velocity",
          "[tasks][property]") {
  for (unsigned seed = 0; seed < 25; ++seed) {
    Random rnd(600 + seed);
    const int n = rnd.integer(3, 9), m = rnd.integer(1, n - 1);
    const double scale = std::pow(10.0, rnd.integer(-2, 4));  // the tolerance follows the Jacobians' size
    const Eigen::MatrixXd Je = scale * rnd.matrix(m, n);
    const Eigen::MatrixXd Jt = rnd.matrix(rnd.integer(1, 4), m) * Je;  // rows in the row space of J_e
    const std::vector<Task> ts{{"e", Je, rnd.vector(m)}, {"t", Jt, 100.0 * rnd.vector(Jt.rows())}};
    INFO("seed " << seed << ", n = " << n << ", m = " << m << ", scale " << scale);
    const auto alone = solve(ts, "e");
    for (const Options& o : {Options{}, Options{0.05, std::nullopt, std::nullopt},
                             Options{std::nullopt, Random(seed).spd(n), std::nullopt}}) {
      const auto s = solve(ts, "e>t", o);
      const auto& l2 = s.levels[1];
      CHECK(l2.Jproj.norm() < 1e-12 * scale * (1 + Jt.norm()));
      CHECK(l2.rankJ == std::min<int>(m, static_cast<int>(Jt.rows())));
      CHECK(l2.rankProj == 0);
      CHECK_FALSE(l2.feasible);
      CHECK_FALSE(l2.fullyExecutable);
      CHECK(l2.JprojPinv.isZero(0.0));
      CHECK((s.qdot - solve(ts, "e", o).qdot).norm() == 0.0);
      REQUIRE(s.notes.size() == 1);
      CHECK(s.notes[0] == "level 2 (t): J_t P_1 has rank 0: task infeasible at this priority level");
    }
    CHECK(solve(ts, "e>t").qdot.norm() <= alone.qdot.norm());
  }
  // The extreme case: J_t = J_e itself.
  const auto exam = examTasks();
  const std::vector<Task> same{exam[0], {"t", exam[0].J, Eigen::Vector2d(3.0, -1.0)}};
  const auto s = solve(same, "e>t");
  CHECK(s.levels[1].rankProj == 0);
  checkNear(s.qdot, {-0.4, -0.5196, 0.1, 0.1});
}

TEST_CASE("The weighted solution minimizes qdot^T W qdot among the solutions of the task", "[tasks][property]") {
  for (unsigned seed = 0; seed < 25; ++seed) {
    Random rnd(700 + seed);
    const int n = rnd.integer(3, 10), m = rnd.integer(1, n - 1);
    const auto ts = rnd.tasks(n, {m});
    const Eigen::MatrixXd W = rnd.spd(n);
    const auto s = solve(ts, "a", {std::nullopt, W, std::nullopt});
    INFO("seed " << seed << ", n = " << n << ", m = " << m);
    const Eigen::VectorXd& qd = s.qdot;
    CHECK((ts[0].J * qd - ts[0].v).norm() < 1e-9 * (1 + ts[0].v.norm()));
    const double cost = qd.dot(W * qd);
    const Eigen::MatrixXd N = core::nullSpaceProjector(ts[0].J, core::pseudoInverse(ts[0].J, 1e-9));
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd z = N * rnd.vector(n) * std::pow(10.0, -rnd.integer(0, 4));
      const Eigen::VectorXd other = qd + z;
      CHECK((ts[0].J * other - ts[0].v).norm() < 1e-8 * (1 + ts[0].v.norm()));
      CHECK(other.dot(W * other) >= cost - 1e-12 * (1 + cost));
    }
    const Eigen::MatrixXd Wi = W.inverse();
    const Eigen::VectorXd closed =
        Wi * ts[0].J.transpose() * (ts[0].J * Wi * ts[0].J.transpose()).ldlt().solve(ts[0].v);
    CHECK((qd - closed).norm() < 1e-8 * (1 + closed.norm()));
    // The W-weighted projector: W-orthogonal (W P symmetric) and in the null space of J.
    const Eigen::MatrixXd& P = s.levels[0].P;
    CHECK((ts[0].J * P).norm() < 1e-9);
    CHECK((W * P - (W * P).transpose()).norm() < 1e-9 * W.norm());
  }
}

TEST_CASE("A weight proportional to the identity gives the unweighted solution at any scale", "[tasks][property]") {
  Random rnd(800);
  const auto ts = rnd.tasks(7, {2, 3, 3});
  const auto plain = solve(ts, "a>b>c");
  for (const double c : {1e-8, 1.0, 1e8}) {
    const auto s = solve(ts, "a>b>c", {std::nullopt, Eigen::MatrixXd(c * Eigen::MatrixXd::Identity(7, 7)), std::nullopt});
    CHECK((s.qdot - plain.qdot).norm() < 1e-9 * (1 + plain.qdot.norm()));
    for (std::size_t k = 0; k < 3; ++k) CHECK(s.levels[k].rankProj == plain.levels[k].rankProj);
  }
}

TEST_CASE("Mismatched sizes and bad options are rejected with a message naming the culprit", "[tasks]") {
  const auto exam = examTasks();
  const Eigen::MatrixXd Je = exam[0].J;
  const auto msg = [](const std::vector<Task>& ts, const std::string& scheme, const Options& o = {}) {
    return messageOf([&] { taskPrioritySolve(ts, parseScheme(scheme, {"e", "t"}), o); });
  };
  CHECK(msg({{"e", Je, Eigen::Vector3d(1, 2, 3)}, exam[1]}, "e") == "task 'e': J has 2 rows but v has 3 entries");
  CHECK(msg({exam[0], {"t", Eigen::MatrixXd::Ones(2, 3), Eigen::Vector2d(1, 2)}}, "e") ==
        "task 't': J has 3 columns but task 'e' has 4 (one per joint)");
  CHECK(msg({exam[0], {"e", Je, exam[0].v}}, "e") == "task 'e' is given twice");
  CHECK(msg({exam[0]}, "t") == "unknown task 't' in scheme 't'");
  CHECK(msg(exam, "e", {std::nullopt, Eigen::MatrixXd(Eigen::MatrixXd::Identity(3, 3)), std::nullopt}) ==
        "weight matrix is 3x3 but the tasks have 4 joints");
  CHECK(msg(exam, "e", {std::nullopt, Eigen::MatrixXd(-Eigen::MatrixXd::Identity(4, 4)), std::nullopt}) ==
        "weight matrix is not positive definite");
  CHECK(msg(exam, "e", {-0.1, std::nullopt, std::nullopt}) == "damping must be a finite non-negative number, got -0.1");
  CHECK(msg(exam, "e", {std::nullopt, std::nullopt, -1.0}) ==
        "rank tolerance must be a finite non-negative number, got -1");
  CHECK(messageOf([] { tasks::analyzeTasks({}, 1e-9); }) == "no tasks given");
}

TEST_CASE("An explicit tolerance decides every rank of the solution", "[tasks]") {
  const auto exam = examTasks();
  // sigma(J_t) = (1.366, 0.366): a tolerance of 0.5 makes J_t rank 1 and level 1 only partially executable.
  const auto s = solve(exam, "t", {std::nullopt, std::nullopt, 0.5});
  CHECK(s.levels[0].rankJ == 1);
  CHECK(s.levels[0].rankProj == 1);
  CHECK(s.notes == std::vector<std::string>{"level 1 (t): J_t has rank 1 < 2: task only partially executable"});
  CHECK(tasks::rankTolerance(exam, {}) == Approx(1e-9 * 1.5811388).epsilon(1e-6));
}
