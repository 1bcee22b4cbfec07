// The batch contract through the built executable (docs/batch.md): directories, standard input,
// --jsonl streaming and order with --jobs, error lines, exit status, summary, progress bar, per-case files.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <sys/wait.h>
#include <unistd.h>

#include <nlohmann/json.hpp>

#include "support/run.hpp"

namespace fs = std::filesystem;
using robosolve::testing::runRobosolve;
using robosolve::testing::slurp;

namespace {

const std::string kCases = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases";
const std::string kNumeric = kCases + "/inertia/2r-vertical-numeric.json";
const std::string kEx1 = kCases + "/june-2023/ex1-inertia.json";

std::string freshDir(const std::string& name) {
  fs::path d = fs::temp_directory_path() / ("robosolve_cli_batch_" + std::to_string(::getpid()) + "_" + name);
  fs::remove_all(d);
  fs::create_directories(d);
  return d.string();
}

std::vector<nlohmann::json> jsonLines(const std::string& out) {
  std::vector<nlohmann::json> lines;
  std::istringstream in(out);
  for (std::string l; std::getline(in, l);) lines.push_back(nlohmann::json::parse(l));
  return lines;
}

// An array file of n cases: the numeric 2R, the symbolic exam 4R and a bad case, in turn.
std::string mixedArray(const std::string& dir, int n) {
  nlohmann::json numeric = nlohmann::json::parse(slurp(kNumeric)), ex1 = nlohmann::json::parse(slurp(kEx1));
  nlohmann::json bad = {{"problem", "inertia"}, {"robot", {{"joints", {{{"m", true}}}}}}};
  nlohmann::json all = nlohmann::json::array();
  for (int i = 0; i < n; ++i) all.push_back(i % 3 == 0 ? numeric : i % 3 == 1 ? ex1 : bad);
  std::string path = dir + "/mixed.json";
  std::ofstream(path) << all.dump();
  return path;
}

const char* const kSummary = "[0-9]+ solved, [0-9]+ failed, [0-9]+\\.[0-9] s\n";

}  // namespace

TEST_CASE("solve DIR solves every *.json under it, recursively, in sorted path order", "[batch]") {
  const std::string d = freshDir("dir");
  fs::create_directories(d + "/b/c");
  fs::copy_file(kNumeric, d + "/b/c/z.json");
  fs::copy_file(kNumeric, d + "/b.json");
  fs::copy_file(kNumeric, d + "/a.json");
  fs::copy_file(kNumeric, d + "/b/a.json");
  std::ofstream(d + "/readme.txt") << "not a case";
  auto r = runRobosolve("solve --jsonl " + d);
  REQUIRE(r.status == 0);
  std::vector<std::string> sources;
  for (const auto& j : jsonLines(r.out)) sources.push_back(j["source"]);
  CHECK(sources == std::vector<std::string>{d + "/a.json", d + "/b.json", d + "/b/a.json", d + "/b/c/z.json"});
}

TEST_CASE("the argument - reads a case from standard input in a kind subcommand and in solve, as <stdin>", "[batch]") {
  auto k = runRobosolve("inertia --json - < " + kNumeric);
  REQUIRE(k.status == 0);
  CHECK(nlohmann::json::parse(k.out)["source"] == "<stdin>");
  auto s = runRobosolve("solve --jsonl " + kNumeric + " - < " + kEx1);
  REQUIRE(s.status == 0);
  auto lines = jsonLines(s.out);
  REQUIRE(lines.size() == 2);
  CHECK(lines[1]["source"] == "<stdin>");
  CHECK(lines[1]["symbolic"]["M"].size() == 4);
  auto bad = runRobosolve("inertia - < /dev/null");
  CHECK(bad.status == 1);
  CHECK_THAT(bad.err, Catch::StartsWith("<stdin>: not valid JSON"));
}

TEST_CASE("option --jsonl prints one parsable line per case in input order, the same with --jobs 2", "[batch]") {
  const std::string arr = mixedArray(freshDir("order"), 30);
  auto one = runRobosolve("solve --jsonl " + arr);
  auto two = runRobosolve("solve --jsonl --jobs 2 " + arr);
  CHECK(one.status == 1);
  CHECK(two.status == 1);
  auto lines = jsonLines(two.out);
  REQUIRE(lines.size() == 30);
  for (size_t i = 0; i < lines.size(); ++i) {
    CHECK(lines[i]["source"] == arr + "[" + std::to_string(i) + "]");
    CHECK(lines[i].contains("error") == (i % 3 == 2));
  }
  // The same cases with the same keys and errors (symbolic strings may differ in GiNaC's term order,
  // which depends on the symbols a process created before: docs/batch.md).
  auto ones = jsonLines(one.out);
  REQUIRE(ones.size() == lines.size());
  for (size_t i = 0; i < lines.size(); ++i) {
    CHECK(lines[i]["source"] == ones[i]["source"]);
    CHECK(lines[i].value("error", nlohmann::json()) == ones[i].value("error", nlohmann::json()));
    CHECK(lines[i].value("numeric", nlohmann::json()).size() == ones[i].value("numeric", nlohmann::json()).size());
  }
  CHECK(two.err.substr(0, two.err.rfind('\n', two.err.size() - 2)) == one.err.substr(0, one.err.rfind('\n', one.err.size() - 2)));
}

TEST_CASE("option --jobs 2 keeps the --json array in input order and the error lines of --jobs 1", "[batch]") {
  const std::string arr = mixedArray(freshDir("same"), 7);
  auto one = runRobosolve("solve --json " + arr), two = runRobosolve("solve --json --jobs 2 " + arr);
  CHECK(one.err == two.err);
  auto a = nlohmann::json::parse(one.out), b = nlohmann::json::parse(two.out);
  REQUIRE(b.size() == 7);
  for (size_t i = 0; i < 7; ++i) CHECK(b[i]["source"] == a[i]["source"]);
  CHECK(runRobosolve("solve --jobs 3 " + arr).err == runRobosolve("solve " + arr).err);
}

TEST_CASE("a failed case is an error line {source, error: {path, message}}, exit 1, and a stderr line", "[batch]") {
  const std::string arr = mixedArray(freshDir("error"), 3);
  auto r = runRobosolve("solve --jsonl " + arr);
  CHECK(r.status == 1);
  auto lines = jsonLines(r.out);
  REQUIRE(lines.size() == 3);
  CHECK(lines[2] == nlohmann::json::parse(R"({"source": ")" + arr + R"([2]", "error": {"path": "[2].robot.joints[0].m",
      "message": "expected a number or expression, got true"}})"));
  CHECK_THAT(r.err, Catch::StartsWith(arr + ": [2].robot.joints[0].m: expected a number or expression, got true\n"));
  CHECK(runRobosolve("solve --jsonl " + kNumeric).status == 0);
}

TEST_CASE("option --jsonl ends with a summary on stderr; no progress bar when stderr is not a terminal", "[batch]") {
  const std::string arr = mixedArray(freshDir("summary"), 60);
  auto r = runRobosolve("solve --jsonl --jobs 2 " + arr);
  CHECK(r.err.find('\r') == std::string::npos);
  CHECK(r.err.find("cases [") == std::string::npos);
  const std::string last = r.err.substr(r.err.rfind('\n', r.err.size() - 2) + 1);
  CHECK_THAT(last, Catch::Matches(kSummary));
  CHECK_THAT(last, Catch::StartsWith("40 solved, 20 failed, "));
}

TEST_CASE("a long batch on a terminal shows a progress bar on stderr", "[batch]") {
  const std::string d = freshDir("tty");
  const std::string arr = mixedArray(d, 60);
  // script(1) gives the command a terminal; stdout goes to a file.
  const std::string cmd = "script -qec '" + std::string(ROBOSOLVE_BINARY) + " solve --jsonl " + arr + " > " + d +
                          "/out.jsonl' " + d + "/typescript > /dev/null";
  std::system(cmd.c_str());  // exit status 1: a third of the cases fail
  const std::string tty = slurp(d + "/typescript");
  CHECK_THAT(tty, Catch::Contains("/60 cases ["));
  CHECK(jsonLines(slurp(d + "/out.jsonl")).size() == 60);
}

TEST_CASE("option --plot DIR/ writes one file per case named after it; {} is the case name", "[batch]") {
  const std::string d = freshDir("plots");
  nlohmann::json numeric = nlohmann::json::parse(slurp(kNumeric));
  std::ofstream(d + "/pair.json") << nlohmann::json::array({numeric, numeric}).dump();
  fs::create_directories(d + "/out");
  auto r = runRobosolve("solve --jsonl --jobs 2 --plot " + d + "/out/ " + d + "/pair.json " + kNumeric);
  REQUIRE(r.status == 0);
  for (const char* f : {"pair-0.svg", "pair-1.svg", "2r-vertical-numeric.svg"}) {
    INFO(f);
    CHECK_THAT(slurp(d + "/out/" + f), Catch::Contains("<svg"));
  }
  auto lines = jsonLines(r.out);
  const auto& notes = lines[1]["notes"];
  CHECK(std::find(notes.begin(), notes.end(), "plot written to " + d + "/out/pair-1.svg") != notes.end());
  auto p = runRobosolve("inertia --plot " + d + "/{}-arm.svg " + d + "/pair.json");
  REQUIRE(p.status == 0);
  CHECK(fs::exists(d + "/pair-0-arm.svg"));
  CHECK(fs::exists(d + "/pair-1-arm.svg"));
}

TEST_CASE("one file name for several cases, or two cases with the same name, is a bad command line", "[batch]") {
  const std::string d = freshDir("clash");
  nlohmann::json numeric = nlohmann::json::parse(slurp(kNumeric));
  std::ofstream(d + "/pair.json") << nlohmann::json::array({numeric, numeric}).dump();
  auto one = runRobosolve("solve --plot " + d + "/arm.svg " + d + "/pair.json");
  CHECK(one.status == 2);
  CHECK_THAT(one.err, Catch::Contains("--plot " + d + "/arm.svg names one file, but there are 2 cases"));
  CHECK_FALSE(fs::exists(d + "/arm.svg"));
  fs::create_directories(d + "/x");
  fs::copy_file(kNumeric, d + "/x/pair.json");
  fs::copy_file(kNumeric, d + "/x/y.json");
  fs::copy_file(kNumeric, d + "/y.json");
  auto twice = runRobosolve("solve --plot " + d + "/out/ " + d + "/x " + d + "/y.json");
  CHECK(twice.status == 2);
  CHECK_THAT(twice.err, Catch::Contains("would write the same output files (y)"));
  CHECK(runRobosolve("inertia --plot " + d + "/arm.svg " + kNumeric).status == 0);  // one case: the file itself
}

TEST_CASE("solve passes a kind's value options through (--csv for pdgain cases)", "[batch]") {
  const std::string d = freshDir("csv");
  auto r = runRobosolve("solve --simulate --csv " + d + "/ " + kCases + "/pdgain/2r-vertical.json");
  REQUIRE(r.status == 0);
  CHECK_THAT(slurp(d + "/2r-vertical.csv"), Catch::StartsWith("t,"));
}

TEST_CASE("an unreadable subdirectory is one failing input; the readable cases beside it are solved",
          "[batch][hardening][cli]") {
  namespace fs = std::filesystem;
  const fs::path dir = fs::temp_directory_path() / ("robosolve_locked_" + std::to_string(::getpid()));
  fs::remove_all(dir);
  fs::create_directories(dir / "ok");
  fs::create_directories(dir / "locked");
  const std::string kase = slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/inertia/2r-vertical-numeric.json");
  std::ofstream(dir / "ok" / "a.json") << kase;
  std::ofstream(dir / "locked" / "b.json") << kase;
  fs::permissions(dir / "locked", fs::perms::none);
  // root reads every directory: the command runs as the user nobody then (setpriv, util-linux)
  const std::string as = ::geteuid() == 0 ? "--reuid=65534 --regid=65534 --clear-groups " : "";
  const std::string cmd = ::geteuid() == 0 ? "setpriv " + as + std::string(ROBOSOLVE_BINARY) : ROBOSOLVE_BINARY;
  const std::string err = (dir / "err.txt").string();
  FILE* p = ::popen((cmd + " solve --jsonl " + dir.string() + " 2>" + err).c_str(), "r");
  REQUIRE(p);
  std::string out;
  char buf[4096];
  for (size_t n; (n = std::fread(buf, 1, sizeof buf, p)) > 0;) out.append(buf, n);
  const int status = WEXITSTATUS(::pclose(p));
  CHECK(status == 1);
  CHECK_THAT(slurp(err), Catch::Contains((dir / "locked").string() +
                                                  ": cannot read the directory (permission denied)"));
  CHECK_THAT(out, Catch::Contains("\"source\":\"" + (dir / "ok" / "a.json").string() + "\""));
  fs::permissions(dir / "locked", fs::perms::owner_all);
  fs::remove_all(dir);
}

TEST_CASE("A batch case that cannot be drawn is solved without its picture, with a note and a line on stderr", "[batch][cli]") {
  const std::string cases = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/";
  const fs::path dir = fs::temp_directory_path() / "robosolve-batch-plot";
  fs::remove_all(dir);
  const std::string numeric = cases + "inertia/2r-vertical-numeric.json", symbolic = cases + "tasks/3r-symbolic-singularities.json";
  const auto r = runRobosolve("solve --json " + numeric + " " + symbolic + " --plot " + dir.string() + "/");
  CHECK(r.status == 0);
  CHECK(fs::exists(dir / "2r-vertical-numeric.svg"));
  CHECK(!fs::exists(dir / "3r-symbolic-singularities.svg"));
  CHECK(r.err == symbolic + ": q: --plot: the robot is drawn at a numeric q (give q) (solved without the file)\n");
  const auto j = nlohmann::json::parse(r.out);
  REQUIRE(j.size() == 2);
  CHECK(j[1]["symbolic"].contains("singularities"));  // the answer is all there
  CHECK(j[1]["notes"].dump().find("no file for this case: q: --plot: the robot is drawn at a numeric q") != std::string::npos);
  // a pdgain case without gains: the closed loop its plot needs cannot be simulated
  const std::string noGains = cases + "pdgain/2r-symbolic.json";
  const auto p = runRobosolve("solve " + numeric + " " + noGains + " --plot " + dir.string() + "/");
  CHECK(p.status == 0);
  CHECK_THAT(p.err, Catch::Contains("2r-symbolic.json: kp: --plot: the simulation it needs cannot run: missing field"));
  CHECK_THAT(p.out, Catch::Contains("alpha"));
  // one case alone: the file it was asked for is an error
  const auto alone = runRobosolve("solve " + symbolic + " --plot " + (dir / "x.svg").string());
  CHECK(alone.status == 1);
  CHECK(alone.err.find("q: --plot: the robot is drawn at a numeric q (give q)") != std::string::npos);
  fs::remove_all(dir);
}
