// problems/zero_sets with conditions that have no closed form: the certified search (core/trig_roots) gives every
// equilibrium of random given models, checked against Newton's method from a dense grid of starts on g written
// here in C++ (an independent evaluation), and a double zero is said, never dropped.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/LU>
#include <fmt/format.h>
#include <nlohmann/json.hpp>

#include "robosolve/core/expr.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {

constexpr double kPi = 3.14159265358979323846;

/// g_i = c_i0 + sum_t c_it cos(a_t . q) + d_it sin(a_t . q) over a_t in {q1, q2, q1 + q2, 2 q1}.
struct RandomGravity {
  std::array<std::array<double, 9>, 2> c{};
  static constexpr int kAngles = 4;
  static double angle(int t, const Eigen::Vector2d& q) {
    return t == 0 ? q[0] : t == 1 ? q[1] : t == 2 ? q[0] + q[1] : 2 * q[0];
  }
  static std::string angleText(int t) { return t == 0 ? "q1" : t == 1 ? "q2" : t == 2 ? "q1 + q2" : "2*q1"; }
  Eigen::Vector2d operator()(const Eigen::Vector2d& q) const {
    Eigen::Vector2d g;
    for (int i = 0; i < 2; ++i) {
      g[i] = c[i][0];
      for (int t = 0; t < kAngles; ++t) g[i] += c[i][1 + 2 * t] * std::cos(angle(t, q)) + c[i][2 + 2 * t] * std::sin(angle(t, q));
    }
    return g;
  }
  std::string text(int i) const {
    std::string s = fmt::format("{}", c[i][0]);
    for (int t = 0; t < kAngles; ++t)
      s += fmt::format(" + ({})*cos({}) + ({})*sin({})", c[i][1 + 2 * t], angleText(t), c[i][2 + 2 * t], angleText(t));
    return s;
  }
};

}  // namespace

TEST_CASE("equilibria without a closed form are every zero of g, as Newton's method from a dense grid finds them",
          "[zero_sets][equilibria]") {
  std::mt19937 rng(20261225);
  std::uniform_real_distribution<double> coef(-1, 1);
  std::bernoulli_distribution keep(0.6);
  int total = 0, searched = 0;
  for (int trial = 0; trial < 30; ++trial) {
    RandomGravity g;
    for (auto& row : g.c)
      for (double& x : row) x = keep(rng) ? std::round(coef(rng) * 1000) / 1000 : 0;
    const json cs = {{"problem", "inertia"},
                     {"model", {{"M", json::array({json::array({"1", "0"}), json::array({"0", "1"})})}, {"g", {g.text(0), g.text(1)}}}},
                     {"equilibria", true}};
    INFO(cs.dump());
    const json out = testing::solvedReport(cs);
    bool undecided = false, curves = false;
    for (const auto& s : out["notes"]) {
      undecided = undecided || s.get<std::string>().find("undecided") != std::string::npos;
      curves = curves || s.get<std::string>().find("curves") != std::string::npos;
    }
    if (undecided || curves) continue;  // a random system with a degenerate zero: said, not counted here
    for (const auto& s : out["notes"]) searched += s.get<std::string>().find("certified search") != std::string::npos;
    std::vector<Eigen::Vector2d> found;
    if (out["numeric"].contains("equilibria"))
      for (const auto& p : out["numeric"]["equilibria"]) found.emplace_back(p[0].get<double>(), p[1].get<double>());
    for (const auto& p : found) CHECK(g(p).norm() < 1e-9);
    for (int i = 0; i < 30; ++i)
      for (int j = 0; j < 30; ++j) {
        Eigen::Vector2d q(-kPi + 2 * kPi * (i + 0.5) / 30, -kPi + 2 * kPi * (j + 0.5) / 30);
        bool converged = false;
        for (int it = 0; it < 60 && q.allFinite(); ++it) {
          const Eigen::Vector2d F = g(q);
          if (F.norm() < 1e-13) {
            converged = true;
            break;
          }
          Eigen::Matrix2d J;
          for (int k = 0; k < 2; ++k) {
            Eigen::Vector2d a = q, b = q;
            a[k] += 1e-7;
            b[k] -= 1e-7;
            J.col(k) = (g(a) - g(b)) / 2e-7;
          }
          q -= J.fullPivLu().solve(F);
        }
        if (!converged) continue;
        for (int k = 0; k < 2; ++k) q[k] = std::remainder(q[k], 2 * kPi);
        bool listed = false;
        for (const auto& p : found) {
          Eigen::Vector2d d = p - q;
          for (int k = 0; k < 2; ++k) d[k] = std::remainder(d[k], 2 * kPi);
          listed = listed || d.norm() < 1e-6;
        }
        CHECK(listed);
      }
    total += static_cast<int>(found.size());
  }
  CHECK(total > 30);
  CHECK(searched > 10);
}

TEST_CASE("a double zero without a closed form is said to be undecided, with its place", "[zero_sets][equilibria]") {
  // 2 - cos q1 - cos q2 vanishes only at 0, with a zero gradient: no closed form, and no test can isolate it
  const json cs = {{"problem", "inertia"},
                   {"model", {{"M", json::array({json::array({"1", "0"}), json::array({"0", "1"})})}, {"g", {"2 - cos(q1) - cos(q2)", "sin(q1) + 0.5*sin(q2) + 0.3*sin(q1 + q2)"}}}},
                   {"equilibria", true}};
  const json out = testing::solvedReport(cs);
  bool said = false, claimsAll = false;
  for (const auto& s : out["notes"]) {
    said = said || s.get<std::string>().find("undecided (a multiple zero) near q = (") != std::string::npos;
    claimsAll = claimsAll || s.get<std::string>().find("no other") != std::string::npos;
  }
  CHECK(said);
  CHECK_FALSE(claimsAll);
  CHECK_FALSE(out["numeric"].contains("equilibria"));
  CHECK(out["symbolic"]["equilibria"].contains("with_values"));
}

TEST_CASE("the derivation gives each condition factored, equal to the member it factors", "[zero_sets][steps]") {
  problems::CommonOptions steps;
  steps.steps = true;
  const io::CaseFile f = io::loadCaseFile(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/inertia/2r-vertical-equilibria.json");
  const json out = io::toJson(problems::solveCase(io::casesOf(f).at(0), "", steps).report);
  REQUIRE(out["steps"]["equilibria"].contains("factored"));
  CHECK(out["steps"]["zero_sets"]["method"].size() == 5);
  const json& factored = out["steps"]["equilibria"]["factored"];
  const json& g = out["symbolic"]["g"];
  REQUIRE(factored.size() == g.size());
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int k = 0; k < 20; ++k) {
    GiNaC::exmap at{{core::q(0), u(rng)}, {core::q(1), u(rng)}};
    for (const char* p : {"m1", "m2", "dc1", "dc2", "l1", "g0"}) at[core::sym(p)] = u(rng);
    auto value = [&](const std::string& text) {
      const core::ex e = core::parseExpression(text, "test").subs(at).evalf();
      REQUIRE(GiNaC::is_a<GiNaC::numeric>(e));
      return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
    };
    for (std::size_t i = 0; i < g.size(); ++i) {
      CHECK(factored[i]["rhs"] == "0");
      CHECK(std::fabs(value(factored[i]["lhs"])) == Approx(std::fabs(value(g[i]))).margin(1e-9));
    }
  }
}

TEST_CASE("a prismatic joint without limits, dependent conditions and a double zero at a fixed joint are each said as they are",
          "[zero_sets][equilibria]") {
  const json M = json::array({json::array({"3", "0"}), json::array({"0", "1"})});
  auto notes = [](const json& out) {
    std::string all;
    for (const auto& s : out["notes"]) all += s.get<std::string>() + "\n";
    return all;
  };
  // q2 prismatic without limits: not searched (said so, not called a curve)
  const json rp = testing::solvedReport({{"problem", "inertia"},
                                         {"model", {{"M", M}, {"joints", "RP"}, {"g", {"q2*cos(q1) + 0.3*sin(2*q1)", "sin(q1) + 0.2*q2 - 0.1"}}}},
                                         {"equilibria", true}});
  CHECK_THAT(notes(rp), Catch::Contains("q2 is prismatic without numeric limits") && !Catch::Contains("curves"));
  // g2 = 2 g1: the search runs out of boxes at once and says so, with a few places
  const json dep = testing::solvedReport({{"problem", "inertia"},
                                          {"model", {{"M", M}, {"g", {"cos(q1) + cos(q2) + 0.3*sin(q1+q2)", "2*cos(q1) + 2*cos(q2) + 0.6*sin(q1+q2)"}}}},
                                          {"equilibria", true}});
  CHECK_THAT(notes(dep), Catch::Contains("ran out of its boxes on 1 solution") && !Catch::Contains("no other") &&
                             !Catch::Contains("proven isolated"));
  // a double zero on a branch q2 = pi: no undecided place at the wrong q2 = 0, and the listed points stand
  const json fix = testing::solvedReport({{"problem", "inertia"},
                                          {"model", {{"M", M}, {"g", {"sin(q1)*cos(q2) + 0.5*sin(2*q1)", "sin(q2)*cos(q1)+0.3*sin(2*q2)"}}}},
                                          {"equilibria", true}});
  CHECK_THAT(notes(fix), !Catch::Contains("near q = (6.3"));
  CHECK(fix["numeric"]["equilibria"].size() == 8);
}
