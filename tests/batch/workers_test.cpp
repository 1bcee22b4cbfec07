// The worker pool: a case that stalls is stopped at the case time limit, a case that kills its worker takes no
// other case with it (a new worker takes over), and the outcomes of all others arrive.
#include <catch2/catch.hpp>

#include <chrono>
#include <cstdlib>
#include <map>
#include <thread>

#include "robosolve/batch/workers.hpp"

using namespace robosolve;

namespace {

std::map<size_t, batch::Outcome> runPool(size_t n, int jobs, double caseSeconds,
                                         const std::function<batch::Outcome(size_t)>& solve) {
  std::map<size_t, batch::Outcome> got;
  batch::CaseWork work;
  work.solve = solve;
  work.fail = [](size_t, const batch::Failure& f) { return batch::Outcome{f.code, "", f.message}; };
  work.deliver = [&](size_t k, batch::Outcome o) { got[k] = std::move(o); };
  work.caseSeconds = caseSeconds;
  batch::solveInWorkers(n, jobs, work);
  return got;
}

batch::Outcome solved(size_t k) { return {ExitCode::Solved, "case " + std::to_string(k), ""}; }

}  // namespace

TEST_CASE("a case past the case time limit is stopped and the cases after it are still solved", "[batch]") {
  const auto start = std::chrono::steady_clock::now();
  const auto got = runPool(5, 1, 0.5, [](size_t k) {
    if (k == 1) std::this_thread::sleep_for(std::chrono::seconds(30));  // a stall
    return solved(k);
  });
  const double seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  REQUIRE(got.size() == 5);
  CHECK(got.at(1).err == "took longer than 0.5 s (--case-timeout): stopped");
  for (size_t k : {0, 2, 3, 4}) CHECK(got.at(k).out == "case " + std::to_string(k));
  CHECK(seconds < 20);  // not the 30 s of the stall
}

TEST_CASE("a case that kills its worker fails alone: with one worker, the rest is solved by a new one", "[batch]") {
  const auto got = runPool(6, 1, 0, [](size_t k) {
    if (k == 2) std::abort();  // as GMP does when it cannot allocate
    return solved(k);
  });
  REQUIRE(got.size() == 6);
  CHECK(got.at(2).err == "the worker process solving this case killed by signal 6 (Aborted)");
  for (size_t k : {0, 1, 3, 4, 5}) CHECK(got.at(k).out == "case " + std::to_string(k));
}

TEST_CASE("a slow reader of the output makes no case time out: answers waiting in a pipe are read first", "[batch]") {
  std::map<size_t, batch::Outcome> got;
  batch::CaseWork work;
  work.solve = solved;
  work.fail = [](size_t, const batch::Failure& f) { return batch::Outcome{f.code, "", f.message}; };
  // the parent blocked on its stdout for longer than the limit, as `| (sleep 3; cat)` does
  work.deliver = [&](size_t k, batch::Outcome o) {
    if (k == 0) std::this_thread::sleep_for(std::chrono::milliseconds(800));
    got[k] = std::move(o);
  };
  work.caseSeconds = 0.3;
  batch::solveInWorkers(6, 1, work);
  REQUIRE(got.size() == 6);
  for (size_t k = 0; k < 6; ++k) CHECK(got.at(k).out == "case " + std::to_string(k));
}

TEST_CASE("the batch stops when nobody reads its output any more", "[batch]") {
  size_t delivered = 0;
  batch::CaseWork work;
  work.solve = solved;
  work.fail = [](size_t, const batch::Failure& f) { return batch::Outcome{f.code, "", f.message}; };
  work.deliver = [&](size_t, batch::Outcome) { ++delivered; };
  work.stop = [&] { return delivered >= 2; };  // as ferror(stdout) after `| head -2`
  batch::solveInWorkers(200, 1, work);
  CHECK(delivered >= 2);
  CHECK(delivered < 200);
}
