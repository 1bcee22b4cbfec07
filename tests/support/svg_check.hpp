#pragma once
// Reading robosolve's SVG pictures back in tests: element counts, the texts of a class, and a
// well-formedness check by an independent XML parser (Python's xml.etree, when /usr/bin/python3 exists).
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <regex>
#include <string>
#include <vector>

#include <unistd.h>

namespace robosolve::testing {

inline int countOf(const std::string& text, const std::string& what) {
  int n = 0;
  for (auto p = text.find(what); p != std::string::npos; p = text.find(what, p + what.size())) ++n;
  return n;
}

/// The contents of every <text class="CLS" ...>...</text> (still escaped, as in the file).
inline std::vector<std::string> textsOfClass(const std::string& svg, const std::string& cls) {
  std::vector<std::string> out;
  const std::regex re("<text class=\"" + cls + "\"[^>]*>([^<]*)</text>");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), re); it != std::sregex_iterator(); ++it)
    out.push_back((*it)[1]);
  return out;
}

/// True when python3's XML parser reads the document without error (true when there is no python3,
/// then the caller's structural checks stand alone).
inline bool wellFormedXml(const std::string& svg) {
  if (::access("/usr/bin/python3", X_OK) != 0) return true;
  const std::string path = "/tmp/robosolve_xml_check_" + std::to_string(::getpid()) + ".svg";
  std::ofstream(path) << svg;
  const std::string cmd = "/usr/bin/python3 -c 'import sys, xml.etree.ElementTree as E; E.parse(sys.argv[1])' " + path +
                          " 2>/dev/null";
  const int st = std::system(cmd.c_str());
  std::remove(path.c_str());
  return st == 0;
}

}  // namespace robosolve::testing
