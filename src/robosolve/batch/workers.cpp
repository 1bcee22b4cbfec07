#include "robosolve/batch/workers.hpp"

#include <algorithm>
#include <cerrno>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <deque>
#include <iostream>
#include <vector>

#include <fmt/format.h>
#include <poll.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

namespace robosolve::batch {

namespace {

bool writeAll(int fd, const void* data, size_t size) {
  const char* p = static_cast<const char*>(data);
  while (size > 0) {
    ssize_t w = ::write(fd, p, size);
    if (w < 0 && errno == EINTR) continue;
    if (w <= 0) return false;
    p += w;
    size -= static_cast<size_t>(w);
  }
  return true;
}

bool readAll(int fd, void* data, size_t size) {
  char* p = static_cast<char*>(data);
  while (size > 0) {
    ssize_t r = ::read(fd, p, size);
    if (r < 0 && errno == EINTR) continue;
    if (r <= 0) return false;
    p += r;
    size -= static_cast<size_t>(r);
  }
  return true;
}

// An outcome on the wire: index, code, out length, err length, then the two strings.
struct Header {
  std::uint64_t index, code, outSize, errSize;
};

bool sendOutcome(int fd, size_t k, const Outcome& o) {
  Header h{k, static_cast<std::uint64_t>(o.code), o.out.size(), o.err.size()};
  return writeAll(fd, &h, sizeof h) && writeAll(fd, o.out.data(), o.out.size()) &&
         writeAll(fd, o.err.data(), o.err.size());
}

bool receiveOutcome(int fd, size_t& k, Outcome& o) {
  Header h;
  if (!readAll(fd, &h, sizeof h)) return false;
  k = h.index;
  o.code = static_cast<ExitCode>(h.code);
  o.out.resize(h.outSize);
  o.err.resize(h.errSize);
  return readAll(fd, o.out.data(), h.outSize) && readAll(fd, o.err.data(), h.errSize);
}

[[noreturn]] void workerLoop(int tasks, int results, const std::function<Outcome(size_t)>& solve) {
  for (std::uint64_t k; readAll(tasks, &k, sizeof k);)
    if (!sendOutcome(results, k, solve(k))) break;
  ::_exit(0);  // no atexit handlers, no static destructors, no stdio buffers of the parent flushed twice
}

struct Worker {
  pid_t pid = -1;
  int tasks = -1, results = -1;  // the parent's ends
  std::deque<size_t> pending;    // handed out, not yet answered (answers come in order)
  std::chrono::steady_clock::time_point started;  // when pending.front() began (the worker solves in order)
  bool timedOut = false;                            // killed for taking longer than the case time limit
};

std::string deathMessage(int status) {
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("exited with status {}", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

}  // namespace

namespace {

// Starts workers[i] (closing, in the child, every other worker's pipes).
void forkWorker(std::vector<Worker>& workers, size_t i, const std::function<Outcome(size_t)>& solve) {
  std::fflush(nullptr);  // nothing buffered may be written twice
  std::cout.flush();
  std::cerr.flush();
  Worker& w = workers[i];
  w = Worker{};
  int t[2], r[2];
  if (::pipe(t) != 0) throw std::runtime_error("cannot create a pipe for a worker");
  if (::pipe(r) != 0) {
    ::close(t[0]), ::close(t[1]);
    throw std::runtime_error("cannot create a pipe for a worker");
  }
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(t[0]), ::close(t[1]), ::close(r[0]), ::close(r[1]);
    throw std::runtime_error("cannot fork a worker process");
  }
  w.pid = pid;
  if (w.pid == 0) {
    ::signal(SIGPIPE, SIG_DFL);
    for (const Worker& other : workers)
      if (&other != &w && other.pid > 0) {
        if (other.tasks >= 0) ::close(other.tasks);
        if (other.results >= 0) ::close(other.results);
      }
    ::close(t[1]);
    ::close(r[0]);
    workerLoop(t[0], r[1], solve);
  }
  ::close(t[0]);
  ::close(r[1]);
  w.tasks = t[1];
  w.results = r[0];
}

}  // namespace

void solveInWorkers(size_t n, int jobs, const CaseWork& work) {
  using Clock = std::chrono::steady_clock;
  ::signal(SIGPIPE, SIG_IGN);  // a dead worker's pipe gives EPIPE, not the parent's death
  std::vector<Worker> workers(static_cast<size_t>(jobs));
  for (size_t i = 0; i < workers.size(); ++i) forkWorker(workers, i, work.solve);
  size_t next = 0;
  std::deque<size_t> retry;  // cases a dead worker had in hand but had not started
  std::vector<bool> done(n, false);
  auto handOut = [&](Worker& w) {
    if (w.tasks < 0 || w.pending.size() >= 2) return;  // two in flight per worker
    const bool fromRetry = !retry.empty();
    if (fromRetry || next < n) {
      std::uint64_t k = fromRetry ? retry.front() : next;
      if (!writeAll(w.tasks, &k, sizeof k)) return;
      if (w.pending.empty()) w.started = Clock::now();
      w.pending.push_back(k);
      fromRetry ? retry.pop_front() : static_cast<void>(++next);
    } else if (w.pending.empty()) {
      ::close(w.tasks);  // no more work: the worker reads end of file and exits
      w.tasks = -1;
    }
  };
  for (int round = 0; round < 2; ++round)
    for (Worker& w : workers) handOut(w);
  for (;;) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers)
      if (w.results >= 0) fds.push_back({w.results, POLLIN, 0});
    if (fds.empty()) break;
    // the case time limit: wake for the first worker whose case would pass it; a worker whose answer waits in its
    // pipe (the parent was slow, blocked on stdout) is read first, not killed
    int timeoutMs = -1;
    if (work.caseSeconds > 0)
      for (Worker& w : workers) {
        if (w.results < 0 || w.pending.empty() || w.timedOut) continue;
        const double left = work.caseSeconds - std::chrono::duration<double>(Clock::now() - w.started).count();
        if (left <= 0) {
          pollfd answer{w.results, POLLIN, 0};
          if (::poll(&answer, 1, 0) > 0) {
            timeoutMs = 0;
            continue;
          }
          w.timedOut = true;
          ::kill(w.pid, SIGKILL);
          continue;
        }
        const int ms = static_cast<int>(std::ceil(left * 1000));
        timeoutMs = timeoutMs < 0 ? ms : std::min(timeoutMs, ms);
      }
    const int ready = ::poll(fds.data(), fds.size(), timeoutMs);
    if (ready < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll failed");
    }
    for (const pollfd& p : fds) {
      if (!(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      const size_t i = static_cast<size_t>(
          std::find_if(workers.begin(), workers.end(), [&](const Worker& x) { return x.results == p.fd; }) -
          workers.begin());
      Worker& w = workers[i];
      size_t k;
      Outcome o;
      if (receiveOutcome(w.results, k, o)) {
        if (!w.pending.empty() && w.pending.front() == k) w.pending.pop_front();
        w.started = Clock::now();  // the next case it holds starts now
        done[k] = true;
        work.deliver(k, std::move(o));
        handOut(w);
        continue;
      }
      // End of file: the worker is done, or died (or was killed) with cases in hand.
      ::close(w.results);
      w.results = -1;
      if (w.tasks >= 0) ::close(w.tasks), w.tasks = -1;
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      if (!w.pending.empty()) {
        const size_t failed = w.pending.front();
        done[failed] = true;
        work.deliver(failed,
                     work.fail(failed, {ExitCode::Unsolvable, "",
                                        w.timedOut ? fmt::format("took longer than {:g} s (--case-timeout): stopped",
                                                                 work.caseSeconds)
                                                   : "the worker process solving this case " + deathMessage(status),
                                        ""}));
        retry.insert(retry.end(), w.pending.begin() + 1, w.pending.end());
        w.pending.clear();
      }
      // a case that kills its worker takes no other case with it: a new worker takes over
      if (!retry.empty() || next < n) {
        try {
          forkWorker(workers, i, work.solve);
        } catch (const std::exception&) {  // no process or pipe left: the other workers go on, if any
          workers[i] = Worker{};
        }
      }
      for (Worker& other : workers) handOut(other);
    }
    if (work.stop && work.stop()) {  // nobody reads the output any more (| head): stop the batch
      for (Worker& w : workers)
        if (w.pid > 0 && w.results >= 0) {
          ::kill(w.pid, SIGKILL);
          ::waitpid(w.pid, nullptr, 0);
        }
      return;
    }
  }
  for (size_t k = 0; k < n; ++k)  // no worker could be started
    if (!done[k]) work.deliver(k, work.fail(k, {ExitCode::Unsolvable, "", "no worker process left to solve this case", ""}));
}

}  // namespace robosolve::batch
