// The compiled evaluator of trigonometric polynomials against GiNaC's own evaluation of the same polynomial
// at random points (random DH robots' M and c: harmonics of several angles, prismatic powers, joint rates).
#include <catch2/catch.hpp>

#include <random>

#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "support/random_dh_robot.hpp"

using namespace robosolve;

namespace {

double ginacValue(const core::TrigPoly& p, const Eigen::VectorXd& q, const Eigen::VectorXd& qd) {
  const int n = p.angles();
  GiNaC::exmap at;
  for (int j = 0; j < n; ++j) at[core::q(j)] = q[j], at[core::dq(j)] = qd[j];
  double x = 0;
  REQUIRE(core::toDouble(p.toEx(core::qSymbols(n)).subs(at).evalf(), x));
  return x;
}

}  // namespace

TEST_CASE("a compiled trigonometric polynomial equals GiNaC's evaluation at random points", "[compiled]") {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-2, 2);
  for (int trial = 0; trial < 12; ++trial) {
    const int n = 1 + trial % 3;
    auto r = testing::randomDH(rng, n, 0.5);
    const auto m = model::DynamicModel::fromDH(r.robot, model::dhKinematics(r.robot));
    const auto M = core::compile(m.M, core::Values{});
    const auto c = core::compileColumn(m.terms.c, core::Values{});
    REQUIRE(M);
    REQUIRE(c);
    for (int k = 0; k < 5; ++k) {
      Eigen::VectorXd q(n), qd(n);
      for (int j = 0; j < n; ++j) q[j] = u(rng), qd[j] = u(rng);
      const Eigen::MatrixXd Mn = (*M)(q, qd), cn = (*c)(q, qd);
      for (int i = 0; i < n; ++i) {
        for (int j = 0; j < n; ++j) CHECK(Mn(i, j) == Approx(ginacValue(m.M(i, j), q, qd)).epsilon(1e-12).margin(1e-12));
        CHECK(cn(i, 0) == Approx(ginacValue(m.terms.c[i], q, qd)).epsilon(1e-12).margin(1e-12));
      }
    }
  }
}

TEST_CASE("compiling a polynomial with a parameter without a value names every such parameter", "[compiled]") {
  const core::TrigPoly p = core::TrigPoly::constant(2, core::sym("m2") * core::sym("l1") + core::sym("g0")) +
                           core::TrigPoly::constant(2, core::sym("l1"));
  core::Values values;
  values.map[core::sym("l1")] = 2;
  std::vector<std::string> missing;
  CHECK_FALSE(core::compile(p, values, &missing));
  std::sort(missing.begin(), missing.end());
  CHECK(missing == std::vector<std::string>{"g0", "m2"});
  values.map[core::sym("m2")] = 3;
  values.map[core::sym("g0")] = GiNaC::numeric(1, 2);
  const auto compiled = core::compile(p, values);
  REQUIRE(compiled);
  CHECK((*compiled)(Eigen::VectorXd::Zero(2), Eigen::VectorXd::Zero(2)) == Approx(8.5));
}
