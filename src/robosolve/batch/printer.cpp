#include "robosolve/batch/printer.hpp"

#include <algorithm>
#include <string>

#include <fmt/format.h>

#include "robosolve/io/latex.hpp"

namespace robosolve::batch {

Printer::Printer(const PrinterSetup& setup) : setup_(setup) {}

void Printer::deliver(size_t k, Outcome o) {
  waiting_.emplace(k, std::move(o));
  for (auto it = waiting_.find(next_); it != waiting_.end(); it = waiting_.find(next_)) {
    print(it->second);
    waiting_.erase(it);
    ++next_;
  }
  drawProgress(false);
}

void Printer::print(const Outcome& o) {
  status_ = std::max(status_, static_cast<int>(o.code));
  if (!o.err.empty()) {
    if (o.code != ExitCode::Solved) ++failed_;  // a solved case may say what it left out
    clearProgress();
    std::fputs(o.err.c_str(), setup_.err);
  }
  switch (setup_.format) {
    case Format::Json: all_.push_back(nlohmann::json::parse(o.out)); return;
    case Format::Jsonl:
      std::fwrite(o.out.data(), 1, o.out.size(), setup_.out);
      std::fflush(setup_.out);
      return;
    case Format::LatexDocument:
      if (o.out.empty()) return;
      if (firstBlock_ && setup_.cases == 1) {  // one case: its heading is the document's title
        static const std::string head = "\\section*{\\raggedright ";
        const size_t end = o.out.find("}\n");
        if (o.out.rfind(head, 0) == 0 && end != std::string::npos) {
          std::fputs(io::latexDocumentBegin(o.out.substr(head.size(), end - head.size())).c_str(), setup_.out);
          std::fputs(o.out.c_str() + end + 2, setup_.out);
          firstBlock_ = false;
          return;
        }
      }
      if (firstBlock_) std::fputs(io::latexDocumentBegin("robosolve").c_str(), setup_.out);
      std::fwrite(o.out.data(), 1, o.out.size(), setup_.out);
      firstBlock_ = false;
      return;
    case Format::Text:
    case Format::Latex:
      if (o.out.empty()) return;
      if (!firstBlock_) std::fputs("\n", setup_.out);
      std::fwrite(o.out.data(), 1, o.out.size(), setup_.out);
      std::fflush(setup_.out);
      firstBlock_ = false;
  }
}

// "  312/1000 cases [=======>            ] 2.1 s", redrawn at most ten times a second.
void Printer::drawProgress(bool force) {
  if (!setup_.progress) return;
  const auto now = std::chrono::steady_clock::now();
  if (!force && barShown_ && now - lastDraw_ < std::chrono::milliseconds(100)) return;
  lastDraw_ = now;
  const size_t width = 30, done = setup_.cases ? next_ * width / setup_.cases : width;
  const double s = std::chrono::duration<double>(now - start_).count();
  std::fputs(fmt::format("\r{:>6}/{} cases [{}{}] {:.1f} s", next_, setup_.cases, std::string(done, '='),
                         std::string(width - done, ' '), s).c_str(), setup_.err);
  std::fflush(setup_.err);
  barShown_ = true;
}

void Printer::clearProgress() {
  if (!barShown_) return;
  std::fputs("\r\033[K", setup_.err);
  barShown_ = false;
}

int Printer::finish() {
  clearProgress();
  if (setup_.format == Format::Json) {
    const nlohmann::json& doc = setup_.singleObject && all_.size() == 1 ? all_[0] : all_;
    std::fputs((doc.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n").c_str(), setup_.out);
  }
  if (setup_.format == Format::LatexDocument && !firstBlock_) std::fputs(io::latexDocumentEnd().c_str(), setup_.out);
  std::fflush(setup_.out);
  if (setup_.summary) {
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::fputs(fmt::format("{} solved, {} failed, {:.1f} s\n", next_ - failed_, failed_, s).c_str(), setup_.err);
  }
  return status_;
}

}  // namespace robosolve::batch
