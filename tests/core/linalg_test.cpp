// core/linalg: the one pseudoinverse, against its defining Penrose conditions and closed forms.
#include <catch2/catch.hpp>

#include <Eigen/Dense>

#include "robosolve/core/linalg.hpp"

using namespace robosolve;

TEST_CASE("the pseudoinverse satisfies the four Penrose conditions on random rank-deficient matrices", "[linalg]") {
  std::srand(7);
  for (int trial = 0; trial < 20; ++trial) {
    const int m = 2 + trial % 3, n = 3 + trial % 4, r = 1 + trial % std::min(m, n);
    Eigen::MatrixXd A = Eigen::MatrixXd::Random(m, r) * Eigen::MatrixXd::Random(r, n);
    core::Pinv p = core::pseudoInverse(A, core::defaultRankTolerance(core::largestSingularValue(A)));
    const Eigen::MatrixXd& X = p.pinv;
    CHECK(p.rank == r);
    CHECK((A * X * A - A).norm() < 1e-9);
    CHECK((X * A * X - X).norm() < 1e-9);
    CHECK(((A * X).transpose() - A * X).norm() < 1e-9);
    CHECK(((X * A).transpose() - X * A).norm() < 1e-9);
  }
}

TEST_CASE("for a full-row-rank matrix the pseudoinverse is J^T (J J^T)^-1 and the damped one tends to it", "[linalg]") {
  Eigen::MatrixXd J(2, 3);
  J << 1, 2, 0, 0, 1, 3;
  Eigen::MatrixXd closed = J.transpose() * (J * J.transpose()).inverse();
  CHECK((core::pseudoInverse(J, 1e-9).pinv - closed).norm() < 1e-12);
  CHECK((core::dampedPseudoInverse(J, 1e-7) - closed).norm() < 1e-9);
  CHECK((core::truncatedDampedPseudoInverse(J, 1e-7, 1e-9).pinv - closed).norm() < 1e-9);
}

TEST_CASE("the weighted pseudoinverse is W^-1 J^T (J W^-1 J^T)^-1 and its projector is W-orthogonal", "[linalg]") {
  Eigen::MatrixXd J(1, 3);
  J << 1, 1, 1;
  Eigen::MatrixXd W = Eigen::Vector3d(1, 2, 4).asDiagonal();
  core::Pinv p = core::weightedPseudoInverse(J, W, 1e-9);
  Eigen::MatrixXd Wi = W.inverse();
  CHECK((p.pinv - Wi * J.transpose() * (J * Wi * J.transpose()).inverse()).norm() < 1e-12);
  Eigen::MatrixXd P = core::nullSpaceProjector(J, p);
  CHECK((J * P).norm() < 1e-12);
  CHECK(((W * P).transpose() - W * P).norm() < 1e-12);
  CHECK_THROWS_AS(core::inverseSquareRoot(-W), std::invalid_argument);
}

TEST_CASE("weights too ill-conditioned for double precision are refused as such, not called indefinite",
          "[linalg][hardening]") {
  // diag(1e300, 1e-300, 1) was "not positive definite" (the solver scales by 1e300 and loses 1e-300)
  const Eigen::MatrixXd W = Eigen::Vector3d(1e300, 1e-300, 1).asDiagonal();
  CHECK_THROWS_WITH(core::inverseSquareRoot(W),
                    "weight matrix is too ill-conditioned for double precision (its eigenvalues span at least 1e600; "
                    "at most 1e14): rescale the weights");
  CHECK_THROWS_WITH(core::inverseSquareRoot(-W), "weight matrix is not positive definite");
  const Eigen::MatrixXd fine = Eigen::Vector3d(1e6, 1e-6, 1).asDiagonal();  // a spread of 1e12: weighed
  const Eigen::MatrixXd R = core::inverseSquareRoot(fine);
  CHECK((R * R * fine - Eigen::MatrixXd::Identity(3, 3)).norm() < 1e-9);
}
