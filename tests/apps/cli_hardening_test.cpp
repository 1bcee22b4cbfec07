// The command line on hostile input: an unknown subcommand is named, expression errors show a caret, lost output
// and forged lines are refused.
#include <catch2/catch.hpp>

#include <algorithm>
#include <cstdio>
#include <filesystem>
#include <fstream>

#include <unistd.h>

#include "support/run.hpp"

using namespace robosolve;

TEST_CASE("an unknown subcommand is named with the known kinds and the one it is a typo of, exit 2", "[hardening][cli]") {
  auto r = testing::runRobosolve("inertiaa x.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("robosolve: unknown subcommand 'inertiaa', did you mean \"inertia\"? (kinds: inertia, tasks, "));
  CHECK_THAT(r.err, Catch::Contains("; or solve, for any kind)"));
  auto far = testing::runRobosolve("dynamics x.json");  // no kind is near: no guess
  CHECK_THAT(far.err, Catch::StartsWith("robosolve: unknown subcommand 'dynamics' (kinds: "));
  auto none = testing::runRobosolve("");  // no subcommand at all: CLI11's message stands
  CHECK(none.status == 2);
  CHECK_THAT(none.err, Catch::StartsWith("A subcommand is required"));
}

TEST_CASE("an expression error prints the path line and then the expression with a caret, exit 1",
          "[hardening][cli]") {
  const std::string path = testing::tempCase(
      "caret", R"({"problem": "inertia", "values": {"l1": "2*μ"}, "robot": {"joints": [{"l": "l1", "m": 1}]}})");
  auto r = testing::runRobosolve("inertia " + path);
  CHECK(r.status == 1);
  CHECK(r.err == path + ": values.l1: cannot parse expression '2*μ': unexpected 'μ' at column 3\n  2*μ\n    ^\n");
  auto j = testing::runRobosolve("inertia --json " + path);
  CHECK_THAT(j.out, Catch::Contains(R"("message": "cannot parse expression '2*μ': unexpected 'μ' at column 3")"));
}

TEST_CASE("output that cannot be written is an error, never a silent success", "[hardening][cli]") {
  const std::string path = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/inertia/2r-vertical-numeric.json";
  for (const char* redirect : {" > /dev/full", " >&-"}) {
    INFO(redirect);
    auto text = testing::runRobosolve("inertia " + path + redirect);
    CHECK(text.status == 1);
    CHECK_THAT(text.err, Catch::StartsWith("robosolve: cannot write the output to standard output"));
    auto jsonl = testing::runRobosolve("solve --jsonl " + path + redirect);
    CHECK(jsonl.status == 1);
    CHECK_THAT(jsonl.err, Catch::Contains("robosolve: cannot write the output to standard output"));
  }
  CHECK(testing::runRobosolve("inertia " + path + " > /dev/null").status == 0);
}

TEST_CASE("an output file never overwrites an input case, and two outputs never share a file", "[hardening][cli]") {
  const std::string path = testing::tempCase(
      "overwrite", testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/inertia/2r-vertical-numeric.json"));
  const std::string before = testing::slurp(path);
  auto r = testing::runRobosolve("inertia --plot " + path + " " + path);
  CHECK(r.status == 2);
  CHECK(r.err == "robosolve: --plot " + path + " would write over the case file " + path + "\n");
  CHECK(testing::slurp(path) == before);
  const std::string traj = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/trajectory/cubic-2r-gravity.json";
  auto same = testing::runRobosolve("trajectory --plot /tmp/robosolve_same_out --csv /tmp/robosolve_same_out " + traj);
  CHECK(same.status == 2);
  CHECK(same.err == "robosolve: --plot and --csv name the same file /tmp/robosolve_same_out\n");
  // per case: a pattern naming the input files is refused, a directory for both is not (case.svg, case.csv)
  const std::string dir = "/tmp/robosolve_pattern_" + std::to_string(::getpid());
  std::filesystem::create_directories(dir);
  std::ofstream(dir + "/a.json") << testing::slurp(traj);
  std::ofstream(dir + "/b.json") << testing::slurp(traj);
  auto pattern = testing::runRobosolve("trajectory --csv '{}.json' a.json b.json", dir);
  CHECK(pattern.status == 2);
  CHECK(pattern.err == "robosolve: --csv {}.json would write over the case file " + dir + "/a.json\n");
  CHECK(testing::slurp(dir + "/a.json") == testing::slurp(traj));
  auto both = testing::runRobosolve("trajectory --plot out/ --csv out/ a.json b.json", dir);
  CHECK(both.err.find("name the same file") == std::string::npos);
  std::filesystem::remove_all(dir);
}

TEST_CASE("the check tolerance --rtol takes a number in [0, 1]: nan and words are refused", "[hardening][cli]") {
  const std::string path = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/check/student-ex1-inertia.json";
  for (const char* bad : {"nan", "-nan", "inf", "2", "-0.1", "1e-3x", ""}) {
    INFO(bad);
    auto r = testing::runRobosolve(std::string("check --rtol '") + bad + "' " + path);
    CHECK(r.status == 2);
    CHECK_THAT(r.err, Catch::StartsWith(std::string("--rtol: expected a number in [0, 1], got '") + bad + "'"));
  }
  CHECK(testing::runRobosolve("check --rtol 0.5 " + path).status == 1);  // the student's slip is still found
}

TEST_CASE("a newline in a key or a file name cannot forge a second error line", "[hardening][cli]") {
  const std::string path = testing::tempCase(
      "forge", "{\"problem\": \"inertia\", \"q\": [0], \"robot\": {\"joints\": [{\"l\": 1, \"m\": 1, "
               "\"x\\nc/evil.json: robot.joints[0].m: forged\": 1}]}}");
  for (const char* command : {"inertia ", "solve ", "check "}) {
    INFO(command);
    auto r = testing::runRobosolve(command + path);
    CHECK(r.status == 1);
    CHECK(r.err == path + ": robot.joints[0].x\\nc/evil.json: robot.joints[0].m: forged: unknown field (expected one "
                          "of: type, l, offset, m, dc, dcy, I, name)\n");
  }
  const std::string named = "/tmp/robosolve_bad\nforged.json";
  std::ofstream(named) << testing::slurp(path);
  auto r = testing::runRobosolve("solve '" + named + "'");
  CHECK(r.err.find("/tmp/robosolve_bad\\nforged.json: robot.joints[0]") == 0);
  CHECK(std::count(r.err.begin(), r.err.end(), '\n') == 1);
  std::remove(named.c_str());
}

TEST_CASE("JSON nested 100,000 deep is refused with the depth limit, not a crash", "[hardening][cli]") {
  for (const auto& [open, close] : {std::pair<std::string, std::string>{"{\"a\": ", "}"}, {"[", "]"}}) {
    std::string text;
    for (int i = 0; i < 100000; ++i) text += open;
    text += "1";
    for (int i = 0; i < 100000; ++i) text += close;
    const std::string path = testing::tempCase("deep", text);
    auto r = testing::runRobosolve("solve " + path);
    CHECK(r.status == 1);
    CHECK_THAT(r.err, Catch::EndsWith(": nested too deeply (more than 256 levels of objects and arrays)\n"));
  }
  const std::string inValues = testing::tempCase(
      "deep-values", "{\"problem\": \"inertia\", \"values\": {\"x\": " + std::string(300, '[') + std::string(300, ']') +
                         "}, \"robot\": {\"joints\": [{\"l\": 1, \"m\": 1}]}}");
  auto v = testing::runRobosolve("inertia " + inValues);
  CHECK(v.status == 1);
  CHECK_THAT(v.err, Catch::StartsWith(inValues + ": values.x[0][0]"));
}

TEST_CASE("an endless or huge input is refused at 64 MB, not read until memory runs out", "[hardening][cli]") {
  auto zero = testing::runRobosolve("inertia /dev/zero");
  CHECK(zero.status == 1);
  CHECK(zero.err == "/dev/zero: larger than 64 MB: a case file is at most that (--max-input-mb raises it)\n");
  auto piped = testing::runRobosolve("solve - < /dev/zero");
  CHECK(piped.status == 1);
  CHECK(piped.err == "<stdin>: larger than 64 MB: a case file is at most that (--max-input-mb raises it)\n");
}

TEST_CASE("the option --max-input-mb sets the input limit for solve, the kinds and check, from 1 MB to 4096 MB", "[hardening][cli]") {
  // a valid case of 1.5 MB: whitespace after the object
  const std::string text = testing::slurp(std::string(ROBOSOLVE_SOURCE_DIR) + "/cases/inertia/2r-vertical-numeric.json");
  const std::string path = testing::tempCase("padded", text + std::string(1536 * 1024, ' '));
  for (const std::string command : {"solve", "inertia", "check"}) {
    INFO(command);
    auto small = testing::runRobosolve(command + " --max-input-mb 1 " + path);
    CHECK(small.status == 1);
    CHECK(small.err == path + ": larger than 1 MB: a case file is at most that (--max-input-mb raises it)\n");
    CHECK(testing::runRobosolve(command + " --max-input-mb 2 " + path + " > /dev/null").status == 0);
    CHECK(testing::runRobosolve(command + " " + path + " > /dev/null").status == 0);  // the default, 64 MB
  }
  auto piped = testing::runRobosolve("solve --max-input-mb 1 - < " + path);
  CHECK(piped.err == "<stdin>: larger than 1 MB: a case file is at most that (--max-input-mb raises it)\n");
  for (const char* bad : {"0", "4097", "-1", "x"}) {
    INFO(bad);
    CHECK(testing::runRobosolve(std::string("solve --max-input-mb ") + bad + " " + path).status == 2);
  }
}

TEST_CASE("no bundled case prints nan: a value that is not there reads none, in text and LaTeX", "[hardening][cli]") {
  // minimum time printed "v_bound = nan" without a velocity bound, samples "(66.2093, nan)" for a torque not measured
  const std::string cases = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases";
  for (const char* format : {"", "--latex "}) {
    INFO(format);
    auto r = testing::runRobosolve(std::string("solve ") + format + cases);
    CHECK(r.status == 0);
    CHECK(r.out.find("nan") == std::string::npos);
    CHECK(r.out.find("none") != std::string::npos);
  }
  auto t = testing::runRobosolve("solve " + cases + "/trajectory/minimum-time-pp-decoupled.json");
  CHECK_THAT(t.out, Catch::Contains("joint 1: v_bound = none"));
}

TEST_CASE("no bundled case prints the unexaminer-like forms: 1 joints, 1 entries, t/1, 2/2, a difference of numbers, internal keys, booleans, W^{-1}/2", "[hardening][cli]") {
  const std::string cases = std::string(ROBOSOLVE_SOURCE_DIR) + "/cases";
  for (const char* format : {"", "--latex "}) {
    INFO(format);
    const auto r = testing::runRobosolve(std::string("solve ") + format + cases);
    CHECK(r.status == 0);
    for (const char* bad : {"1 joints", "1 entries", "1 rows", "t/1,", "(2/2)", " - (-", "(1.45 - 0.95)", "(0.3 - (-0.2))",
                            "alpha_kind", "= true", "= false", "= from", ": from =", "W^{-1}/2", "$pinv$", "$pg$", "$rg$",
                            "$sns$", "> unbounded", "(pi)^2", "cos(pi/2", "sin(pi/2", "cos(-", "sin(-", "\\cos(-",
                            "\\sin(-", "2*dq1*dq2 + dq1^2 + dq2^2)", "vdot_d*s2 - vdot_d*s12", "constraint}\\bigr]"}) {
      INFO(bad);
      CHECK(r.out.find(bad) == std::string::npos);
    }
  }
}
