// robosolve check: validation without solving, "expect" compared with the answer, the bundled examples.
#include <functional>
#include <catch2/catch.hpp>

#include <algorithm>

#include <nlohmann/json.hpp>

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
  // the same results: the same keys, and the same strings once each is put in one canonical order (the
  // term order of GiNaC's strings may differ between processes of a dynamically linked build)
  auto canonical = [](const json& j) {
    std::vector<std::string> out;
    std::function<void(const std::string&, const json&)> walk = [&](const std::string& at, const json& v) {
      if (v.is_object() || v.is_array()) {
        for (auto it = v.begin(); it != v.end(); ++it) walk(at + "/" + (v.is_object() ? it.key() : ""), *it);
      } else {
        std::string s = v.dump();
        std::sort(s.begin(), s.end());
        out.push_back(at + "=" + s);
      }
    };
    walk("", j);
    std::sort(out.begin(), out.end());
    return out;
  };
  CHECK(canonical(json::parse(with.out)["symbolic"]) == canonical(json::parse(without.out)["symbolic"]));
  CHECK(canonical(json::parse(kind.out)["symbolic"]) == canonical(json::parse(without.out)["symbolic"]));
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
  CHECK(lines(r.err) == 2);  // every failing case of the file
  CHECK_THAT(r.err, Catch::Contains(arr + ": [0].robot.joints[0].m: missing mass"));
  CHECK_THAT(r.err, Catch::Contains(arr + ": [2].robot.joints[0]"));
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
