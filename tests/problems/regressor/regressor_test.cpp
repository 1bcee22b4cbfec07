#include <catch2/catch.hpp>

#include <filesystem>
#include <random>

#include <Eigen/LU>
#include <Eigen/SVD>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/core/trig.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/regressor/regressor.hpp"
#include "robosolve/problems/regressor/report.hpp"
#include "support/solve_error.hpp"
#include "robosolve/core/sign.hpp"
#include "support/random_robot.hpp"
#include "support/run.hpp"

using namespace robosolve;
using core::ex;
using core::TrigPoly;
using nlohmann::json;

namespace {

ex P(const std::string& s) { return core::parseExpression(s, "test"); }

regressor::RegressorCase readCase(const std::string& text) {
  json j = json::parse(text);
  return regressor::readRegressorCase(io::Node(j, ""));
}

json solve(const std::string& text, regressor::RegressorOptions opt = {}) {
  return io::toJson(regressor::solveRegressor(readCase(text), opt).report);
}

regressor::RegressorCase chainCase(const testing::RandomChain& rc) {
  regressor::RegressorCase c;
  c.common.problem = "regressor";
  c.common.values = rc.values;
  c.robot = rc.robot;
  return c;
}

// A GiNaC-only evaluation (subs + evalf), independent of the solver's fast evaluator.
double valueAt(const ex& e, const GiNaC::exmap& m) {
  double x;
  REQUIRE(core::toDouble(e.subs(m), x));
  return x;
}

GiNaC::exmap randomState(std::mt19937& rng, int n, const core::Values& values) {
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  GiNaC::exmap m = values.map;
  for (int i = 0; i < n; ++i) {
    m[core::q(i)] = core::exactNumber(std::round(u(rng) * 1000) / 1000);
    m[core::dq(i)] = core::exactNumber(std::round(u(rng) * 1000) / 1000);
    m[core::ddq(i)] = core::exactNumber(std::round(u(rng) * 1000) / 1000);
  }
  return m;
}

// The monomials of `vars` in e with their coefficients, by repeated GiNaC coeff (not the solver's split).
void monomials(const ex& e, const std::vector<core::symbol>& vars, size_t i, const ex& mono,
               std::map<ex, ex, GiNaC::ex_is_less>& out) {
  if (e.is_zero()) return;
  if (i == vars.size()) {
    out[mono] += e;
    return;
  }
  for (int k = e.ldegree(vars[i]); k <= e.degree(vars[i]); ++k)
    monomials(e.coeff(vars[i], k).expand(), vars, i + 1, mono * GiNaC::pow(vars[i], k), out);
}

// Rank of tau's coefficient matrix over the monomials of the unknowns, rows stacked at random states
// with the known symbols fixed at random values.
int coefficientRank(const regressor::Derived& d, int n, std::mt19937& rng) {
  std::vector<std::map<ex, ex, GiNaC::ex_is_less>> perEntry(n);
  std::set<ex, GiNaC::ex_is_less> all;
  for (int i = 0; i < n; ++i) {
    monomials(d.tau[i].toEx(core::qSymbols(n)).expand(), d.p.parameters, 0, 1, perEntry[i]);
    for (const auto& [m, c] : perEntry[i]) all.insert(m);
  }
  all.erase(ex(1));
  std::vector<ex> cols(all.begin(), all.end());
  std::uniform_real_distribution<double> u(0.6, 1.6);
  core::Values none;
  GiNaC::exmap known;
  for (const auto& s : d.known) known[s] = core::exactNumber(std::round(u(rng) * 1000) / 1000);
  const int states = static_cast<int>(cols.size()) / n + 4;
  Eigen::MatrixXd A(states * n, cols.size());
  for (int s = 0; s < states; ++s) {
    GiNaC::exmap m = randomState(rng, n, none);
    for (const auto& [k, v] : known) m[k] = v;
    for (int i = 0; i < n; ++i)
      for (size_t j = 0; j < cols.size(); ++j) {
        auto it = perEntry[i].find(cols[j]);
        A(s * n + i, j) = it == perEntry[i].end() ? 0.0 : valueAt(it->second, m);
      }
  }
  Eigen::JacobiSVD<Eigen::MatrixXd> svd(A);
  svd.setThreshold(1e-9);
  return static_cast<int>(svd.rank());
}

// p equals the expression (rates in p's keys, in the expression's symbols: compared as expressions).
bool sameAs(const TrigPoly& p, const std::string& text, int n) {
  auto q = core::qSymbols(n);
  return TrigPoly::fromEx((p.toEx(q) - P(text)).expand(), q).isZero();
}

bool free_of(const ex& e, const std::vector<core::symbol>& syms) {
  for (const auto& s : syms)
    if (e.has(s)) return false;
  return true;
}

}  // namespace

TEST_CASE("Y a equals the numeric model's M qdd + c + g at random states on random R/P chains", "[regressor]") {
  std::mt19937 rng(11);
  for (int trial = 0; trial < 16; ++trial) {
    const int n = 1 + trial % 4;
    const bool absolute = trial % 2 == 1;
    auto rc = testing::randomChain(rng, n, /*allowPrismatic=*/true, absolute);
    regressor::Derived d = regressor::deriveRegressor(chainCase(rc));
    model::NumericWorkspace ws(rc.numeric);
    for (int s = 0; s < 3; ++s) {
      GiNaC::exmap m = randomState(rng, n, rc.values);
      Eigen::VectorXd q(n), qd(n), qdd(n);
      for (int i = 0; i < n; ++i) {
        q[i] = valueAt(core::q(i), m);
        qd[i] = valueAt(core::dq(i), m);
        qdd[i] = valueAt(core::ddq(i), m);
      }
      Eigen::MatrixXd M;
      Eigen::VectorXd c, g;
      model::inertiaMatrix(rc.numeric, q, ws, M);
      model::coriolisVector(rc.numeric, q, qd, ws, c);
      model::gravityVector(rc.numeric, q, ws, g);
      Eigen::VectorXd want = M * qdd + c + g;
      for (int i = 0; i < n; ++i) {
        double got = valueAt(d.p.known[i].toEx(core::qSymbols(n)), m);
        for (int b = 0; b < d.p.rank(); ++b) got += valueAt(d.p.Y[b][i].toEx(core::qSymbols(n)), m) * valueAt(d.p.a[b], m);
        INFO("trial " << trial << " (" << n << " joints, " << (absolute ? "absolute" : "DH") << "), tau_" << i + 1);
        CHECK(got == Approx(want[i]).epsilon(1e-9).margin(1e-9));
      }
    }
  }
}

TEST_CASE("Y is free of the unknowns and a is free of the joint variables", "[regressor]") {
  std::mt19937 rng(5);
  for (int trial = 0; trial < 8; ++trial) {
    auto rc = testing::randomChain(rng, 1 + trial % 4, true, trial % 2 == 0);
    regressor::Derived d = regressor::deriveRegressor(chainCase(rc));
    const int n = rc.robot.dof();
    for (const auto& col : d.p.Y)
      for (const auto& e : col) CHECK(free_of(e.toEx(core::qSymbols(n)), d.p.parameters));
    std::vector<core::symbol> joint;
    for (int i = 0; i < n; ++i)
      for (const auto& s : {core::q(i), core::dq(i), core::ddq(i)}) joint.push_back(s);
    for (const auto& a : d.p.a) CHECK(free_of(a, joint));
    CHECK(d.p.rank() > 0);
  }
}

TEST_CASE("p equals the rank of tau's coefficient matrix over the monomials of the unknowns", "[regressor]") {
  std::mt19937 rng(3);
  for (int trial = 0; trial < 10; ++trial) {
    const int n = 1 + trial % 3;
    auto rc = testing::randomChain(rng, n, true, trial % 2 == 1);
    regressor::Derived d = regressor::deriveRegressor(chainCase(rc));
    INFO("trial " << trial << ", " << n << " joints");
    CHECK(coefficientRank(d, n, rng) == d.p.rank());
  }
  // and with friction and in the textbook 2R
  auto c = readCase(R"J({"problem": "regressor", "robot": {"joints": [{"l": "l1", "dc": "dc1", "m": "m1", "I": "I1"},
    {"l": "l2", "dc": "dc2", "m": "m2", "I": "I2"}], "gravity": [0, "-g0"], "payload": {"m": "mp", "I": "Ip"}},
    "friction": {"viscous": ["fv1", "fv2"], "coulomb": ["fc1", "fc2"]}})J");
  regressor::Derived d = regressor::deriveRegressor(c);
  CHECK(d.p.rank() == 8);
  CHECK(coefficientRank(d, 2, rng) == 8);
}

TEST_CASE("the 2R under gravity has the four coefficients of the textbook reduction", "[regressor]") {
  auto c = readCase(R"J({"problem": "regressor", "robot": {"joints": [{"l": "l1", "dc": "dc1", "m": "m1", "I": "I1"},
    {"l": "l2", "dc": "dc2", "m": "m2", "I": "I2"}], "gravity": [0, "-g0"]}})J");
  regressor::Derived d = regressor::deriveRegressor(c);
  REQUIRE(d.p.rank() == 4);
  const char* a[] = {"I1 + m1*dc1^2 + m2*l1^2", "g0*(m1*dc1 + m2*l1)", "I2 + m2*dc2^2", "m2*dc2"};
  for (int b = 0; b < 4; ++b) CHECK((d.p.a[b] - P(a[b])).expand().is_zero());
  const char* Y[2][4] = {{"ddq1", "cos(q1)", "ddq1 + ddq2",
                          "l1*(2*ddq1 + ddq2)*cos(q2) - l1*(2*dq1 + dq2)*dq2*sin(q2) + g0*cos(q1+q2)"},
                         {"0", "0", "ddq1 + ddq2", "l1*ddq1*cos(q2) + l1*dq1^2*sin(q2) + g0*cos(q1+q2)"}};
  for (int i = 0; i < 2; ++i)
    for (int b = 0; b < 4; ++b) {
      INFO("Y(" << i + 1 << "," << b + 1 << ")");
      CHECK(sameAs(d.p.Y[b][i], Y[i][b], 2));
    }
  CHECK(regressor::stackedRank(d.p, 6, *std::make_unique<std::mt19937>(1)) == 4);
}

TEST_CASE("the seed's a1..a5 model has Y in those five, of full rank, and is not minimal exactly when l1 and g0 are both known",
          "[regressor][seed]") {
  std::string text = testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/regressor/seed-ex4-model.json");
  auto c = readCase(text);
  regressor::Derived d = regressor::deriveRegressor(c);
  REQUIRE(d.p.rank() == 5);
  const char* Y[2][5] = {{"ddq1", "(2*ddq1 + ddq2)*cos(q2) - (2*dq1 + dq2)*dq2*sin(q2)", "ddq2", "cos(q1)", "cos(q1+q2)"},
                         {"0", "ddq1*cos(q2) + dq1^2*sin(q2)", "ddq1 + ddq2", "0", "cos(q1+q2)"}};
  for (int b = 0; b < 5; ++b) {
    CHECK(d.p.a[b].is_equal(core::sym(fmt::format("a{}", b + 1))));
    for (int i = 0; i < 2; ++i) CHECK(sameAs(d.p.Y[b][i], Y[i][b], 2));
  }
  json out = io::toJson(regressor::solveRegressor(c, {}).report);
  CHECK(out["symbolic"]["rank"] == 5);
  CHECK(out["checks"]["rank"] == 5);
  // the physical reduction: a5 = g0 a2 / l1, four coefficients
  REQUIRE(out["descriptions"]["reduced"]["relations"].size() == 1);
  CHECK(out["symbolic"]["reduced"]["a"].size() == 4);
  CHECK(out["symbolic"]["reduced"]["a_physical"].size() == 4);
  std::string rel = out["descriptions"]["reduced"]["relations"][0];
  CHECK(rel.find("a5 = ") == 0);
  ex r = P(rel.substr(5));
  CHECK((r - P("g0*a2/l1")).normal().is_zero());
  // with l1 (or g0) unknown, a2 = l1 (m2 dc2 + mp l2) and a5 = g0 (m2 dc2 + mp l2) are independent: five are minimal
  for (const char* known : {R"J(["l2", "g0"])J", R"J(["l1", "l2"])J"}) {
    json j = json::parse(text);
    j["known"] = json::parse(known);
    json o = io::toJson(regressor::solveRegressor(regressor::readRegressorCase(io::Node(j, "")), {}).report);
    INFO("known " << known);
    CHECK(!o["symbolic"].contains("reduced"));
    bool minimal = false;
    for (const auto& n : o["notes"]) minimal = minimal || n.get<std::string>().find("the 5 given coefficients are minimal") != std::string::npos;
    CHECK(minimal);
  }
  // without the expressions, the note says what holds: minimal as given
  json bare = solve(R"J({"problem": "regressor", "model": {"M": [["a1 + 2*a2*cos(q2)", "a3 + a2*cos(q2)"],
    ["a3 + a2*cos(q2)", "a3"]], "g": ["a4*cos(q1) + a5*cos(q1+q2)", "a5*cos(q1+q2)"]}})J");
  bool said = false;
  for (const auto& n : bare["notes"]) said = said || n.get<std::string>().find("minimal as given") != std::string::npos;
  CHECK(said);
}

TEST_CASE("the Slotine-Li regressor at qdot_r = qdot, qdd_r = qdd is the regressor of tau", "[regressor]") {
  std::string robot = R"J("robot": {"joints": [{"l": "l1", "dc": "dc1", "m": "m1", "I": "I1"}, {"type": "P", "offset": "pi/2",
    "dc": "dc2", "m": "m2", "I": "I2"}, {"l": "l3", "dc": "dc3", "dcy": "e3", "m": "m3", "I": "I3"}], "gravity": [0, "-g0"]},
    "friction": {"viscous": ["fv1", "fv2", "fv3"], "coulomb": ["fc1", "fc2", "fc3"]})J";
  auto plain = regressor::deriveRegressor(readCase(R"J({"problem": "regressor", )J" + robot + "}"));
  auto ref = regressor::deriveRegressor(readCase(R"J({"problem": "regressor", "reference": true, )J" + robot + "}"));
  CHECK(ref.p.rank() == plain.p.rank());
  GiNaC::exmap toActual;
  for (int i = 0; i < 3; ++i) {
    toActual[core::dqr(i)] = core::dq(i);
    toActual[core::ddqr(i)] = core::ddq(i);
  }
  auto q = core::qSymbols(3);
  for (int i = 0; i < 3; ++i) {
    ex yr = 0, y = 0;
    for (int b = 0; b < ref.p.rank(); ++b) yr += ref.p.Y[b][i].toEx(q) * ref.p.a[b];
    for (int b = 0; b < plain.p.rank(); ++b) y += plain.p.Y[b][i].toEx(q) * plain.p.a[b];
    CHECK(TrigPoly::fromEx((yr.subs(toActual) - y).expand(), q).isZero());
  }
}

TEST_CASE("friction adds one coefficient per friction parameter: F_v qdot and F_c sign(qdot)", "[regressor]") {
  std::string text = testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/regressor/2r-friction-x-gravity.json");
  regressor::Derived d = regressor::deriveRegressor(readCase(text));
  // I1 + m1 dc1^2 + m2 l1^2, g0 (m1 dc1 + m2 l1), I2 (dc2 = 0), fv1, fc1, fv2, fc2
  REQUIRE(d.p.rank() == 7);
  auto q = core::qSymbols(2);
  for (int b = 3; b < 7; ++b) {
    int joint = (b - 3) / 2;
    bool coulomb = (b - 3) % 2 == 1;
    ex want = coulomb ? ex(core::sign(core::dq(joint))) : ex(core::dq(joint));
    CHECK((d.p.Y[b][joint].toEx(q) - want).expand().is_zero());
    CHECK(d.p.Y[b][1 - joint].isZero());
  }
  CHECK((d.p.a[2] - P("I2")).is_zero());
}

TEST_CASE("numeric Y, a and tau at the case's state agree with the CAS-free model", "[regressor]") {
  json out = solve(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/regressor/2r-numeric-state.json"));
  REQUIRE(out["numeric"].contains("tau"));
  CHECK(out["checks"]["numeric_model"] == "holds");
  model::NumericRobot r;
  r.joints = {{model::JointType::Revolute, 1.0, 0, 10, 0.5, 0, 0.8}, {model::JointType::Revolute, 0.8, 0, 6, 0.4, 0, 0.35}};
  r.gravity = {0, -9.81};
  r.payloadM = 1.5;
  Eigen::VectorXd q(2), qd(2), qdd(2);
  q << M_PI / 4, -M_PI / 6;
  qd << 0.5, -1;
  qdd << 1, 2;
  model::NumericWorkspace ws(r);
  Eigen::MatrixXd M;
  Eigen::VectorXd c, g;
  model::inertiaMatrix(r, q, ws, M);
  model::coriolisVector(r, q, qd, ws, c);
  model::gravityVector(r, q, ws, g);
  Eigen::VectorXd tau = M * qdd + c + g;
  for (int i = 0; i < 2; ++i) CHECK(out["numeric"]["tau"][i].get<double>() == Approx(tau[i]).epsilon(1e-12));
}

TEST_CASE("the torque along a motion is the numeric model's at q(t) and its derivatives", "[regressor]") {
  json out = solve(R"J({"problem": "regressor", "robot": {"joints": [{"l": "l1", "dc": "dc1", "m": "m1", "I": "I1"},
    {"l": "l2", "dc": "dc2", "m": "m2", "I": "I2"}], "gravity": [0, "-g0"]},
    "values": {"l1": 1, "l2": 0.5, "dc1": 0.4, "dc2": 0.2, "m1": 3, "m2": 2, "I1": 0.3, "I2": 0.1, "g0": 9.81},
    "motion": {"q": ["t^2", "sin(t)"], "times": [0, 0.7]}})J");
  model::NumericRobot r;
  r.joints = {{model::JointType::Revolute, 1.0, 0, 3, 0.4, 0, 0.3}, {model::JointType::Revolute, 0.5, 0, 2, 0.2, 0, 0.1}};
  r.gravity = {0, -9.81};
  model::NumericWorkspace ws(r);
  for (int k = 0; k < 2; ++k) {
    double t = k == 0 ? 0 : 0.7;
    Eigen::VectorXd q(2), qd(2), qdd(2);
    q << t * t, std::sin(t);
    qd << 2 * t, std::cos(t);
    qdd << 2, -std::sin(t);
    Eigen::MatrixXd M;
    Eigen::VectorXd c, g;
    model::inertiaMatrix(r, q, ws, M);
    model::coriolisVector(r, q, qd, ws, c);
    model::gravityVector(r, q, ws, g);
    Eigen::VectorXd tau = M * qdd + c + g;
    for (int i = 0; i < 2; ++i) CHECK(out["numeric"]["motion"]["tau"][k][i].get<double>() == Approx(tau[i]).epsilon(1e-10));
  }
}

TEST_CASE("a symbol declared unknown that is not polynomial in tau, and bad fields, are one-line errors", "[regressor]") {
  auto err = [](const std::string& text) {
    try {
      solve(text);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  std::string robot = R"J("robot": {"joints": [{"l": "l1", "offset": "o1", "dc": "dc1", "m": "m1"}, {"l": "l2", "dc": "dc2", "m": "m2"}],
    "gravity": [0, "-g0"]})J";
  CHECK(err(R"J({"problem": "regressor", "known": ["l1", "g0"], )J" + robot + "}").find("o1") != std::string::npos);
  CHECK(err(R"J({"problem": "regressor", "known": ["l9"], )J" + robot + "}").find("known[0]") != std::string::npos);
  CHECK(err(R"J({"problem": "regressor", "friction": {"viscous": ["fv1"]}, )J" + robot + "}").find("friction.viscous") !=
        std::string::npos);
  CHECK(err(R"J({"problem": "regressor", "known": ["dq1"], )J" + robot + "}").find("joint variable") != std::string::npos);
  CHECK(err(R"J({"problem": "regressor", "reference": true, "motion": {"q": ["t", "0"], "times": [0]}, )J" + robot + "}")
            .find("motion") != std::string::npos);
  CHECK(err(R"J({"problem": "regressor", "motion": {"q": ["t", "0"], "times": []}, )J" + robot + "}").find("motion.times") !=
        std::string::npos);
  auto r = testing::runRobosolve("regressor " + testing::tempCase("regressor_bad", R"J({"problem": "regressor", "frictions": 1, )J" +
                                                                                       robot + "}"));
  CHECK(r.status == 1);
  CHECK(r.err.find("frictions: unknown field") != std::string::npos);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
}

TEST_CASE("every bundled regressor case prints as text and LaTeX with its derivation", "[regressor]") {
  for (const auto& entry : std::filesystem::directory_iterator(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/regressor")) {
    const std::string path = entry.path().string();
    INFO(path);
    for (const char* mode : {"", "--latex", "--json"}) {
      auto r = testing::runRobosolve(std::string("regressor --steps ") + mode + " " + path);
      CHECK(r.status == 0);
      CHECK(r.err.empty());
      if (std::string(mode) == "--json") {
        json out = json::parse(r.out);
        CHECK(out["steps"].contains("candidates"));
        CHECK(out["steps"].contains("groups"));
        CHECK(out["checks"]["identity"] == "holds");
        CHECK(out["checks"]["rank"] == out["symbolic"]["rank"]);
      }
    }
  }
}

TEST_CASE("a motion with a pole at one of its times is refused naming the joint and the instant",
          "[regressor][hardening]") {
  // GiNaC's "power::eval(): division by zero" reached the user
  for (const char* q : {"1/t", "sqrt(t)", "log(t + 1) + t^(3/2)"}) {
    INFO(q);
    const nlohmann::json j = {
        {"problem", "regressor"},
        {"robot", {{"joints", {{{"l", 1}, {"dc", "d"}, {"m", "m"}, {"I", 0.1}}}}, {"gravity", {0, -9.81}}}},
        {"motion", {{"q", {q}}, {"times", {0, 1}}}}};
    CHECK(testing::solveError(j, "regressor") ==
          "motion.q[0]: the motion, its velocity or its acceleration cannot be evaluated at t = 0: division by zero");
  }
}

TEST_CASE("numeric friction coefficients are nonnegative, and a motion takes at most 1000 times, as trajectory's at",
          "[regressor][hardening]") {
  const std::string robot = R"J("robot": {"joints": [{"l": 1, "dc": "d1", "m": "m1", "I": "I1"}]})J";
  CHECK(testing::solveError(json::parse(R"J({"problem": "regressor", "friction": {"viscous": ["fv"], "coulomb": [-2]}, )J" + robot + "}")) ==
        "friction.coulomb[0]: expected a nonnegative finite friction coefficient (friction dissipates), got -2");
  CHECK(testing::solveError(json::parse(R"J({"problem": "regressor", "friction": {"viscous": ["fv"]}, "values": {"fv": -1}, )J" + robot +
                                        "}")) ==
        "friction.viscous[0]: expected a nonnegative finite friction coefficient (friction dissipates), got -1");
  CHECK(testing::solveError(json::parse(R"J({"problem": "regressor", "friction": {"viscous": ["fv"]}, )J" + robot + "}")) == "(no error)");
  json many = json::parse(R"J({"problem": "regressor", "motion": {"q": ["t"]}, )J" + robot + "}");
  many["motion"]["times"] = std::vector<double>(1001, 0.5);
  CHECK(testing::solveError(many) == "motion.times: at most 1000 instants, got 1001 (each is a symbolic evaluation)");
}
