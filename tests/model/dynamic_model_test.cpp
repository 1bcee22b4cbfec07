#include <catch2/catch.hpp>

#include "robosolve/core/reader.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/model/dynamic_model.hpp"

using namespace robosolve;
using core::sym;

namespace {

bool sameModel(const model::DynamicModel& a, const model::DynamicModel& b) {
  if (!core::isZero(a.M - b.M) || !core::isZero(a.terms.S - b.terms.S)) return false;
  for (int i = 0; i < a.dof(); ++i)
    if (!(a.terms.c[i] - b.terms.c[i]).isZero() || !(a.terms.g[i] - b.terms.g[i]).isZero()) return false;
  return a.prismatic == b.prismatic;
}

}  // namespace

// The planar RP: joint 2 slides along link 1's direction u(q1). As a DH table: theta_1 = q1 + pi/2 and
// alpha_1 = pi/2 turn z_1 onto u(q1) (the slide axis) and y_1 onto the plane normal z_0.
TEST_CASE("a planar RP chain written as a DH table with twists that keep it in the plane has the same M, c, S, g",
          "[dh][dynamic_model]") {
  model::Robot planar;
  planar.joints.push_back({model::JointType::Revolute, 0, 0, sym("dc1"), 0, sym("I1"), sym("m1")});
  planar.joints.push_back({model::JointType::Prismatic, 0, 0, sym("dc2"), 0, sym("I2"), sym("m2")});
  planar.gravity = {0, -sym("g0")};

  model::DHRobot dh;
  model::DHRow r1, r2;
  r1.theta = GiNaC::Pi / 2;  // theta_1 = q1 + pi/2: the rows hold the constant parts
  r1.alpha = GiNaC::Pi / 2;
  r1.m = sym("m1");
  r1.com = {0, 0, sym("dc1")};
  r1.inertia[0][0] = sym("Ja1"), r1.inertia[1][1] = sym("I1"), r1.inertia[2][2] = sym("Jb1");  // y_1: the normal
  r2.type = model::JointType::Prismatic;
  r2.m = sym("m2");
  r2.com = {0, 0, sym("dc2")};
  r2.inertia[0][0] = sym("Ja2"), r2.inertia[1][1] = sym("I2"), r2.inertia[2][2] = sym("Jb2");
  dh.rows = {r1, r2};
  dh.gravity = {0, -sym("g0"), 0};

  const auto a = model::DynamicModel::fromRobot(planar);
  const auto b = model::DynamicModel::fromDH(dh, model::dhKinematics(dh));
  CHECK(sameModel(a, b));
  // and an independent number: M22 = m2, M11 = I1 + m1 dc1^2 + I2 + m2 (q2 + dc2)^2
  CHECK((a.M(1, 1) - core::TrigPoly::constant(2, sym("m2"))).isZero());
}

TEST_CASE("a given M with a robot's g gives the robot's c and S", "[dynamic_model]") {
  model::Robot r = model::genericRevoluteChain(3, model::Coordinates::DH, "I");
  r.gravity = {0, -sym("g0")};
  const auto fromRobot = model::DynamicModel::fromRobot(r);
  const auto given = model::DynamicModel::fromGiven(fromRobot.M, fromRobot.prismatic, fromRobot.terms.g);
  CHECK(sameModel(fromRobot, given));
  CHECK(given.terms.gNote == "as given");
  CHECK_FALSE(given.terms.U);
}

TEST_CASE("the gravity terms without M are the dynamic model's U and g, planar and DH", "[dynamic_model]") {
  model::Robot r = model::genericRevoluteChain(3, model::Coordinates::DH, "I");
  r.gravity = {0, -sym("g0")};
  const auto full = model::DynamicModel::fromRobot(r);
  const auto grav = model::GravityTerms::fromRobot(r);
  CHECK((grav.U - *full.terms.U).isZero());
  for (int i = 0; i < 3; ++i) CHECK((grav.g[i] - full.terms.g[i]).isZero());
  model::DHRobot dh;
  for (int i = 0; i < 2; ++i) {
    model::DHRow row;
    row.a = sym("a" + std::to_string(i + 1));
    row.alpha = i == 0 ? GiNaC::ex(GiNaC::Pi / 2) : GiNaC::ex(0);
    row.m = sym("m" + std::to_string(i + 1));
    row.com = {sym("x" + std::to_string(i + 1)), 0, 0};
    dh.rows.push_back(row);
  }
  dh.gravity = {0, 0, -sym("g0")};
  const auto kin = model::dhKinematics(dh);
  const auto fullDH = model::DynamicModel::fromDH(dh, kin);
  const auto gravDH = model::GravityTerms::fromDH(dh, kin);
  for (int i = 0; i < 2; ++i) CHECK((gravDH.g[i] - fullDH.terms.g[i]).isZero());
  CHECK_FALSE(gravDH.g[1].isZero());
}
