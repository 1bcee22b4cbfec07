// tasks with q symbolic (docs/tasks.md, "q symbolic"): on random planar R/P chains the printed formulas are
// checked against the numeric route at random q (model/numeric_dynamics' point Jacobian, the SVD pseudoinverse):
// det J or det(J J^T), J^# and qdot = J^# v; and every singular configuration found makes the numeric J lose rank.
#include <catch2/catch.hpp>

#include <random>

#include <fmt/format.h>
#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "robosolve/core/expr.hpp"
#include "robosolve/core/linalg.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

struct Chain {
  json robot;
  json values = json::object();
  model::NumericRobot numeric;
};

Chain randomChain(std::mt19937& rng, int n) {
  std::uniform_real_distribution<double> len(0.3, 1.5), off(-1.0, 1.0);
  std::bernoulli_distribution prismatic(0.3), offset(0.4);
  Chain c;
  c.robot = {{"joints", json::array()}};
  for (int i = 0; i < n; ++i) {
    model::NumericJoint j;
    j.type = prismatic(rng) ? model::JointType::Prismatic : model::JointType::Revolute;
    j.l = std::round(len(rng) * 1000) / 1000;
    j.offset = offset(rng) ? std::round(off(rng) * 1000) / 1000 : 0;
    const std::string l = fmt::format("l{}", i + 1);
    c.robot["joints"].push_back({{"type", j.type == model::JointType::Prismatic ? "P" : "R"}, {"l", l}, {"offset", j.offset}});
    c.values[l] = j.l;
    c.numeric.joints.push_back(j);
  }
  return c;
}

double eval(const std::string& text, const GiNaC::exmap& at) {
  const core::ex v = core::parseExpression(text, "test").subs(at).evalf();
  REQUIRE(GiNaC::is_a<GiNaC::numeric>(v));
  return GiNaC::ex_to<GiNaC::numeric>(v).to_double();
}

GiNaC::exmap pointOf(const Chain& c, const Eigen::VectorXd& q) {
  GiNaC::exmap at;
  for (const auto& [k, v] : c.values.items()) at[core::sym(k)] = v.get<double>();
  for (int i = 0; i < q.size(); ++i) at[core::q(i)] = q[i];
  return at;
}

/// The task's numeric Jacobian: the tip of the last link, or one row of it.
Eigen::MatrixXd numericJ(const Chain& c, const Eigen::VectorXd& q, int row) {
  const int n = static_cast<int>(c.numeric.joints.size());
  const Eigen::MatrixXd J = model::pointJacobian(c.numeric, q, n - 1, c.numeric.joints.back().l);
  if (row < 0) return J;
  return J.row(row);
}

}  // namespace

TEST_CASE("symbolic det, pseudoinverse and qdot agree with the numeric route at random q", "[tasks][symbolic]") {
  std::mt19937 rng(2026);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  int compared = 0, singularChecked = 0;
  for (int trial = 0; trial < 40; ++trial) {
    const int n = 2 + trial % 2;
    const Chain c = randomChain(rng, n);
    const int row = trial % 3 == 0 ? 0 : -1;  // a 1-row task now and then
    json task = {{"name", "e"}, {"link", n}, {"v", row < 0 ? json{0.3, -0.2} : json{0.3}}};
    if (row >= 0) task["axis"] = "x";
    const json cs = {{"problem", "tasks"}, {"robot", c.robot}, {"values", c.values}, {"tasks", {task}}};
    const json out = testing::solvedReport(cs);
    const json& sym = out["symbolic"];
    INFO(cs.dump());
    const int m = row < 0 ? 2 : 1;
    for (int k = 0; k < 10; ++k) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q[i] = angle(rng);
      const GiNaC::exmap at = pointOf(c, q);
      const Eigen::MatrixXd J = numericJ(c, q, row);
      const Eigen::MatrixXd G = J * J.transpose();
      const double det = m == n ? J.determinant() : G.determinant();
      if (sym["singularities"]["e"].contains("always")) {  // parallel prismatic joints: never full rank
        Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
        CHECK(svd.singularValues()[m - 1] < 1e-9);
        continue;
      }
      CHECK(eval(sym["singularities"]["e"]["det"], at) == Approx(det).margin(1e-9));
      const auto pinv = core::pseudoInverse(J, 1e-9);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      if (svd.singularValues().minCoeff() < 1e-3 || !sym.contains("pseudoinverses")) continue;
      for (int i = 0; i < n; ++i)
        for (int j = 0; j < m; ++j)
          CHECK(eval(sym["pseudoinverses"]["e"][i][j], at) == Approx(pinv.pinv(i, j)).margin(1e-8));
      Eigen::VectorXd v(m);
      v[0] = 0.3;
      if (m == 2) v[1] = -0.2;
      const Eigen::VectorXd qdot = pinv.pinv * v;
      for (int i = 0; i < n; ++i) CHECK(eval(sym["qdot"]["e"][i], at) == Approx(qdot[i]).margin(1e-8));
      ++compared;
    }
    // every solution fixing joints to numbers makes J lose rank, whatever the other joints
    if (!sym["singularities"]["e"].contains("solutions")) continue;
    for (const auto& sol : sym["singularities"]["e"]["solutions"]) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q[i] = angle(rng);
      bool closed = true;
      for (const auto& r : sol) {
        const core::ex lhs = core::parseExpression(r["lhs"].get<std::string>(), "test");
        int joint = -1;
        for (int i = 0; i < n; ++i)
          if (lhs.is_equal(core::q(i))) joint = i;
        if (joint < 0 || r["rel"] != "=") {
          closed = false;
          break;
        }
        q[joint] = eval(r["rhs"], pointOf(c, q));
      }
      if (!closed) continue;
      const Eigen::MatrixXd J = numericJ(c, q, row);
      Eigen::JacobiSVD<Eigen::MatrixXd> svd(J);
      INFO(sol.dump());
      CHECK(svd.singularValues()[m - 1] < 1e-9 * std::max(1.0, svd.singularValues()[0]));
      ++singularChecked;
    }
  }
  CHECK(compared > 200);
  CHECK(singularChecked > 30);
}

TEST_CASE("the 2R arm is singular at q2 = 0 and q2 = pi, with det J = l1 l2 sin(q2)", "[tasks][symbolic]") {
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "robot": {"joints": [{"type": "R", "l": "l1"}, {"type": "R", "l": "l2"}]},
    "tasks": [{"name": "e", "link": 2, "v": [1, 0]}]})J"));
  const json& s = out["symbolic"]["singularities"]["e"];
  CHECK(s["det"] == "l1*l2*sin(q2)");
  CHECK(s["conditions"] == json::parse(R"J([[{"lhs": "sin(q2)", "rel": "=", "rhs": "0"}]])J"));
  CHECK(s["solutions"] == json::parse(R"J([[{"lhs": "q2", "rel": "=", "rhs": "0"}], [{"lhs": "q2", "rel": "=", "rhs": "pi"}]])J"));
  CHECK(s["assumed_nonzero"][0]["lhs"] == "l1*l2");
}

TEST_CASE("a q entry q_i keeps that joint symbolic and the others fixed", "[tasks][symbolic]") {
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "robot": {"joints": [{"type": "R", "l": 1}, {"type": "R", "l": 1}, {"type": "R", "l": 1}]},
    "q": ["pi/2", "q2", "q3"], "tasks": [{"name": "e", "link": 3, "v": [1, 0]}]})J"));
  const json& J = out["symbolic"]["jacobians"]["e"];
  for (const auto& row : J)
    for (const auto& e : row) CHECK(e.get<std::string>().find("q1") == std::string::npos);
  CHECK(out["symbolic"]["singularities"]["e"]["solutions"].size() == 4);
}

TEST_CASE("explicit Jacobians in q without q are analysed symbolically", "[tasks][symbolic]") {
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "tasks": [{"name": "a", "J": [["-sin(q1)", "-sin(q1 + q2)"], ["cos(q1)", "cos(q1 + q2)"]], "v": [0, 1]}]})J"));
  CHECK(out["symbolic"]["singularities"]["a"]["det"] == "sin(q2)");
}

TEST_CASE("with q symbolic, what needs numbers is refused or noted, naming the field", "[tasks][symbolic]") {
  const json base = json::parse(R"J({"problem": "tasks",
    "robot": {"joints": [{"type": "R", "l": 1}, {"type": "R", "l": 1}]},
    "tasks": [{"name": "e", "link": 2, "v": [1, 0]}]})J");
  json r = base;
  r["redundancy"] = json::parse(R"J([{"name": "a", "task": "e", "method": "pg", "null": {"objective": "range"}}])J");
  CHECK_THAT(testing::solveError(r), Catch::Contains("redundancy") && Catch::Contains("numeric configuration q"));
  json q = base;
  q["q"] = {"x", 0};
  CHECK_THAT(testing::solveError(q), Catch::Contains("q[0]") && Catch::Contains("own symbol q1"));
  json dh = json::parse(R"J({"problem": "tasks", "robot": {"dh": [{"a": 1, "theta": "q1"}, {"a": 1, "theta": "q2"}]},
    "q": [0, "q2"], "tasks": [{"name": "e", "link": 2, "v": [1, 0, 0]}]})J");
  CHECK_THAT(testing::solveError(dh), Catch::Contains("q[1]") && Catch::Contains("expected a number"));
}

TEST_CASE("two parallel prismatic joints lose rank for every q, and no pseudoinverse formula is given", "[tasks][symbolic]") {
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "robot": {"joints": [{"type": "P", "l": 0, "offset": 0.5}, {"type": "P", "l": 0}]},
    "tasks": [{"name": "e", "link": 2, "v": [1, 0]}]})J"));
  CHECK(out["symbolic"]["singularities"]["e"]["always"] == "for every q");
  CHECK_FALSE(out["symbolic"].contains("pseudoinverses"));
}

TEST_CASE("a condition in one angle combination is solved for its last joint", "[tasks][symbolic]") {
  // det J = sin(q1 + q2): q2 = -q1 or q2 = pi - q1
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "tasks": [{"name": "a", "J": [["1", "cos(q1 + q2)"], ["0", "sin(q1 + q2)"]], "v": [0, 1]}]})J"));
  const json& sol = out["symbolic"]["singularities"]["a"]["solutions"];
  REQUIRE(sol.size() == 2);
  CHECK(sol[0][0]["lhs"] == "q2");
  CHECK(sol[0][0]["rhs"] == "-q1");
  CHECK(sol[1][0]["rhs"] == "pi-q1");
}

TEST_CASE("an algorithmic singularity found by the general closed form a + b cos + d sin is given", "[tasks][symbolic]") {
  // neither task loses rank; the stack does where 1 + cos(q1) + sin(q1) = 0: q1 = pi and q1 = -pi/2
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "tasks": [{"name": "a", "J": [["1", "1"]], "v": [1]}, {"name": "b", "J": [["1", "2 + cos(q1) + sin(q1)"]], "v": [0]}]})J"));
  const json& alg = out["symbolic"]["singularities"]["algorithmic"];
  REQUIRE(alg.size() == 2);
  CHECK(alg[0][0]["rhs"] == "pi");
  CHECK(alg[1][0]["rhs"] == "-1/2*pi");
}

TEST_CASE("with the values, a parameter factor that vanishes is solved again in numbers", "[tasks][symbolic]") {
  // J = [a + 2 cos(q1), sin(q1)] never loses rank for a != +-2; with a = 2 it does at q1 = pi
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks", "values": {"a": 2},
    "tasks": [{"name": "a", "J": [["a + 2*cos(q1)", "sin(q1)"]], "v": [1]}]})J"));
  const json& pts = out["numeric"]["singularities"]["a"];
  REQUIRE(pts.size() == 1);
  CHECK(pts[0][0].get<double>() == Approx(M_PI));
  CHECK(out["symbolic"]["singularities"]["a"].contains("assumed_nonzero"));
}

TEST_CASE("an explicit Jacobian may hold a prismatic position polynomially", "[tasks][symbolic]") {
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "tasks": [{"name": "p", "J": [["-q2*sin(q1)", "cos(q1)"], ["q2*cos(q1)", "sin(q1)"]], "v": [1, 0]}]})J"));
  CHECK(out["symbolic"]["singularities"]["p"]["det"] == "-q2");
  const json bad = json::parse(R"J({"problem": "tasks", "tasks": [{"name": "p", "J": [["q1*sin(q1)", "1"]], "v": [1]}]})J");
  CHECK_THAT(testing::solveError(bad), Catch::Contains("q1 enters both inside sin/cos"));
}

TEST_CASE("a 5R chain with q symbolic is analysed without stalling (large minors keep only their monomial factor)", "[tasks][symbolic]") {
  const json out = testing::solvedReport(json::parse(R"J({"problem": "tasks",
    "robot": {"joints": [{"l": "l1"}, {"l": "l2"}, {"l": "l3"}, {"l": "l4"}, {"l": "l5"}]},
    "tasks": [{"name": "e", "link": 5, "v": [0.2, -0.1]}, {"name": "h", "link": 2, "v": [0.1, 0]}]})J"));
  CHECK(out["symbolic"]["singularities"].contains("stacked"));
}

TEST_CASE("the two-level priority formula agrees with the numeric recursion at random q", "[tasks][symbolic]") {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  int compared = 0;
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 2 + trial % 2;
    const Chain c = randomChain(rng, n);
    json cs = {{"problem", "tasks"}, {"robot", c.robot}, {"values", c.values}, {"solve", {"x>h"}},
               {"tasks", {{{"name", "x"}, {"link", n}, {"axis", "x"}, {"v", 0.7}}, {{"name", "h"}, {"link", 1}, {"axis", "y"}, {"v", -0.4}}}}};
    const json sym = testing::solvedReport(cs)["symbolic"];
    if (!sym.contains("priority")) continue;  // the pair conflicts everywhere (parallel prismatic joints)
    INFO(cs.dump());
    for (int k = 0; k < 8; ++k) {
      Eigen::VectorXd q(n);
      for (int i = 0; i < n; ++i) q[i] = angle(rng);
      const GiNaC::exmap at = pointOf(c, q);
      if (std::abs(eval(sym["priority"]["x>h"]["delta"], at)) < 1e-3) continue;
      json withQ = cs;
      withQ["q"] = std::vector<double>(q.data(), q.data() + n);
      const json num = testing::solvedReport(withQ)["numeric"]["solutions"][0]["qdot"];
      for (int i = 0; i < n; ++i) CHECK(eval(sym["priority"]["x>h"]["qdot"][i], at) == Approx(num[i].get<double>()).margin(1e-8));
      ++compared;
    }
  }
  CHECK(compared > 50);
}

TEST_CASE("two-level priority with two-row tasks agrees with the numeric recursion at random q", "[tasks][symbolic]") {
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> angle(-3.0, 3.0);
  struct Pair {
    int n;
    json first, second;
  };
  // 2 + 1 and 1 + 2 on 3 joints (both tasks met: the stack's inverse), 2 + 2 on 3 and 1 + 2 on 2 (one free direction)
  const std::vector<Pair> pairs{
      {3, {{"name", "a"}, {"link", 3}, {"v", {0.2, -0.1}}}, {{"name", "b"}, {"angle", 3}, {"v", 0.5}}},
      {3, {{"name", "a"}, {"link", 2}, {"axis", "x"}, {"v", 0.3}}, {{"name", "b"}, {"link", 3}, {"v", {0.2, -0.1}}}},
      {3, {{"name", "a"}, {"link", 3}, {"v", {0.2, -0.1}}}, {{"name", "b"}, {"link", 2}, {"v", {0.1, 0.3}}}},
      {2, {{"name", "a"}, {"link", 2}, {"axis", "y"}, {"v", -0.4}}, {{"name", "b"}, {"link", 1}, {"v", {0.1, 0.3}}}},
  };
  std::map<int, int> compared;
  for (int trial = 0; trial < 24; ++trial) {
    const int p = trial % 4;
    const Pair& pair = pairs[static_cast<std::size_t>(p)];
    const Chain c = randomChain(rng, pair.n);
    json cs = {{"problem", "tasks"}, {"robot", c.robot}, {"values", c.values}, {"solve", {"a>b"}},
               {"tasks", {pair.first, pair.second}}};
    const json sym = testing::solvedReport(cs)["symbolic"];
    if (!sym.contains("priority")) continue;  // the pair conflicts everywhere (parallel prismatic joints)
    INFO(cs.dump());
    for (int k = 0; k < 8; ++k) {
      Eigen::VectorXd q(pair.n);
      for (int i = 0; i < pair.n; ++i) q[i] = angle(rng);
      const GiNaC::exmap at = pointOf(c, q);
      if (std::abs(eval(sym["priority"]["a>b"]["delta"], at)) < 1e-3) continue;
      json withQ = cs;
      withQ["q"] = std::vector<double>(q.data(), q.data() + pair.n);
      const json out = testing::solvedReport(withQ)["numeric"];
      if (out["ranks"]["a"].get<int>() < static_cast<int>(pair.first.contains("axis") || pair.first.contains("angle") ? 1 : 2)) continue;
      if (p == 2) {  // 2 + 2 on 3 joints: qdot is not written out; z spans the null space of J_a, Delta = |J_b z|^2
        Eigen::Vector3d z;
        for (int i = 0; i < 3; ++i) z[i] = eval(sym["priority"]["a>b"]["null_direction"][i], at);
        Eigen::Matrix3d Ja = Eigen::Matrix3d::Zero();
        Eigen::MatrixXd Jb(2, 3);
        for (int r = 0; r < 2; ++r)
          for (int j = 0; j < 3; ++j) {
            Ja(r, j) = out["jacobians"]["a"][r][j].get<double>();
            Jb(r, j) = out["jacobians"]["b"][r][j].get<double>();
          }
        CHECK((Ja * z).norm() <= 1e-9 * std::max(1.0, z.norm()));
        CHECK(z.norm() > 1e-6);
        CHECK(eval(sym["priority"]["a>b"]["delta"], at) == Approx((Jb * z).squaredNorm()).margin(1e-9));
        ++compared[p];
        continue;
      }
      const json num = out["solutions"][0]["qdot"];
      for (int i = 0; i < pair.n; ++i) CHECK(eval(sym["priority"]["a>b"]["qdot"][i], at) == Approx(num[i].get<double>()).margin(1e-7));
      ++compared[p];
    }
  }
  for (int p = 0; p < 4; ++p) {
    INFO("pair " << p);
    CHECK(compared[p] > 15);
  }
}
