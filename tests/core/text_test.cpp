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

TEST_CASE("closestName finds the name a typo was meant for, within a budget that grows with the length", "[text]") {
  const std::vector<std::string> fields = {"type", "l", "offset", "m", "dc", "dcy", "I", "name", "gravity", "joints"};
  CHECK(core::closestName("tpye", fields) == "type");      // a swap of neighbours is one edit
  CHECK(core::closestName("ofset", fields) == "offset");   // a deletion
  CHECK(core::closestName("Gravity", fields) == "gravity"); // case ignored
  CHECK(core::closestName("gravty", fields) == "gravity");
  CHECK(core::closestName("jionts", fields) == "joints");
  CHECK(core::closestName("x", fields).empty());            // one letter is no typo of another
  CHECK(core::closestName("mass", fields).empty());         // 3 edits from "m": too far for 4 letters
  CHECK(core::closestName("velocity", fields).empty());
  CHECK(core::closestName(std::string(200, 'a'), fields).empty());
  CHECK(core::didYouMean("nmae", fields) == ", did you mean \"name\"?");
  CHECK(core::didYouMean("unrelated", fields).empty());
  // every allowed name is its own closest name
  for (const auto& f : fields)
    if (f.size() > 1) CHECK(core::closestName(f, fields) == f);
}
