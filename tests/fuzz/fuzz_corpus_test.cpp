// Replays every input the fuzzer kept (tests/fuzz-corpus/: its crashes once fixed, and inputs that reach new
// code) exactly as the fuzzer runs it: each solves or is refused with a robosolve::Error, nothing else.
#include <catch2/catch.hpp>

#include <algorithm>
#include <chrono>
#include <filesystem>
#include <fstream>
#include <map>
#include <sstream>

#include "../../fuzz/replay.hpp"

namespace {

namespace fs = std::filesystem;
const fs::path kCorpus = fs::path(ROBOSOLVE_SOURCE_DIR) / "tests" / "fuzz-corpus";

std::string slurpBytes(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

// tests/fuzz-corpus.skip: "<file> <reason>" lines; '#' starts a comment.
std::map<std::string, std::string> skipList() {
  std::map<std::string, std::string> out;
  std::ifstream in(fs::path(ROBOSOLVE_SOURCE_DIR) / "tests" / "fuzz-corpus.skip");
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream ls(line);
    std::string name, reason;
    ls >> name;
    std::getline(ls, reason);
    out[name] = reason;
  }
  return out;
}

// Sanitized builds run several times slower.
#if defined(__SANITIZE_ADDRESS__)
constexpr double kCapSeconds = 60;
#elif defined(__has_feature)
#if __has_feature(address_sanitizer)
constexpr double kCapSeconds = 60;
#else
constexpr double kCapSeconds = 20;
#endif
#else
constexpr double kCapSeconds = 20;
#endif

}  // namespace

TEST_CASE("every fuzz-corpus input solves or is refused with a robosolve::Error, within the time cap",
          "[hardening]") {
  REQUIRE(fs::is_directory(kCorpus));
  const auto skip = skipList();
  std::vector<fs::path> inputs;
  for (const auto& e : fs::directory_iterator(kCorpus))
    if (e.is_regular_file()) inputs.push_back(e.path());
  std::sort(inputs.begin(), inputs.end());
  int replayed = 0;
  for (const auto& p : inputs) {
    if (skip.count(p.filename().string())) continue;
    INFO("input tests/fuzz-corpus/" << p.filename().string());
    const std::string text = slurpBytes(p);
    const auto t0 = std::chrono::steady_clock::now();
    CHECK_NOTHROW(robosolve::fuzz::replay(text));
    const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    CHECK(seconds < kCapSeconds);
    ++replayed;
  }
  CHECK(replayed + static_cast<int>(skip.size()) >= static_cast<int>(inputs.size()));
}

TEST_CASE("every file of the fuzz-corpus skip list exists and says why it is skipped", "[hardening]") {
  for (const auto& [name, reason] : skipList()) {
    INFO(name);
    CHECK(fs::is_regular_file(kCorpus / name));
    CHECK(reason.find_first_not_of(" \t") != std::string::npos);
  }
}
