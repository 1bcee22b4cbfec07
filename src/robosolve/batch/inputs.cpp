#include "robosolve/batch/inputs.hpp"

#include <algorithm>
#include <filesystem>
#include <istream>
#include <streambuf>

#include <unistd.h>

namespace robosolve::batch {

namespace fs = std::filesystem;

std::vector<std::string> expandPaths(const std::vector<std::string>& args, bool directories) {
  std::vector<std::string> out;
  for (const std::string& a : args) {
    std::error_code ec;
    if (a == "-" || !directories || !fs::is_directory(a, ec)) {
      out.push_back(a);
      continue;
    }
    std::vector<std::string> found;
    for (auto it = fs::recursive_directory_iterator(a, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec)) {
      std::error_code kind;
      // a subdirectory that cannot be read is one failing input of its own; the readable rest is still solved
      if (it->is_directory(kind) && ::access(it->path().c_str(), R_OK | X_OK) != 0) {
        it.disable_recursion_pending();
        found.push_back(it->path().string());
        continue;
      }
      if (it->path().extension() == ".json" && it->is_regular_file(kind)) found.push_back(it->path().string());
    }
    if (found.empty()) found.push_back(a);  // fails to load: "is a directory" names it
    std::sort(found.begin(), found.end());
    out.insert(out.end(), found.begin(), found.end());
  }
  return out;
}

namespace {

std::string readAll(std::FILE* in, std::size_t maxBytes) {
  // the same limit as a file's (io::readCaseText), read through a stream over the C file
  struct FileBuf : std::streambuf {
    std::FILE* f;
    char buf[65536];
    explicit FileBuf(std::FILE* file) : f(file) {}
    int_type underflow() override {
      const std::size_t n = std::fread(buf, 1, sizeof buf, f);
      if (n == 0) return traits_type::eof();
      setg(buf, buf, buf + n);
      return traits_type::to_int_type(buf[0]);
    }
  } fb(in);
  std::istream stream(&fb);
  return io::readCaseText(stream, maxBytes);
}

std::string stemOf(const std::string& file) { return file == kStdinName ? "stdin" : fs::path(file).stem().string(); }

}  // namespace

Batch loadBatch(const std::vector<std::string>& paths, std::FILE* standardInput, std::size_t maxBytes) {
  Batch b;
  bool stdinRead = false;
  for (const std::string& path : paths) {
    const std::string file = path == "-" ? kStdinName : path;
    try {
      if (path == "-") {
        std::string text = stdinRead ? "" : readAll(standardInput, maxBytes);
        stdinRead = true;
        b.files.push_back(io::parseCaseFile(file, text));
      } else {
        b.files.push_back(io::loadCaseFile(path, maxBytes));
      }
      const io::CaseFile& f = b.files.back();
      for (const io::Node& root : io::casesOf(f)) {
        const std::string i = root.path().empty() ? "" : "-" + root.path().substr(1, root.path().size() - 2);
        b.items.push_back({file, root, std::nullopt, file + root.path(), stemOf(file) + i});
      }
    } catch (const Error& e) {
      b.items.push_back({file, std::nullopt, Failure::of(e), file, stemOf(file)});
    }
  }
  b.singleObject = paths.size() == 1 && b.items.size() == 1 && b.items[0].root && b.items[0].root->path().empty();
  return b;
}

}  // namespace robosolve::batch
