// core/linalg on matrices whose squares overflow: sigma^2 and A A^T must never be formed unscaled.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "robosolve/core/linalg.hpp"

using namespace robosolve;

TEST_CASE("the pseudoinverse of J = [1e160 1e160] is J^T / (2e320) computed without overflow", "[hardening]") {
  Eigen::MatrixXd J(1, 2);
  J << 1e160, 1e160;
  const core::Pinv p = core::pseudoInverse(J, core::defaultRankTolerance(core::largestSingularValue(J)));
  REQUIRE(p.rank == 1);
  // J^# = J^T / ||J||^2 = (0.5e-160, 0.5e-160): J J^# = 1 exactly up to rounding
  CHECK(p.pinv(0, 0) == Approx(0.5e-160).epsilon(1e-12));
  CHECK(p.pinv(1, 0) == Approx(0.5e-160).epsilon(1e-12));
  CHECK((J * p.pinv)(0, 0) == Approx(1.0).epsilon(1e-12));
}

TEST_CASE("the damped inverses of a huge matrix equal the scaled ones: (cA)^# = A^#/c", "[hardening]") {
  Eigen::MatrixXd A(2, 3);
  A << 1, 2, 0, 0, 1, 3;
  const double c = 1e200, lambda = 0.3;
  // sigma/(sigma^2 + lambda^2) at c*sigma with lambda*c: exactly (1/c) of the unscaled filter
  const Eigen::MatrixXd small = core::truncatedDampedPseudoInverse(A, lambda, 1e-9).pinv;
  const Eigen::MatrixXd big = core::truncatedDampedPseudoInverse(c * A, lambda * c, 1e-9 * c).pinv;
  CHECK((big * c - small).norm() < 1e-12 * small.norm());
  const Eigen::MatrixXd dsmall = core::dampedPseudoInverse(A, lambda);
  const Eigen::MatrixXd dbig = core::dampedPseudoInverse(c * A, lambda * c);
  CHECK(dbig.allFinite());
  CHECK((dbig * c - dsmall).norm() < 1e-12 * dsmall.norm());
  // and the two damped inverses still agree with each other at full rank
  CHECK((dsmall - small).norm() < 1e-12);
}

TEST_CASE("a damped singular value far below lambda gets sigma/lambda^2, not 0 or 1/sigma", "[hardening]") {
  Eigen::MatrixXd A(1, 1);
  A << 1e-170;
  const double lambda = 1e-150;
  const core::Pinv p = core::truncatedDampedPseudoInverse(A, lambda, 0.0);
  CHECK(p.pinv(0, 0) == Approx(1e130).epsilon(1e-12));  // 1e-170 / (1e-300 + 1e-340): the 1e-340 is below rounding
}
