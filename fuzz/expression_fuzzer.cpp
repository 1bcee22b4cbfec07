// libFuzzer target over the expression reader (core/reader) with the tree evaluator as its oracle: see
// fuzz/expression_replay.hpp for what one input does, scripts/fuzz.sh (FUZZ_TARGET=expression_fuzzer) for how it
// is built and run. Findings go to tests/fuzz-corpus-expression/, which the test suite replays
// (tests/fuzz/expression_corpus_test.cpp). A disagreement aborts.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>

#include "expression_replay.hpp"

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  try {
    robosolve::fuzz::replayExpression(data, size);
  } catch (const robosolve::fuzz::ExpressionDisagreement& e) {
    std::fprintf(stderr, "expression fuzzer: the reader disagrees with the tree: %s\n", e.what());
    std::abort();
  }
  return 0;
}
