#include <catch2/catch.hpp>

#include <nlohmann/json.hpp>

#include "support/run.hpp"

using robosolve::testing::runRobosolve;
using robosolve::testing::tempCase;

static const std::string kEx1 = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/june-2023/ex1-inertia.json";

TEST_CASE("robosolve --help, --version and subcommand help exit 0", "[cli]") {
  auto h = runRobosolve("--help");
  CHECK(h.status == 0);
  CHECK_THAT(h.out, Catch::Contains("inertia"));
  auto v = runRobosolve("--version");
  CHECK(v.status == 0);
  CHECK_THAT(v.out, Catch::StartsWith("robosolve "));
  CHECK(runRobosolve("inertia --help").status == 0);
}

TEST_CASE("a bad command line exits 2", "[cli]") {
  CHECK(runRobosolve("").status == 2);
  CHECK(runRobosolve("inertia").status == 2);
  CHECK(runRobosolve("inertia " + kEx1 + " --precision nine").status == 2);
  CHECK(runRobosolve("frobnicate " + kEx1).status == 2);
  CHECK(runRobosolve("inertia " + kEx1 + " --json --latex").status == 2);
}

TEST_CASE("a bad case exits 1 with one line naming the file and the JSON path", "[cli]") {
  std::string path = tempCase("badmass", R"({"problem": "inertia", "robot": {"joints": [{"m": 1}, {"m": 1}, {"m": true}]}})");
  auto r = runRobosolve("inertia " + path);
  CHECK(r.status == 1);
  CHECK(r.err == path + ": robot.joints[2].m: expected a number or expression, got true\n");
}

TEST_CASE("a case of another kind is refused by a subcommand but accepted by solve", "[cli]") {
  std::string path = tempCase("kind", R"({"problem": "inertia", "robot": {"joints": [{"m": 1, "l": 1}]}})");
  CHECK(runRobosolve("solve " + path).status == 0);
  CHECK(runRobosolve("tasks " + path).status == 1);
}

TEST_CASE("robosolve inertia --json prints one object with symbolic and numeric parts", "[cli]") {
  auto r = runRobosolve("inertia --dynamics --json " + kEx1);
  REQUIRE(r.status == 0);
  auto j = nlohmann::json::parse(r.out);
  CHECK(j["problem"] == "inertia");
  CHECK(j["symbolic"]["M"].size() == 4);
  CHECK(j["symbolic"]["M"][0].size() == 4);
  CHECK(j["symbolic"]["kinetic_energy"]["links"].size() == 4);
  CHECK(j["symbolic"]["c"].size() == 4);
  CHECK(j["symbolic"]["S"].size() == 4);
  CHECK(j["symbolic"]["M_dh"].size() == 4);
  CHECK(j["symbolic"]["T"][1][0] == "1");
  // SymPy syntax: ** for powers, no ^
  CHECK(j["symbolic"]["M"][0][0].get<std::string>().find("**2") != std::string::npos);
  CHECK(j["symbolic"]["M"][0][0].get<std::string>().find('^') == std::string::npos);
}

TEST_CASE("several cases give a JSON array and an error does not stop the others", "[cli]") {
  std::string bad = tempCase("bad2", R"({"problem": "inertia"})");
  auto r = runRobosolve("solve --json " + kEx1 + " " + bad);
  CHECK(r.status == 1);
  auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.is_array());
  CHECK(j.size() == 2);
  CHECK(j[1]["error"]["path"] == "robot");
  CHECK(j[1]["error"]["message"] == "missing field (or give a \"model\")");
}

TEST_CASE("LaTeX output uses the exam notation", "[cli]") {
  auto r = runRobosolve("inertia --latex " + kEx1);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("\\begin{pmatrix}"));
  CHECK_THAT(r.out, Catch::Contains("c_{2-1}"));
}

TEST_CASE("a missing file or a directory is a bad case, exit 1 with one line", "[cli]") {
  auto r = runRobosolve("inertia /nonexistent/case.json");
  CHECK(r.status == 1);
  CHECK(r.err == "/nonexistent/case.json: no such file\n");
  auto d = runRobosolve("inertia /tmp");
  CHECK(d.status == 1);
  CHECK(d.err == "/tmp: is a directory, not a case file\n");
}

TEST_CASE("the text output prints the exam's M(q) in exam notation", "[cli][seed]") {
  auto r = runRobosolve("inertia " + kEx1);
  REQUIRE(r.status == 0);
  CHECK_THAT(r.out, Catch::Contains("[1,1] = Ic1 + (m2 + m3 + m4)*l1^2 + m1*dc1^2"));
  CHECK_THAT(r.out, Catch::Contains("[2,1] = ((m3 + m4)*l2 + m2*dc2)*l1*c_{2-1}"));
  CHECK_THAT(r.out, Catch::Contains("[3,1] = (m3*dc3 + m4*l3)*l1*c_{3-1}"));
  CHECK_THAT(r.out, Catch::Contains("[4,3] = m4*dc4*l3*c_{4-3}"));
  CHECK_THAT(r.out, Catch::Contains("c_{2-1} = cos(q2 - q1)"));
}

TEST_CASE("help shows the defaults of the common options and the exit codes", "[cli]") {
  for (const char* kind : {"inertia", "trajectory", "solve"}) {
    auto h = runRobosolve(std::string(kind) + " --help");
    CHECK(h.status == 0);
    CHECK_THAT(h.out, Catch::Contains("=4"));     // --precision default
    CHECK_THAT(h.out, Catch::Contains("=exam"));  // --notation default
    CHECK_THAT(h.out, Catch::Contains("Exit status: 0 solved; 1 bad input"));
  }
  CHECK_THAT(runRobosolve("--help").out, Catch::Contains("2 bad command line"));
}

TEST_CASE("The precision option sets the numbers in sentences too: the K_P verdict's reason", "[cli]") {
  const std::string c = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/pdgain/rp-limits.json";
  CHECK_THAT(runRobosolve("solve " + c + " --precision 2").out, Catch::Contains("K_P > alpha I holds: kp_min = 60.82 < K_P,min = 150"));
  CHECK_THAT(runRobosolve("solve " + c + " --precision 1").out, Catch::Contains("K_P > alpha I holds: kp_min = 60.8 < K_P,min = 150"));
  CHECK_THAT(runRobosolve("solve " + c + " --json").out, Catch::Contains("kp_min = 60.822 < K_P,min = 150"));
}
