// The heap in 2 MB pages. On the virtual machines robosolve is measured on, one page fault costs about
// as much as 10 us of computing, and a symbolic 8R case touches about 5 MB of heap: 1,200 faults of
// 4 KB pages, a fifth of its time. So, before the libraries' own start-up allocates (priority 101 runs
// first), the heap is moved to a 2 MB boundary and made to grow 64 MB at a time (address space only:
// a page costs nothing until it is touched), and the kernel is asked for transparent huge pages there.
// Where THP is off or sbrk fails, nothing changes but the padding; without glibc (or under
// AddressSanitizer, whose allocator ignores the break) this file does nothing. Measured in docs/benchmarks.md.
#include <cstdint>
#include <cstdlib>  // defines __GLIBC__ with glibc

#include "sanitized.hpp"

// glibc's malloc (mallinfo2 from 2.33) and the program break; not in instrumented builds
#if defined(__linux__) && defined(__GLIBC__) && !defined(__UCLIBC__) && !defined(ROBOSOLVE_INSTRUMENTED)
#if __GLIBC_PREREQ(2, 33)
#include <malloc.h>
#include <sys/mman.h>
#include <unistd.h>
#define ROBOSOLVE_HUGE_PAGE_HEAP 1
#endif
#endif

namespace {

#if defined(ROBOSOLVE_HUGE_PAGE_HEAP)
__attribute__((constructor(101))) void hugePageHeap() {
  constexpr std::uintptr_t kHuge = std::uintptr_t{2} << 20;
  constexpr int kGrowth = 64 << 20;
  const long pageSize = sysconf(_SC_PAGESIZE);
  if (pageSize <= 0 || kHuge % static_cast<std::uintptr_t>(pageSize) != 0) return;
  const auto kPage = static_cast<std::uintptr_t>(pageSize);
  void* const failed = reinterpret_cast<void*>(-1);  // NOLINT(performance-no-int-to-ptr): sbrk's error value
  // Use up what is left of malloc's first heap (its pages stay untouched), so that the next allocation
  // extends the heap from the aligned break.
  const std::size_t left = mallinfo2().keepcost;
  static void* volatile rest = nullptr;  // volatile: an unused malloc would be optimized away
  if (left > 256) rest = malloc(left - 256);  // kept for the life of the process

  void* const brk = sbrk(0);
  if (brk == failed) return;
  // The new heap starts one page below a 2 MB boundary: malloc writes its first headers in that page
  // before madvise can be called, and a 2 MB range with a page already mapped gets no huge page.
  const auto at = reinterpret_cast<std::uintptr_t>(brk);
  const std::uintptr_t boundary = (at + kPage + kHuge - 1) & ~(kHuge - 1), start = boundary - kPage;
  if (start != at && sbrk(static_cast<std::intptr_t>(start - at)) == failed) return;
  // A memory limit (ulimit -v, RLIMIT_DATA) may refuse the growth: then malloc keeps its usual steps.
  if (sbrk(kGrowth) == failed) return;
  if (sbrk(-kGrowth) == failed) return;
  mallopt(M_TOP_PAD, kGrowth);
  void* volatile first = malloc(512);  // the extension, kGrowth of address space from `start`
  free(first);
  void* const top = sbrk(0);
  // Later growth in the usual steps, large blocks from the heap too (setting the pad fixed malloc's
  // thresholds), and the advised region never given back.
  mallopt(M_TOP_PAD, 128 * 1024);
  mallopt(M_MMAP_THRESHOLD, kGrowth / 2);
  mallopt(M_TRIM_THRESHOLD, kGrowth);
  if (top == failed || reinterpret_cast<std::uintptr_t>(top) <= boundary) return;
  madvise(reinterpret_cast<void*>(start), reinterpret_cast<std::uintptr_t>(top) - start, MADV_HUGEPAGE);
  (void)rest;
}
#endif

}  // namespace
