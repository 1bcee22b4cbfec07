// The trajectory kind against independent computations: tau(t) against the numeric (Eigen) dynamics
// of model/numeric_dynamics at sampled instants with finite-difference rates, the symbolic tau per
// segment against the numbers, the profiles against their boundary conditions, the uniform scaling
// against dense brute-force sampling (the bound is touched at k and broken just below it), the
// closed form without gravity, samples against the hand formula, and the minimum time against an
// odeint integration of the forward dynamics under the bang torques.
#include <catch2/catch.hpp>

#include <algorithm>
#include <functional>

#include <chrono>
#include <cmath>
#include <string>

#include <boost/numeric/odeint.hpp>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/io/case.hpp"
#include "robosolve/io/robot.hpp"
#include "robosolve/model/numeric_dynamics.hpp"
#include "robosolve/problems/trajectory/scaling.hpp"
#include "robosolve/problems/trajectory/trajectory.hpp"
#include "support/solve_error.hpp"
#include "support/run.hpp"

using namespace robosolve;
using namespace robosolve::trajectory;
using nlohmann::json;

namespace {

struct Loaded {
  json j;
  TrajectoryCase c;
};

Loaded load(const std::string& text) {
  Loaded l;
  l.j = json::parse(text);
  l.c = readTrajectoryCase(io::Node(l.j, ""));
  return l;
}

Loaded loadFile(const std::string& name) {
  return load(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/trajectory/" + name));
}

MotionEvaluator evaluator(const TrajectoryCase& c) {
  auto ev = MotionEvaluator::make(*c.trajectory, symbolicModel(c), c.friction, c.common.values);
  REQUIRE(ev);
  return std::move(*ev);
}

// through text, as the CLI writes it (NaN becomes null)
json solveJson(const TrajectoryCase& c, TrajectoryOptions opt = {}) {
  return json::parse(io::toJson(solveTrajectory(c, opt).report).dump());
}

// SymPy syntax back to GiNaC's (^ powers; spaces so that an exponent ends before the next term)
core::ex fromSympy(std::string s) {
  for (size_t p; (p = s.find("**")) != std::string::npos;) s.replace(p, 2, "^");
  std::string spaced;
  for (char ch : s) spaced += (ch == '+' || ch == '-') ? std::string(" ") + ch + " " : std::string(1, ch);
  return core::parseExpression(spaced, "");
}

const char* kTwoR = R"({
  "problem": "trajectory",
  "values": {"g0": 9.81, "l1": 0.9, "l2": 0.7, "m1": 7, "m2": 4},
  "robot": {"joints": [
      {"l": "l1", "dc": 0.4, "dcy": 0.05, "m": "m1", "I": 0.5, "offset": 0.2},
      {"l": "l2", "dc": 0.3, "m": "m2", "I": 0.2}],
    "gravity": [0, "-g0"]},
  "trajectory": {"T": 1.2, "joints": [
      {"profile": "quintic", "q_i": 0.1, "q_f": 1.4},
      {"profile": "trapezoidal", "q_i": -0.5, "q_f": 0.9, "t_acc": 0.3, "T": 1}]}
})";

}  // namespace

TEST_CASE("tau along the motion equals M qddot + c + g of the numeric Eigen model at sampled instants", "[trajectory]") {
  for (bool absolute : {false, true}) {
    json j = json::parse(kTwoR);
    if (absolute) j["coordinates"] = "absolute";
    TrajectoryCase c = readTrajectoryCase(io::Node(j, ""));
    auto ev = evaluator(c);
    auto nr = io::numericRobot(c.robot, c.common.values);
    REQUIRE(nr);
    model::NumericWorkspace ws(*nr);
    Eigen::MatrixXd M;
    Eigen::VectorXd cv, g;
    for (int seg = 0; seg < static_cast<int>(ev.segments().size()); ++seg)
      for (double t : gridInstants(ev.segments()[seg].a, ev.segments()[seg].b, 7)) {
        State st = ev.at(seg, t);
        // rates by central differences of q(t) inside the segment
        const double h = 1e-5, tt = std::clamp(t, ev.segments()[seg].a + 2 * h, ev.segments()[seg].b - 2 * h);
        State s0 = ev.at(seg, tt), sp = ev.at(seg, tt + h), sm = ev.at(seg, tt - h);
        CHECK((s0.qdot - (sp.q - sm.q) / (2 * h)).norm() < 1e-6);
        CHECK((s0.qddot - (sp.qdot - sm.qdot) / (2 * h)).norm() < 1e-5);
        model::inertiaMatrix(*nr, st.q, ws, M);
        model::coriolisVector(*nr, st.q, st.qdot, ws, cv);
        model::gravityVector(*nr, st.q, ws, g);
        Eigen::VectorXd tau = M * st.qddot + cv + g;
        CHECK((st.tau() - tau).norm() < 1e-9 * (1 + tau.norm()));
      }
  }
}

TEST_CASE("the symbolic tau of each segment evaluates to the numeric torque", "[trajectory]") {
  Loaded l = load(kTwoR);
  auto ev = evaluator(l.c);
  json out = solveJson(l.c);
  const auto& segs = out["symbolic"]["trajectory"];
  REQUIRE(segs.size() == ev.segments().size());
  for (size_t k = 0; k < segs.size(); ++k)
    for (int i = 0; i < 2; ++i) {
      core::ex tau = l.c.common.values.subs(fromSympy(segs[k]["tau"][i].get<std::string>()));
      const double t = 0.3 * ev.segments()[k].a + 0.7 * ev.segments()[k].b;
      double x;
      REQUIRE(core::toDouble(tau.subs(core::sym("t") == t), x));
      CHECK(x == Approx(ev.at(static_cast<int>(k), t).tau()[i]).epsilon(1e-9));
    }
}

TEST_CASE("profiles meet their boundary conditions and are continuous in q and qdot", "[trajectory]") {
  const char* profiles[] = {
      R"({"profile": "cubic", "q_i": 0.2, "q_f": -1.1})",
      R"({"profile": "quintic", "q_i": 0.2, "q_f": -1.1})",
      R"({"profile": "bang-bang", "q_i": 0.2, "q_f": -1.1, "t_switch": 0.7})",
      R"({"profile": "trapezoidal", "q_i": 0.2, "q_f": -1.1, "t_acc": 0.5})",
      R"({"profile": "trapezoidal", "q_i": 0.2, "q_f": -1.1, "t_acc_ratio": 0.5})",
      R"({"profile": "trapezoidal", "q_i": 0.2, "q_f": -1.1, "v_cruise": 0.8})"};
  for (const char* p : profiles) {
    json j = {{"problem", "trajectory"},
              {"robot", {{"joints", {{{"l", 1}, {"dc", 0.5}, {"m", 1}, {"I", 0.1}}}}}},
              {"trajectory", {{"T", 2}, {"joints", {json::parse(p)}}}}};
    TrajectoryCase c = readTrajectoryCase(io::Node(j, ""));
    auto ev = evaluator(c);
    const auto& segs = ev.segments();
    INFO(p);
    CHECK(ev.at(0, 0).q[0] == Approx(0.2).margin(1e-12));
    CHECK(ev.at(0, 0).qdot[0] == Approx(0).margin(1e-12));
    const int last = static_cast<int>(segs.size()) - 1;
    CHECK(ev.at(last, 2).q[0] == Approx(-1.1).margin(1e-12));
    CHECK(ev.at(last, 2).qdot[0] == Approx(0).margin(1e-12));
    for (int k = 0; k < last; ++k) {
      CHECK(ev.at(k, segs[k].b).q[0] == Approx(ev.at(k + 1, segs[k].b).q[0]).margin(1e-12));
      CHECK(ev.at(k, segs[k].b).qdot[0] == Approx(ev.at(k + 1, segs[k].b).qdot[0]).margin(1e-12));
    }
  }
  // the trapezoid's cruise speed V = Delta/(T - Ts) and acceleration A = V/Ts
  json j = {{"problem", "trajectory"},
            {"robot", {{"joints", {{{"l", 1}, {"dc", 0.5}, {"m", 1}, {"I", 0.1}}}}}},
            {"trajectory", {{"T", 2}, {"joints", {{{"profile", "trapezoidal"}, {"q_i", 0}, {"q_f", 3}, {"v_cruise", 2}}}}}}};
  auto ev = evaluator(readTrajectoryCase(io::Node(j, "")));
  REQUIRE(ev.segments().size() == 3);
  CHECK(ev.segments()[0].b == Approx(0.5));  // Ts = T - Delta/V
  CHECK(ev.at(1, 1.0).qdot[0] == Approx(2));
  CHECK(ev.at(0, 0.2).qddot[0] == Approx(4));
}

TEST_CASE("the scaled motion touches its bound at the critical instant and a slightly smaller k breaks it", "[trajectory]") {
  for (const char* name : {"cubic-2r-gravity.json", "bang-bang-2r-horizontal.json", "trapezoidal-quarter.json",
                           "friction-1r-pendulum.json"}) {
    INFO(name);
    Loaded l = loadFile(name);
    auto ev = evaluator(l.c);
    json out = solveJson(l.c);
    const double k = out["numeric"]["scaling"]["k"].get<double>();
    const auto& crit = out["numeric"]["scaling"]["critical"];
    REQUIRE(crit.size() >= 1);
    const double hi0 = l.j["bounds"]["tau_max"].is_array() ? l.j["bounds"]["tau_max"][0].get<double>()
                                                            : l.j["bounds"]["tau_max"].get<double>();
    auto bound = [&](int i) {
      return l.j["bounds"]["tau_max"].is_array() ? l.j["bounds"]["tau_max"][i].get<double>() : hi0;
    };
    // brute force: the worst ratio |tau_k| / tau_max over a dense grid, at k and at k (1 - 1e-6)
    auto worst = [&](double kk) {
      double w = 0;
      for (int seg = 0; seg < static_cast<int>(ev.segments().size()); ++seg)
        for (double t : gridInstants(ev.segments()[seg].a, ev.segments()[seg].b, 20000)) {
          Eigen::VectorXd tau = ev.at(seg, t).tauScaled(1 / kk);
          for (int i = 0; i < ev.dof(); ++i) w = std::max(w, std::fabs(tau[i]) / bound(i));
        }
      return w;
    };
    CHECK(worst(k) <= 1 + 1e-9);
    CHECK(worst(k * (1 - 1e-6)) > 1);
    // at the critical instant the critical joint is on its bound
    const int joint = crit[0]["joint"].get<int>() - 1;
    CHECK(std::fabs(crit[0]["tau_scaled"][joint].get<double>()) == Approx(bound(joint)).epsilon(1e-9));
    CHECK(out["numeric"]["scaling"]["T"].get<double>() == Approx(k * ev.T()));
  }
}

TEST_CASE("without gravity and friction k equals the closed form sqrt(max |tau_i| / tau_max_i)", "[trajectory]") {
  Loaded l = loadFile("bang-bang-2r-horizontal.json");
  json out = solveJson(l.c);
  const auto& mx = out["numeric"]["inverse_dynamics"]["max_abs_tau"];
  const double k = std::max(std::sqrt(mx[0].get<double>() / 4), std::sqrt(mx[1].get<double>() / 2));
  CHECK(out["numeric"]["scaling"]["k"].get<double>() == Approx(k).epsilon(1e-10));
  // a bang-bang switch: both one-sided torques reported at t = 1
  const auto& segs = out["numeric"]["inverse_dynamics"]["segments"];
  REQUIRE(segs.size() == 2);
  CHECK(segs[0]["to"].get<double>() == Approx(1));
  CHECK(segs[0]["tau_end"][0].get<double>() != Approx(segs[1]["tau_start"][0].get<double>()));
}

TEST_CASE("with gravity the closed form is not the scaling, and gravity alone can make a motion infeasible", "[trajectory]") {
  Loaded l = loadFile("cubic-2r-gravity.json");
  json out = solveJson(l.c);
  const auto& mx = out["numeric"]["inverse_dynamics"]["max_abs_tau"];
  const double closed = std::max(std::sqrt(mx[0].get<double>() / 200), std::sqrt(mx[1].get<double>() / 60));
  CHECK(std::fabs(out["numeric"]["scaling"]["k"].get<double>() - closed) > 1e-3);
  l.j["bounds"]["tau_max"] = {50, 60};  // m g at the horizontal arm exceeds 50
  TrajectoryCase c = readTrajectoryCase(io::Node(l.j, ""));
  json bad = solveJson(c);
  CHECK(bad["numeric"]["scaling"]["k"] == "unbounded");
  CHECK(bad["numeric"]["scaling"]["feasible_by_scaling"] == false);
  REQUIRE(bad["numeric"]["scaling"]["critical"].size() == 1);
  const auto& cr = bad["numeric"]["scaling"]["critical"][0];
  CHECK(cr["joint"] == 1);
  // static_torque is the vector D(t) = g(q(t)): here g1 = g0 (11 c1 + 2.4 c12), g2 = 2.4 g0 c12 by hand
  const double t = cr["t"].get<double>(), s = 3 * t * t - 2 * t * t * t;
  const double q1 = M_PI / 2 * s, q2 = M_PI / 2 * (1 - s);
  REQUIRE(cr["static_torque"].size() == 2);
  CHECK(cr["static_torque"][0].get<double>() == Approx(9.81 * (11 * std::cos(q1) + 2.4 * std::cos(q1 + q2))).epsilon(1e-9));
  CHECK(cr["static_torque"][1].get<double>() == Approx(9.81 * 2.4 * std::cos(q1 + q2)).epsilon(1e-9));
  CHECK(cr["static_torque"][0].get<double>() > 50);  // the violated bound
}

TEST_CASE("the Coulomb term at rest instants takes the sign of the coming and of the ending motion", "[trajectory]") {
  Loaded l = loadFile("friction-1r-pendulum.json");
  json out = solveJson(l.c);
  const auto& at = out["numeric"]["tau_at"];
  // at rest: tau = M qddot + g + Fc sign, qddot(0) = 0 for a quintic, so tau(0) = g(q_i) + Fc
  const double g0 = 3 * 9.81 * 0.3 * std::cos(-M_PI / 2), gT = 3 * 9.81 * 0.3 * std::cos(M_PI / 4);
  CHECK(at[0]["tau"][0].get<double>() == Approx(g0 + 1.2).margin(1e-9));
  CHECK(at[2]["tau"][0].get<double>() == Approx(gT + 1.2).margin(1e-9));
  CHECK(out["symbolic"]["tau_at"][0]["tau"][0].get<std::string>().find("Fc") != std::string::npos);
}

TEST_CASE("a symbolic single-segment motion gives tau(t) and tau at the instants in the symbols", "[trajectory]") {
  Loaded l = loadFile("symbolic-1r.json");
  json out = solveJson(l.c);
  CHECK(out["numeric"].empty());
  core::ex tau0 = fromSympy(out["symbolic"]["tau_at"][0]["tau"][0].get<std::string>());
  // at t = 0: qddot = b pi^2/T^2, q = a: tau = (Ic + m d^2) b pi^2/T^2 + m g0 d cos(a)
  core::ex expect = (core::sym("Ic") + core::sym("m") * GiNaC::pow(core::sym("d"), 2)) * core::sym("b") *
                        GiNaC::pow(GiNaC::Pi, 2) / GiNaC::pow(core::sym("T"), 2) +
                    core::sym("m") * core::sym("g0") * core::sym("d") * GiNaC::cos(core::sym("a"));
  CHECK((tau0 - expect).expand().is_zero());
}

TEST_CASE("scaling from samples follows k_i^2 = (tau_i - g_i)/(bound - g_i) over the given entries", "[trajectory]") {
  Loaded l = loadFile("samples-2r.json");
  json out = solveJson(l.c);
  const auto& s = out["numeric"]["samples"];
  // point 0 at q = 0: g = (m1 g0/2 + m2 g0 (l1 + 1/2), m2 g0 /2)
  const double g1 = 5 * 9.81 * 0.5 + 5 * 9.81 * 1.5, g2 = 5 * 9.81 * 0.5;
  CHECK(s["points"][0]["g"][0].get<double>() == Approx(g1));
  CHECK(s["points"][0]["g"][1].get<double>() == Approx(g2));
  const double k1 = std::sqrt((140 - g1) / (120 - g1));
  CHECK(s["k_joint"][0].get<double>() >= k1 * (1 - 1e-12));
  const double k = s["k"].get<double>();
  CHECK(s["T"].get<double>() == Approx(3 * k));
  for (const auto& p : s["points"])
    for (int i = 0; i < 2; ++i)
      if (!p["tau_scaled"][i].is_null()) CHECK(p["tau_scaled"][i].get<double>() <= l.j["bounds"]["tau_max"][i].get<double>() * (1 + 1e-9));
}

namespace {
// Integrates the forward dynamics under the bang torques: joint `k` gets the torque that realises a_acc
// until t_switch, the coast torque, then a_dec; the other joints hold with their gravity torque.
Eigen::VectorXd integrateBang(const TrajectoryCase& c, const json& mt, int k, Eigen::VectorXd q0) {
  auto nr = io::numericRobot(c.robot, c.common.values);
  REQUIRE(nr);
  model::NumericWorkspace ws(*nr);
  const int n = nr->dof();
  const double T = mt["T"].get<double>(), ts = mt["t_switch"].get<double>(), td = mt["t_dec_start"].get<double>();
  const double aAcc = mt["a_acc"].get<double>(), aDec = mt["a_dec"].get<double>();
  using S = std::vector<double>;
  double phaseAcc = 0;
  auto rhs = [&](const S& x, S& dx, double /*t*/) {
    Eigen::VectorXd q = Eigen::Map<const Eigen::VectorXd>(x.data(), n), qd = Eigen::Map<const Eigen::VectorXd>(x.data() + n, n);
    Eigen::MatrixXd M;
    Eigen::VectorXd cv, g, qdd(n);
    model::inertiaMatrix(*nr, q, ws, M);
    model::coriolisVector(*nr, q, qd, ws, cv);
    model::gravityVector(*nr, q, ws, g);
    Eigen::VectorXd want = Eigen::VectorXd::Zero(n);
    want[k] = phaseAcc;
    Eigen::VectorXd tau = M * want + cv + g;  // the torques of the optimum (constant on each phase)
    model::forwardDynamics(*nr, q, qd, tau, ws, qdd);
    for (int i = 0; i < n; ++i) {
      dx[i] = qd[i];
      dx[n + i] = qdd[i];
    }
  };
  S x(2 * n, 0.0);
  for (int i = 0; i < n; ++i) x[i] = q0[i];
  namespace ode = boost::numeric::odeint;
  auto phase = [&](double a, double b, double acc) {
    phaseAcc = acc;  // constant on the phase: the steps never straddle a switch
    if (b > a) ode::integrate_n_steps(ode::runge_kutta4<S>(), rhs, x, a, (b - a) / 4000, 4000);
  };
  phase(0, ts, aAcc);
  phase(ts, td, 0.0);
  phase(td, T, aDec);
  return Eigen::Map<Eigen::VectorXd>(x.data(), 2 * n);
}
}  // namespace

TEST_CASE("minimum-time motions reach q_f at rest at T under the bounds (odeint of the forward dynamics)", "[trajectory]") {
  for (const char* name : {"minimum-time-vertical-prismatic.json", "minimum-time-pp-decoupled.json"}) {
    INFO(name);
    Loaded l = loadFile(name);
    json out = solveJson(l.c);
    const auto& mt = out["numeric"]["minimum_time"];
    Eigen::VectorXd q0(2), qf(2);
    for (int i = 0; i < 2; ++i) {
      q0[i] = l.j["minimum_time"]["q_i"][i].get<double>();
      qf[i] = l.j["minimum_time"]["q_f"][i].get<double>();
    }
    double Tmax = 0;
    for (const auto& jt : mt["joints"]) {
      const int k = jt["joint"].get<int>() - 1;
      Eigen::VectorXd x = integrateBang(l.c, jt, k, q0);
      CHECK(x[k] == Approx(qf[k]).margin(1e-7));
      CHECK(x[2 + k] == Approx(0).margin(1e-7));
      Tmax = std::max(Tmax, jt["T"].get<double>());
      // optimality: with |a| bounded by [a_lo, a_hi] and |v| <= V, no rest-to-rest motion covers D in less time:
      // the farthest reachable distance in 0.999 T (bang-bang or bang-coast-bang) is shorter than D
      const double a1 = std::fabs(jt["a_acc"].get<double>()), a2 = std::fabs(jt["a_dec"].get<double>());
      const double V = jt["v_bound"].is_null() ? 1e300 : jt["v_bound"].get<double>(), T1 = 0.999 * jt["T"].get<double>();
      double vp = std::min(V, T1 * a1 * a2 / (a1 + a2));
      double reach = vp * T1 - vp * vp / (2 * a1) - vp * vp / (2 * a2);
      CHECK(reach < std::fabs(qf[k] - q0[k]));
    }
    CHECK(mt["T"].get<double>() == Approx(Tmax));
    CHECK(mt["feasible"] == true);
  }
}

TEST_CASE("the vertical prismatic joint has asymmetric accelerations (tau_max - g)/m and (tau_min - g)/m", "[trajectory]") {
  Loaded l = loadFile("minimum-time-vertical-prismatic.json");
  json out = solveJson(l.c);
  const auto& j = out["numeric"]["minimum_time"]["joints"][0];
  const double g = 15 * 9.81;
  CHECK(j["a_bounds"][1].get<double>() == Approx((300 - g) / 15));
  CHECK(j["a_bounds"][0].get<double>() == Approx((-300 - g) / 15));
  CHECK(j["limited_by"]["acc"] == "tau1_max");
  CHECK(j["limited_by"]["dec"] == "tau1_min");
}

TEST_CASE("the symbolic minimum-time joints name their joint as the numeric ones do", "[trajectory]") {
  Loaded l = loadFile("minimum-time-pp-decoupled.json");
  json out = solveJson(l.c);
  const auto& num = out["numeric"]["minimum_time"]["joints"];
  const auto& sym = out["symbolic"]["minimum_time"]["joints"];
  REQUIRE(num.size() == 2);
  REQUIRE(sym.size() == num.size());
  for (size_t k = 0; k < num.size(); ++k) CHECK(sym[k]["joint"] == num[k]["joint"]);
  CHECK(sym[1]["joint"] == 2);
}

TEST_CASE("a two-joint scaling to 1e-9 takes a few milliseconds in-process", "[trajectory]") {
  Loaded l = loadFile("cubic-2r-gravity.json");
  auto ev = evaluator(l.c);
  Bounds b{{200.0, 60.0}, {-200.0, -60.0}, {std::nullopt, std::nullopt}, {std::nullopt, std::nullopt}};
  auto t0 = std::chrono::steady_clock::now();
  ScalingResult r = uniformScaling(ev, b);
  const double ms = std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
  WARN(fmt::format("2-joint uniform scaling: {:.2f} ms, k = {:.12g}", ms, r.k));
  CHECK(r.k > 0);
  CHECK(ms < 200);  // generous: shared CI cores
}

TEST_CASE("every input error of the contract is one line naming its path", "[trajectory]") {
  const std::string robot = R"("robot": {"joints": [{"l": 1, "dc": 0.5, "m": 1, "I": 0.1}, {"l": 1, "dc": 0.5, "m": 1, "I": 0.1}]})";
  const std::string traj = R"("trajectory": {"T": 2, "joints": [{"profile": "cubic", "q_i": 0, "q_f": 1}, 0]})";
  auto kase = [&](const std::string& body) { return "{\"problem\": \"trajectory\", " + body + "}"; };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {kase(traj), "robot: missing field (or give a \"model\")"},
      {kase(robot + R"(, "model": {"M": [[1, 0], [0, 1]]}, )" + traj), "model: give either \"robot\" or \"model\", not both"},
      {kase(R"("robot": {"joints": [{"l": 1}]}, "trajectory": {"T": 1, "joints": [0]})"),
       "robot.joints[0].m: missing mass (the inverse dynamics needs every link's mass)"},
      {kase(R"("model": {"M": [[1, "q2"], [0, 1]]}, )" + traj), "model.M: expected a symmetric matrix"},
      {kase(R"("values": {"t": 1}, )" + robot + ", " + traj), "values.t: reserved name (time t or a joint variable)"},
      {kase(R"("robot": {"joints": [{"l": "2*t", "m": 1}, {"m": 1}]}, )" + traj),
       "robot.joints[0].l: t: reserved name (time t or a joint variable), not a parameter"},
      {kase(R"("robot": {"joints": [{"l": 1, "m": -2}, {"m": 1}]}, )" + traj),
       "robot.joints[0].m: expected a nonnegative finite mass, got -2"},
      {kase(robot), "trajectory: missing (give \"trajectory\", \"samples\" or \"minimum_time\")"},
      {kase(robot + R"(, "trajectory": {"joints": ["t", 0]})"), "trajectory.T: missing field (needed by expression joints)"},
      {kase(robot + R"(, "trajectory": {"T": 1, "joints": [0]})"), "trajectory.joints: expected 2 entries (one per joint), got 1"},
      {kase(robot + R"(, "trajectory": {"T": 1, "joints": ["q1*t", 0]})"),
       "trajectory.joints[0]: joint variables ['q1'] in a motion expression (use t)"},
      {kase(robot + R"(, "trajectory": {"T": 1, "joints": [{"profile": "cubicc", "q_i": 0, "q_f": 1}, 0]})"),
       "trajectory.joints[0].profile: expected one of cubic, quintic, bang-bang, trapezoidal"},
      {kase(robot + R"(, "trajectory": {"T": 1, "joints": [{"profile": "trapezoidal", "q_i": 0, "q_f": 1}, 0]})"),
       "trajectory.joints[0]: trapezoidal: give exactly one of t_acc, t_acc_ratio, v_cruise"},
      {kase(robot + R"(, "trajectory": {"T": 1, "joints": [{"profile": "trapezoidal", "q_i": 0, "q_f": 1, "t_acc": 0.7}, 0]})"),
       "trajectory.joints[0].t_acc: expected an acceleration time in (0, T/2], got 0.7"},
      {kase(robot + R"(, "trajectory": {"T": 1, "joints": [{"profile": "bang-bang", "q_i": 0, "q_f": 1, "t_acc": 0.3}, 0]})"),
       "trajectory.joints[0].t_acc: not a parameter of the bang-bang profile"},
      {kase(robot + R"(, "trajectory": {"T": 1, "joints": [0, {"profile": "cubic", "q_i": 0, "q_f": 1, "T": 2}]})"),
       "trajectory.joints[1].T: longer than the trajectory T"},
      {kase(robot + R"(, "trajectory": {"joints": [{"profile": "cubic", "q_i": 0, "q_f": 1, "T": "T1"}, {"profile": "cubic", "q_i": 0, "q_f": 1, "T": "T2"}]})"),
       "trajectory: the switching instants need numeric values (\"values\") to be ordered"},
      {kase(robot + ", " + traj + R"(, "at": [3])"), "at[0]: instant 3 outside [0, T]"},
      {kase(robot + R"(, "minimum_time": {"q_i": [0, 0], "q_f": [1, 0]})"), "bounds: missing field"},
      {kase(robot + ", " + traj + R"(, "bounds": {"tau_max": [-1, 2]})"),
       "bounds.tau_max[0]: expected a positive bound (tau_min defaults to -tau_max)"},
      {kase(robot + ", " + traj + R"(, "bounds": {"tau_max": [1, 2], "tau_min": [3, -2]})"),
       "bounds.tau_max[0]: expected tau_min < tau_max"},
      {kase(robot + ", " + traj + R"(, "samples": {"points": [{"q": [0, 0], "tau": [1, 1]}]}, "bounds": {"tau_max": 1})"),
       "samples: not together with \"trajectory\""},
      {kase(robot + R"(, "friction": {"viscous": 1}, "samples": {"points": [{"q": [0, 0], "tau": [1, 1]}]}, "bounds": {"tau_max": 1})"),
       "friction: not allowed with samples (the sampled torque must be M q'' + c + g)"},
      {kase(robot + R"(, "friction": {"viscous": 1}, "minimum_time": {"q_i": [0, 0], "q_f": [1, 0]}, "bounds": {"tau_max": 1})"),
       "friction: not supported by minimum_time"},
      {kase(robot + R"(, "minimum_time": {"q_i": [0, 0], "q_f": [0, 0]}, "bounds": {"tau_max": 1})"),
       "minimum_time.q_f: equal to q_i (no motion)"},
      {kase(robot + R"(, "minimum_time": {"q_i": [0, 0], "q_f": [1, 0], "limiting": [3]}, "bounds": {"tau_max": 1})"),
       "minimum_time.limiting: expected distinct joint numbers from 1 to 2"},
      {kase(robot + R"(, "minimum_time": {"q_i": [0, 0], "q_f": [1, 0], "limiting": [2]}, "bounds": {"tau_max": [1, null]})"),
       "minimum_time.limiting: joint 2 has no torque bound"},
  };
  for (const auto& [text, message] : cases) {
    INFO(text);
    auto r = testing::runRobosolve("trajectory " + testing::tempCase("traj_err", text));
    CHECK(r.status == 1);
    CHECK(r.err.find(": " + message) != std::string::npos);
    CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  }
}

TEST_CASE("minimum_time refuses what section 6 does not solve, naming the joint", "[trajectory]") {
  const std::string pend = R"({"problem": "trajectory", "values": {"g0": 9.81},
    "robot": {"joints": [{"l": 1, "dc": 0.5, "m": 2, "I": 0.1}], "gravity": [0, "-g0"]},
    "minimum_time": {"q_i": [0], "q_f": [1]}, "bounds": {"tau_max": 30}})";
  auto r = testing::runRobosolve("trajectory " + testing::tempCase("traj_mt1", pend));
  CHECK(r.status == 1);
  CHECK(r.err.find("minimum_time: the torque of joint 1 is not constant along the motion (g varies)") != std::string::npos);
  const std::string rr = R"({"problem": "trajectory",
    "robot": {"joints": [{"l": 1, "dc": 0.5, "m": 2, "I": 0.1}, {"l": 1, "dc": 0.5, "m": 2, "I": 0.1}]},
    "minimum_time": {"q_i": [0, 0.5], "q_f": [1, 0.5]}, "bounds": {"tau_max": [30, 10]}})";
  r = testing::runRobosolve("trajectory " + testing::tempCase("traj_mt2", rr));
  CHECK(r.err.find("minimum_time: the torque of joint 2 depends on both the acceleration and the squared velocity of joint 1") != std::string::npos);
  const std::string held = R"({"problem": "trajectory", "values": {"g0": 9.81},
    "robot": {"joints": [{"type": "P", "offset": "pi/2", "m": 20}, {"type": "P", "offset": "-pi/2", "m": 5}], "gravity": [0, "-g0"]},
    "minimum_time": {"q_i": [0, 0], "q_f": [0, 1]}, "bounds": {"tau_max": [100, 50]}})";
  r = testing::runRobosolve("trajectory " + testing::tempCase("traj_mt3", held));
  CHECK(r.err.find("minimum_time: joint 1 cannot hold the static torque 245.25 within its bounds") != std::string::npos);
  const std::string noacc = R"({"problem": "trajectory",
    "robot": {"joints": [{"type": "P", "m": 20}, {"type": "P", "offset": "pi/2", "m": 5}]},
    "minimum_time": {"q_i": [0, 0], "q_f": [0, 1]}, "bounds": {"tau_max": [100, null]}})";
  r = testing::runRobosolve("trajectory " + testing::tempCase("traj_mt4", noacc));
  CHECK(r.err.find("minimum_time: joint 2 has no acceleration bound (the minimum time would be zero)") != std::string::npos);
}

TEST_CASE("a motion written without spaces after a power (t^3-100*t) is read as two terms", "[trajectory]") {
  json j = {{"problem", "trajectory"},
            {"robot", {{"joints", {{{"l", 1}, {"dc", 0.5}, {"m", 1}, {"I", 0.1}}}}}},
            {"trajectory", {{"T", 1}, {"joints", {"t^3-100*t"}}}}};
  auto ev = evaluator(readTrajectoryCase(io::Node(j, "")));
  CHECK(ev.at(0, 0.5).q[0] == Approx(0.125 - 50));
}

TEST_CASE("k is accurate to 1e-9 against a 10^6-point brute force of the hand-derived pendulum exits", "[trajectory]") {
  // q = a + b (1 - cos(pi t/T)): qddot = b (pi/T)^2 cos(pi t/T); tau = J qddot + m g0 d cos(q), J = Ic + m d^2
  const double a = 0.3, b = 1.1, T = 0.8, m = 2, d = 0.5, Ic = 0.1, g0 = 9.81, hi = 25, lo = -18;
  json j = {{"problem", "trajectory"},
            {"values", {{"a", a}, {"b", b}, {"T", T}, {"m", m}, {"d", d}, {"Ic", Ic}, {"g0", g0}}},
            {"robot", {{"joints", {{{"l", 1}, {"dc", "d"}, {"m", "m"}, {"I", "Ic"}}}}, {"gravity", {0, "-g0"}}}},
            {"trajectory", {{"T", "T"}, {"joints", {"a + b*(1 - cos(pi*t/T))"}}}},
            {"bounds", {{"tau_max", hi}, {"tau_min", lo}, {"qdot_max", 7}}}};
  TrajectoryCase c = readTrajectoryCase(io::Node(j, ""));
  json out = solveJson(c);
  const double J = Ic + m * d * d, w = M_PI / T;
  double sMin = 1e300;
  const int N = 1000000;
  for (int k = 0; k <= N; ++k) {
    const double t = T * k / N, q = a + b * (1 - std::cos(w * t)), A = J * b * w * w * std::cos(w * t);
    const double D = m * g0 * d * std::cos(q), v = std::fabs(b * w * std::sin(w * t));
    if (A > 0) sMin = std::min(sMin, std::sqrt((hi - D) / A));
    if (A < 0) sMin = std::min(sMin, std::sqrt((lo - D) / A));
    if (v > 0) sMin = std::min(sMin, 7 / v);
  }
  CHECK(out["numeric"]["scaling"]["k"].get<double>() == Approx(1 / sMin).epsilon(1e-9));
}

TEST_CASE("a given model without joint types takes q2 outside cos/sin as prismatic and matches the robot's torque", "[trajectory]") {
  // RP polar arm: M = [[I1 + m2 q2^2, 0], [0, m2]], c = (2 m2 q2 dq1 dq2, -m2 q2 dq1^2), horizontal
  const char* traj = R"("trajectory": {"T": 1, "joints": [{"profile": "cubic", "q_i": 0, "q_f": 1}, {"profile": "quintic", "q_i": 0.5, "q_f": 0.9}]})";
  json given = json::parse(std::string(R"({"problem": "trajectory", "values": {"I1": 0.4, "m2": 3},
      "model": {"M": [["I1 + m2*q2^2", 0], [0, "m2"]]}, )") + traj + "}");
  json robot = json::parse(std::string(R"({"problem": "trajectory",
      "robot": {"joints": [{"l": 0, "dc": 0, "m": 1, "I": 0.4}, {"type": "P", "l": 0, "dc": 0, "m": 3}]}, )") + traj + "}");
  auto a = evaluator(readTrajectoryCase(io::Node(given, ""))), b = evaluator(readTrajectoryCase(io::Node(robot, "")));
  for (double t : {0.0, 0.3, 0.77, 1.0}) CHECK((a.at(0, t).tau() - b.at(0, t).tau()).norm() < 1e-12);
}

TEST_CASE("a motion that is not smooth on [0, T] is refused with the instant, never searched as a number",
          "[trajectory][hardening]") {
  // these gave max |tau| = 0 and "feasible by scaling" (NaN lost in the searches) or k = 5e23 (tan's pole)
  const std::string robot = R"j("robot": {"joints": [{"l": 1, "dc": 0.5, "m": 1, "I": 0.1}], "gravity": [0, -9.81]})j";
  auto kase = [&](const std::string& motion, const std::string& T = "1") {
    return R"j({"problem": "trajectory", )j" + robot + R"j(, "trajectory": {"T": )j" + T + R"j(, "joints": [)j" + motion +
           R"j(]}, "bounds": {"tau_max": [100]}})j";
  };
  const std::vector<std::pair<std::string, std::string>> cases = {
      {kase("\"1/(t - 1/2)\""), "it has a pole near t = 0.5"},
      {kase("\"tan(pi*t)\""), "it has a pole near t = 0.50025"},
      {kase("\"tan(pi*t)\"", "1.2"), "it has a pole near t = 0.5001"},  // between two instants of the grid
      {kase("\"1/(t - 1/3)^2\""), "it has a pole near t = 0.33325"},  // the base changes sign
      {kase("\"t/sin(3*t - 1)\""), "it has a pole near t = 0.33325"},
      {kase("\"sqrt(t)\""), "its velocity is not finite at t = 0"},
      {kase("\"log(t)\""), "the motion is not finite at t = 0"},
      {kase("\"sqrt(t - 1/2)\""), "the motion is not a real number (or overflows double precision) at t = 0"},
      {kase("\"t^(5/2)\""), ""},  // smooth enough: q, qdot, qddot finite on [0, 1]
      {kase("\"(t - 1/3)^(1/3)\""), "the motion is not a real number (or overflows double precision) at t = 0"}};
  for (const auto& [text, message] : cases) {
    INFO(text);
    const Loaded l = load(text);
    if (message.empty()) {
      CHECK_NOTHROW(solveTrajectory(l.c, {}));
      continue;
    }
    try {
      solveTrajectory(l.c, {});
      FAIL("solved");
    } catch (const InputError& e) {
      CHECK(e.where() == "trajectory.joints[0]");
      CHECK(e.message() == "the motion is not smooth on [0, T]: " + message);
    }
  }
}

TEST_CASE("abs and sign of t are refused in a motion (a kink, a jump: no qddot)", "[trajectory][hardening]") {
  for (const char* motion : {"sign(t - 1/2)", "abs(t - 1/2)", "t + 2*abs(sin(t))"}) {
    INFO(motion);
    const std::string text = std::string(R"j({"problem": "trajectory", "robot": {"joints": [{"l": 1, "m": 1}]}, )j") +
                             R"j("trajectory": {"T": 1, "joints": [")j" + motion + R"j("]}})j";
    try {
      load(text);
      FAIL("read");
    } catch (const InputError& e) {
      CHECK(e.where() == "trajectory.joints[0]");
      CHECK_THAT(e.message(), Catch::EndsWith(" of t in a motion: a motion is smooth on [0, T] (write its pieces as "
                                              "separate cases, or use a profile)"));
    }
  }
  CHECK_NOTHROW(load(R"j({"problem": "trajectory", "values": {"a": -2}, "robot": {"joints": [{"l": 1, "m": 1}]},
                         "trajectory": {"T": 1, "joints": ["abs(a)*t"]}})j"));  // abs of a constant: smooth
}

TEST_CASE("a model beyond double precision is said, not left without numeric results", "[trajectory][hardening]") {
  const Loaded l = load(R"j({"problem": "trajectory", "values": {"m": 1e308},
      "robot": {"joints": [{"l": 1, "dc": 0.5, "m": "m", "I": 0.1}], "gravity": [0, -9.81]},
      "trajectory": {"T": 1, "joints": [{"profile": "cubic", "q_i": 0, "q_f": 1}]}, "bounds": {"tau_max": [100]}})j");
  CHECK_THROWS_WITH(solveTrajectory(l.c, {}),
                    "the model cannot be evaluated in double precision: a number in it is no finite double: it is too "
                    "large for floating point (about 1e308)");
}

TEST_CASE("more than 1000 instants in at are refused at once", "[trajectory][hardening]") {
  nlohmann::json j = nlohmann::json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/trajectory/cubic-2r-gravity.json"));
  j["at"] = nlohmann::json::array();
  for (int k = 0; k <= 100000; ++k) j["at"].push_back(k / 100000.0);
  try {
    readTrajectoryCase(io::Node(j, ""));
    FAIL("read");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "at: at most 1000 instants, got 100001 (each is a symbolic evaluation)");
  }
}

TEST_CASE("friction coefficients are nonnegative: negative viscous or Coulomb friction is refused naming the entry",
          "[trajectory][hardening]") {
  const auto withFriction = [](const json& friction) {
    json j = json::parse(R"({"problem": "trajectory", "values": {"Fv": -0.5},
        "robot": {"joints": [{"l": 0.6, "dc": 0.3, "m": 3, "I": 0.09}], "gravity": [0, -9.81]},
        "trajectory": {"T": 1.5, "joints": [{"profile": "quintic", "q_i": "-pi/2", "q_f": "pi/4"}]}})");
    j["friction"] = friction;
    return testing::solveError(j);
  };
  CHECK(withFriction({{"viscous", -0.5}}) ==
        "friction.viscous: expected a nonnegative finite friction coefficient (friction dissipates), got -0.5");
  CHECK(withFriction({{"viscous", "Fv"}}) ==
        "friction.viscous: expected a nonnegative finite friction coefficient (friction dissipates), got -0.5");
  CHECK(withFriction({{"coulomb", json::array({-1})}}) ==
        "friction.coulomb[0]: expected a nonnegative finite friction coefficient (friction dissipates), got -1");
  CHECK(withFriction({{"viscous", 0.5}, {"coulomb", 1.2}}) == "(no error)");
}

TEST_CASE("a duration outside [1e-6, 1e6] s is refused where it is given, never evaluated to zeros", "[trajectory][hardening]") {
  const auto withT = [](const json& T, bool profileT) {
    json j = json::parse(R"({"problem": "trajectory", "robot": {"joints": [{"l": 1, "dc": 0.5, "m": 1, "I": 0.1}]},
                             "values": {"T0": 1e300}, "trajectory": {"joints": [{"profile": "cubic", "q_i": 0, "q_f": 1}]}})");
    if (profileT) j["trajectory"]["joints"][0]["T"] = T;
    else j["trajectory"]["T"] = T;
    return testing::solveError(j);
  };
  CHECK(withT(1e300, false) == "trajectory.T: expected a duration in [1e-6, 1e6] s, got 1e+300");
  CHECK(withT("T0", false) == "trajectory.T: expected a duration in [1e-6, 1e6] s, got 1e+300");
  CHECK(withT(1e-300, false) == "trajectory.T: expected a duration in [1e-6, 1e6] s, got 1e-300");
  CHECK(withT(1e-12, true) == "trajectory.joints[0].T: expected a duration in [1e-6, 1e6] s, got 1e-12");
  CHECK(withT(-1, true) == "trajectory.joints[0].T: expected a positive duration, got -1");
  CHECK(withT(1e6, false) == "(no error)");
  CHECK(withT(1e-6, false) == "(no error)");
}

TEST_CASE("bounds, sampled torques and minimum-time positions beyond double-precision scales are refused naming the entry",
          "[trajectory][hardening]") {
  const auto edited = [](const std::string& rel, const std::function<void(json&)>& edit) {
    json j = json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/trajectory/" + rel));
    edit(j);
    return testing::solveError(j);
  };
  // a sampled torque of 1e308 was scaled into "feasible" with k = 0.94
  CHECK(edited("samples-2r.json", [](json& j) { j["samples"]["points"][0]["tau"] = {"1e308", "1e308"}; }) ==
        "samples.points[0].tau[0]: expected |x| <= 1e+12, got 1e+308");
  // "floating point overflow" and "power::eval(): division by zero" without a path
  CHECK(edited("minimum-time-pp-decoupled.json", [](json& j) { j["bounds"]["tau_max"][0] = "1e300"; }) ==
        "bounds.tau_max[0]: expected a magnitude in [1e-09, 1e+12], got 1e+300");
  CHECK(edited("minimum-time-pp-decoupled.json", [](json& j) { j["values"]["F1"] = "1e-300"; }) ==
        "bounds.tau_max[0]: expected a magnitude in [1e-09, 1e+12], got 1e-300");
  CHECK(edited("minimum-time-pp-decoupled.json", [](json& j) { j["bounds"]["qdot_max"] = {"1e-300", 1.2}; }) ==
        "bounds.qdot_max[0]: expected a magnitude in [1e-09, 1e+12], got 1e-300");
  // it blamed trajectory.joints[0], a field the case does not have
  CHECK(edited("minimum-time-pp-decoupled.json", [](json& j) { j["minimum_time"]["q_f"][0] = "1e300"; }) ==
        "minimum_time.q_f[0]: expected |x| <= 1e+06, got 1e+300");
  CHECK(edited("minimum-time-pp-decoupled.json", [](json&) {}) == "(no error)");
  CHECK(edited("samples-2r.json", [](json&) {}) == "(no error)");
}

TEST_CASE("trajectory and regressor take at most 16 joints: their model is symbolic in q whatever the values",
          "[trajectory][hardening]") {
  // 1,000 numeric joints reached 940 MB before the term budget stopped them
  json j = {{"problem", "trajectory"}, {"trajectory", {{"T", 1}, {"joints", json::array()}}}};
  for (int i = 0; i < 17; ++i) {
    j["robot"]["joints"].push_back({{"l", 1}, {"m", 1}, {"dc", 0.5}, {"I", 0.1}});
    j["trajectory"]["joints"].push_back({{"profile", "cubic"}, {"q_i", 0}, {"q_f", 1}});
  }
  CHECK(testing::solveError(j) ==
        "robot.joints: 17 joints: trajectory is solved for chains of at most 16 joints (its model is symbolic in q, whatever the values)");
  json r = {{"problem", "regressor"}, {"robot", j["robot"]}};
  CHECK(testing::solveError(r) ==
        "robot.joints: 17 joints: regressor is solved for chains of at most 16 joints (its model is symbolic in q, whatever the values)");
}

TEST_CASE("a finite motion value beyond 1e15 is said with its size, not called infinite", "[trajectory][hardening]") {
  json j = json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/trajectory/symbolic-1r.json"));
  // q = a + b (1 - cos(pi t / T)) with b = 1e300: finite, but no robot's (qddot(0) = b pi^2 = 9.87e300)
  j["values"] = {{"a", 0}, {"b", "1e300"}, {"T", 1}, {"m", 1}, {"d", 0.5}, {"Ic", 0.1}, {"l", 1}, {"g0", 9.81}};
  CHECK(testing::solveError(j) == "trajectory.joints[0]: the motion is not smooth on [0, T]: its acceleration is 9.87e+300, "
                                  "beyond 1e15 (a pole double precision missed, or a value far beyond a robot's) at t = 0");
}

TEST_CASE("the plot and csv files draw the minimum-time motion, refuse a samples-only case and create their directory",
          "[trajectory][files]") {
  const std::string cases = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/trajectory/";
  const std::string dir = "/tmp/robosolve_plot_" + std::to_string(::getpid());
  std::remove((dir + "/new/min.svg").c_str());
  auto r = testing::runRobosolve("trajectory --plot " + dir + "/new/min.svg --csv " + dir + "/new/min.csv " + cases +
                                 "minimum-time-pp-decoupled.json");
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("plot of the minimum-time motion written to " + dir + "/new/min.svg"));
  const std::string svg = testing::slurp(dir + "/new/min.svg"), csv = testing::slurp(dir + "/new/min.csv");
  CHECK_THAT(svg, Catch::StartsWith("<svg") || Catch::StartsWith("<?xml"));
  CHECK(std::count(csv.begin(), csv.end(), '\n') > 10);
  auto samples = testing::runRobosolve("trajectory --plot " + dir + "/s.svg " + cases + "samples-2r.json");
  CHECK(samples.status == 1);
  CHECK_THAT(samples.err, Catch::Contains("samples: --plot: the case has samples only, no motion to draw"));
  auto blocked = testing::runRobosolve("trajectory --plot " + dir + "/new/min.svg/x.svg " + cases + "cubic-2r-gravity.json");
  CHECK(blocked.status != 0);  // a file where the directory should be: said, not ignored
  CHECK_THAT(blocked.err, Catch::Contains("cannot create the directory"));
}
