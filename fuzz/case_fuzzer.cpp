// libFuzzer target over the case reader and every kind's solver: see fuzz/replay.hpp for what one input
// does, scripts/fuzz.sh for how it is built and run. Findings go to tests/fuzz-corpus/, which the test
// suite replays (tests/fuzz/fuzz_corpus_test.cpp).
#include <cstddef>
#include <cstdint>
#include <string>

#include "replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  robosolve::fuzz::replay(std::string(reinterpret_cast<const char*>(data), size));
  return 0;
}
