// The expression reader through the CLI of three kinds: the signs after '*', '/' and '^' that GiNaC's parser read
// wrongly give Python's numbers in tasks (an explicit J), inertia (M = m dc^2) and pdgain (alpha = m g0 |dc|).
#include <catch2/catch.hpp>

#include <cmath>

#include <nlohmann/json.hpp>

#include "robosolve/core/expr.hpp"
#include "support/run.hpp"

using nlohmann::json;
using robosolve::testing::runRobosolve;
using robosolve::testing::tempCase;

namespace {

// written -> Python's value at a = 2, b = 3, c = 5
const std::vector<std::pair<std::string, double>> kTable = {
    {"a*-b - c", -11},       {"a*-b + c", -1},       {"a/-b - c", 2.0 / -3 - 5},        {"b^-1*c", 5.0 / 3},
    {"a*-sin(b) - c", 2 * -std::sin(3.0) - 5},      {"a*+b - c", 1},    {"a*-1 - c", -7},  {"a**-b*c", 5.0 / 8},
    {"2^3^2 - 510", 2},      {"-a^2", -4},
};

json solve(const std::string& kind, const std::string& name, const std::string& text) {
  const auto r = runRobosolve(kind + " --json " + tempCase(name, text));
  INFO(r.err);
  REQUIRE(r.status == 0);
  return json::parse(r.out);
}

}  // namespace

TEST_CASE("the table of signs after operators gives Python's numbers through tasks, inertia and pdgain", "[reader][cli]") {
  const std::string values = R"("values": {"a": 2, "b": 3, "c": 5, "g0": 1})";
  for (const auto& [text, want] : kTable) {
    INFO(text);
    const json t = solve("tasks", "reader_tasks",
                         R"({"problem": "tasks", )" + values + R"(, "q": [0], "tasks": [{"name": "x", "J": [[")" +
                             text + R"("]], "v": 1}]})");
    CHECK(t["numeric"]["jacobians"]["x"][0][0].get<double>() == Approx(want).epsilon(1e-12));
    const std::string robot = R"("robot": {"joints": [{"type": "R", "l": 1, "m": 1, "dc": ")" + text + R"("}])";
    const json i = solve("inertia", "reader_inertia", R"({"problem": "inertia", )" + robot + "}, " + values + R"(, "q": [0]})");
    CHECK(i["numeric"]["M"][0][0].get<double>() == Approx(want * want).epsilon(1e-12));
    const json p = solve("pdgain", "reader_pdgain",
                         R"({"problem": "pdgain", )" + robot + R"(, "gravity": [0, "-g0"]}, )" + values + "}");
    CHECK(p["numeric"]["alpha"].get<double>() == Approx(std::fabs(want)).epsilon(1e-6));
  }
}

TEST_CASE("a formula copied from the JSON output reads back in a case; I and beta are parameter names", "[reader][cli]") {
  const json first = solve("inertia", "reader_copy",
                           R"({"problem": "inertia", "robot": {"joints": [{"type": "R", "l": "l1", "m": "m1", "dc": "dc1",
                              "I": "I"}, {"type": "R", "m": "m2", "dc": "beta*l1"}]}})");
  CHECK(first["symbols"] == json::parse(R"(["I", "beta", "dc1", "dq1", "dq2", "l1", "m1", "m2", "q2"])"));
  const std::string m11 = first["symbolic"]["M"][0][0].get<std::string>();
  CHECK(m11.find("**") != std::string::npos);  // the JSON writes powers as SymPy does
  // M11 given back as a model's inertia: the same M11
  const json second = solve("inertia", "reader_copy_back",
                            R"({"problem": "inertia", "model": {"M": [[")" + m11 + R"(", 0], [0, 1]]}})");
  const auto read = [](const json& j) { return robosolve::core::parseExpression(j.get<std::string>(), "x"); };
  CHECK((read(second["symbolic"]["M"][0][0]) - read(first["symbolic"]["M"][0][0])).expand().is_zero());
}
