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

TEST_CASE("exam names are symbols; Python keywords, e, pi, the grammar's functions and parse_expr's own names are not",
          "[names]") {
  for (const char* n : {"lambda", "None", "True", "e", "E", "pi", "Pi", "sin", "sqrt", "sign", "atan2", "Integer",
                        "Float", "Rational", "Symbol", "Function", "__debug__"})
    CHECK(core::isReservedName(n));
  for (const char* n : {"m1", "l2", "dc1", "Ic1", "g0", "alpha", "theta", "mu", "a1", "kp", "T", "t", "mp", "I", "S",
                        "N", "O", "Q", "beta", "gamma", "zeta", "oo", "nan", "Si", "max", "len", "binomial"})
    CHECK_FALSE(core::isReservedName(n));
  CHECK_THROWS_WITH(core::parseExpression("lambda + 1", "values.x"),
                    Catch::StartsWith("values.x: 'lambda' cannot be a symbol: it is a Python keyword"));
  CHECK_THROWS_WITH(core::parseExpression("2*e", "values.x"),
                    Catch::StartsWith("values.x: 'e' cannot be a symbol: SymPy reads it as Euler's number"));
  CHECK(core::parseExpression("I*beta + gamma", "values.x").is_equal(core::sym("I") * core::sym("beta") + core::sym("gamma")));
  CHECK_THAT(core::parameterNameProblem("pi"), Catch::Contains("pi is the constant"));
  CHECK_THAT(core::parameterNameProblem("sin"), Catch::Contains("function"));
  CHECK(core::parameterNameProblem("I").empty());
  CHECK(core::parameterNameProblem("m1").empty());
}
