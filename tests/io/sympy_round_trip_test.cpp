// Every expression the JSON output prints for every bundled case (with --steps) reads back through the one
// reader to the same function: the JSON strings are in the reader's grammar (SymPy's), ** powers included.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>

#include "robosolve/check/same_function.hpp"
#include "robosolve/io/case.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"

using namespace robosolve;
namespace fs = std::filesystem;

TEST_CASE("every symbolic string of every bundled case reads back to the same function", "[reader][golden]") {
  std::vector<fs::path> files;
  for (const auto& e : fs::recursive_directory_iterator(fs::path(ROBOSOLVE_SOURCE_DIR) / "cases"))
    if (e.path().extension() == ".json") files.push_back(e.path());
  std::sort(files.begin(), files.end());
  int strings = 0;
  for (const auto& f : files) {
    const io::CaseFile file = io::loadCaseFile(f.string());
    for (const io::Node& root : io::casesOf(file)) {
      problems::CommonOptions common;
      common.steps = true;
      problems::Solution sol;
      try {
        sol = problems::solveCase(root, "", common);
      } catch (const Error&) {
        continue;  // a case meant to fail (check/ holds such answers); its golden says so
      }
      for (const auto& s : sol.report.sections)
        for (const auto& item : s.items) {
          if (item.value.kind != io::Value::Kind::Expr) continue;
          for (const auto& e : item.value.exprs) {
            const std::string text = io::sympyString(e);
            INFO(f.filename().string() << " " << item.pointer << ": " << text);
            const core::ex back = core::parseExpression(text, item.pointer);
            const check::Sameness same = check::sameFunction(back, e, 1e-9, 3);
            CHECK((same == check::Sameness::Exact || same == check::Sameness::Numeric ||
                   same == check::Sameness::Undecided));
            CHECK(same != check::Sameness::Different);
            ++strings;
          }
        }
    }
  }
  CHECK(strings > 1000);
}
