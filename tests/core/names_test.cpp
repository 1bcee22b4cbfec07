// core/names: the names robosolve gives things and the names a case may not use.
#include <catch2/catch.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/core/names.hpp"

using namespace robosolve;

TEST_CASE("identifiers are letters, digits and underscores, not starting with a digit", "[names]") {
  CHECK(core::isIdentifier("l1"));
  CHECK(core::isIdentifier("_x"));
  CHECK(core::isIdentifier("vdot_d1"));
  CHECK_FALSE(core::isIdentifier(""));
  CHECK_FALSE(core::isIdentifier("1a"));
  CHECK_FALSE(core::isIdentifier("a-b"));
  CHECK_FALSE(core::isIdentifier("m\xCE\xBC"));
}

TEST_CASE("joint variables and their relatives are recognised by their family and index", "[names]") {
  for (const char* n : {"q1", "dq2", "ddq3", "th4", "qd5", "dqr1", "ddqr12"}) CHECK(core::isJointVariable(n));
  for (const char* n : {"q", "dq", "qq1", "l1", "q1a", "theta1"}) CHECK_FALSE(core::isJointVariable(n));
}

TEST_CASE("the exam notation c2, s12 is recognised and refused as a parameter name", "[names]") {
  for (const char* n : {"c1", "s12", "c123"}) CHECK(core::isExamNotation(n));
  for (const char* n : {"c", "c0", "s10", "cc1", "c1a", "sx", "dc1", "Ic2"}) CHECK_FALSE(core::isExamNotation(n));
  CHECK_THAT(core::parameterNameProblem("c2"), Catch::Contains("how the output writes cos"));
  CHECK_THAT(core::parameterNameProblem("s12"), Catch::Contains("how the output writes sin"));
  CHECK_THROWS_WITH(core::parseExpression("2*c2", "robot.joints[0].l"),
                    Catch::StartsWith("robot.joints[0].l: 'c2' is how the output writes cos"));
}

TEST_CASE("names SymPy reads as something else are refused, ordinary parameter names are not", "[names]") {
  for (const char* n : {"oo", "zoo", "nan", "gamma", "Si", "sin", "exp", "true", "Sum", "ln", "E", "I", "S", "N", "O",
                        "Q", "lambda", "e", "beta", "re"})
    CHECK(core::isReservedName(n));
  for (const char* n : {"m1", "l2", "dc1", "Ic1", "g0", "alpha", "theta", "mu", "a1", "kp", "T", "t", "mp", "pi"})
    CHECK_FALSE(core::isReservedName(n));
  CHECK_THROWS_WITH(core::parseExpression("gamma + 1", "values.x"),
                    "values.x: 'gamma' cannot be a symbol: SymPy, which reads the JSON output, gives it another meaning");
  CHECK(core::parameterNameProblem("pi") == "not a symbol name");
  CHECK(core::parameterNameProblem("m1").empty());
}
