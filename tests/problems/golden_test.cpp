// Every bundled case has a golden result (tests/golden/<case>.json, written by scripts/update-golden.sh):
// numbers must agree to 1e-9, strings (the symbolic ones included) byte for byte but for the last digits of floats.
#include <catch2/catch.hpp>

#include <algorithm>
#include <filesystem>
#include <regex>

#include <nlohmann/json.hpp>

#include "robosolve/core/trig.hpp"
#include "support/run.hpp"

namespace fs = std::filesystem;
using namespace robosolve;
using nlohmann::json;

namespace {

// The JSON strings are SymPy syntax; GiNaC's parser wants ^ for powers.
core::ex fromSympy(std::string s) {
  for (size_t p; (p = s.find("**")) != std::string::npos;) s.replace(p, 2, "^");
  return core::parseExpression(s, "");
}

// For the message only: whether two strings are one expression printed in two ways.
bool sameExpression(const std::string& a, const std::string& b) {
  try {
    core::ex d = (fromSympy(a) - fromSympy(b)).expand();
    std::vector<core::symbol> vars;
    for (const auto& s : core::freeSymbols(d)) {
      const std::string& n = s.get_name();
      if ((n.rfind("q", 0) == 0 || n.rfind("th", 0) == 0) && n.find_first_not_of("qth0123456789") == std::string::npos)
        vars.push_back(s);
    }
    try {
      return core::TrigPoly::fromEx(d, vars).isZero();
    } catch (const std::domain_error&) {
      return GiNaC::normal(d).is_zero();
    }
  } catch (const std::exception&) {
    return false;
  }
}

// A float inside a formula (cos(0.5) evaluated at a state) is summed in GiNaC's term order, which follows the order
// in which symbols were made: its last of 20 digits may move between builds. The same text with its floats equal to
// 1e-12 relative is the same result.
bool sameUpToFloatDigits(const std::string& a, const std::string& b) {
  static const std::regex number(R"([0-9]+\.[0-9]+(e[-+]?[0-9]+)?)");
  const auto split = [](const std::string& s, std::vector<double>& floats) {
    std::string skeleton;
    std::size_t last = 0;
    for (auto it = std::sregex_iterator(s.begin(), s.end(), number); it != std::sregex_iterator(); ++it) {
      skeleton += s.substr(last, static_cast<std::size_t>(it->position()) - last) + "#";
      floats.push_back(std::stod(it->str()));
      last = static_cast<std::size_t>(it->position() + it->length());
    }
    return skeleton + s.substr(last);
  };
  std::vector<double> fa, fb;
  if (split(a, fa) != split(b, fb) || fa.empty()) return false;
  for (std::size_t i = 0; i < fa.size(); ++i)
    if (std::fabs(fa[i] - fb[i]) > 1e-12 * std::max(1.0, std::fabs(fb[i]))) return false;
  return true;
}

void compare(const json& got, const json& want, const std::string& where, std::vector<std::string>& diffs) {
  if (want.is_number() && got.is_number()) {
    // Numbers to 1e-9; an instant located by a search (the t of a smooth extremum, and the state there) is
    // determined only to about sqrt(machine epsilon): those to 1e-6, as the trajectory contract says.
    const bool located = where.find(".critical[") != std::string::npos || where.find("t_max_abs_tau") != std::string::npos;
    const double tol = located ? 1e-6 : 1e-9;
    double a = got.get<double>(), b = want.get<double>();
    if (std::fabs(a - b) > tol * std::max(1.0, std::fabs(b))) diffs.push_back(where + ": " + got.dump() + " != " + want.dump());
    return;
  }
  if (want.type() != got.type()) {
    diffs.push_back(where + ": type differs (" + got.dump().substr(0, 80) + " vs " + want.dump().substr(0, 80) + ")");
    return;
  }
  if (want.is_string()) {
    // byte for byte (the printed term order is GiNaC-independent); the message says whether only the
    // printing changed
    const std::string& a = got.get_ref<const std::string&>();
    const std::string& b = want.get_ref<const std::string&>();
    if (a != b && !sameUpToFloatDigits(a, b))
      diffs.push_back(where + ": \"" + a + "\" != \"" + b + "\"" +
                      (sameExpression(a, b) ? " (the same expression, printed otherwise)" : ""));
  } else if (want.is_array()) {
    if (want.size() != got.size()) {
      diffs.push_back(where + ": length differs");
      return;
    }
    for (size_t i = 0; i < want.size(); ++i) compare(got[i], want[i], where + "[" + std::to_string(i) + "]", diffs);
  } else if (want.is_object()) {
    for (auto it = want.begin(); it != want.end(); ++it) {
      if (!got.contains(it.key()))
        diffs.push_back(where + "." + it.key() + ": missing");
      else
        compare(got[it.key()], it.value(), where + "." + it.key(), diffs);
    }
    for (auto it = got.begin(); it != got.end(); ++it)
      if (!want.contains(it.key())) diffs.push_back(where + "." + it.key() + ": not in the golden file");
  } else if (want != got) {
    diffs.push_back(where + ": " + got.dump() + " != " + want.dump());
  }
}

}  // namespace

std::vector<std::string> bundledCases() {
  fs::path root = fs::path(ROBOSOLVE_SOURCE_DIR) / "cases";
  std::vector<std::string> cases;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.path().extension() == ".json") cases.push_back(fs::relative(e.path(), root).string());
  std::sort(cases.begin(), cases.end());
  return cases;
}

TEST_CASE("every bundled case reproduces its golden result", "[golden]") {
  const fs::path root(ROBOSOLVE_SOURCE_DIR);
  const std::string rel = GENERATE(from_range(bundledCases()));
  const fs::path c = root / "cases" / rel, golden = root / "tests" / "golden" / rel;
  INFO("case " << rel);
  INFO("no golden file? run scripts/update-golden.sh and review the diff");
  REQUIRE(fs::exists(golden));
  auto r = testing::runRobosolve("solve --dynamics --json " + c.string());
  REQUIRE(r.status == 0);
  json got = json::parse(r.out), want = json::parse(testing::slurp(golden.string()));
  got.erase("source");
  want.erase("source");
  std::vector<std::string> diffs;
  compare(got, want, "", diffs);
  std::string all;
  for (size_t i = 0; i < diffs.size() && i < 10; ++i) all += diffs[i] + "\n";
  INFO(all);
  CHECK(diffs.empty());
}

// The exam that started the project: its text and LaTeX answers too, character for character.
TEST_CASE("the June 2023 cases print their golden text and LaTeX", "[golden]") {
  const fs::path root(ROBOSOLVE_SOURCE_DIR);
  const std::string rel = GENERATE(filter([](const std::string& r) { return r.rfind("june-2023/", 0) == 0; },
                                          from_range(bundledCases())));
  for (const auto& [ext, flag] : {std::pair<std::string, std::string>{".txt", ""}, {".tex", " --latex"}}) {
    fs::path golden = root / "tests" / "golden" / fs::path(rel).replace_extension(ext);
    INFO("case " << rel << ", " << golden.filename().string() << " (scripts/update-golden.sh rewrites it)");
    REQUIRE(fs::exists(golden));
    auto r = testing::runRobosolve("solve --dynamics" + flag + " cases/" + rel, root.string());  // as the script runs it
    REQUIRE(r.status == 0);
    CHECK(r.out == testing::slurp(golden.string()));
  }
}
