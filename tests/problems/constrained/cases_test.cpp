// The bundled constrained cases beyond the seed: each shows what its name says.
#include <catch2/catch.hpp>

#include <cmath>
#include <random>

#include <Eigen/Dense>
#include <nlohmann/json.hpp>

#include "robosolve/core/reader.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/run.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {
json solveCase(const std::string& name) {
  json j = json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/constrained/" + name));
  io::Node root(j, "");
  return io::toJson(constrained::solveConstrained(constrained::readConstrainedCase(root), {}).report);
}
}  // namespace

TEST_CASE("on the guide x = 0.6 with lambda_d = 5 N the simulated reaction force is 5 N throughout", "[constrained]") {
  json n = solveCase("2r-offset-guide-force.json")["numeric"];
  CHECK(n["simulation"]["max_abs_lambda"].get<double>() == Approx(5).epsilon(1e-9));
  CHECK(n["simulation"]["max_lambda_error"].get<double>() < 1e-6);
  CHECK(n["simulation"]["max_tracking_error"].get<double>() < 1e-6);
}

TEST_CASE("on the horizontal guide v is the tip's velocity along x and vdot_d = p_x,d''", "[constrained]") {
  json out = solveCase("2r-horizontal-guide.json");
  CHECK(out["descriptions"]["v_meaning"] == "the velocity of the tip of link 2 along x");
  CHECK(out["descriptions"]["vdot_d_profile"]["command"] == "p_x,d''(t)");
  CHECK(out["numeric"]["simulation"]["max_abs_lambda"].get<double>() < 1e-6);
  // the tracked x has its own Jacobian's name, J_x, never J_y
  CHECK(out.dump().find("J_x F = 1") != std::string::npos);
  CHECK(out.dump().find("J_y") == std::string::npos);
}

TEST_CASE("on the circle with D = (1, 0) v is the rate of joint 1 and the command is the general one", "[constrained]") {
  json out = solveCase("2r-circle.json");
  CHECK(out["descriptions"]["v_meaning"] == "dq1, the rate of joint 1");
  CHECK(out["descriptions"]["vdot_d_profile"]["command"].get<std::string>().find("(J_y F)^#") == 0);
  CHECK(out["numeric"]["simulation"]["max_tracking_error"].get<double>() < 1e-6);
  CHECK(out["numeric"]["simulation"]["max_vdot_error"].get<double>() < 1e-6);
}

TEST_CASE("a 3R robot with two constraints has a scalar v; a 4R one a 2-dimensional v with a 2 x 2 reduced inertia",
          "[constrained]") {
  json three = solveCase("3r-line-orientation.json");
  CHECK(three["symbolic"]["A"].size() == 2);
  CHECK(three["symbolic"]["v"].size() == 1);
  CHECK(three["numeric"]["simulation"]["max_constraint_violation"].get<double>() < 1e-9);
  json four = solveCase("4r-line-orientation-2d.json");
  CHECK(four["symbolic"]["v"].size() == 2);
  CHECK(four["descriptions"]["v_meaning"].size() == 2);
  const json& R = four["numeric"]["reduced_inertia"];
  REQUIRE(R.size() == 2);
  Eigen::Matrix2d m;
  m << R[0][0].get<double>(), R[0][1].get<double>(), R[1][0].get<double>(), R[1][1].get<double>();
  CHECK(Eigen::LLT<Eigen::Matrix2d>(m).info() == Eigen::Success);
  CHECK(four["numeric"]["simulation"]["max_lambda_error"].get<double>() < 1e-6);
}

TEST_CASE("the derivation gives the law with feedback when kv or kf is given, and not otherwise", "[constrained][steps]") {
  problems::CommonOptions steps;
  steps.steps = true;
  auto solved = [&](const std::string& file) {
    const io::CaseFile f = io::loadCaseFile(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/constrained/" + file);
    return io::toJson(problems::solveCase(io::casesOf(f).at(0), "", steps).report);
  };
  const nlohmann::json fb = solved("seed-feedback.json");
  REQUIRE(fb["steps"].contains("feedback"));
  CHECK(fb["steps"]["feedback"].size() == 3);
  CHECK(fb["steps"]["feedback"][0].get<std::string>().find("e_v' + K_v e_v = 0") != std::string::npos);
  CHECK_FALSE(solved("2r-circle.json")["steps"].contains("feedback"));
}

TEST_CASE("results on a constraint linear in the angles equal the general ones at random points of the constraint",
          "[constrained][on_constraint]") {
  json j = json::parse(testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/constrained/3r-line-last-link-angle.json"));
  j["values"].erase("beta");  // beta symbolic: cos(beta)^2 + sin(beta)^2 = 1 may be used
  j.erase("trajectory");
  j.erase("simulate");
  io::Node root(j, "");
  const json s = io::toJson(constrained::solveConstrained(constrained::readConstrainedCase(root), {}).report)["symbolic"];
  REQUIRE(s.contains("on_constraint"));
  const json& on = s["on_constraint"];
  CHECK(on.contains("A"));
  CHECK(on.contains("qddot_d"));
  CHECK(on["qddot_d"].dump().find("q3") == std::string::npos);
  std::mt19937 rng(5);
  std::uniform_real_distribution<double> u(-2, 2);
  int compared = 0;
  for (int k = 0; k < 50; ++k) {
    const double q1 = u(rng), q2 = u(rng), beta = u(rng), dq1 = u(rng), dq2 = u(rng);
    if (std::fabs(std::sin(q2)) < 0.1) continue;
    GiNaC::exmap at{{core::q(0), q1}, {core::q(1), q2}, {core::q(2), beta - q1 - q2}, {core::dq(0), dq1}, {core::dq(1), dq2},
                    {core::dq(2), -dq1 - dq2}, {core::sym("beta"), beta}, {core::sym("vdot_d"), u(rng)}};
    auto value = [&](const std::string& text) {
      const core::ex e = core::parseExpression(text, "test").subs(at).evalf();
      REQUIRE(GiNaC::is_a<GiNaC::numeric>(e));
      return GiNaC::ex_to<GiNaC::numeric>(e).to_double();
    };
    for (const auto& [key, full] : on.items()) {
      INFO(key);
      const std::string flat = full.dump();
      for (std::size_t i = 0; i < full.size(); ++i) {
        if (full[i].is_array()) {
          for (std::size_t c = 0; c < full[i].size(); ++c)
            CHECK(value(full[i][c]) == Approx(value(s[key][i][c])).margin(1e-9));
        } else {
          CHECK(value(full[i]) == Approx(value(s[key][i])).margin(1e-9));
        }
      }
    }
    ++compared;
  }
  CHECK(compared > 30);
}
