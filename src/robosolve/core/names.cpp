#include "robosolve/core/names.hpp"

#include "robosolve/core/reader.hpp"

#include <algorithm>
#include <cctype>
#include <iterator>

namespace robosolve::core {

bool isIdentifierStart(char c) { return std::isalpha(static_cast<unsigned char>(c)) || c == '_'; }
bool isIdentifierChar(char c) { return std::isalnum(static_cast<unsigned char>(c)) || c == '_'; }

bool isIdentifier(const std::string& s) {
  return !s.empty() && isIdentifierStart(s[0]) && std::all_of(s.begin(), s.end(), isIdentifierChar);
}

IndexedName splitIndexed(std::string_view name) {
  size_t k = 0;
  while (k < name.size() && std::isalpha(static_cast<unsigned char>(name[k]))) ++k;
  if (k == 0 || k == name.size()) return {};
  for (size_t i = k; i < name.size(); ++i)
    if (!std::isdigit(static_cast<unsigned char>(name[i]))) return {};
  return {name.substr(0, k), name.substr(k)};
}

bool isJointVariable(const std::string& name) {
  const std::string_view stem = splitIndexed(name).stem;
  return stem == "q" || stem == "dq" || stem == "ddq" || stem == "th" || stem == "qd" || stem == "dqr" ||
         stem == "ddqr";
}

bool isExamNotation(const std::string& name) {
  const IndexedName n = splitIndexed(name);
  return (n.stem == "c" || n.stem == "s") && n.digits.find('0') == std::string_view::npos;
}

namespace {

// Python's keywords and constants: SymPy's parser cannot read them as names.
bool isPythonKeyword(const std::string& name) {
  static const char* const keywords[] = {
      "False", "None",   "True",    "__debug__", "and",   "as",       "assert", "async", "await",
      "break", "class",  "continue", "def",      "del",   "elif",     "else",   "except", "finally",
      "for",   "from",   "global",  "if",        "import", "in",      "is",     "lambda", "nonlocal",
      "not",   "or",     "pass",    "raise",     "return", "try",     "while",  "with",   "yield",
  };
  return std::find(std::begin(keywords), std::end(keywords), name) != std::end(keywords);
}

// The names of SymPy's classes that parse_expr writes into the code it evaluates (auto_number, auto_symbol):
// a symbol of that name in its local_dict would replace them.
bool isParserName(const std::string& name) {
  return name == "Integer" || name == "Float" || name == "Rational" || name == "Symbol" || name == "Function";
}

}  // namespace

bool isReservedName(const std::string& name) {
  return isPythonKeyword(name) || isParserName(name) || name == "e" || name == "E" || name == "pi" ||
         name == "Pi" || functionArity(name) > 0;
}

std::string symbolNameProblem(const std::string& name) {
  const std::string quoted = "'" + name + "' cannot be a symbol: ";
  if (isPythonKeyword(name)) return quoted + "it is a Python keyword (SymPy, which reads the JSON output, cannot read it as a name)";
  if (isParserName(name)) return quoted + "SymPy's parser, which reads the JSON output, uses that name for its numbers and symbols";
  if (name == "e" || name == "E")
    return quoted + "SymPy reads it as Euler's number (write exp(1) for the number, or choose another name)";
  if (name == "pi" || name == "Pi") return quoted + "pi is the constant (write pi for it, or choose another name)";
  if (functionArity(name) > 0) return quoted + "it is a function of the expression grammar (write " + name + "(x))";
  if (isExamNotation(name))
    return "'" + name + "' is how the output writes " + (name[0] == 'c' ? "cos" : "sin") +
           " of joint angles (c12 = cos(q1 + q2)): write cos(...)/sin(...) or choose another name";
  return "";
}

std::string parameterNameProblem(const std::string& name) {
  if (!isIdentifier(name)) return "not a symbol name";
  return symbolNameProblem(name);
}

}  // namespace robosolve::core
