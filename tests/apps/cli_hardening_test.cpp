// The command line on hostile input: an unknown subcommand is named, expression errors show a caret.
#include <catch2/catch.hpp>

#include "support/run.hpp"

using namespace robosolve;

TEST_CASE("an unknown subcommand is named with the known kinds, exit 2", "[hardening][cli]") {
  auto r = testing::runRobosolve("inertiaa x.json");
  CHECK(r.status == 2);
  CHECK_THAT(r.err, Catch::StartsWith("robosolve: unknown subcommand 'inertiaa' (kinds: inertia, tasks, "));
  CHECK_THAT(r.err, Catch::Contains("; or solve, for any kind)"));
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
