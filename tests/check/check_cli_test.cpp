// robosolve check: validation without solving, "expect" compared with the answer, the bundled examples.
#include <functional>
#include <catch2/catch.hpp>

#include <algorithm>

#include <nlohmann/json.hpp>

#include "robosolve/check/check.hpp"
#include "robosolve/check/same_function.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/run.hpp"

using namespace robosolve;
using nlohmann::json;

namespace {
const std::string kRoot = ROBOSOLVE_SOURCE_DIR;

size_t lines(const std::string& s) { return static_cast<size_t>(std::count(s.begin(), s.end(), '\n')); }
}  // namespace

TEST_CASE("the bundled student answer to Exercise 1 exits 1 with exactly its one wrong entry", "[check]") {
  auto r = testing::runRobosolve("check cases/check/student-ex1-inertia.json", kRoot);
  CHECK(r.status == 1);
  CHECK(lines(r.err) == 1);
  // robosolve's value is printed as its --json output writes it (GiNaC's term order)
  CHECK_THAT(r.err, Catch::StartsWith("cases/check/student-ex1-inertia.json: expect.M[0][0]: expected by the case "
                                      "'Ic1 + m1*dc1^2 + (m2 + m3)*l1^2', robosolve gives '"));
  CHECK_THAT(r.err, Catch::EndsWith("' (symbolic.M[0][0])\n"));
  CHECK_THAT(r.err, Catch::Contains("m4"));
  CHECK_THAT(r.out, Catch::StartsWith("cases/check/student-ex1-inertia.json: 1 of 16 expected entries differs; not given: "));
  CHECK_THAT(r.out, Catch::Contains("symbolic.M_dh"));

  auto j = testing::runRobosolve("check --json cases/check/student-ex1-inertia.json", kRoot);
  CHECK(j.status == 1);
  json o = json::parse(j.out);
  CHECK(o["ok"] == false);
  CHECK(o["compared"] == true);
  CHECK(o["matches"].size() == 15);
  REQUIRE(o["mismatches"].size() == 1);
  CHECK(o["mismatches"][0]["path"] == "expect.M[0][0]");
  CHECK(o["mismatches"][0]["output"] == "symbolic.M[0][0]");
  CHECK(o["mismatches"][0]["expected"] == "Ic1 + m1*dc1^2 + (m2 + m3)*l1^2");
  CHECK(o["errors"].empty());
}

TEST_CASE("the bundled student answer to Exercise 3 matches and exits 0", "[check]") {
  auto r = testing::runRobosolve("check cases/check/student-ex3-pdgain.json", kRoot);
  CHECK(r.status == 0);
  CHECK(r.err.empty());
  CHECK_THAT(r.out, Catch::StartsWith("cases/check/student-ex3-pdgain.json: all 5 expected entries match"));
}

TEST_CASE("solve and the kind subcommands ignore expect and give the case's answer", "[check]") {
  auto with = testing::runRobosolve("solve --json cases/check/student-ex1-inertia.json", kRoot);
  auto kind = testing::runRobosolve("inertia --json cases/check/student-ex1-inertia.json", kRoot);
  auto without = testing::runRobosolve("inertia --json cases/june-2023/ex1-inertia.json", kRoot);
  REQUIRE(with.status == 0);
  REQUIRE(kind.status == 0);
  // the same results: the same keys and shapes, every string the same function (the term order and grouping
  // of GiNaC's strings may differ between processes of a dynamically linked build)
  std::function<void(const json&, const json&, const std::string&)> same = [&](const json& a, const json& b,
                                                                               const std::string& at) {
    INFO("at " << at);
    REQUIRE(a.type() == b.type());
    if (a.is_object()) {
      REQUIRE(a.size() == b.size());
      for (auto it = a.begin(); it != a.end(); ++it) {
        REQUIRE(b.contains(it.key()));
        same(*it, b.at(it.key()), at + "/" + it.key());
      }
    } else if (a.is_array()) {
      REQUIRE(a.size() == b.size());
      for (size_t i = 0; i < a.size(); ++i) same(a[i], b[i], at + "/" + std::to_string(i));
    } else if (a.is_string()) {
      CHECK(check::sameFunction(check::parseAnswer(a.get<std::string>(), at), check::parseAnswer(b.get<std::string>(), at),
                                1e-12) == check::Sameness::Exact);
    } else {
      CHECK(a == b);
    }
  };
  same(json::parse(with.out)["symbolic"], json::parse(without.out)["symbolic"], "symbolic");
  same(json::parse(kind.out)["symbolic"], json::parse(without.out)["symbolic"], "symbolic");
  std::string bad = testing::tempCase("expect_not_object", R"({"problem": "inertia", "robot": {"joints": [{"l": 1, "m": 1}]},
    "expect": [1]})");
  auto r = testing::runRobosolve("solve " + bad);
  CHECK(r.status == 1);
  CHECK(r.err == bad + ": expect: expected an object, got an array\n");
}

TEST_CASE("check without expect only validates: a bad case exits 1 with its path, a good one 0", "[check]") {
  auto good = testing::runRobosolve("check cases/june-2023/ex1-inertia.json cases/june-2023/ex3-pdgain.json", kRoot);
  CHECK(good.status == 0);
  CHECK(good.err.empty());
  CHECK(good.out == "cases/june-2023/ex1-inertia.json: valid (inertia case; no \"expect\" to compare)\n"
                    "cases/june-2023/ex3-pdgain.json: valid (pdgain case; no \"expect\" to compare)\n");
  std::string arr = testing::tempCase("check_arr", R"([{"problem": "inertia", "robot": {"joints": [{"l": 1}]}},
    {"problem": "inertia", "robot": {"joints": [{"l": 1, "m": 1}]}},
    {"problem": "pdgain", "robot": {"joints": [{"l": 1, "m": 1, "colour": 2}]}}])");
  auto r = testing::runRobosolve("check " + arr);
  CHECK(r.status == 1);
  CHECK(lines(r.err) == 3);  // every failing case of the file, every problem of each
  CHECK_THAT(r.err, Catch::Contains(arr + ": [0].robot.joints[0].m: missing mass"));
  CHECK_THAT(r.err, Catch::Contains(arr + ": [2].robot.joints[0]"));
  CHECK_THAT(r.err, Catch::Contains(arr + ": [2].robot.gravity"));  // found once colour is set aside
  CHECK_THAT(r.out, Catch::Contains(arr + "[1]: valid"));
  auto j = testing::runRobosolve("check --json " + arr);
  json o = json::parse(j.out);
  REQUIRE(o.size() == 3);
  CHECK(o[0]["valid"] == false);
  CHECK(o[0]["error"]["path"] == "[0].robot.joints[0].m");
  CHECK(o[1]["ok"] == true);
}

TEST_CASE("check reports expect keys the output lacks with the case's path in its file", "[check]") {
  std::string arr = testing::tempCase("check_unknown", R"([{"problem": "inertia", "robot": {"joints": [{"l": 1, "m": 1}]},
    "expect": {"M": [[0]], "Mass": 1}}])");
  auto r = testing::runRobosolve("check " + arr);
  CHECK(r.status == 1);
  CHECK_THAT(r.err, Catch::Contains(arr + ": [0].expect.Mass: robosolve's output has no result 'Mass'"));
  CHECK(lines(r.err) == 1);  // M = m dc^2 + I = 0 (dc and I default to 0) matches
}

TEST_CASE("validateCase runs the reader only and keeps the case's index in error paths", "[check]") {
  json file = json::parse(R"([{"problem": "inertia", "robot": {"joints": [{"l": 1, "m": 1}]}, "expect": {"M": 1}},
    {"problem": "inertia", "robot": {"joints": [{"l": 1}]}}])");
  io::CaseFile f{"arr.json", file};
  auto cases = io::casesOf(f);
  CHECK_NOTHROW(problems::validateCase(cases[0], ""));
  try {
    problems::validateCase(cases[1], "");
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == "[1].robot.joints[0].m");
  }
}

TEST_CASE("check lists every independent problem of a case, not only the reader's first", "[check]") {
  std::string f = testing::tempCase("check_many", R"({"problem": "inertia", "colour": "red",
    "robot": {"joints": [{"l": 1, "m": 1, "mass": 2}, {"l": "2*", "m": 1}]}, "values": {"a": 1, "b": "1/0"}})");
  auto r = testing::runRobosolve("check " + f);
  CHECK(r.status == 1);
  CHECK(lines(r.err) == 4);
  CHECK_THAT(r.err, Catch::Contains(f + ": colour: "));
  CHECK_THAT(r.err, Catch::Contains(f + ": robot.joints[0].mass: "));
  CHECK_THAT(r.err, Catch::Contains(f + ": robot.joints[1].l: "));
  CHECK_THAT(r.err, Catch::Contains(f + ": values.b: "));
  CHECK_THAT(r.out, Catch::Contains("invalid (4 problems)"));
  json o = json::parse(testing::runRobosolve("check --json " + f).out);
  CHECK(o["input_errors"].size() == 4);
  CHECK(o["error"] == o["input_errors"][0]);
  // A required field that is missing is listed once; the listing stops there (erasing cannot fix it).
  std::string g = testing::tempCase("check_required", R"({"problem": "inertia", "robot": {"joints": [{"l": 1}]}})");
  CHECK(lines(testing::runRobosolve("check " + g).err) == 1);
}

TEST_CASE("laterInputErrors places paths under the case's root and leaves the first problem out", "[check]") {
  json c = json::parse(R"({"problem": "inertia", "robot": {"joints": [{"l": 1, "m": 1, "x": 0, "y": 0}]}})");
  auto all = check::laterInputErrors(c, "[3]", check::Problem{});
  REQUIRE(all.size() == 2);  // x and y
  CHECK(all[0].path == "[3].robot.joints[0].x");
  CHECK(all[1].path == "[3].robot.joints[0].y");
  auto later = check::laterInputErrors(c, "[3]", all[0]);
  REQUIRE(later.size() == 1);
  CHECK(later[0].path == all[1].path);
}
