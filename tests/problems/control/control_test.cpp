// control against independent routes: each law's torque put into the CAS-free dynamics M qdd + c + g = tau gives the
// closed loop the law claims (the error polynomial, Vdot of its Lyapunov function, dT/dt = -gamma T), Mdot by finite
// differences; the force loop against the eigenvalues of its state matrix; the interaction matrix against finite
// differences of the projection.
#include <cmath>
#include <fstream>
#include <random>

#include <Eigen/Dense>
#include <catch2/catch.hpp>

#include "robosolve/model/numeric_dynamics.hpp"
#include "support/planar_case.hpp"
#include "support/random_robot.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using testing::matrixOf;
using testing::randomVector;
using testing::relativeError;

namespace {

/// The CAS-free model of a chain: M, c, g, qdd, and Mdot along qdot by central differences.
struct Plant {
  model::NumericRobot r;
  Eigen::MatrixXd M(const Eigen::VectorXd& q) const {
    model::NumericWorkspace ws(r);
    Eigen::MatrixXd m;
    model::inertiaMatrix(r, q, ws, m);
    return m;
  }
  Eigen::VectorXd g(const Eigen::VectorXd& q) const {
    model::NumericWorkspace ws(r);
    Eigen::VectorXd v;
    model::gravityVector(r, q, ws, v);
    return v;
  }
  Eigen::VectorXd qdd(const Eigen::VectorXd& q, const Eigen::VectorXd& dq, const Eigen::VectorXd& tau) const {
    model::NumericWorkspace ws(r);
    Eigen::VectorXd a;
    model::forwardDynamics(r, q, dq, tau, ws, a);
    return a;
  }
  Eigen::MatrixXd Mdot(const Eigen::VectorXd& q, const Eigen::VectorXd& dq) const {
    const double h = 1e-6;
    return (M(q + h * dq) - M(q - h * dq)) / (2 * h);
  }
};

nlohmann::json lawCase(const std::string& law, const model::NumericRobot& r, const Eigen::VectorXd& q, const Eigen::VectorXd& dq) {
  nlohmann::json c = testing::chainCase("control", r, q, dq);
  c["law"] = law;
  return c;
}

// The desired motion as numbers at the state: qd, dqd, ddqd in "values".
void desiredValues(nlohmann::json& c, const Eigen::VectorXd& qd, const Eigen::VectorXd& dqd, const Eigen::VectorXd& ddqd) {
  for (int i = 0; i < qd.size(); ++i) {
    const std::string k = std::to_string(i + 1);
    c["values"]["qd" + k] = qd[i];
    c["values"]["dqd" + k] = dqd[i];
    c["values"]["ddqd" + k] = ddqd[i];
  }
}

struct Trial {
  testing::RandomChain chain;
  Eigen::VectorXd q, dq, qd, dqd, ddqd, kp, kd, fv;
};

Trial randomTrial(std::mt19937& rng, int trial) {
  const int n = 2 + trial % 2;
  Trial t{testing::randomChain(rng, n, /*allowPrismatic=*/trial % 3 == 0, /*absolute=*/trial % 4 == 1), {}, {}, {}, {}, {}, {}, {}, {}};
  t.q = randomVector(rng, n, -2, 2);
  t.dq = randomVector(rng, n, -1.5, 1.5);
  t.qd = randomVector(rng, n, -2, 2);
  t.dqd = randomVector(rng, n, -1, 1);
  t.ddqd = randomVector(rng, n, -1, 1);
  t.kp = randomVector(rng, n, 1, 20);
  t.kd = randomVector(rng, n, 1, 10);
  t.fv = randomVector(rng, n, 0, 2);
  return t;
}

Eigen::VectorXd tauOf(const nlohmann::json& out) { return matrixOf(out["numeric"]["tau"]); }

}  // namespace

TEST_CASE("fbl put into the dynamics gives dde + Kd de + Kp e = 0 on random chains with friction", "[control]") {
  std::mt19937 rng(25);
  for (int trial = 0; trial < 40; ++trial) {
    const Trial t = randomTrial(rng, trial);
    nlohmann::json c = lawCase("fbl", t.chain.numeric, t.q, t.dq);
    desiredValues(c, t.qd, t.dqd, t.ddqd);
    c["kp"] = testing::vectorJson(t.kp);
    c["kd"] = testing::vectorJson(t.kd);
    c["friction"] = {{"viscous", testing::vectorJson(t.fv)}};
    const Eigen::VectorXd tau = tauOf(testing::solvedJson(c));
    const Plant p{t.chain.numeric};
    // the robot with friction: M qdd + c + g = tau - Fv dq
    const Eigen::VectorXd qdd = p.qdd(t.q, t.dq, tau - t.fv.cwiseProduct(t.dq));
    const Eigen::VectorXd e = t.qd - t.q, de = t.dqd - t.dq, dde = t.ddqd - qdd;
    CHECK((dde + t.kd.cwiseProduct(de) + t.kp.cwiseProduct(e)).norm() < 1e-8 * std::max(1.0, qdd.norm()));
  }
}

TEST_CASE("lyapunov put into the dynamics gives Vdot = -de^T (Kd + Fv) de with Mdot by finite differences", "[control]") {
  std::mt19937 rng(26);
  for (int trial = 0; trial < 40; ++trial) {
    const Trial t = randomTrial(rng, trial);
    nlohmann::json c = lawCase("lyapunov", t.chain.numeric, t.q, t.dq);
    desiredValues(c, t.qd, t.dqd, t.ddqd);
    c["kp"] = testing::vectorJson(t.kp);
    c["kd"] = testing::vectorJson(t.kd);
    c["friction"] = {{"viscous", testing::vectorJson(t.fv)}};
    const Eigen::VectorXd tau = tauOf(testing::solvedJson(c));
    const Plant p{t.chain.numeric};
    const Eigen::VectorXd qdd = p.qdd(t.q, t.dq, tau - t.fv.cwiseProduct(t.dq));
    const Eigen::VectorXd e = t.qd - t.q, de = t.dqd - t.dq, dde = t.ddqd - qdd;
    const Eigen::MatrixXd M = p.M(t.q), Mdot = p.Mdot(t.q, t.dq);
    // V = 1/2 de^T M de + 1/2 e^T Kp e
    const double Vdot = (de.transpose() * M * dde).value() + 0.5 * (de.transpose() * Mdot * de).value() + e.dot(t.kp.cwiseProduct(de));
    const double claimed = -de.dot((t.kd + t.fv).cwiseProduct(de));
    CHECK(std::fabs(Vdot - claimed) < 1e-6 * std::max(1.0, std::fabs(claimed) + M.norm()));
  }
}

TEST_CASE("slotine_li put into the dynamics gives d/dt (1/2 s^T M s) = -s^T (Kd + Fv) s, in both gain forms", "[control]") {
  std::mt19937 rng(27);
  for (int trial = 0; trial < 40; ++trial) {
    const Trial t = randomTrial(rng, trial);
    const int n = static_cast<int>(t.q.size());
    const bool fromKp = trial % 2 == 0;
    nlohmann::json c = lawCase("slotine_li", t.chain.numeric, t.q, t.dq);
    desiredValues(c, t.qd, t.dqd, t.ddqd);
    c["kd"] = testing::vectorJson(t.kd);
    Eigen::VectorXd lambda = t.kp;
    if (fromKp) {
      c["kp"] = testing::vectorJson(t.kp);
      lambda = t.kp.cwiseQuotient(t.kd);
    } else {
      c["lambda"] = testing::vectorJson(t.kp / 5);
      lambda = t.kp / 5;
    }
    c["friction"] = {{"viscous", testing::vectorJson(t.fv)}};
    const nlohmann::json out = testing::solvedJson(c);
    const Eigen::VectorXd tau = tauOf(out);
    const Plant p{t.chain.numeric};
    const Eigen::VectorXd qdd = p.qdd(t.q, t.dq, tau - t.fv.cwiseProduct(t.dq));
    const Eigen::VectorXd e = t.qd - t.q, de = t.dqd - t.dq;
    const Eigen::VectorXd dqr = t.dqd + lambda.cwiseProduct(e), ddqr = t.ddqd + lambda.cwiseProduct(de);
    const Eigen::VectorXd s = dqr - t.dq, sdot = ddqr - qdd;
    CHECK(relativeError(matrixOf(out["numeric"]["dqr"]), dqr) < 1e-9);
    CHECK(relativeError(matrixOf(out["numeric"]["s"]), s) < 1e-9);
    const Eigen::MatrixXd M = p.M(t.q), Mdot = p.Mdot(t.q, t.dq);
    const double Vdot = (s.transpose() * M * sdot).value() + 0.5 * (s.transpose() * Mdot * s).value();
    const double claimed = -s.dot((t.kd + t.fv).cwiseProduct(s));
    CHECK(std::fabs(Vdot - claimed) < 1e-6 * std::max(1.0, std::fabs(claimed) + M.norm()));
    (void)n;
  }
}

TEST_CASE("the symbolic laws at random points equal the closed loops they claim (2R, symbolic parameters and gains)", "[control]") {
  const nlohmann::json robot = nlohmann::json::parse(R"J({
    "joints": [{"l": "l1", "m": "m1", "dc": "d1", "I": "I1"}, {"type": "P", "l": "l2", "m": "m2", "dc": "d2", "I": "I2"}],
    "gravity": [0, "-g0"]})J");
  std::mt19937 rng(28);
  std::uniform_real_distribution<double> u(0.2, 2.0), angle(-3, 3);
  for (const char* law : {"fbl", "lyapunov", "slotine_li"}) {
    nlohmann::json c = {{"problem", "control"}, {"law", law}, {"robot", robot}, {"kd", {"kd1", "kd2"}},
                        {"friction", {{"viscous", {"fv1", "fv2"}}}}};
    if (std::string(law) == "slotine_li") c["lambda"] = {"la1", "la2"};
    else c["kp"] = {"kp1", "kp2"};
    const nlohmann::json s = testing::solvedJson(c)["symbolic"];
    for (int trial = 0; trial < 40; ++trial) {
      std::map<std::string, double> at;
      for (const char* name : {"l1", "l2", "m1", "m2", "d1", "d2", "I1", "I2", "g0", "kp1", "kp2", "kd1", "kd2", "la1", "la2", "fv1",
                               "fv2", "qd1", "qd2", "dqd1", "dqd2", "ddqd1", "ddqd2", "dq1", "dq2"})
        at[name] = u(rng);
      at["q1"] = angle(rng);
      at["q2"] = u(rng);
      const Eigen::VectorXd tau = testing::evaluateStrings(s["tau"], at);
      Plant p;
      p.r.gravity = {0, -at["g0"]};
      p.r.joints = {{model::JointType::Revolute, at["l1"], 0, at["m1"], at["d1"], 0, at["I1"]},
                    {model::JointType::Prismatic, at["l2"], 0, at["m2"], at["d2"], 0, at["I2"]}};
      const Eigen::Vector2d q(at["q1"], at["q2"]), dq(at["dq1"], at["dq2"]), fv(at["fv1"], at["fv2"]);
      const Eigen::Vector2d qd(at["qd1"], at["qd2"]), dqd(at["dqd1"], at["dqd2"]), ddqd(at["ddqd1"], at["ddqd2"]);
      const Eigen::Vector2d kp(at["kp1"], at["kp2"]), kd(at["kd1"], at["kd2"]), la(at["la1"], at["la2"]);
      const Eigen::VectorXd qdd = p.qdd(q, dq, tau - fv.cwiseProduct(dq));
      const Eigen::Vector2d e = qd - q, de = dqd - dq;
      const Eigen::MatrixXd M = p.M(q), Mdot = p.Mdot(q, dq);
      if (std::string(law) == "fbl") {
        CHECK((ddqd - qdd + kd.cwiseProduct(de) + kp.cwiseProduct(e)).norm() < 1e-8 * std::max(1.0, qdd.norm()));
      } else if (std::string(law) == "lyapunov") {
        const double Vdot = (de.transpose() * M * (ddqd - qdd)).value() + 0.5 * (de.transpose() * Mdot * de).value() +
                            e.dot(kp.cwiseProduct(de));
        CHECK(std::fabs(Vdot + de.dot((kd + fv).cwiseProduct(de))) < 1e-6 * std::max(1.0, M.norm()));
      } else {
        const Eigen::Vector2d s2 = dqd + la.cwiseProduct(e) - dq, sdot = ddqd + la.cwiseProduct(de) - qdd;
        const double Vdot = (s2.transpose() * M * sdot).value() + 0.5 * (s2.transpose() * Mdot * s2).value();
        CHECK(std::fabs(Vdot + s2.dot((kd + fv).cwiseProduct(s2))) < 1e-6 * std::max(1.0, M.norm()));
        // the closed loop itself: M s_dot + (S + Fv + Kd) s = 0, with the case's S(q, dq) (Mdot - 2S skew-symmetric)
        const Eigen::MatrixXd S = testing::evaluateStrings(s["S"], at);
        CHECK(((Mdot - 2 * S) + (Mdot - 2 * S).transpose()).norm() < 1e-5 * std::max(1.0, M.norm()));
        const Eigen::Vector2d loop = M * sdot + (S + Eigen::Matrix2d(fv.asDiagonal()) + Eigen::Matrix2d(kd.asDiagonal())) * s2;
        CHECK(loop.norm() < 1e-8 * std::max(1.0, M.norm() * sdot.norm()));
        // tau_r at dqr, ddqr is tau - Kd s
        std::map<std::string, double> r = at;
        for (int i = 0; i < 2; ++i) {
          r["dqr" + std::to_string(i + 1)] = dqd[i] + la[i] * e[i];
          r["ddqr" + std::to_string(i + 1)] = ddqd[i] + la[i] * de[i];
        }
        CHECK(relativeError(testing::evaluateStrings(s["tau_r"], r), tau - kd.cwiseProduct(s2)) < 1e-9);
      }
    }
  }
}

TEST_CASE("fbl gains from poles and from omega and zeta: Kp = p1 p2, Kd = -(p1 + p2); Kp = omega^2, Kd = 2 zeta omega", "[control]") {
  nlohmann::json c = nlohmann::json::parse(R"J({"problem": "control", "law": "fbl",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]},
    "poles": [[-2, -3], ["-1 + 2*I", "-1 - 2*I"]]})J");
  nlohmann::json s = testing::solvedJson(c)["symbolic"];
  CHECK(s["Kp"] == nlohmann::json::parse(R"([["6", "0"], ["0", "5"]])"));
  CHECK(s["Kd"] == nlohmann::json::parse(R"([["5", "0"], ["0", "2"]])"));
  c["poles"] = {"-1 + 2*I", "-1 - 2*I"};  // one pair for every joint
  s = testing::solvedJson(c)["symbolic"];
  CHECK(s["Kp"] == nlohmann::json::parse(R"([["5", "0"], ["0", "5"]])"));
  c.erase("poles");
  c["omega"] = {2, "w"};
  c["zeta"] = 0.5;
  s = testing::solvedJson(c)["symbolic"];
  CHECK(s["Kp"][0][0] == "4");
  CHECK(s["Kp"][1][1] == "w**2");
  CHECK(s["Kd"][1][1] == "w");
  CHECK(s["error_dynamics"][1] == "s**2+s*w+w**2");
}

TEST_CASE("energy, kinetic target: the torque gives dT/dt = -gamma T in the CAS-free dynamics", "[control]") {
  std::mt19937 rng(29);
  for (int trial = 0; trial < 30; ++trial) {
    const Trial t = randomTrial(rng, trial);
    nlohmann::json c = lawCase("energy", t.chain.numeric, t.q, t.dq);
    c["target"] = "kinetic";
    c["gamma"] = t.kp[0] / 4;
    c["friction"] = {{"viscous", testing::vectorJson(t.fv)}};
    const nlohmann::json out = testing::solvedJson(c);
    const Plant p{t.chain.numeric};
    const Eigen::VectorXd qdd = p.qdd(t.q, t.dq, tauOf(out) - t.fv.cwiseProduct(t.dq));
    const Eigen::MatrixXd M = p.M(t.q), Mdot = p.Mdot(t.q, t.dq);
    const double T = 0.5 * (t.dq.transpose() * M * t.dq).value();
    const double Tdot = (t.dq.transpose() * M * qdd).value() + 0.5 * (t.dq.transpose() * Mdot * t.dq).value();
    CHECK(std::fabs(Tdot + t.kp[0] / 4 * T) < 1e-6 * std::max(1.0, M.norm()));
    CHECK(std::fabs(out["numeric"]["T"].get<double>() - T) < 1e-9 * std::max(1.0, T));
  }
}

TEST_CASE("energy, max_decrease at rest: tau = g/2 minimizes Eddot = (tau - g)^T M^-1 tau; moving: Edot = dq^T tau", "[control]") {
  std::mt19937 rng(30);
  std::normal_distribution<double> step(0, 1);
  for (int trial = 0; trial < 30; ++trial) {
    const Trial t = randomTrial(rng, trial);
    const int n = static_cast<int>(t.q.size());
    const bool rest = trial % 2 == 0;
    const Eigen::VectorXd dq = rest ? Eigen::VectorXd::Zero(n) : t.dq;
    nlohmann::json c = lawCase("energy", t.chain.numeric, t.q, dq);
    c["target"] = "max_decrease";
    c["tau_max"] = testing::vectorJson(t.kp * 10);
    const nlohmann::json out = testing::solvedJson(c);
    const Eigen::VectorXd tau = tauOf(out);
    const Plant p{t.chain.numeric};
    const Eigen::MatrixXd Minv = p.M(t.q).inverse();
    const Eigen::VectorXd g = p.g(t.q);
    if (rest) {
      CHECK(out["checks"]["regime"] == "at rest");
      const auto Eddot = [&](const Eigen::VectorXd& u) { return ((u - g).transpose() * Minv * u).value(); };
      CHECK(std::fabs(out["numeric"]["Eddot"].get<double>() - Eddot(tau)) < 1e-8 * std::max(1.0, g.squaredNorm()));
      for (int k = 0; k < 20; ++k) {
        Eigen::VectorXd d(n);
        for (int i = 0; i < n; ++i) d[i] = step(rng);
        CHECK(Eddot(tau + 0.1 * d) >= Eddot(tau) - 1e-12);
      }
      const Eigen::VectorXd qdd = Minv * (tau - g);  // Tddot = qdd^T M qdd at rest
      CHECK(std::fabs(out["numeric"]["Tddot"].get<double>() - (qdd.transpose() * p.M(t.q) * qdd).value()) < 1e-8 * std::max(1.0, g.squaredNorm()));
    } else {
      CHECK(out["checks"]["regime"] == "moving");
      CHECK(std::fabs(out["numeric"]["Edot"].get<double>() - dq.dot(tau)) < 1e-9);
      CHECK(tau.cwiseAbs().isApprox(t.kp * 10));
      CHECK(dq.dot(tau) < 0);
    }
  }
}

TEST_CASE("force: the stability verdict and the steady state agree with the closed loop's state matrix", "[control]") {
  std::mt19937 rng(31);
  std::uniform_real_distribution<double> u(0.1, 5);
  int stable = 0, unstable = 0;
  for (int trial = 0; trial < 200; ++trial) {
    const double m = u(rng), b = u(rng), k = 10 * u(rng), kp = u(rng) - 1, ki = trial % 4 == 0 ? 0.0 : 20 * u(rng) - 10;
    const double ff = u(rng) - 1, fd = 3 * u(rng), x0 = u(rng) - 2;
    const nlohmann::json c = {{"problem", "control"}, {"law", "force"}, {"system", {{"m", m}, {"b", b}, {"k", k}, {"x0", x0}}},
                              {"kp", kp}, {"ki", ki}, {"ff", ff}, {"fd", fd}};
    const nlohmann::json out = testing::solvedJson(c);
    // states (y = x - x0, y', z = int (Fd - k y)): m y'' = -b y' - k y + ff Fd + kp (Fd - k y) + ki z
    Eigen::Matrix3d A;
    A << 0, 1, 0, (-k - kp * k) / m, -b / m, ki / m, -k, 0, 0;
    const Eigen::Vector3d w(0, (ff + kp) * fd / m, fd);
    const int dim = ki == 0 ? 2 : 3;
    const Eigen::MatrixXd Ad = A.topLeftCorner(dim, dim);
    const Eigen::VectorXcd ev = Ad.eigenvalues();
    const double maxRe = ev.real().maxCoeff();
    if (std::fabs(maxRe) < 1e-6) continue;  // marginal: no verdict to compare
    const bool isStable = maxRe < 0;
    CHECK(out["checks"]["stable"] == (isStable ? "yes" : "no"));
    (isStable ? stable : unstable)++;
    const Eigen::VectorXd eq = -Ad.fullPivLu().solve(w.head(dim));  // the equilibrium
    const double Fc = k * eq[0];
    CHECK(std::fabs(out["numeric"]["steady_state"]["Fc"].get<double>() - Fc) < 1e-8 * std::max(1.0, std::fabs(Fc)));
    CHECK(std::fabs(out["numeric"]["steady_state"]["x"].get<double>() - (x0 + eq[0])) < 1e-8 * std::max(1.0, std::fabs(x0 + eq[0])));
    CHECK(std::fabs(out["numeric"]["steady_state"]["error"].get<double>() - (fd - Fc)) < 1e-8 * std::max(1.0, std::fabs(fd)));
  }
  CHECK(stable > 20);
  CHECK(unstable > 20);
}

TEST_CASE("ibvs: J times a camera twist is the feature rate by finite differences of the projection; null space twists give none",
          "[control]") {
  std::mt19937 rng(32);
  std::uniform_real_distribution<double> u(-1, 1), depth(0.5, 3), lam(0.5, 2);
  for (int trial = 0; trial < 100; ++trial) {
    const double f = lam(rng);
    const int k = 1 + trial % 3;
    std::vector<Eigen::Vector3d> P;
    nlohmann::json features = nlohmann::json::array();
    for (int i = 0; i < k; ++i) {
      const Eigen::Vector3d p(u(rng), u(rng), depth(rng));
      P.push_back(p);
      features.push_back({{"u", f * p.x() / p.z()}, {"v", f * p.y() / p.z()}, {"Z", p.z()}});
    }
    Eigen::VectorXd twist(6);
    for (int i = 0; i < 6; ++i) twist[i] = u(rng);
    const nlohmann::json c = {{"problem", "control"}, {"law", "ibvs"}, {"focal", f}, {"features", features},
                              {"twist", testing::vectorJson(twist)}};
    const nlohmann::json out = testing::solvedJson(c);
    // a point fixed in the world seen from a moving camera: Pdot = -V - Omega x P (camera frame)
    Eigen::VectorXd rate(2 * k);
    const double h = 1e-6;
    for (int i = 0; i < k; ++i) {
      const Eigen::Vector3d Pdot = -twist.head<3>() - twist.tail<3>().cross(P[i]);
      const Eigen::Vector3d a = P[i] + h * Pdot, b = P[i] - h * Pdot;
      rate[2 * i] = (f * a.x() / a.z() - f * b.x() / b.z()) / (2 * h);
      rate[2 * i + 1] = (f * a.y() / a.z() - f * b.y() / b.z()) / (2 * h);
    }
    CHECK(relativeError(matrixOf(out["numeric"]["feature_rate"]), rate) < 1e-7);
    const Eigen::MatrixXd J = matrixOf(out["numeric"]["J"]);
    CHECK(out["numeric"]["rank"] == std::min(6, 2 * k));
    if (out["numeric"].contains("null_space")) {
      const Eigen::MatrixXd N = matrixOf(out["numeric"]["null_space"]);
      CHECK(N.rows() == 6 - out["numeric"]["rank"].get<int>());
      CHECK((J * N.transpose()).norm() < 1e-9);
    }
  }
}

TEST_CASE("ibvs: the symbolic null space of a point's J is annihilated at random values, the command solves J V = k (s_d - s)",
          "[control]") {
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "control", "law": "ibvs", "focal": "lam",
    "features": [{"u": "u", "v": "v", "Z": "Z"}]})J");
  const nlohmann::json s = testing::solvedJson(c)["symbolic"];
  std::mt19937 rng(33);
  std::uniform_real_distribution<double> u(0.2, 2);
  for (int trial = 0; trial < 30; ++trial) {
    const std::map<std::string, double> at = {{"lam", u(rng)}, {"u", u(rng) - 1}, {"v", u(rng) - 1}, {"Z", u(rng)}};
    const Eigen::MatrixXd J = testing::evaluateStrings(s["J"], at), N = testing::evaluateStrings(s["null_space"], at);
    CHECK(N.rows() == 4);
    CHECK((J * N.transpose()).norm() < 1e-9 * std::max(1.0, N.norm()));
    Eigen::JacobiSVD<Eigen::MatrixXd> svd(N);
    CHECK(svd.singularValues().minCoeff() > 1e-6);  // a basis: independent rows
  }
  const nlohmann::json three = nlohmann::json::parse(R"J({"problem": "control", "law": "ibvs", "focal": 1, "gain": 0.5,
    "features": [{"u": 0.1, "v": 0.1, "Z": 2}, {"u": -0.1, "v": 0.1, "Z": 2}, {"u": 0, "v": -0.1, "Z": 1}],
    "desired": [{"u": 0.2, "v": 0.2}, {"u": -0.2, "v": 0.2}, {"u": 0, "v": -0.2}]})J");
  const nlohmann::json out = testing::solvedJson(three)["numeric"];
  const Eigen::MatrixXd J = matrixOf(out["J"]);
  const Eigen::VectorXd V = matrixOf(out["twist_command"]);
  Eigen::VectorXd err(6);
  err << 0.1, 0.1, -0.1, 0.1, 0, -0.1;
  CHECK(out["rank"] == 6);
  CHECK(relativeError(J * V, 0.5 * err) < 1e-9);
}

TEST_CASE("control errors name the field and say what is wrong", "[control]") {
  const nlohmann::json base = nlohmann::json::parse(R"J({"problem": "control", "law": "fbl",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]},
    "kp": 4, "kd": 4})J");
  const auto error = [&](nlohmann::json patch, const std::vector<std::string>& erase = {}) {
    nlohmann::json c = base;
    for (const auto& k : erase) c.erase(k);
    if (!patch.is_null()) c.merge_patch(patch);
    return testing::solveError(c);
  };
  CHECK(error({{"law", "pid"}}).find("law: expected one of fbl, lyapunov, slotine_li") == 0);
  CHECK(error({{"foo", 1}}).find("foo: unknown field") == 0);
  CHECK(error({}, {"robot"}).find("robot: missing field") == 0);
  CHECK(error({{"model", {{"M", {{1, 0}, {0, 1}}}}}}) == "robot: give either \"robot\" (planar chain) or \"model\" ({\"M\", \"g\"}), not both");
  CHECK(error({}, {"kp", "kd"}).find("kp: missing field (give \"kp\" and \"kd\", \"poles\" or \"omega\" and \"zeta\")") == 0);
  CHECK(error({{"poles", {{-1, -2}, {-1, -2}}}}, {"kd"}).find("kp: give exactly one of") == 0);
  CHECK(error({{"poles", {{-1, -2}, {-1, -2}}}}, {"kp"}).find("kd: not with \"poles\" or \"omega\"") == 0);
  CHECK(error({{"poles", {{1, -2}, {-1, -2}}}}, {"kp", "kd"}) == "poles[0]: the poles must have negative real part");
  CHECK(error({{"poles", {{"-1+2*I", "-1+2*I"}, {-1, -2}}}}, {"kp", "kd"}) == "poles[0]: complex poles must be conjugate");
  CHECK(error({{"poles", {{-1, -2}, {-1, -2}, {-1, -2}}}}, {"kp", "kd"}) == "poles: expected 2 pairs of poles (one pair per joint)");
  CHECK(error({{"omega", 2}}, {"kp", "kd"}) == "zeta: missing field (with omega)");
  CHECK(error({{"kp", {1, 2, 3}}}) == "kp: expected a scalar, 2 entries or a 2 x 2 matrix");
  CHECK(error({{"law", "slotine_li"}, {"lambda", 1}}).find("lambda: give exactly one of \"lambda\" or \"kp\"") == 0);
  CHECK(error({{"law", "energy"}, {"target", "kinetic"}}, {"kp", "kd"}) == "gamma: missing field (dT/dt = -gamma T)");
  CHECK(error({{"law", "energy"}, {"target", "x"}}, {"kp", "kd"}) == "target: expected \"kinetic\" or \"max_decrease\", got \"x\"");
  CHECK(error({{"law", "energy"}, {"target", "max_decrease"}}, {"kp", "kd"}).find("tau_max: missing field") == 0);
  CHECK(error({{"law", "energy"}, {"target", "max_decrease"}, {"tau_max", 1}, {"friction", {{"viscous", 1}}}}, {"kp", "kd"})
            .find("friction: not with target \"max_decrease\"") == 0);
  CHECK(error({{"law", "energy"}, {"target", "kinetic"}, {"gamma", 1}}).find("kd: not used by law energy") == 0);
  CHECK(error({{"values", {{"q1", 1}}}}).find("values.q1: a joint or trajectory variable cannot be given a value") == 0);
  CHECK(error({{"values", {{"t", 1}}}}).find("values.t: a joint or trajectory variable cannot be given a value") == 0);
  CHECK(error({{"desired", {{"q", {"q1", 0}}}}}) == "desired.q[0]: q1 is not allowed here (the desired motion is a function of t)");
  CHECK(error({{"robot", {{"joints", {{{"l", 1}}, {{"l", 1}, {"m", 1}}}}}}}).find("robot.joints[0].m") == 0);
  const nlohmann::json force = {{"problem", "control"}, {"law", "force"}, {"system", {{"m", 1}, {"b", 1}}}, {"fd", 1}};
  CHECK(testing::solveError(force) == "system.k: missing field");
  nlohmann::json noFd = force;
  noFd["system"]["k"] = 1;
  noFd.erase("fd");
  CHECK(testing::solveError(noFd) == "fd: missing field (the desired contact force)");
  const nlohmann::json ibvs = {{"problem", "control"}, {"law", "ibvs"}, {"features", {{{"u", 0}, {"v", 0}, {"Z", -1}}}}};
  CHECK(testing::solveError(ibvs) == "focal: missing field (the focal length lambda)");
  nlohmann::json badZ = ibvs;
  badZ["focal"] = 1;
  CHECK(testing::solveError(badZ) == "features[0].Z: the depth must be positive");
  badZ["features"][0]["Z"] = 1;
  badZ["combine"] = "sum";
  CHECK(testing::solveError(badZ) == "combine: expected \"stack\" or \"average\", got \"sum\"");
}

TEST_CASE("adaptive: Y_r a + Y_K a_K = tau_r, rank Y_r = p, and the update law gives Vdot = -s^T (Kd + Fv) s for any a_hat",
          "[control]") {
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "control", "law": "adaptive",
    "robot": {"joints": [{"l": "l1", "m": "m1", "dc": "d1", "I": "I1"}, {"l": "l2", "m": "m2", "dc": "d2", "I": "I2"}],
              "gravity": [0, "-g0"]},
    "friction": {"viscous": ["fv1", "fv2"]}, "lambda": ["la1", "la2"], "kd": ["kd1", "kd2"]})J");
  const nlohmann::json out = testing::solvedJson(c);
  const nlohmann::json& s = out["symbolic"];
  const int p = out["numeric"]["p"].get<int>();
  CHECK(p == 6);  // the 2R's 4 base coefficients and the two viscous ones (lengths and gravity known)
  std::mt19937 rng(34);
  std::uniform_real_distribution<double> u(0.2, 2.0), angle(-3, 3);
  Eigen::MatrixXd stacked(0, p);
  for (int trial = 0; trial < 40; ++trial) {
    std::map<std::string, double> at;
    for (const char* name : {"l1", "l2", "m1", "m2", "d1", "d2", "I1", "I2", "g0", "kd1", "kd2", "la1", "la2", "fv1", "fv2", "qd1",
                             "qd2", "dqd1", "dqd2", "ddqd1", "ddqd2", "dq1", "dq2", "dqr1", "dqr2", "ddqr1", "ddqr2"})
      at[name] = u(rng);
    at["q1"] = angle(rng);
    at["q2"] = angle(rng);
    const Eigen::MatrixXd Y = testing::evaluateStrings(s["Y_r"], at);
    const Eigen::VectorXd a = testing::evaluateStrings(s["a"], at), known = testing::evaluateStrings(s["tau_known"], at);
    CHECK(relativeError(Y * a + known, testing::evaluateStrings(s["tau_r"], at)) < 1e-9);
    stacked.conservativeResize(stacked.rows() + 2, p);
    stacked.bottomRows(2) = Y;
    // the loop with a wrong estimate a_hat: tau = Y_r a_hat + Y_K a_K + Kd s at dqr = dqd + Lambda e, ddqr = ddqd + Lambda de
    const Eigen::Vector2d q(at["q1"], at["q2"]), dq(at["dq1"], at["dq2"]), qd(at["qd1"], at["qd2"]), dqd(at["dqd1"], at["dqd2"]);
    const Eigen::Vector2d ddqd(at["ddqd1"], at["ddqd2"]), la(at["la1"], at["la2"]), kd(at["kd1"], at["kd2"]), fv(at["fv1"], at["fv2"]);
    const Eigen::Vector2d e = qd - q, de = dqd - dq, dqr = dqd + la.cwiseProduct(e), ddqr = ddqd + la.cwiseProduct(de), sv = dqr - dq;
    std::map<std::string, double> ref = at;
    for (int i = 0; i < 2; ++i) {
      ref["dqr" + std::to_string(i + 1)] = dqr[i];
      ref["ddqr" + std::to_string(i + 1)] = ddqr[i];
    }
    const Eigen::MatrixXd Yr = testing::evaluateStrings(s["Y_r"], ref);
    const Eigen::VectorXd aTrue = testing::evaluateStrings(s["a"], ref), aHat = aTrue + randomVector(rng, p, -1, 1);
    const Eigen::VectorXd tau = Yr * aHat + testing::evaluateStrings(s["tau_known"], ref) + kd.cwiseProduct(sv);
    Plant plant;
    plant.r.gravity = {0, -at["g0"]};
    plant.r.joints = {{model::JointType::Revolute, at["l1"], 0, at["m1"], at["d1"], 0, at["I1"]},
                      {model::JointType::Revolute, at["l2"], 0, at["m2"], at["d2"], 0, at["I2"]}};
    const Eigen::VectorXd qdd = plant.qdd(q, dq, tau - fv.cwiseProduct(dq));
    const Eigen::VectorXd aHatDot = testing::evaluateStrings(s["update"], ref);  // Gamma = I
    const Eigen::MatrixXd M = plant.M(q), Mdot = plant.Mdot(q, dq);
    const Eigen::VectorXd sdot = ddqr - qdd;
    const double Vdot = (sv.transpose() * M * sdot).value() + 0.5 * (sv.transpose() * Mdot * sv).value() - (aTrue - aHat).dot(aHatDot);
    CHECK(std::fabs(Vdot + sv.dot((kd + fv).cwiseProduct(sv))) < 1e-6 * std::max(1.0, M.norm() + aHat.norm()));
  }
  Eigen::FullPivLU<Eigen::MatrixXd> lu(stacked);
  lu.setThreshold(1e-9);
  CHECK(lu.rank() == p);  // minimal: the columns of Y_r are independent functions
  // known parameters named by the case
  nlohmann::json k = c;
  k["known"] = {"l1", "g0", "m2"};
  CHECK(testing::solvedJson(k)["numeric"]["p"].get<int>() <= p);
  k["known"] = {"zz"};
  CHECK(testing::solveError(k) == "known[0]: zz does not appear in the model");
}

TEST_CASE("impedance put into the dynamics M qdd + c + g = tau + F gives the target impedance; F cancels with Md = M", "[control]") {
  std::mt19937 rng(35);
  for (int trial = 0; trial < 40; ++trial) {
    const Trial t = randomTrial(rng, trial);
    const int n = static_cast<int>(t.q.size());
    const bool shaped = trial % 2 == 0;
    nlohmann::json c = lawCase("impedance", t.chain.numeric, t.q, t.dq);
    desiredValues(c, t.qd, t.dqd, t.ddqd);
    const Eigen::VectorXd md = randomVector(rng, n, 0.5, 3), F = randomVector(rng, n, -5, 5);
    c["kp"] = testing::vectorJson(t.kp);
    c["kd"] = testing::vectorJson(t.kd);
    if (shaped) {
      c["md"] = testing::vectorJson(md);
      c["force"] = testing::vectorJson(F);
    }
    const nlohmann::json out = testing::solvedJson(c);
    CHECK(out["checks"]["force_sensor"] == (shaped ? "needed" : "not needed"));
    const Eigen::VectorXd tau = tauOf(out);  // without a sensor: a number with F left symbolic
    const Plant p{t.chain.numeric};
    const Eigen::VectorXd qdd = p.qdd(t.q, t.dq, tau + F);
    const Eigen::MatrixXd Md = shaped ? Eigen::MatrixXd(md.asDiagonal()) : p.M(t.q);
    const Eigen::VectorXd target = Md * (qdd - t.ddqd) + t.kd.cwiseProduct(t.dq - t.dqd) + t.kp.cwiseProduct(t.q - t.qd);
    CHECK(relativeError(target, F) < 1e-8 * std::max(1.0, Md.norm()));
  }
}

TEST_CASE("iterative_gravity: each q_i is an exact equilibrium, the errors contract by the ratio, alpha bounds ||dg/dq||", "[control]") {
  std::mt19937 rng(36);
  for (int trial = 0; trial < 20; ++trial) {
    const int n = 2 + trial % 2;
    auto chain = testing::randomChain(rng, n, /*allowPrismatic=*/false, /*absolute=*/trial % 3 == 1);
    chain.numeric.gravity = {0, -9.81};
    nlohmann::json c = {{"problem", "control"}, {"law", "iterative_gravity"}, {"robot", testing::robotJson(chain.numeric)},
                        {"coordinates", chain.numeric.coordinates == model::Coordinates::Absolute ? "absolute" : "dh"}};
    const Eigen::VectorXd qd = randomVector(rng, n, -2, 2), q0 = randomVector(rng, n, -2, 2);
    const double kp = trial % 4 == 3 ? 5.0 : 400.0;
    c["kp"] = kp;
    c["qd"] = testing::vectorJson(qd);
    c["q0"] = testing::vectorJson(q0);
    nlohmann::json out;
    try {
      out = testing::solvedJson(c);
    } catch (const UnsolvableError&) {  // a small Kp: the step's equilibrium may not be found
      CHECK(kp < 100);
      continue;
    }
    const nlohmann::json& num = out["numeric"];
    const Plant p{chain.numeric};
    const double alpha = num["alpha"].get<double>();
    // alpha >= ||dg/dq|| at random q (dg/dq by central differences of the CAS-free g)
    for (int k = 0; k < 10; ++k) {
      const Eigen::VectorXd q = randomVector(rng, n, -3.1, 3.1);
      Eigen::MatrixXd H(n, n);
      for (int j = 0; j < n; ++j) {
        Eigen::VectorXd h = Eigen::VectorXd::Zero(n);
        h[j] = 1e-6;
        H.col(j) = (p.g(q + h) - p.g(q - h)) / 2e-6;
      }
      CHECK(H.jacobiSvd().singularValues()[0] <= alpha * (1 + 1e-6) + 1e-6);
    }
    CHECK(out["checks"]["converges"] == (kp > 2 * alpha ? "yes" : "no"));
    const Eigen::MatrixXd Q = matrixOf(num["q"]), U = matrixOf(num["u"]), E = matrixOf(num["e"]);
    Eigen::VectorXd uPrev = Eigen::VectorXd::Zero(n);
    for (int i = 0; i < Q.rows(); ++i) {
      const Eigen::VectorXd qi = Q.row(i).transpose();
      CHECK(relativeError(p.g(qi), kp * (qd - qi) + uPrev) < 1e-8);
      CHECK(relativeError(E.row(i).transpose(), qd - qi) < 1e-12);
      uPrev = U.row(i).transpose();
    }
    if (kp > 2 * alpha) {
      const double ratio = num["ratio"].get<double>();
      for (int i = 1; i < E.rows(); ++i) CHECK(E.row(i).norm() <= ratio * E.row(i - 1).norm() * (1 + 1e-9) + 1e-12);
      const int iMin = num["i_min"].get<int>();
      const Eigen::VectorXd bounds = matrixOf(num["bounds"]);
      CHECK(bounds[iMin] < 0.01);
      if (iMin > 0) CHECK(bounds[iMin - 1] >= 0.01);
      CHECK(Q.rows() == iMin + 1);
    }
  }
}

namespace {

nlohmann::json simulated(const nlohmann::json& c, const std::string& csv = "") {
  // the kind's own flags, as the CLI sets them (and reset after the case)
  problems::Kind* k = problems::findKind("control");
  REQUIRE(k);
  const auto set = [&](bool on) {
    for (auto& f : k->flags()) {
      if (f.name == "--simulate") *std::get<bool*>(f.target) = on && csv.empty();
      if (f.name == "--csv") *std::get<std::string*>(f.target) = on ? csv : "";
    }
  };
  set(true);
  problems::Solution s;
  try {
    io::Node root(c, "");
    s = k->solve(root, problems::CommonOptions{});
  } catch (...) {
    set(false);
    throw;
  }
  set(false);
  nlohmann::json out = io::toJson(s.report);
  if (!csv.empty()) {
    REQUIRE(s.files.size() == 1);
    out["csv"] = s.files.front().content;
  }
  return out;
}

}  // namespace

TEST_CASE("the simulated closed loop: fbl follows the prescribed error dynamics, slotine_li and adaptive converge, a plant mismatch shows",
          "[control]") {
  const auto bundled = [](const std::string& name) {
    std::ifstream in(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/control/" + name);
    return nlohmann::json::parse(in);
  };
  nlohmann::json fbl = simulated(bundled("fbl-2r-poles.json"));
  CHECK(fbl["numeric"]["simulation"]["max_model_deviation"].get<double>() < 1e-6);
  // a heavier plant: fbl no longer follows the prescribed dynamics exactly
  nlohmann::json heavy = bundled("fbl-2r-poles.json");
  heavy["simulate"]["plant"] = {{"m2", 4}};
  CHECK(simulated(heavy)["numeric"]["simulation"]["max_model_deviation"].get<double>() > 1e-3);
  // slotine_li: converges with the model's own plant, a steady error with the mismatched one
  nlohmann::json robust = bundled("slotine-li-2r-robust.json");
  const double mismatched = simulated(robust)["numeric"]["simulation"]["max_error_last_tenth"].get<double>();
  robust["simulate"].erase("plant");
  const double matched = simulated(robust)["numeric"]["simulation"]["max_error_last_tenth"].get<double>();
  CHECK(matched < 1e-4);
  CHECK(mismatched > 100 * matched);
  // adaptive: the error shrinks, a_hat stays bounded, also with a plant whose a differs from the law's values
  nlohmann::json adaptive = bundled("adaptive-2r.json");
  adaptive["simulate"]["plant"] = {{"m2", 3}, {"I1", 0.5}};
  const nlohmann::json a = simulated(adaptive)["numeric"]["simulation"];
  CHECK(a["max_error_last_tenth"].get<double>() < 0.05 * std::max(1.0, a["error_norm_initial"].get<double>()));
  CHECK(a["a_hat_max_norm"].get<double>() < 100);
  const nlohmann::json withCsv = simulated(bundled("adaptive-2r.json"), "/tmp/robosolve-control-test.csv");
  const std::string csv = withCsv["csv"];
  CHECK(csv.substr(0, csv.find('\n')) == "t,q1,q2,qd1,qd2,e1,e2,a_hat1,a_hat2,a_hat3,a_hat4");
  CHECK(std::count(csv.begin(), csv.end(), '\n') == 1002);
}

TEST_CASE("simulation errors name the field", "[control]") {
  nlohmann::json c = nlohmann::json::parse(R"J({"problem": "control", "law": "lyapunov",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]}, "kp": 4, "kd": 4})J");
  const auto error = [](const nlohmann::json& j) {
    try {
      simulated(j);
    } catch (const Error& e) {
      return std::string(e.what());
    }
    return std::string("(no error)");
  };
  CHECK(error(c) == "simulate.q0: missing field (the initial configuration; default the case's q)");
  c["q"] = {0.5};
  CHECK(error(c).find("desired") == 0);
  c["values"] = {{"qd1", 0}, {"dqd1", 0}, {"ddqd1", 0}};
  CHECK(error(c) == "(no error)");
  c["simulate"] = {{"gamma", 2}};
  CHECK(testing::solveError(c) == "simulate.gamma: applies to law adaptive");
  c["simulate"] = {{"duration", 0}};
  CHECK(error(c) == "simulate.duration: expected a duration in [0.001, 10000] s");
  c["law"] = "energy";
  c["target"] = "kinetic";
  c["gamma"] = 1;
  c.erase("kp");
  c.erase("kd");
  c.erase("simulate");
  CHECK(error(c) == "law: --simulate runs the joint-space laws fbl, lyapunov, slotine_li and adaptive");
}

TEST_CASE("review fixes: Lambda's definiteness is its symmetric part's, a failing number is unstable, coupled gains give "
          "det(s^2 I + Kd s + Kp), a symbolic rank-4 J has a closed-form null space", "[control]") {
  const nlohmann::json sl = nlohmann::json::parse(R"J({"problem": "control", "law": "slotine_li",
    "model": {"M": [["a1 + a2*q2^2", "a3"], ["a3", "a2"]], "g": ["a4*cos(q1)", 0], "joints": "RP"},
    "kp": [[1, 3], [3, 10]], "kd": [1, 10], "values": {"a1": 2, "a2": 1, "a3": 0.1, "a4": 1}})J");
  CHECK(testing::solvedJson(sl)["checks"]["Lambda_positive_definite"] == "no");  // Lambda = [[1, 3], [0.3, 1]]
  const nlohmann::json force = {{"problem", "control"}, {"law", "force"}, {"system", {{"m", 2}, {"b", 4}, {"k", 500}}},
                                {"kp", 1}, {"ki", 5}, {"fd", 10}};
  const nlohmann::json f = testing::solvedJson(force);
  CHECK(f["checks"]["stable"] == "no");
  CHECK(f["symbolic"]["stability"] == nlohmann::json::array({"-1000 > 0"}));
  const nlohmann::json fbl = nlohmann::json::parse(R"J({"problem": "control", "law": "fbl",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}, {"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]},
    "kp": [[4, 1], [1, 3]], "kd": [[3, 0.5], [0.5, 2]]})J");
  const std::string det = testing::solvedJson(fbl)["symbolic"]["error_dynamics"];
  // det([[s^2 + 3 s + 4, s/2 + 1], [s/2 + 1, s^2 + 2 s + 3]]) at s = 1.5
  const double s = 1.5, expected = (s * s + 3 * s + 4) * (s * s + 2 * s + 3) - (s / 2 + 1) * (s / 2 + 1);
  CHECK(std::fabs(testing::evaluateString(det, {{"s", s}}) - expected) < 1e-12);
  const nlohmann::json ibvs = nlohmann::json::parse(R"J({"problem": "control", "law": "ibvs", "focal": "lam",
    "features": [{"u": "u1", "v": "v1", "Z": "Z1"}, {"u": "u2", "v": "v2", "Z": "Z2"}]})J");
  const nlohmann::json out = testing::solvedJson(ibvs)["symbolic"];
  REQUIRE(out.contains("null_space"));
  std::mt19937 rng(37);
  std::uniform_real_distribution<double> u(0.3, 1.7);
  for (int trial = 0; trial < 20; ++trial) {
    std::map<std::string, double> at;
    for (const char* name : {"lam", "u1", "v1", "Z1", "u2", "v2", "Z2"}) at[name] = u(rng);
    const Eigen::MatrixXd J = testing::evaluateStrings(out["J"], at), N = testing::evaluateStrings(out["null_space"], at);
    CHECK(N.rows() == 2);
    CHECK((J * N.transpose()).norm() < 1e-8 * std::max(1.0, N.norm()));
  }
}

TEST_CASE("iterative_gravity with a Kp below alpha still finds each step's equilibrium (several exist)", "[control]") {
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "control", "law": "iterative_gravity",
    "robot": {"joints": [{"l": 0.6, "m": 2, "dc": 0.3, "I": 0.05}, {"l": 0.5, "m": 1, "dc": 0.4, "I": 0.02}], "gravity": [0, -9.81]},
    "kp": [10, 12], "qd": [1, -0.5], "q0": [0.2, 0.1], "u0": [5, 1]})J");
  const nlohmann::json out = testing::solvedJson(c);
  CHECK(out["checks"]["converges"] == "no");
  const Eigen::MatrixXd Q = matrixOf(out["numeric"]["q"]), U = matrixOf(out["numeric"]["u"]);
  model::NumericRobot r;
  r.gravity = {0, -9.81};
  r.joints = {{model::JointType::Revolute, 0.6, 0, 2, 0.3, 0, 0.05}, {model::JointType::Revolute, 0.5, 0, 1, 0.4, 0, 0.02}};
  const Plant p{r};
  Eigen::VectorXd uPrev(2);
  uPrev << 5, 1;
  const Eigen::Vector2d qd(1, -0.5), kp(10, 12);
  for (int i = 0; i < Q.rows(); ++i) {
    const Eigen::VectorXd qi = Q.row(i).transpose();
    CHECK(relativeError(p.g(qi), kp.cwiseProduct(qd - qi) + uPrev) < 1e-8);
    uPrev = U.row(i).transpose();
  }
}

TEST_CASE("control refuses degenerate inputs with their field", "[control]") {
  const nlohmann::json robot = nlohmann::json::parse(R"J({"joints": [{"l": 1, "m": "m1", "dc": 0.5, "I": 0.1},
    {"l": 1, "m": "m2", "dc": 0.5, "I": 0.1}], "gravity": [0, -9.81]})J");
  const auto law = [&](const char* name, nlohmann::json extra) {
    nlohmann::json c = {{"problem", "control"}, {"law", name}, {"robot", robot}, {"values", {{"m1", 2}, {"m2", 1}}}};
    c.merge_patch(extra);
    return testing::solveError(c);
  };
  CHECK(law("slotine_li", {{"kp", 1}, {"kd", 0}}) == "kd: the matrix is singular (det = 0): Lambda = Kd^-1 Kp needs Kd^-1");
  CHECK(law("fbl", {{"omega", -2}, {"zeta", 1}}) == "omega: the natural frequency must be positive");
  CHECK(law("fbl", {{"omega", 2}, {"zeta", 0}}).find("zeta: the damping ratio") == 0);
  CHECK(law("impedance", {{"kp", 1}, {"kd", 1}, {"md", 0}}) == "md: the matrix is singular (det = 0): the law uses M Md^-1");
  CHECK(law("impedance", {{"kp", 1}, {"kd", 1}, {"md", {-1, 1}}}) == "md: the desired inertia must be positive definite");
  CHECK(law("energy", {{"target", "kinetic"}, {"gamma", -1}}) == "gamma: expected a positive decay rate (dT/dt = -gamma T)");
  CHECK(law("iterative_gravity", {{"kp", 0}, {"qd", {0, 0}}}).find("kp: expected a positive definite Kp") == 0);
  CHECK(law("lyapunov", {{"kp", 1}, {"kd", 1}, {"values", {{"m1", "t"}}}}) == "values.m1: t is the time of the desired motion, not a value");
  nlohmann::json tRobot = robot;
  tRobot["joints"][0]["l"] = "t";
  CHECK(law("lyapunov", {{"kp", 1}, {"kd", 1}, {"robot", tRobot}}) == "robot: t is the time of the desired motion, not a parameter of the robot");
  const auto force = [](nlohmann::json system, nlohmann::json extra = nlohmann::json::object()) {
    nlohmann::json c = {{"problem", "control"}, {"law", "force"}, {"system", system}, {"fd", 1}};
    c.merge_patch(extra);
    return testing::solveError(c);
  };
  CHECK(force({{"m", 0}, {"b", 1}, {"k", 1}}) == "system.m: the mass must be positive");
  CHECK(force({{"m", 1}, {"b", 1}, {"k", 0}}) == "system.k: the contact stiffness must be positive (Fc = k (x - x0))");
  CHECK(force({{"m", 1}, {"b", 1}, {"k", 1}}, {{"kp", -1}}) == "kp: kp = -1 gives k (1 + kp) = 0: the loop has no stiffness");
  const nlohmann::json ibvs = {{"problem", "control"}, {"law", "ibvs"}, {"focal", 1},
                               {"features", {{{"u", 1e300}, {"v", 0.1}, {"Z", 2}}}}};
  CHECK(testing::solveError<Error>(ibvs).find("features[0].u: the interaction matrix has entries beyond 1e12") == 0);
  // a plant value must name a symbol of the robot's model
  nlohmann::json sim = {{"problem", "control"}, {"law", "lyapunov"}, {"robot", robot}, {"values", {{"m1", 2}, {"m2", 1}}},
                        {"kp", 4}, {"kd", 4}, {"q", {0, 0}}, {"desired", {{"q", {"sin(t)", 0}}}}, {"simulate", {{"plant", {{"M2", 4}}}}}};
  CHECK_THROWS_WITH(simulated(sim), Catch::StartsWith("simulate.plant.M2: not a parameter of the robot's model"));
  sim["simulate"]["plant"] = {{"m2", 1.5}};
  CHECK(simulated(sim)["numeric"]["simulation"]["final_error"].size() == 2);
}

TEST_CASE("the desired motion may use its own symbols qd_i; ibvs takes the desired features stacked as s_d", "[control]") {
  const nlohmann::json c = nlohmann::json::parse(R"J({"problem": "control", "law": "fbl",
    "robot": {"joints": [{"l": 1, "m": 1, "dc": 0.5, "I": 0.1}]}, "kp": 4, "kd": 4,
    "desired": {"q": ["qd1 + sin(t)"]}})J");
  const nlohmann::json s = testing::solvedJson(c)["symbolic"];
  CHECK(testing::evaluateString(s["dqd"][0], {{"t", 0.3}}) == Approx(std::cos(0.3)));
  const nlohmann::json a = nlohmann::json::parse(R"J({"problem": "control", "law": "ibvs", "focal": 1, "gain": 0.5,
    "features": [{"u": 0.1, "v": 0.1, "Z": 2}, {"u": -0.1, "v": 0.1, "Z": 2}, {"u": 0, "v": -0.1, "Z": 1}],
    "desired": [0.2, 0.2, -0.2, 0.2, 0, -0.2]})J");
  nlohmann::json b = a;
  b["desired"] = nlohmann::json::parse(R"([{"u": 0.2, "v": 0.2}, {"u": -0.2, "v": 0.2}, {"u": 0, "v": -0.2}])");
  CHECK(relativeError(matrixOf(testing::solvedJson(a)["numeric"]["twist_command"]),
                      matrixOf(testing::solvedJson(b)["numeric"]["twist_command"])) < 1e-15);
  nlohmann::json bad = a;
  bad["desired"] = {0.2, 0.2};
  CHECK(testing::solveError(bad) == "desired: expected 6 entries (u_1, v_1, ... one pair per feature), got 2");
}
