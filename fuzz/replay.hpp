#pragma once
// One fuzz input, as the fuzzer (fuzz/case_fuzzer.cpp) and the test suite (tests/fuzz/) run it: the bytes
// are a case file; every case is read and solved by its kind with the default options (no files are
// written: the plot/CSV flags stay off) and printed as text, LaTeX and JSON. An odd-length input is solved
// with --steps. robosolve::Error is the expected answer to bad input and is swallowed; anything else (another
// exception, a crash, a sanitizer report) escapes: it is a finding.
#include <cstddef>
#include <string>
#include <vector>

#include "robosolve/core/error.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"

namespace robosolve::fuzz {

/// The number of cases of the input that solved (the others were refused with a robosolve::Error).
inline int replay(const std::string& text) {
  io::CaseFile file;
  std::vector<io::Node> roots;
  try {
    file = io::parseCaseFile("fuzz.json", text);
    roots = io::casesOf(file);
  } catch (const Error&) {
    return 0;
  }
  problems::CommonOptions common;
  common.steps = (text.size() % 2) == 1;
  int solved = 0;
  for (const io::Node& root : roots) {
    try {
      problems::Solution s = problems::solveCase(root, "", common);
      s.report.source = "fuzz.json" + root.path();
      io::PrintOptions print;
      std::size_t n = io::toText(s.report, print).size();
      print.fullNotation = true;
      n += io::toLatex(s.report, print).size();
      n += io::toJson(s.report).dump(2).size();
      solved += n > 0;
    } catch (const Error&) {
    }
  }
  return solved;
}

}  // namespace robosolve::fuzz
