// Replays every input the expression fuzzer kept (tests/fuzz-corpus-expression/: its findings once fixed, and
// inputs that reach new code) exactly as the fuzzer runs it (fuzz/expression_replay.hpp): the text is read or
// refused with a robosolve::Error; a tree reads back equal to itself or is refused for what it is.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <fstream>

#include "../../fuzz/expression_replay.hpp"

namespace {
namespace fs = std::filesystem;
const fs::path kCorpus = fs::path(ROBOSOLVE_SOURCE_DIR) / "tests" / "fuzz-corpus-expression";
}  // namespace

TEST_CASE("every expression-fuzzer corpus input is read as the tree it encodes or refused with a robosolve::Error",
          "[hardening]") {
  REQUIRE(fs::is_directory(kCorpus));
  std::vector<fs::path> inputs;
  for (const auto& e : fs::directory_iterator(kCorpus))
    if (e.is_regular_file()) inputs.push_back(e.path());
  std::sort(inputs.begin(), inputs.end());
  REQUIRE(inputs.size() >= 20);
  int trees = 0;
  for (const auto& p : inputs) {
    INFO("input tests/fuzz-corpus-expression/" << p.filename().string());
    std::ifstream in(p, std::ios::binary);
    const std::string bytes(std::istreambuf_iterator<char>(in), {});
    CHECK_NOTHROW(robosolve::fuzz::replayExpression(reinterpret_cast<const uint8_t*>(bytes.data()), bytes.size()));
    trees += !bytes.empty() && bytes[0] % 2 != 0;
  }
  CHECK(trees > 0);  // the corpus exercises the oracle, not only the text path
}
