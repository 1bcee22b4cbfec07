#pragma once
// The ordered output of a batch: outcomes arrive in any order (from worker processes) and are printed in
// input order, each as soon as every earlier case is printed; --jsonl lines are flushed one by one.
#include <chrono>
#include <cstdio>
#include <map>

#include "robosolve/batch/outcome.hpp"

namespace robosolve::batch {

struct PrinterSetup {
  size_t cases = 0;
  Format format = Format::Text;
  bool singleObject = false;  // --json: one object instead of an array
  bool progress = false;      // a progress bar on stderr (a terminal, a long batch)
  bool summary = false;       // "2798 solved, 2 failed, 3.1 s" on stderr at the end
  std::FILE* out = stdout;
  std::FILE* err = stderr;
};

class Printer {
 public:
  explicit Printer(const PrinterSetup& setup);
  /// Case k's outcome; prints it and every following one already here.
  void deliver(size_t k, Outcome o);
  /// Prints the --json document and the summary; the exit status (the worst of the cases').
  int finish();

 private:
  void print(const Outcome& o);
  void drawProgress(bool force);
  void clearProgress();

  PrinterSetup setup_;
  std::map<size_t, Outcome> waiting_;
  size_t next_ = 0, failed_ = 0;
  int status_ = 0;
  bool firstBlock_ = true, barShown_ = false;
  nlohmann::json all_ = nlohmann::json::array();
  std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now(), lastDraw_{};
};

}  // namespace robosolve::batch
