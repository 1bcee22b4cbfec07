#pragma once
// Runs the robosolve binary (built beside the tests) and captures its output and exit status.
#include <array>
#include <cstdio>
#include <fstream>
#include <string>
#include <sys/wait.h>

namespace robosolve::testing {

struct RunResult {
  int status = -1;
  std::string out, err;
};

inline std::string slurp(const std::string& path) {
  std::ifstream in(path);
  return std::string(std::istreambuf_iterator<char>(in), {});
}

/// Runs robosolve with `args` (in directory `cwd` when given) and captures stdout, stderr and the status.
inline RunResult runRobosolve(const std::string& args, const std::string& cwd = "") {
  static int counter = 0;
  std::string errFile = "/tmp/robosolve_test_err_" + std::to_string(::getpid()) + "_" + std::to_string(counter++);
  std::string cmd = (cwd.empty() ? "" : "cd '" + cwd + "' && ") + std::string(ROBOSOLVE_BINARY) + " " + args + " 2>" + errFile;
  RunResult r;
  FILE* p = ::popen(cmd.c_str(), "r");
  std::array<char, 4096> buf;
  size_t n;
  while ((n = std::fread(buf.data(), 1, buf.size(), p)) > 0) r.out.append(buf.data(), n);
  int st = ::pclose(p);
  r.status = WIFEXITED(st) ? WEXITSTATUS(st) : -1;
  r.err = slurp(errFile);
  std::remove(errFile.c_str());
  return r;
}

/// Writes text to a fresh temporary file and returns its path.
inline std::string tempCase(const std::string& name, const std::string& text) {
  std::string path = "/tmp/robosolve_case_" + std::to_string(::getpid()) + "_" + name + ".json";
  std::ofstream(path) << text;
  return path;
}

}  // namespace robosolve::testing
