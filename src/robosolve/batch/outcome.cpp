#include "robosolve/batch/outcome.hpp"

#include "robosolve/core/text.hpp"
#include "robosolve/io/latex.hpp"
#include "robosolve/problems/registry.hpp"

namespace robosolve::batch {

nlohmann::json errorJson(const std::string& source, const Failure& f) {
  return {{"source", source}, {"error", {{"path", f.where}, {"message", f.message}}}};
}

namespace {

// Compact JSON; invalid UTF-8 in a case's strings is replaced rather than thrown at the printer.
std::string compact(const nlohmann::json& j) { return j.dump(-1, ' ', false, nlohmann::json::error_handler_t::replace); }

Outcome failed(const CaseItem& item, const Failure& f, Format format) {
  Outcome o{f.code, "", core::oneLine(item.file) + ": " + f.line() + "\n"};
  if (format == Format::Json) o.out = compact(errorJson(item.source, f));
  if (format == Format::Jsonl) o.out = compact(errorJson(item.source, f)) + "\n";
  return o;
}

}  // namespace

Outcome solveItem(const CaseItem& item, const Settings& s) {
  if (!item.root) return failed(item, *item.failure, s.format);
  try {
    problems::CommonOptions common = s.common;
    common.caseName = item.name;
    problems::Solution sol = problems::solveCase(*item.root, s.kind, common);
    problems::writeFiles(sol);
    sol.report.source = item.source;
    std::string err;  // solved, but a file it cannot give is said on stderr too
    for (const auto& why : sol.filesLeftOut) err += core::oneLine(item.file) + ": " + core::oneLine(why) + " (solved without the file)\n";
    switch (s.format) {
      case Format::Text: return {ExitCode::Solved, io::toText(sol.report, s.print), err};
      case Format::Latex: return {ExitCode::Solved, io::toLatex(sol.report, s.print), err};
      case Format::LatexDocument: return {ExitCode::Solved, io::latexDocumentSection(sol.report, s.print), err};
      case Format::Json: return {ExitCode::Solved, compact(io::toJson(sol.report)), err};
      case Format::Jsonl: return {ExitCode::Solved, compact(io::toJson(sol.report)) + "\n", err};
    }
  } catch (const Error& e) {
    return failed(item, Failure::of(e), s.format);
  }
  return {};
}

}  // namespace robosolve::batch
