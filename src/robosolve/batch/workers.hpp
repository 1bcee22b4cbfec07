#pragma once
// Parallel solving without threads. GiNaC is not thread-safe (non-atomic reference counts, global
// flyweights and caches), so cases are solved by N worker processes forked from this one after the cases
// are loaded (JSON only: nothing GiNaC-heavy has run yet, and the workers share the parsed cases
// copy-on-write). The parent hands out case indices on demand through one pipe per worker and reads the
// outcomes back through another; a worker that dies fails its pending cases, the others go on.
#include <functional>

#include "robosolve/batch/outcome.hpp"

namespace robosolve::batch {

struct CaseWork {
  std::function<Outcome(size_t)> solve;                       // runs in a worker
  std::function<Outcome(size_t, const Failure&)> fail;        // a case its worker could not answer
  std::function<void(size_t, Outcome)> deliver;               // runs here, as outcomes arrive (any order)
  double caseSeconds = 0;  // a case running longer is stopped (its worker killed and replaced); 0: no limit
  std::function<bool()> stop;  // checked after each round of outcomes: true ends the batch (the output is gone)
};

/// Solves cases 0..n-1 in `jobs` worker processes. Cases are handed out in order, two in flight per
/// worker; when a worker dies (or is stopped at the case time limit), the case it was solving fails, its other
/// case goes to another worker, and a new worker takes its place while cases are left.
void solveInWorkers(size_t n, int jobs, const CaseWork& work);

}  // namespace robosolve::batch
