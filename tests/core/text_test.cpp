// core/text: joining and the one-line escaper every message goes through.
#include <catch2/catch.hpp>

#include "robosolve/core/text.hpp"

using namespace robosolve;

TEST_CASE("join puts the separator between parts only", "[text]") {
  CHECK(core::join({}, ", ").empty());
  CHECK(core::join({"a"}, ", ") == "a");
  CHECK(core::join({"a", "b", "c"}, "+") == "a+b+c");
}

TEST_CASE("oneLine escapes control characters and invalid UTF-8 and keeps other characters", "[text]") {
  CHECK(core::oneLine("a\nb\tc") == "a\\nb\\tc");
  CHECK(core::oneLine(std::string("x\0y", 3)) == "x\\x00y");
  CHECK(core::oneLine("m\xCE\xBC") == "m\xCE\xBC");  // mu stays as it is
  CHECK(core::oneLine("\xCE") == "\\xCE");          // a truncated sequence is escaped
  CHECK(core::oneLine("plain").find('\n') == std::string::npos);
}
