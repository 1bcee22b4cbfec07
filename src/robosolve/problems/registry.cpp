#include "robosolve/problems/registry.hpp"

#include <cerrno>
#include <cstring>
#include <filesystem>
#include <fstream>

#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/acceleration/acceleration.hpp"
#include "robosolve/problems/collision/collision.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "robosolve/problems/control/control.hpp"
#include "robosolve/problems/inertia/inertia.hpp"
#include "robosolve/problems/kinematics/kinematics.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "robosolve/problems/regressor/regressor.hpp"
#include "robosolve/problems/tasks/tasks.hpp"
#include "robosolve/problems/taskspace/taskspace.hpp"
#include "robosolve/problems/trajectory/trajectory.hpp"
#include "robosolve/problems/units.hpp"

namespace robosolve::problems {

const std::vector<Kind*>& kinds() {
  static const std::vector<Kind*> all = {
      &inertia::kind(),
      &tasks::kind(),
      &pdgain::kind(),
      &acceleration::kind(),
      &constrained::kind(),
      &regressor::kind(),
      &trajectory::kind(),
      &kinematics::kind(),
      &taskspace::kind(),
      &collision::kind(),
      &control::kind(),
  };
  return all;
}

Kind* findKind(const std::string& name) {
  for (Kind* k : kinds())
    if (k->name() == name) return k;
  return nullptr;
}

namespace {

std::vector<std::string> kindNames() {
  std::vector<std::string> names;
  for (const Kind* k : kinds()) names.push_back(k->name());
  return names;
}

const Kind& kindFor(const io::Node& root, const std::string& expected) {
  root.requireObject();
  const std::string kind = root.at("problem").string();
  const Kind* k = findKind(kind);
  if (!k)
    throw InputError("problem", "unknown problem kind \"" + kind + "\"" + core::didYouMean(kind, kindNames()) +
                                    " (expected one of: " + core::join(kindNames(), ", ") + ")");
  if (!expected.empty() && expected != kind)
    throw InputError("problem", "this is a '" + kind + "' case: run `robosolve " + kind + "` or `robosolve solve`");
  return *k;
}

// No result is a complex number: an I left in one (sqrt(a) with a = -1 in a field) is an error, not output.
void checkResultsAreReal(const io::Report& r) {
  for (const auto& section : r.sections)
    for (const auto& item : section.items)
      for (const auto& e : item.value.exprs)
        if (core::hasNonRealNumber(e))
          throw UnsolvableError(item.label + " is a complex number (" + core::toString(e).substr(0, 80) +
                                "): some value gives the square root of a negative number, an arcsine of more "
                                "than 1, ...: check the values");
}

// Runs `work` on the case seen from its own root, without its "expect"; errors get the case's index back.
template <class Work>
Solution guarded(const io::Node& root, Work work) {
  nlohmann::json stripped;
  try {
    stripped = withoutExpect(io::Node(root.json(), ""));
    core::TermBudget budget;  // core/budget.hpp: a symbolic blow-up in any kind stops within seconds
    Solution s = work(io::Node(stripped, ""));
    checkResultsAreReal(s.report);
    return s;
  } catch (const core::TermBudgetExceeded& e) {
    InputError err(io::largestExpressionField(io::Node(stripped, "")), model::budgetMessage(e));
    err.within(root.path());
    throw err;
  } catch (const NumberOverflowError& e) {  // which input made it so large: the case's largest number
    const auto largest = io::largestNumberField(io::Node(stripped, ""));
    const bool named = largest && largest->second >= 1e100;  // a number large enough to be the cause
    UnsolvableError err(named ? fmt::format("{}: the case's largest number, {:.3g}, is here", e.message(), largest->second)
                              : e.message(),
                        named ? largest->first : e.where());
    err.within(root.path());
    throw err;
  } catch (Error& e) {
    e.within(root.path());
    throw;
  } catch (const std::bad_alloc&) {
    throw UnsolvableError("out of memory: the case is too large to solve", root.path());
  } catch (const std::exception& e) {  // anything the algebra refuses (a division by zero, ...)
    if (auto field = io::findFailingField(io::Node(stripped.is_null() ? root.json() : stripped, ""))) {  // 1/a with a = 0: name the field
      field->within(root.path());
      throw *field;
    }
    throw UnsolvableError(std::string("cannot solve this case: ") + e.what(), root.path());
  }
}

}  // namespace

nlohmann::json withoutExpect(const io::Node& root) {
  if (!root.json().is_object() || !root.json().contains("expect")) return root.json();
  root.at("expect").requireObject();
  nlohmann::json out = root.json();
  out.erase("expect");
  return out;
}

Solution solveCase(const io::Node& root, const std::string& expected, const CommonOptions& common) {
  auto solveWith = [&](const CommonOptions& o) {
    return guarded(root, [&](const io::Node& relative) {
      Solution s = kindFor(relative, expected).solve(relative, o);
      if (s.report.siUnits) attachUnits(s.report);
      return s;
    });
  };
  if (!common.fileErrorsAsNotes) return solveWith(common);
  try {
    return solveWith(common);
  } catch (const FileOptionError& e) {  // the answer without the file, and why it is not there
    CommonOptions without = common;
    without.withoutFiles = true;
    Solution s = solveWith(without);
    s.report.notes.push_back(std::string("no file for this case: ") + e.what());
    s.filesLeftOut.push_back(e.what());
    return s;
  }
}

void validateCase(const io::Node& root, const std::string& expected) {
  guarded(root, [&](const io::Node& relative) {
    kindFor(relative, expected).validate(relative);
    return Solution{};
  });
}

void writeFiles(Solution& s) {
  for (const OutputFile& f : s.files) {
    namespace fs = std::filesystem;
    const fs::path parent = fs::path(f.path).parent_path();
    std::error_code ec;
    if (!parent.empty() && !fs::is_directory(parent, ec) && !fs::create_directories(parent, ec) && ec)
      throw UnsolvableError("cannot create the directory " + parent.string() + " for " + f.path + ": " + ec.message());
    std::ofstream out(f.path, std::ios::binary);
    out << f.content;
    out.close();
    if (!out) throw UnsolvableError("cannot write the file " + f.path + ": " + std::strerror(errno));
    s.report.notes.push_back(f.what + " written to " + f.path);
  }
}

}  // namespace robosolve::problems
