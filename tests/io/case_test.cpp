#include <catch2/catch.hpp>

#include <fstream>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/solve_error.hpp"

using namespace robosolve;

namespace {

std::string errorOf(const std::string& json) { return testing::solveError(nlohmann::json::parse(json)); }

const char* kTwoLinks = R"("joints": [{"l": 1, "m": 1, "dc": 0.5}, {"l": 1, "m": 1, "dc": 0.5}])";

}  // namespace

TEST_CASE("a wrong type names the JSON path and what was found", "[case]") {
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"m": 1}, {"m": 1}, {"m": true}]}})") ==
        "robot.joints[2].m: expected a number or expression, got true");
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": {"m": 1}}})") ==
        "robot.joints: expected an array, got an object");
}

TEST_CASE("an unknown field is an error, not ignored", "[case]") {
  CHECK_THAT(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"m": 1, "mass": 2}]}})"),
             Catch::StartsWith("robot.joints[0].mass: unknown field (expected one of: type, l, offset, m, dc, dcy, I"));
  CHECK_THAT(errorOf(std::string(R"({"problem": "inertia", "coordinate": "dh", "robot": {)") + kTwoLinks + "}}"),
             Catch::StartsWith("coordinate: unknown field, did you mean \"coordinates\"? (expected one of: "));
  CHECK_THAT(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"m": 1, "ofset": 2}]}})"),
             Catch::StartsWith("robot.joints[0].ofset: unknown field, did you mean \"offset\"? (expected one of: "));
}

TEST_CASE("a vector of the wrong length names its field", "[case]") {
  CHECK(errorOf(std::string(R"({"problem": "inertia", "q": [0, 1, 2], "robot": {)") + kTwoLinks + "}}") ==
        "q: expected 2 entries (one per joint), got 3");
  // q and qdot disagree: the one that does not match the robot is named (a short q, not qdot)
  CHECK(errorOf(std::string(R"({"problem": "inertia", "q": [0], "qdot": [0, 1], "robot": {)") + kTwoLinks + "}}") ==
        "q: expected 2 entries (one per joint), got 1");
  CHECK(errorOf(std::string(R"({"problem": "inertia", "q": [0, 1], "qdot": [0], "robot": {)") + kTwoLinks + "}}") ==
        "qdot: expected 2 entries like q, got 1");
  CHECK(errorOf(R"({"problem": "inertia", "q": [0, 1], "robot": {"joints": [{"l": 1, "m": 1}]}})") ==
        "q: expected 1 entry (one per joint), got 2");
  CHECK(errorOf(R"({"problem": "inertia", "model": {"M": [["1"]]}, "q": [0, 0], "qdot": [0]})") ==
        "q: expected 1 entry (one per joint), got 2");  // a given model's joints: the rows of M
  CHECK(errorOf(std::string(R"({"problem": "inertia", "robot": {"gravity": [0, 1, 2], )") + kTwoLinks + "}}") ==
        "robot.gravity: expected 2 entries [gx, gy], got 3");
}

TEST_CASE("an unparsable expression names its field", "[case]") {
  CHECK_THAT(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"m": "2*(m1"}]}})"),
             Catch::StartsWith("robot.joints[0].m: cannot parse expression '2*(m1'"));
}

TEST_CASE("an unknown problem kind lists the known ones", "[case]") {
  CHECK_THAT(errorOf(R"({"problem": "motion"})"),
             Catch::StartsWith("problem: unknown problem kind \"motion\" (expected one of: inertia"));
  CHECK_THAT(errorOf(R"({"problem": "constraind"})"),
             Catch::StartsWith("problem: unknown problem kind \"constraind\", did you mean \"constrained\"? (expected"));
}

TEST_CASE("a missing mass is an error where the problem needs it", "[case]") {
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"l": 1}]}})") ==
        "robot.joints[0].m: missing mass (the problem needs every link's mass)");
}

TEST_CASE("bad joint types and coordinates are named", "[case]") {
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"type": "S", "m": 1}]}})") ==
        "robot.joints[0].type: expected \"R\" or \"P\", got \"S\"");
  CHECK(errorOf(R"({"problem": "inertia", "coordinates": "relative", "robot": {"joints": [{"m": 1}]}})") ==
        "coordinates: expected \"dh\" or \"absolute\", got \"relative\"");
}

TEST_CASE("cases in an array file carry their index in the path", "[case]") {
  io::CaseFile f{"x.json", nlohmann::json::parse(R"([{"problem": "inertia"}, {"problem": 3}])")};
  auto cases = io::casesOf(f);
  REQUIRE(cases.size() == 2);
  try {
    problems::solveCase(cases[1], "", {});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(std::string(e.what()) == "[1].problem: expected a string, got 3");
  }
}

TEST_CASE("a missing file and invalid JSON are one-line errors", "[case]") {
  CHECK_THROWS_WITH(io::loadCaseFile("/nonexistent/case.json"), "no such file");
  CHECK_THROWS_WITH(io::loadCaseFile("/tmp"), "is a directory, not a case file");
  std::string path = "/tmp/robosolve_bad_json.json";
  std::ofstream(path) << "{\"problem\": ";
  try {
    io::loadCaseFile(path);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::StartsWith("not valid JSON: parse error"));
    CHECK(std::string(e.what()).find('\n') == std::string::npos);
  }
}

TEST_CASE("a number too large for a double is a one-line error, not a crash", "[case]") {
  std::string path = "/tmp/robosolve_huge_number.json";
  std::ofstream(path) << R"({"problem": "inertia", "robot": {"joints": [{"m": 1e400}]}})";
  try {
    io::loadCaseFile(path);
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK_THAT(e.what(), Catch::StartsWith("not valid JSON: number overflow"));
  }
}

TEST_CASE("joint variables cannot be robot parameters or values", "[case]") {
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"l": "q2", "m": 1}, {"m": 1}]}})") ==
        "robot.joints[0].l: q2 is a joint variable, not a parameter");
  CHECK(errorOf(R"({"problem": "inertia", "values": {"q1": 0}, "robot": {"joints": [{"m": 1}]}})") ==
        "values.q1: q1 is a joint variable: give it in \"q\" (or \"qdot\", \"qd\")");
}

TEST_CASE("messages stay on one line whatever the keys and strings hold", "[case]") {
  std::string e = errorOf("{\"problem\": \"inertia\", \"fo\\no\": 1, \"robot\": {\"joints\": [{\"m\": 1}]}}");
  CHECK(e.find('\n') == std::string::npos);
  CHECK_THAT(e, Catch::StartsWith("fo\\no: unknown field"));
  std::string p = errorOf("{\"problem\": \"inertia\", \"robot\": {\"joints\": [{\"m\": \"a\\nb\"}]}}");
  // the message line, then the expression (escaped too) with a caret under the bad character
  CHECK(p == "robot.joints[0].m: cannot parse expression 'a\\nb': expected an operator, got 'b' (a product is written with '*': 2*a) at column 3\n  a\\nb\n     ^");
}

TEST_CASE("joint positions too large for double precision trigonometry are refused", "[case]") {
  CHECK(errorOf(R"({"problem": "inertia", "q": [1e308], "robot": {"joints": [{"m": 1, "l": 1}]}})") ==
        "q[0]: too large for a joint position (|q| <= 1e6)");
}

TEST_CASE("a key given twice in one object is an error naming its path", "[case]") {
  auto errorIn = [](const std::string& name, const std::string& text) {
    std::string path = "/tmp/robosolve_dup_" + name + ".json";
    std::ofstream(path) << text;
    try {
      io::loadCaseFile(path);
    } catch (const InputError& e) {
      return std::string(e.what());
    }
    return std::string("no error");
  };
  CHECK(errorIn("top", R"({"problem": "inertia", "problem": "tasks"})") ==
        "problem: duplicate key (a field may be given once)");
  CHECK(errorIn("deep", R"([{"problem": "inertia"}, {"problem": "inertia", "robot": {"joints": [{"m": 1}, {"m": 1, "l": 1, "m": 2}]}}])") ==
        "[1].robot.joints[1].m: duplicate key (a field may be given once)");
  CHECK(errorIn("ok", R"([{"a": {"m": 1}}, {"a": {"m": 1}}])") == "no error");  // the same key in different objects
}

TEST_CASE("negative masses and inertias are refused by inertia as by pdgain, also through values", "[case]") {
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"l": 1, "m": -3}]}})") ==
        "robot.joints[0].m: expected a nonnegative finite mass, got -3");
  CHECK(errorOf(R"({"problem": "inertia", "values": {"J": "-1/2"}, "robot": {"joints": [{"l": 1, "m": 1, "I": "J"}]}})") ==
        "robot.joints[0].I: expected a nonnegative finite inertia, got -0.5");
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"l": 1, "m": 1}], "payload": {"m": -1}}})") ==
        "robot.payload.m: expected a nonnegative finite mass, got -1");
  CHECK(errorOf(R"({"problem": "inertia", "robot": {"joints": [{"l": 1, "m": "m1"}]}})") == "(no error)");
}

TEST_CASE("a per-joint field has one message for a wrong count, in every kind", "[case]") {
  const std::string robot = std::string(R"("robot": {)") + kTwoLinks + "}";
  const std::string robotWithGravity = std::string(R"("robot": {"gravity": [0, -9.81], )") + kTwoLinks + "}";
  const std::vector<std::pair<std::string, std::string>> cases = {
      {R"({"problem": "inertia", "q": [0, 1, 2], )" + robot + "}", "q: expected 2 entries (one per joint), got 3"},
      {R"({"problem": "regressor", "qddot": [1], )" + robot + "}", "qddot: expected 2 entries (one per joint), got 1"},
      {R"({"problem": "pdgain", "qd": [0, 1, 2], )" + robotWithGravity + "}", "qd: expected 2 entries (one per joint), got 3"},
      {R"({"problem": "pdgain", "qd": {"a": 1}, )" + robotWithGravity + "}",
       "qd: expected an array of 2 entries (one per joint), got an object"},
      {R"({"problem": "trajectory", "trajectory": {"T": 1, "joints": [0, 1, 2]}, )" + robot + "}",
       "trajectory.joints: expected 2 entries (one per joint), got 3"},
      {R"({"problem": "trajectory", "trajectory": {"T": 1, "joints": "t"}, )" + robot + "}",
       "trajectory.joints: expected an array of 2 entries (one per joint), got \"t\""},
  };
  for (const auto& [json, message] : cases) {
    INFO(json);
    CHECK(errorOf(json) == message);
  }
}

TEST_CASE("jointEntries repeats one scalar for all joints and keeps nulls only where allowed", "[case]") {
  const nlohmann::json one = 2, list = nlohmann::json::parse("[1, null, 3]"), null = nullptr;
  const auto all = io::jointEntries(io::Node(one, "b"), 3, {.oneForAll = true});
  REQUIRE(all.size() == 3);
  CHECK(all[2]->number() == 2);
  const auto some = io::jointEntries(io::Node(list, "b"), 3, {.nulls = true});
  CHECK((some[0] && !some[1] && some[2]));
  CHECK(some[2]->path() == "b[2]");
  const auto none = io::jointEntries(io::Node(null, "b"), 2, {.nulls = true});
  CHECK((none.size() == 2 && !none[0] && !none[1]));
  CHECK_THROWS_WITH(io::jointEntries(io::Node(one, "b"), 3), "b: expected an array of 3 entries (one per joint), got 2");
  CHECK_THROWS_WITH(io::jointEntries(io::Node(list, "b"), 2, {.oneForAll = true}),
                    "b: expected 2 entries (one per joint) or one for all, got 3");
}
