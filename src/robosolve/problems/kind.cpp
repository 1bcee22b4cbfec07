#include "robosolve/problems/kind.hpp"

#include <filesystem>

namespace robosolve::problems {

bool namesFilePerCase(const std::string& value) {
  std::error_code ec;
  return value.find("{}") != std::string::npos || (!value.empty() && value.back() == '/') ||
         std::filesystem::is_directory(value, ec);
}

std::string outputPath(const std::string& value, const std::string& caseName, const std::string& extension) {
  const std::string name = caseName.empty() ? "case" : caseName;
  if (value.find("{}") != std::string::npos) {
    std::string out = value;
    for (size_t p = out.find("{}"); p != std::string::npos; p = out.find("{}", p + name.size()))
      out.replace(p, 2, name);
    return out;
  }
  if (!namesFilePerCase(value)) return value;
  return value + (value.back() == '/' ? "" : "/") + name + extension;
}

}  // namespace robosolve::problems
