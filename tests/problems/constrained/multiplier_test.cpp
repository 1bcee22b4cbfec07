// lambda(q, qdot, u) and the reduced dynamics with the input against the KKT solution of the constrained
// dynamics [M -A^T; A 0] [qdd; lambda] = [u - c - g; -A_dot qdot], solved by LU at random states.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "support/run.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

json solveText(const std::string& text) {
  json j = json::parse(text);
  io::Node root(j, "");
  return io::toJson(constrained::solveConstrained(constrained::readConstrainedCase(root), {}).report);
}

double at(const json& s, const GiNaC::exmap& m) {
  double v = 0;
  INFO(s.get<std::string>());
  REQUIRE(core::toDouble(core::parseExpression(s.get<std::string>(), "test").subs(m), v));
  return v;
}

Eigen::MatrixXd matrixAt(const json& s, const GiNaC::exmap& m) {
  const bool nested = s.is_array() && !s.empty() && s[0].is_array();
  const int rows = s.is_array() ? static_cast<int>(s.size()) : 1;
  const int cols = nested ? static_cast<int>(s[0].size()) : 1;
  Eigen::MatrixXd out(rows, cols);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) out(i, j) = at(nested ? s[i][j] : s.is_array() ? s[i] : s, m);
  return out;
}

// The symbolic lambda and reduced dynamics of `text` at `states` random states on the constraint's tangent.
// Without `withLambda` lambda must be absent (too long to print).
void checkAgainstKkt(const std::string& text, const GiNaC::exmap& values, int n, int k, int states, bool withLambda = true) {
  const json s = solveText(text)["symbolic"];
  REQUIRE(s.contains("lambda") == withLambda);
  std::mt19937 rng(11 + n);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), unit(-1, 1), input(-20, 20);
  int checked = 0;
  for (int trial = 0; trial < 4 * states && checked < states; ++trial) {
    GiNaC::exmap m = values;
    Eigen::VectorXd q(n), u(n);
    for (int i = 0; i < n; ++i) {
      q[i] = angle(rng), u[i] = input(rng);
      m[core::q(i)] = q[i];
      m[core::sym("u" + std::to_string(i + 1))] = u[i];
    }
    GiNaC::exmap mq = m;  // A and D need only q
    for (int i = 0; i < n; ++i) mq[core::dq(i)] = 0;
    const Eigen::MatrixXd A = matrixAt(s["A"], mq), D = matrixAt(s["D"], mq);
    Eigen::MatrixXd AD(n, n);
    AD << A, D;
    if (std::fabs(AD.determinant()) < 1e-2) continue;  // near a singular completion
    const Eigen::MatrixXd kernel = Eigen::FullPivLU<Eigen::MatrixXd>(A).kernel();
    const Eigen::VectorXd qdot = kernel * Eigen::VectorXd::NullaryExpr(kernel.cols(), [&] { return unit(rng); });
    for (int i = 0; i < n; ++i) m[core::dq(i)] = qdot[i];
    const Eigen::MatrixXd M = matrixAt(s["M"], m), Adot = matrixAt(s["A_dot"], m), Ddot = matrixAt(s["D_dot"], m);
    const Eigen::VectorXd c = matrixAt(s["c"], m), g = matrixAt(s["g"], m);
    Eigen::MatrixXd K = Eigen::MatrixXd::Zero(n + k, n + k);
    K.topLeftCorner(n, n) = M;
    K.topRightCorner(n, k) = -A.transpose();
    K.bottomLeftCorner(k, n) = A;
    Eigen::VectorXd rhs(n + k);
    rhs << u - c - g, -Adot * qdot;
    const Eigen::VectorXd sol = K.fullPivLu().solve(rhs);
    const Eigen::VectorXd qdd = sol.head(n), lambda = sol.tail(k);
    const Eigen::VectorXd vdot = D * qdd + Ddot * qdot;
    INFO("q = " << q.transpose() << ", qdot = " << qdot.transpose() << ", u = " << u.transpose());
    if (withLambda)
      for (int i = 0; i < k; ++i) CHECK(at(s["lambda"][i], m) == Approx(lambda[i]).epsilon(1e-8).margin(1e-8));
    for (int i = 0; i < n - k; ++i) m[core::sym(n - k == 1 ? std::string("vdot") : "vdot" + std::to_string(i + 1))] = vdot[i];
    REQUIRE(s["reduced_dynamics"].size() == static_cast<size_t>(n - k));
    for (const auto& row : s["reduced_dynamics"]) {
      CHECK(row["rel"] == "=");
      const double lhs = at(row["lhs"], m), r = at(row["rhs"], m);
      CHECK(lhs == Approx(r).epsilon(1e-8).margin(1e-8));
    }
    ++checked;
  }
  CHECK(checked == states);
}

const char* kSeedModel = R"x("model": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)"], ["a3 + a2*cos(q2)", "a3"]],
                                     "g": ["a4*cos(q1) + a5*cos(q1+q2)", "a5*cos(q1+q2)"]},
                            "robot": {"joints": [{"l": 1}, {"l": 1}]}, "constraint": {"link": 2, "axis": "x", "value": 0})x";

GiNaC::exmap seedValues() {
  GiNaC::exmap v;
  const double a[] = {3.1, 0.9, 0.5, 12.0, 6.5};
  for (int i = 0; i < 5; ++i) v[core::sym("a" + std::to_string(i + 1))] = a[i];
  return v;
}

}  // namespace

TEST_CASE("the seed's lambda(q, qdot, u) and reduced dynamics with u agree with the KKT solution at 200 states", "[constrained][multiplier]") {
  checkAgainstKkt(std::string(R"({"problem": "constrained", )") + kSeedModel + "}", seedValues(), 2, 1, 200);
}

TEST_CASE("two constraints on a 3R robot: the reduced dynamics agrees with the KKT solution (lambda is too long to print)", "[constrained][multiplier]") {
  checkAgainstKkt(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/constrained/3r-line-orientation.json"), {}, 3, 2, 60,
                  /*withLambda=*/false);
}

TEST_CASE("two constraints on a given 3-joint model: both multipliers agree with the KKT solution", "[constrained][multiplier]") {
  const std::string text = R"x({"problem": "constrained",
      "model": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)", 0], ["a3 + a2*cos(q2)", "a3", 0], [0, 0, "a4"]],
                "g": ["a5*cos(q1)", 0, "a5*sin(q3)"]},
      "constraint": [{"h": "cos(q1) + cos(q1 + q2) - 1"}, {"h": "sin(q3) - sin(q1)/2"}]})x";
  GiNaC::exmap v = seedValues();
  checkAgainstKkt(text, v, 3, 2, 100);
}

TEST_CASE("a 4R robot under two constraints: lambda and the reduced dynamics are too long to print, and a note says so", "[constrained][multiplier]") {
  const json j = solveText(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/constrained/4r-line-orientation-2d.json"));
  CHECK_FALSE(j["symbolic"].contains("lambda"));
  int said = 0;
  for (const auto& n : j["notes"]) {
    const std::string t = n.get<std::string>();
    said += t.find("terms: not printed (more than 400)") != std::string::npos;
  }
  CHECK(said >= 1);
}

TEST_CASE("with u at a state on the constraint the numbers are the KKT solution's; off it vdot is withheld, saying why", "[constrained][multiplier]") {
  // q = (pi/3, 2pi/3) puts the tip at x = c1 + c12 = 0; qdot = (s12, -(s1 + s12)) v is tangent there.
  const double q1 = M_PI / 3, q2 = 2 * M_PI / 3, s1 = std::sin(q1), s12 = std::sin(q1 + q2);
  const std::string state = fmt::format(R"("q": ["pi/3", "2*pi/3"], "qdot": [{}, {}], "u": [4, -3],)", 0.7 * s12, -0.7 * (s1 + s12));
  const std::string values = R"("values": {"a1": 3.1, "a2": 0.9, "a3": 0.5, "a4": 12, "a5": 6.5},)";
  const json on = solveText(std::string(R"({"problem": "constrained", )") + state + values + kSeedModel + "}");
  GiNaC::exmap m = seedValues();
  m[core::q(0)] = q1, m[core::q(1)] = q2, m[core::dq(0)] = 0.7 * s12, m[core::dq(1)] = -0.7 * (s1 + s12);
  m[core::sym("u1")] = 4, m[core::sym("u2")] = -3;
  CHECK(on["numeric"]["lambda"][0].get<double>() == Approx(at(on["symbolic"]["lambda"][0], m)).epsilon(1e-10));
  REQUIRE(on["numeric"].contains("vdot"));
  m[core::sym("vdot")] = on["numeric"]["vdot"].get<double>();
  const auto& row = on["symbolic"]["reduced_dynamics"][0];
  CHECK(at(row["lhs"], m) == Approx(at(row["rhs"], m)).epsilon(1e-9));

  const json off = solveText(std::string(R"({"problem": "constrained", "q": ["pi/3", "2*pi/3"], "qdot": [0.5, -1], "u": [4, -3], )") +
                             values + kSeedModel + "}");
  CHECK(off["numeric"].contains("lambda"));
  CHECK_FALSE(off["numeric"].contains("vdot"));
  bool said = false;
  for (const auto& n : off["notes"]) said = said || n.get<std::string>().find("vdot at (q, qdot, u) is not given") != std::string::npos;
  CHECK(said);
}

TEST_CASE("u must have one entry per joint", "[constrained][multiplier][errors]") {
  json j = json::parse(std::string(R"({"problem": "constrained", "u": [1, 2, 3], )") + kSeedModel + "}");
  io::Node root(j, "");
  CHECK_THROWS_WITH(constrained::readConstrainedCase(root), Catch::Contains("u"));
}

TEST_CASE("a polar RP arm on a line (prismatic position in M, g and h): lambda and the reduced dynamics agree with the KKT solution", "[constrained][multiplier]") {
  const std::string text = R"x({"problem": "constrained",
      "model": {"M": [["I1 + m2*q2^2", 0], [0, "m2"]], "g": ["m2*g0*q2*cos(q1)", "m2*g0*sin(q1)"], "joints": "RP"},
      "constraint": {"h": "q2*cos(q1) - 1/2"}})x";
  GiNaC::exmap v;
  v[core::sym("I1")] = 0.4, v[core::sym("m2")] = 2.5, v[core::sym("g0")] = 9.81;
  checkAgainstKkt(text, v, 2, 1, 100);
}

TEST_CASE("a parameter named as the input or the pseudo-acceleration is refused, naming the field", "[constrained][multiplier][errors]") {
  auto errorOf = [](const std::string& text) {
    json j = json::parse(text);
    io::Node root(j, "");
    try {
      constrained::solveConstrained(constrained::readConstrainedCase(root), {});
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  const std::string clash = R"x({"problem": "constrained", "model": {"M": [["a1", 0], [0, "a3"]], "g": ["u1*cos(q1)", 0]},
      "constraint": {"h": "cos(q1) + cos(q1 + q2)"}})x";
  CHECK_THAT(errorOf(clash), Catch::StartsWith("model: the parameter name u1 is robosolve's own here"));
  const std::string vdot = R"x({"problem": "constrained", "model": {"M": [["a1", 0], [0, "a3"]]},
      "constraint": {"h": "cos(q1) + vdot*cos(q1 + q2)"}})x";
  CHECK_THAT(errorOf(vdot), Catch::StartsWith("constraint: the parameter name vdot is robosolve's own here"));
}

TEST_CASE("a u without numbers gives lambda symbolically only, with a note saying why the numbers are missing", "[constrained][multiplier]") {
  const std::string values = R"("values": {"a1": 3.1, "a2": 0.9, "a3": 0.5, "a4": 12, "a5": 6.5},)";
  const json j = solveText(std::string(R"({"problem": "constrained", "q": ["pi/3", "2*pi/3"], "qdot": [0, 0], "u": ["b", 1], )") +
                           values + kSeedModel + "}");
  CHECK(j["symbolic"].contains("lambda"));
  CHECK_FALSE(j["numeric"].contains("lambda"));
  bool said = false;
  for (const auto& n : j["notes"]) said = said || n.get<std::string>().find("u needs a number for every entry") != std::string::npos;
  CHECK(said);
}

TEST_CASE("a constraint linear in the angles (q1 + q2 + q3 - beta) has A = [1 1 1], and lambda agrees with the KKT solution", "[constrained][multiplier]") {
  const std::string text = R"x({"problem": "constrained",
      "model": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)", 0], ["a3 + a2*cos(q2)", "a3", 0], [0, 0, "a4"]],
                "g": ["a5*cos(q1)", 0, "a5*sin(q3)"]},
      "constraint": [{"h": "q1 + q2 + q3 - beta"}, {"h": "cos(q1) + cos(q1 + q2) - 1"}]})x";
  GiNaC::exmap v = seedValues();
  v[core::sym("beta")] = 0.3;
  const json s = solveText(text)["symbolic"];
  for (int j = 0; j < 3; ++j) CHECK(s["A"][0][j] == "1");
  checkAgainstKkt(text, v, 3, 2, 100);
}

TEST_CASE("a constraint with an angle times a function of q is refused, saying what a constraint may be", "[constrained][errors]") {
  json j = json::parse(R"x({"problem": "constrained", "model": {"M": [["1", 0], [0, "1"]]},
      "constraint": {"h": "q1*sin(q2)"}})x");
  io::Node root(j, "");
  CHECK_THROWS_WITH(constrained::readConstrainedCase(root),
                    Catch::Contains("constraint.h") && Catch::Contains("linear combination of the angles"));
}

TEST_CASE("the law with velocity and force feedback makes vdot = vdot_c and lambda = lambda_c in the KKT dynamics", "[constrained][feedback]") {
  const std::string text = std::string(R"({"problem": "constrained", "kv": 4, "kf": 0.5, "lambda_d": "ld", )") + kSeedModel + "}";
  const json out = solveText(text);
  const json& s = out["symbolic"];
  REQUIRE(s.contains("closed_loop"));
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> angle(-M_PI, M_PI), unit(-1, 1);
  int checked = 0;
  for (int trial = 0; trial < 400 && checked < 100; ++trial) {
    GiNaC::exmap m = seedValues();
    Eigen::Vector2d q(angle(rng), angle(rng));
    for (int i = 0; i < 2; ++i) m[core::q(i)] = q[i], m[core::dq(i)] = 0;
    const Eigen::MatrixXd A = matrixAt(s["A"], m), D = matrixAt(s["D"], m);
    Eigen::Matrix2d AD;
    AD << A, D;
    if (std::fabs(AD.determinant()) < 1e-2) continue;
    const Eigen::Vector2d qdot = Eigen::FullPivLU<Eigen::MatrixXd>(A).kernel() * unit(rng);
    for (int i = 0; i < 2; ++i) m[core::dq(i)] = qdot[i];
    const double vd = unit(rng), vdotD = unit(rng), lambdaMeasured = 3 * unit(rng), ld = unit(rng);
    m[core::sym("vd")] = vd, m[core::sym("vdot_d")] = vdotD, m[core::sym("lambda_m")] = lambdaMeasured, m[core::sym("ld")] = ld;
    const double vdotC = at(s["velocity_command"][0], m);
    m[core::sym("vdot_c")] = vdotC;
    const Eigen::VectorXd tau = matrixAt(s["tau"], m);
    const Eigen::MatrixXd M = matrixAt(s["M"], m), Adot = matrixAt(s["A_dot"], m), Ddot = matrixAt(s["D_dot"], m);
    const Eigen::VectorXd c = matrixAt(s["c"], m), g = matrixAt(s["g"], m);
    Eigen::Matrix3d K = Eigen::Matrix3d::Zero();
    K.topLeftCorner(2, 2) = M;
    K.topRightCorner(2, 1) = -A.transpose();
    K.bottomLeftCorner(1, 2) = A;
    Eigen::Vector3d rhs;
    rhs << tau - c - g, -(Adot * qdot)(0);
    const Eigen::Vector3d sol = K.fullPivLu().solve(rhs);
    const double vdot = (D * sol.head(2) + Ddot * qdot)(0), lambda = sol[2];
    // the commands are what the dynamics does, whatever lambda was measured
    CHECK(vdot == Approx(vdotC).margin(1e-9));
    CHECK(lambda == Approx(ld + 0.5 * (ld - lambdaMeasured)).margin(1e-9));
    CHECK(vdotC == Approx(vdotD + 4 * (vd - (D * qdot)(0))).margin(1e-9));
    // the closed loop's velocity equation at the true vdot and v = D qdot
    m[core::sym("vdot")] = vdot, m[core::sym("v")] = (D * qdot)(0);
    CHECK(at(s["closed_loop"][0]["lhs"], m) == Approx(0).margin(1e-9));
    ++checked;
  }
  CHECK(checked == 100);
}

TEST_CASE("feedback gains have the sizes n - k and k, and the law's own names are refused as parameters", "[constrained][feedback][errors]") {
  json j = json::parse(std::string(R"({"problem": "constrained", "kv": [1, 2], )") + kSeedModel + "}");
  io::Node root(j, "");
  CHECK_THROWS_WITH(constrained::readConstrainedCase(root), "kv: expected 1 entries or rows (n - k = 1), got 2");
  json r = json::parse(std::string(R"({"problem": "constrained", "kf": 1, "lambda_d": "lambda_m", )") + kSeedModel + "}");
  io::Node rr(r, "");
  CHECK_THROWS_WITH(constrained::solveConstrained(constrained::readConstrainedCase(rr), {}), Catch::Contains("lambda_d: the parameter name lambda_m"));
}
