// Hostile case files: complex or overflowing numbers, divisions by zero in fields, control characters in
// names. Each is refused with an error naming the field, or printed escaped; none is printed silently wrong.
#include <catch2/catch.hpp>

#include <fstream>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/io/svg.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;

namespace {

// The error of the case's first solve ("(no error)" when it solves).
std::string errorOf(const std::string& json) { return testing::solveError<Error>(nlohmann::json::parse(json)); }

problems::Solution solve(const std::string& json) {
  static nlohmann::json j;
  j = nlohmann::json::parse(json);
  return problems::solveCase(io::Node(j, ""), "", {});
}

std::string inertia(const std::string& values, const std::string& joint0) {
  return R"({"problem": "inertia", "values": {)" + values + R"(}, "q": [0.3, 0.2], "robot": {"joints": [)" + joint0 +
         R"(, {"l": 1, "m": 1, "dc": 0.5}]}})";
}

}  // namespace

TEST_CASE("a value that is a complex number is refused naming it: asin(2), also through another value",
          "[hardening]") {
  CHECK(errorOf(inertia(R"j("m1": "asin(2)")j", R"({"l": 1, "m": "m1"})")) ==
        "values.m1: 'asin(2)': it is the complex number 1.5708-1.31696*I, not a real number");
  CHECK(errorOf(inertia(R"j("a": 2, "m1": "asin(a)")j", R"({"l": 1, "m": "m1"})")) ==
        "values.m1: cannot be evaluated with the other values: asin(2) is not a real number");
  CHECK(errorOf(inertia("", R"j({"l": 1, "m": "asin(2)"})j")) ==
        "robot.joints[0].m: 'asin(2)': it is the complex number 1.5708-1.31696*I, not a real number");
}

TEST_CASE("a number too large for floating point is refused naming its field, not left out of the numeric results",
          "[hardening]") {
  CHECK(errorOf(inertia(R"j("m1": "exp(1000)")j", R"({"l": 1, "m": "m1"})")) ==
        "values.m1: 'exp(1000)': it is too large for floating point (about 1e434)");
  CHECK(errorOf(inertia("", R"j({"l": "exp(800)", "m": 1})j")) ==
        "robot.joints[0].l: 'exp(800)': it is too large for floating point (about 1e347)");
}

TEST_CASE("a robot parameter that is complex with the values is refused naming the parameter", "[hardening]") {
  CHECK(errorOf(inertia(R"("a": -1)", R"j({"l": "sqrt(a)", "m": 1})j")) ==
        "robot.joints[0].l: cannot evaluate expression 'sqrt(a)' with the values: (-1)^(1/2) is not a real number");
}

TEST_CASE("the root of a negative number times a symbol is refused, as typed or through the values", "[hardening]") {
  // (-3)^(1/2)*l1 holds no complex number: once squared in M it would give a negative inertia, silently
  CHECK(errorOf(inertia("", R"j({"l": 1, "m": 1, "dc": "sqrt(-3)*l1"})j")) ==
        "robot.joints[0].dc: 'sqrt(-3)*l1' is not a real expression (it holds a complex number, the root of a negative "
        "number, an arcsine of more than 1, ...)");
  CHECK(errorOf(inertia(R"("a": -3)", R"j({"l": 1, "m": 1, "dc": "sqrt(a)*l1"})j")) ==
        "robot.joints[0].dc: cannot evaluate expression 'sqrt(a)*l1' with the values: (-3)^(1/2) is not a real number");
  CHECK(errorOf(inertia(R"("a": "-pi")", R"j({"l": 1, "m": 1, "dc": "sqrt(a)*l1"})j")) ==
        "robot.joints[0].dc: cannot evaluate expression 'sqrt(a)*l1' with the values: (-3.14159)^(1/2) is not a real "
        "number");
  // a complex intermediate that the result squares away: refused too (robosolve computes in the reals)
  CHECK(errorOf(inertia(R"("a": -40)", R"j({"l": 1, "m": "abs(acosh(a))"})j")) ==
        "robot.joints[0].m: cannot evaluate expression 'abs(acosh(a))' with the values: acosh(-40) is not a real "
        "number");
  CHECK(errorOf(inertia(R"j("a": -40, "b": "sign(log(a))")j", R"j({"l": 1, "m": "b + 2"})j")) ==
        "values.b: cannot be evaluated with the other values: log(-40) is not a real number");
  CHECK(errorOf(inertia("", R"j({"l": 1, "m": 1, "dc": "asin(2)*l1"})j")).find("not a real expression") != std::string::npos);
  CHECK(errorOf(inertia(R"("a": 3)", R"j({"l": 1, "m": 1, "dc": "sqrt(a)*l1"})j")) == "(no error)");
}

TEST_CASE("1/0 in a field and 1/a with a = 0 name the field, the column and the zero value", "[hardening]") {
  CHECK(errorOf(inertia("", R"({"l": "1/0", "m": 1})")) ==
        "robot.joints[0].l: cannot evaluate expression '1/0': division by zero at column 2\n  1/0\n   ^");
  CHECK(errorOf(inertia(R"("a": 0)", R"({"l": 1, "m": "2 + 1/a"})")) ==
        "robot.joints[0].m: cannot evaluate expression '2 + 1/a' with the values (a = 0): division by zero at column 7"
        "\n  2 + 1/a\n        ^");
}

TEST_CASE("control characters of name and description are escaped in text, LaTeX and SVG output", "[hardening]") {
  problems::Solution s =
      solve(R"({"problem": "inertia", "name": "two\nlines \\input{x} $%&_~^ \u0001", "description": "a\rb",)"
            R"( "robot": {"joints": [{"l": 1, "m": 1}]}})");
  io::PrintOptions print;
  const std::string text = io::toText(s.report, print);
  CHECK(text.substr(0, text.find('\n')) == "robosolve inertia: two\\nlines \\input{x} $%&_~^ \\x01");
  const std::string tex = io::toLatex(s.report, print);
  const std::string first = tex.substr(0, tex.find('\n'));
  CHECK(first == "% robosolve inertia: two\\nlines \\input{x} $%&_~^ \\x01");
  CHECK(tex.find("\nlines") == std::string::npos);
  CHECK(io::toJson(s.report)["name"] == "two\nlines \\input{x} $%&_~^ \x01");  // JSON keeps the text
  CHECK(io::svg::escape("a\nb\x01<") == "a\\nb\\x01&lt;");
}

TEST_CASE("LaTeX prose escapes backslashes, dollars, comment and alignment characters and every control character", "[hardening]") {
  io::Report r;
  r.problem = "inertia";
  r.notes.push_back("50% of $x_1$ {in} \\input ~ # & ^\nnext");
  const std::string tex = io::toLatex(r, {});
  CAPTURE(tex);
  CHECK(tex.find("50\\% of") != std::string::npos);
  CHECK(tex.find("\\textbackslash{}input") != std::string::npos);
  CHECK(tex.find("\\#") != std::string::npos);
  CHECK(tex.find("\\&") != std::string::npos);
  const size_t line = tex.find("50\\% of");
  CHECK(tex.substr(line, tex.find('\n', line) - line).find("nnext") != std::string::npos);  // the newline escaped: one line
  CHECK(tex.find("\nnext") == std::string::npos);
}

TEST_CASE("negative masses are refused by every kind that reads masses: constrained and regressor too",
          "[hardening]") {
  for (const char* kase : {"constrained/2r-circle.json", "regressor/2r-motion.json"}) {
    std::ifstream in(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/" + kase);
    nlohmann::json j = nlohmann::json::parse(in);
    j["robot"]["joints"][0]["m"] = -3;
    INFO(kase);
    CHECK(errorOf(j.dump()) == "robot.joints[0].m: expected a nonnegative finite mass, got -3");
  }
}

TEST_CASE("a result that is exactly zero at an inverse-kinematics q is solved (g1 = 0)", "[hardening]") {
  const nlohmann::json j = nlohmann::json::parse(R"j({"problem": "inertia", "values": {"g0": 9.81},
      "q": ["pi/2 - atan2(sin(acos(1/8)), 1 + cos(acos(1/8)))", "acos(1/8)"], "qdot": [0, 0], "dynamics": true,
      "robot": {"joints": [{"l": 1, "dc": 0.5, "m": 0}, {"l": 1, "dc": 1, "m": 2}], "gravity": [0, "-g0"]}})j");
  CHECK(testing::solveError(j, "inertia") == "(no error)");
}
