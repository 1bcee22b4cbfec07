// A test tool: reads expressions through robosolve's one reader and evaluates them at given values, one per line,
// for the differential test against SymPy (tests/core/reader_sympy_test.py).
//   stdin, first line: the values, "name=p/q name=p/q ..."; then one expression a line.
//   stdout, one line each: "ok <value>" (a real finite number, 17 digits), "refused <message>" (robosolve refuses
//   it as a number at those values: not real, too large, undefined) or "error <message>" (the reader refuses the
//   text).
// With --sympy: no values line; each answer is "sym <symbols, comma-separated>|<the JSON output's string>" or
// "error <message>".
// With --complex: as without, but each value is GiNaC's own numeric value, complex allowed: "c <re> <im>" (for
// locating the node where robosolve's and Python's values part, tests/core/reader_disagreement.py).
#include <cstdio>
#include <iostream>
#include <sstream>
#include <string>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/io/report.hpp"

using namespace robosolve;

namespace {

int printSympy() {
  for (std::string line; std::getline(std::cin, line);) {
    try {
      const std::string s = io::sympyString(core::parseExpression(line, "x"));
      std::set<std::string> names;
      io::addSymbolNames(s, names);
      std::string list;
      for (const auto& n : names) list += (list.empty() ? "" : ",") + n;
      std::cout << "sym " << list << "|" << s << '\n';
    } catch (const Error& err) {
      std::cout << "error " << err.message() << '\n';
    }
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc > 1 && std::string(argv[1]) == "--sympy") return printSympy();
  const bool complexValues = argc > 1 && std::string(argv[1]) == "--complex";
  std::string line;
  if (!std::getline(std::cin, line)) return 2;
  std::vector<std::pair<std::string, core::ex>> raw;
  std::istringstream in(line);
  for (std::string pair; in >> pair;) {
    const auto eq = pair.find('=');
    raw.emplace_back(pair.substr(0, eq), core::parseExpression(pair.substr(eq + 1), "values." + pair.substr(0, eq)));
  }
  const core::Values values = core::resolveValues(raw, "values");
  while (std::getline(std::cin, line)) {
    std::string out;
    try {
      const core::ex e = core::parseExpression(line, "x");
      core::ex v;
      try {
        v = values.subs(e);
        if (complexValues) {
          if (std::string why = core::hugeArgumentProblem(v); !why.empty()) throw std::runtime_error(why);
          const core::ex n = GiNaC::evalf(v);
          if (!GiNaC::is_a<GiNaC::numeric>(n)) throw std::runtime_error("not a number");
          const auto& z = GiNaC::ex_to<GiNaC::numeric>(n);
          std::cout << "c " << GiNaC::real(z) << ' ' << GiNaC::imag(z) << '\n';
          continue;
        }
        std::string why = core::numberProblem(v);
        double x = 0;
        if (why.empty() && !core::toDouble(v, x)) why = "no real finite number";
        char buf[64];
        std::snprintf(buf, sizeof buf, "%.17g", x);
        out = why.empty() ? std::string("ok ") + buf : "refused " + why;
      } catch (const std::exception& err) {
        out = "refused " + core::evaluationFailure(err);
      }
    } catch (const Error& err) {
      out = "error " + err.message();
    } catch (const std::exception& err) {
      out = std::string("crash ") + err.what();
    }
    for (char& c : out)
      if (c == '\n') c = ' ';
    std::cout << out << '\n';
  }
  return 0;
}
