// Expressions are compared as functions: exactly when their difference reduces to 0, else at random points.
#include <catch2/catch.hpp>

#include "robosolve/check/same_function.hpp"
#include "robosolve/core/error.hpp"

using namespace robosolve;
using check::Sameness;

namespace {
Sameness same(const std::string& a, const std::string& b, double rtol = 1e-6) {
  return check::sameFunction(check::parseAnswer(a, "a"), check::parseAnswer(b, "b"), rtol);
}
bool equal(const std::string& a, const std::string& b, double rtol = 1e-6) {
  Sameness s = same(a, b, rtol);
  return s == Sameness::Exact || s == Sameness::Numeric;
}
}  // namespace

TEST_CASE("a sum written in another order is exactly the same expression", "[check]") {
  CHECK(same("a1 + a2", "a2 + a1") == Sameness::Exact);
  CHECK(same("l1*(m2*dc2 + m3*l2)", "m3*l2*l1 + l1*dc2*m2") == Sameness::Exact);
}

TEST_CASE("c1*c2 - s1*s2 is cos(q1 + q2), in exam notation or written out", "[check]") {
  CHECK(same("c1*c2 - s1*s2", "cos(q1 + q2)") == Sameness::Exact);
  CHECK(same("cos(q1)*cos(q2) - sin(q1)*sin(q2)", "c12") == Sameness::Exact);
  CHECK(same("cos(q2 - q1)", "cos(q1 - q2)") == Sameness::Exact);
  CHECK(same("s123", "sin(q1 + q2 + q3)") == Sameness::Exact);
}

TEST_CASE("different functions are told apart, including sign slips in angles", "[check]") {
  CHECK(same("c1*c2 + s1*s2", "cos(q1 + q2)") == Sameness::Different);
  CHECK(same("cos(q1 - q2)", "sin(q1 - q2)") == Sameness::Different);
  CHECK(same("(m2 + m3)*l1^2", "(m2 + m3 + m4)*l1^2") == Sameness::Different);
  CHECK(same("a1", "-a1") == Sameness::Different);
}

TEST_CASE("an identity the canonical form does not reduce is recognised at random points", "[check]") {
  // cos(a)^2 + sin(a)^2 of a parameter a: exact reduction only acts on joint angles
  CHECK(same("m1*(cos(a)^2 + sin(a)^2)", "m1") == Sameness::Numeric);
  CHECK(same("sqrt(m1^2*l1^2)", "m1*l1") != Sameness::Different);  // parameters are positive
}

TEST_CASE("a relative gap at the points matches within rtol and differs outside it", "[check]") {
  CHECK(equal("m1*l1", "m1*l1*(1 + 1/10^9)", 1e-6));
  CHECK(!equal("m1*l1", "m1*l1*(1 + 1/10^9)", 1e-12));
  CHECK(!equal("m1*l1", "m1*l1*(1 + 1/10^3)", 1e-6));
}

TEST_CASE("answers accept SymPy's ** and refuse text that is no expression", "[check]") {
  CHECK(same("dc2**2*m2", "m2*dc2^2") == Sameness::Exact);
  CHECK_THROWS_AS(check::parseAnswer("m1 +* 2", "expect.M"), InputError);
  // dc1 and Ic2 are parameters, not exam notation
  CHECK(same("dc1 + Ic2", "Ic2 + dc1") == Sameness::Exact);
  CHECK(check::parseAnswer("dc1", "x").is_equal(core::sym("dc1")));
}
