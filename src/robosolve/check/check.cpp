#include "robosolve/check/check.hpp"

#include "robosolve/batch/inputs.hpp"

#include <algorithm>
#include <ostream>

#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/registry.hpp"

namespace robosolve::check {
namespace {

// A path relative to a case placed under the case's root in its file ("[1]" + "expect.M" -> "[1].expect.M").
std::string within(const std::string& root, const std::string& where) {
  if (root.empty()) return where;
  return where.empty() ? root : (where[0] == '[' ? root + where : root + "." + where);
}

std::string plural(size_t n, const std::string& one, const std::string& many) {
  return std::to_string(n) + " " + (n == 1 ? one : many);
}

// Erases the object key that `where` ("robot.joints[2].m") ends in; false when there is none to erase.
bool eraseField(nlohmann::json& j, const std::string& where) {
  nlohmann::json* node = &j;
  nlohmann::json* parent = nullptr;
  std::string key;
  for (size_t i = 0; i < where.size();) {
    if (where[i] == '[') {
      const size_t close = where.find(']', i);
      if (close == std::string::npos || !node->is_array()) return false;
      const std::string digits = where.substr(i + 1, close - i - 1);
      if (digits.empty() || digits.find_first_not_of("0123456789") != std::string::npos || digits.size() > 9) return false;
      const size_t index = std::stoul(digits);
      if (index >= node->size()) return false;
      parent = nullptr;
      node = &(*node)[index];
      i = close + 1;
      continue;
    }
    if (where[i] == '.') ++i;
    const size_t end = std::min(where.find_first_of(".[", i), where.size());
    key = where.substr(i, end - i);
    if (!node->is_object() || !node->contains(key)) return false;
    parent = node;
    node = &(*node)[key];
    i = end;
  }
  if (!parent) return false;
  parent->erase(key);
  return true;
}

}  // namespace

std::vector<Problem> laterInputErrors(const nlohmann::json& caseJson, const std::string& root, const Problem& first) {
  std::vector<Problem> out;
  if (!caseJson.is_object()) return out;
  nlohmann::json j = caseJson;
  j.erase("expect");
  std::vector<std::string> seen;
  for (int k = 0; k < 20; ++k) {
    try {
      problems::validateCase(io::Node(j, ""), "");
      break;
    } catch (const InputError& e) {
      if (std::find(seen.begin(), seen.end(), e.where()) != seen.end()) break;
      seen.push_back(e.where());
      Problem p{within(root, e.where()), e.message()};
      if (p.path != first.path || p.message != first.message) out.push_back(p);
      if (!eraseField(j, e.where())) break;
    } catch (const Error&) {
      break;
    }
  }
  return out;
}

std::vector<Problem> CaseCheck::problems() const {
  if (invalid) {
    std::vector<Problem> all{*invalid};
    all.insert(all.end(), moreInvalid.begin(), moreInvalid.end());
    return all;
  }
  std::vector<Problem> all;
  for (const auto& e : comparison.errors) all.push_back({within(root, e.expectPath), e.message});
  for (const auto& m : comparison.mismatches) all.push_back({within(root, m.expectPath), m.message});
  return all;
}

CaseCheck checkCase(const io::Node& root, const std::string& source, const problems::CommonOptions& common,
                    const CheckOptions& opt) {
  CaseCheck c;
  c.source = source;
  c.root = root.path();
  const nlohmann::json& j = root.json();
  if (j.is_object()) {
    if (j.contains("problem") && j["problem"].is_string()) c.problem = j["problem"].get<std::string>();
    if (j.contains("name") && j["name"].is_string()) c.name = j["name"].get<std::string>();
  }
  try {
    if (!j.is_object() || !j.contains("expect")) {
      problems::validateCase(root, "");
      return c;
    }
    problems::Solution s = problems::solveCase(root, "", common);  // also checks that expect is an object
    c.compared = true;
    c.comparison = compareExpect(j.at("expect"), io::toJson(s.report), opt.rtol);
  } catch (const Error& e) {
    c.invalid = Problem{e.where(), e.message()};
    if (dynamic_cast<const InputError*>(&e)) c.moreInvalid = laterInputErrors(j, root.path(), *c.invalid);
  }
  return c;
}

std::string summary(const CaseCheck& c) {
  if (c.invalid) return c.moreInvalid.empty() ? "invalid" : "invalid (" + plural(1 + c.moreInvalid.size(), "problem", "problems") + ")";
  if (!c.compared) return "valid (" + c.problem + " case; no \"expect\" to compare)";
  const Comparison& r = c.comparison;
  const size_t given = r.matches.size() + r.mismatches.size();
  const size_t bad = r.mismatches.size();
  std::string s = bad == 0 ? (given == 1 ? "the 1 expected entry matches" : "all " + std::to_string(given) + " expected entries match")
                           : std::to_string(bad) + " of " + std::to_string(given) + " expected entries " + (bad == 1 ? "differs" : "differ");
  if (!r.errors.empty()) s += ", " + plural(r.errors.size(), "expect key is", "expect keys are") + " not in the output";
  if (!r.notGiven.empty()) {
    std::vector<std::string> shown(r.notGiven.begin(), r.notGiven.begin() + std::min<size_t>(r.notGiven.size(), 10));
    if (r.notGiven.size() > shown.size()) shown.push_back("... " + std::to_string(r.notGiven.size() - shown.size()) + " more");
    s += "; not given: " + core::join(shown, ", ");
  }
  return s;
}

nlohmann::json toJson(const CaseCheck& c) {
  nlohmann::json j = {{"source", c.source}, {"problem", c.problem}, {"name", c.name}, {"valid", !c.invalid},
                      {"compared", c.compared}, {"ok", c.ok()}};
  if (c.invalid) j["error"] = {{"path", c.invalid->path}, {"message", c.invalid->message}};
  j["input_errors"] = nlohmann::json::array();
  if (c.invalid)
    for (const auto& p : c.problems()) j["input_errors"].push_back({{"path", p.path}, {"message", p.message}});
  const std::string& root = c.root;
  j["matches"] = c.comparison.matches;
  j["mismatches"] = nlohmann::json::array();
  for (const auto& m : c.comparison.mismatches)
    j["mismatches"].push_back({{"path", within(root, m.expectPath)}, {"output", m.outputPath},
                               {"expected", m.expected}, {"got", m.got}, {"message", m.message}});
  j["errors"] = nlohmann::json::array();
  for (const auto& e : c.comparison.errors) j["errors"].push_back({{"path", within(root, e.expectPath)}, {"message", e.message}});
  j["not_given"] = c.comparison.notGiven;
  return j;
}

int checkFiles(const std::vector<std::string>& files, const problems::CommonOptions& common,
               const CheckOptions& opt, bool json, std::ostream& out, std::ostream& err) {
  int status = 0;
  nlohmann::json all = nlohmann::json::array();
  // the same inputs as `solve`: files, directories (every *.json under them), - (standard input)
  const batch::Batch b = batch::loadBatch(batch::expandPaths(files, true), stdin, opt.maxInputBytes);
  for (const batch::CaseItem& item : b.items) {
    if (!item.root) {
      const batch::Failure& f = *item.failure;
      err << core::oneLine(item.file) << ": " << f.line() << "\n";
      if (json) all.push_back({{"source", item.source}, {"valid", false}, {"ok", false}, {"error", {{"path", f.where}, {"message", f.message}}}});
      status = 1;
      continue;
    }
    CaseCheck c = checkCase(*item.root, item.source, common, opt);
    for (const auto& p : c.problems())
      err << core::oneLine(item.file) << ": " << (p.path.empty() ? "" : core::oneLine(p.path) + ": ") << core::oneLine(p.message)
          << "\n";
    if (json)
      all.push_back(toJson(c));
    else
      out << core::oneLine(c.source) << ": " << summary(c) << "\n";
    if (!c.ok()) status = 1;
  }
  if (json) out << (b.singleObject && all.size() == 1 ? all[0] : all).dump(2) << "\n";
  return status;
}

}  // namespace robosolve::check
