// libFuzzer target: the bytes are a case file. Every case is read and solved by its kind with the default
// options (no files are written: the plot/CSV flags stay off) and printed in text, LaTeX and JSON.
// robosolve::Error is the expected answer to bad input; anything else (a crash, another exception escaping,
// a sanitizer report) is a finding. An odd-length input is solved with --steps too.
#include <cstddef>
#include <cstdint>
#include <string>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"

using namespace robosolve;

extern "C" int LLVMFuzzerTestOneInput(const uint8_t* data, size_t size) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  io::CaseFile file;
  try {
    file = io::parseCaseFile("fuzz.json", text);
  } catch (const Error&) {
    return 0;
  }
  std::vector<io::Node> roots;
  try {
    roots = io::casesOf(file);
  } catch (const Error&) {
    return 0;
  }
  problems::CommonOptions common;
  common.steps = (size % 2) == 1;
  for (const io::Node& root : roots) {
    try {
      problems::Solution s = problems::solveCase(root, "", common);
      s.report.source = "fuzz.json" + root.path();
      io::PrintOptions print;
      volatile size_t n = io::toText(s.report, print).size();
      print.fullNotation = true;
      n = n + io::toLatex(s.report, print).size();
      n = n + io::toJson(s.report).dump(2).size();
      (void)n;
    } catch (const Error&) {
    }
  }
  return 0;
}
