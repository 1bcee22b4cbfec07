// The registry: every kind is complete (a bundled case, a docs page, golden results, --help), and `solve`
// dispatches through it with paths relative to each case.
#include <catch2/catch.hpp>

#include <filesystem>
#include <fstream>
#include <set>

#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/problems/registry.hpp"
#include "support/run.hpp"
#include "support/solve_error.hpp"

namespace fs = std::filesystem;
using namespace robosolve;

namespace {

// kind -> the bundled case files (relative to cases/) that hold a case of that kind
std::map<std::string, std::vector<std::string>> casesByKind() {
  const fs::path root = fs::path(ROBOSOLVE_SOURCE_DIR) / "cases";
  std::map<std::string, std::vector<std::string>> out;
  for (const auto& e : fs::recursive_directory_iterator(root)) {
    if (e.path().extension() != ".json") continue;
    nlohmann::json j = nlohmann::json::parse(testing::slurp(e.path().string()));
    for (const auto& c : j.is_array() ? j : nlohmann::json::array({j}))
      if (c.is_object() && c.contains("problem") && c["problem"].is_string())
        out[c["problem"].get<std::string>()].push_back(fs::relative(e.path(), root).string());
  }
  return out;
}

}  // namespace

TEST_CASE("every registered kind has a bundled case, a docs page, golden results and --help text", "[registry]") {
  REQUIRE(!problems::kinds().empty());
  const auto byKind = casesByKind();
  const fs::path root(ROBOSOLVE_SOURCE_DIR);
  std::set<std::string> names;
  for (problems::Kind* k : problems::kinds()) {
    INFO("kind " << k->name());
    CHECK(names.insert(k->name()).second);  // unique names
    CHECK(!k->help().empty());
    CHECK(fs::exists(root / k->docs()));
    REQUIRE(byKind.count(k->name()));
    for (const auto& rel : byKind.at(k->name())) CHECK(fs::exists(root / "tests" / "golden" / rel));
    auto h = testing::runRobosolve(k->name() + " --help");
    CHECK(h.status == 0);
    CHECK_THAT(h.out, Catch::Contains(k->help()));
    for (const auto& f : k->flags()) CHECK_THAT(h.out, Catch::Contains(f.name));
    auto top = testing::runRobosolve("--help");
    CHECK_THAT(top.out, Catch::Contains(k->name()));
  }
}

TEST_CASE("every bundled case names a registered kind", "[registry]") {
  for (const auto& [kind, files] : casesByKind()) {
    INFO(kind << " in " << files.front());
    CHECK(problems::findKind(kind) != nullptr);
  }
}

TEST_CASE("solveCase sees each case of a file from its own root and puts the index back into error paths",
          "[registry]") {
  nlohmann::json file = nlohmann::json::parse(R"([{"problem": "inertia", "robot": {"joints": [{"l": 1, "m": 1}]}},
    {"problem": "inertia", "robot": {"joints": [{"l": 1}]}}, {"problem": "pdgain"}])");
  io::CaseFile f{"arr.json", file};
  auto cases = io::casesOf(f);
  CHECK_NOTHROW(problems::solveCase(cases[0], "", {}));
  try {
    problems::solveCase(cases[1], "", {});
    FAIL("no error");
  } catch (const Error& e) {
    CHECK(e.where() == "[1].robot.joints[0].m");
    CHECK(std::string(e.what()) == "[1].robot.joints[0].m: missing mass (the problem needs every link's mass)");
    CHECK(e.exitCode() == ExitCode::BadInput);
  }
  try {
    problems::solveCase(cases[2], "inertia", {});
    FAIL("no error");
  } catch (const InputError& e) {
    CHECK(e.where() == "[2].problem");
  }
}

TEST_CASE("a plot that a case in an array cannot give is said with the case's index, and the case is solved", "[registry][cli]") {
  std::string path = testing::tempCase("arr_plot", R"([{"problem": "inertia", "q": [0], "robot": {"joints": [{"l": 1, "m": 1}]}},
    {"problem": "inertia", "q": [0], "robot": {"joints": [{"l": "l1", "m": 1}]}}])");
  auto r = testing::runRobosolve("inertia --plot /tmp/robosolve_arr_plot_{}.svg " + path);
  CHECK(r.status == 0);
  CHECK(r.err == path + ": [1].robot: --plot: every length, offset and mass needs a value to draw the robot (missing: l1) (solved without the file)\n");
  CHECK(r.out.find("M(q) =") != std::string::npos);
}

TEST_CASE("errors carry their exit codes: bad input 1, unsolvable 1, command line 2", "[registry]") {
  CHECK(InputError("a", "b").exitCode() == ExitCode::BadInput);
  CHECK(UnsolvableError("b").exitCode() == ExitCode::Unsolvable);
  CHECK(CommandLineError("b").exitCode() == ExitCode::BadCommandLine);
  Error e = InputError("robot", "bad");
  e.within("[3]");
  CHECK(std::string(e.what()) == "[3].robot: bad");
  Error whole = UnsolvableError("no answer");
  whole.within("[0]");
  CHECK(std::string(whole.what()) == "[0]: no answer");
}

TEST_CASE("a symbolic blow-up stops at the registry's term budget in every kind that builds a model, naming the field",
          "[registry][limits]") {
  for (const char* file : {"inertia/2r-vertical-numeric.json", "regressor/2r-gravity-dh.json", "trajectory/cubic-2r-gravity.json",
                           "constrained/2r-circle.json", "pdgain/2r-symbolic.json"}) {
    INFO(file);
    std::ifstream in(fs::path(ROBOSOLVE_SOURCE_DIR) / "cases" / file);
    nlohmann::json j = nlohmann::json::parse(in);
    if (j.is_array()) j = j[0];
    j["robot"]["joints"][1]["dc"] = "(a+b+c+d)^60";  // 39,711 terms: readable, its square in M is not
    try {
      robosolve::problems::solveCase(robosolve::io::Node(j, ""), "", {});
      FAIL("solved");
    } catch (const robosolve::InputError& e) {
      CHECK(e.where() == "robot.joints[1].dc");
      CHECK(e.message().rfind("the symbolic model would exceed 200000 terms", 0) == 0);
    }
  }
}

TEST_CASE("A numeric result beyond double precision names the case's largest number", "[registry][limits]") {
  const nlohmann::json j = nlohmann::json::parse(R"J({"problem": "inertia", "q": [0.1, 0.2], "qdot": [1, 0],
    "model": {"M": [["1e300*m1^2", "0"], ["0", "1"]]}, "values": {"m1": 1e10}})J");
  CHECK(testing::solveError<Error>(j) == "model.M[0][0]: a numeric result cannot be given: it is too large for floating point "
                                  "(about 1e320): the case's largest number, 1e+300, is here");
}
