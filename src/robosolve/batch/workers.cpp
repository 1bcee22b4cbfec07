#include "robosolve/batch/workers.hpp"

#include <algorithm>
#include <cerrno>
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
};

std::string deathMessage(int status) {
  if (WIFSIGNALED(status)) return fmt::format("killed by signal {} ({})", WTERMSIG(status), strsignal(WTERMSIG(status)));
  return fmt::format("exited with status {}", WIFEXITED(status) ? WEXITSTATUS(status) : -1);
}

}  // namespace

namespace {

std::vector<Worker> forkWorkers(int jobs, const std::function<Outcome(size_t)>& solve) {
  std::fflush(nullptr);  // nothing buffered may be written twice
  std::cout.flush();
  std::cerr.flush();
  std::vector<Worker> workers(static_cast<size_t>(jobs));
  for (Worker& w : workers) {
    int t[2], r[2];
    if (::pipe(t) != 0 || ::pipe(r) != 0) throw std::runtime_error("cannot create a pipe for a worker");
    w.pid = ::fork();
    if (w.pid < 0) throw std::runtime_error("cannot fork a worker process");
    if (w.pid == 0) {
      ::signal(SIGPIPE, SIG_DFL);
      for (const Worker& other : workers)
        if (&other != &w && other.pid > 0) ::close(other.tasks), ::close(other.results);
      ::close(t[1]);
      ::close(r[0]);
      workerLoop(t[0], r[1], solve);
    }
    ::close(t[0]);
    ::close(r[1]);
    w.tasks = t[1];
    w.results = r[0];
  }
  return workers;
}

}  // namespace

void solveInWorkers(size_t n, int jobs, const CaseWork& work) {
  ::signal(SIGPIPE, SIG_IGN);  // a dead worker's pipe gives EPIPE, not the parent's death
  std::vector<Worker> workers = forkWorkers(jobs, work.solve);
  size_t next = 0;
  std::deque<size_t> retry;  // cases a dead worker had in hand but had not started
  std::vector<bool> done(n, false);
  auto handOut = [&](Worker& w) {
    if (w.tasks < 0) return;
    const bool fromRetry = !retry.empty();
    if (fromRetry || next < n) {
      std::uint64_t k = fromRetry ? retry.front() : next;
      if (!writeAll(w.tasks, &k, sizeof k)) return;
      w.pending.push_back(k);
      fromRetry ? retry.pop_front() : static_cast<void>(++next);
    } else if (w.pending.empty()) {
      ::close(w.tasks);  // no more work: the worker reads end of file and exits
      w.tasks = -1;
    }
  };
  for (int round = 0; round < 2; ++round)
    for (Worker& w : workers) handOut(w);
  for (size_t open = workers.size(); open > 0;) {
    std::vector<pollfd> fds;
    for (const Worker& w : workers)
      if (w.results >= 0) fds.push_back({w.results, POLLIN, 0});
    if (::poll(fds.data(), fds.size(), -1) < 0) {
      if (errno == EINTR) continue;
      throw std::runtime_error("poll failed");
    }
    for (const pollfd& p : fds) {
      if (!(p.revents & (POLLIN | POLLHUP | POLLERR))) continue;
      Worker& w = *std::find_if(workers.begin(), workers.end(), [&](const Worker& x) { return x.results == p.fd; });
      size_t k;
      Outcome o;
      if (receiveOutcome(w.results, k, o)) {
        if (!w.pending.empty() && w.pending.front() == k) w.pending.pop_front();
        done[k] = true;
        work.deliver(k, std::move(o));
        handOut(w);
        continue;
      }
      // End of file: the worker is done, or died with cases in hand.
      ::close(w.results);
      w.results = -1;
      if (w.tasks >= 0) ::close(w.tasks), w.tasks = -1;
      int status = 0;
      ::waitpid(w.pid, &status, 0);
      --open;
      if (!w.pending.empty()) {
        done[w.pending.front()] = true;
        work.deliver(w.pending.front(), work.fail(w.pending.front(), {ExitCode::Unsolvable, "",
                                                   "the worker process solving this case " + deathMessage(status), ""}));
        retry.insert(retry.end(), w.pending.begin() + 1, w.pending.end());
        w.pending.clear();
        for (Worker& other : workers) handOut(other);
      }
    }
  }
  for (size_t k = 0; k < n; ++k)  // every worker died
    if (!done[k]) work.deliver(k, work.fail(k, {ExitCode::Unsolvable, "", "no worker process left to solve this case", ""}));
}

}  // namespace robosolve::batch
