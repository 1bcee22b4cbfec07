#include "robosolve/io/report.hpp"

#include <algorithm>
#include <cmath>
#include <map>
#include <regex>
#include <sstream>

#include <fmt/format.h>

#include "robosolve/core/text.hpp"
#include "robosolve/core/trig.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/io/latex.hpp"

namespace robosolve::io {

// ---------------------------------------------------------------------------------------------- Value
Value Value::expr(const ex& e) {
  Value v;
  v.exprs = {e};
  return v;
}
Value Value::exprVector(const std::vector<ex>& e) {
  Value v;
  v.shape = Shape::Vector;
  v.rows = static_cast<int>(e.size());
  v.exprs = e;
  return v;
}
Value Value::exprMatrix(int rows, int cols, const std::vector<ex>& rowMajor, bool symmetric) {
  Value v;
  v.shape = Shape::Matrix;
  v.rows = rows;
  v.cols = cols;
  v.symmetric = symmetric && rows == cols && rows > 1;
  v.exprs = rowMajor;
  return v;
}
Value Value::number(double x) {
  Value v;
  v.kind = Kind::Number;
  v.numbers = Eigen::MatrixXd::Constant(1, 1, x);
  return v;
}
Value Value::numberVector(const Eigen::VectorXd& x) {
  Value v;
  v.kind = Kind::Number;
  v.shape = Shape::Vector;
  v.rows = static_cast<int>(x.size());
  v.numbers = x;
  return v;
}
Value Value::numberMatrix(const Eigen::MatrixXd& m, bool symmetric) {
  Value v;
  v.kind = Kind::Number;
  v.shape = Shape::Matrix;
  v.rows = static_cast<int>(m.rows());
  v.cols = static_cast<int>(m.cols());
  v.symmetric = symmetric && m.rows() == m.cols() && m.rows() > 1;
  v.numbers = m;
  return v;
}
Value Value::integer(long k) {
  Value v;
  v.kind = Kind::Integer;
  v.numbers = Eigen::MatrixXd::Constant(1, 1, static_cast<double>(k));
  return v;
}
Value Value::text(const std::string& s) {
  Value v;
  v.kind = Kind::Text;
  v.texts = {s};
  return v;
}
Value Value::boolean(bool b) {
  Value v;
  v.kind = Kind::Boolean;
  v.numbers = Eigen::MatrixXd::Constant(1, 1, b ? 1.0 : 0.0);
  return v;
}
Value Value::textList(const std::vector<std::string>& items) {
  Value v;
  v.kind = Kind::Text;
  v.shape = Shape::List;
  v.rows = static_cast<int>(items.size());
  v.texts = items;
  return v;
}

Value Value::relationList(const std::vector<Relation>& items) {
  Value v;
  v.kind = Kind::Relation;
  v.shape = Shape::List;
  v.rows = static_cast<int>(items.size());
  for (const auto& r : items) {
    v.exprs.push_back(r.lhs);
    v.exprs.push_back(r.rhs);
    v.texts.push_back(r.rel);
  }
  return v;
}
Value Value::relation(const Relation& r) {
  Value v = relationList({r});
  v.shape = Shape::Scalar;
  return v;
}

Section& Report::section(const std::string& title) {
  for (auto& s : sections)
    if (s.title == title) return s;
  sections.push_back(Section{title, {}, {}});
  return sections.back();
}

void Report::add(const std::string& sectionTitle, Item item) { section(sectionTitle).items.push_back(std::move(item)); }

// ------------------------------------------------------------------------------------------- notation
namespace {

// Index of a joint-variable symbol: q3 -> ("q", 3), th2 -> ("th", 2); 0 when it is not one.
int variableIndex(const std::string& name, std::string& family) {
  const core::IndexedName n = core::splitIndexed(name);
  if ((n.stem != "q" && n.stem != "th") || n.digits.size() > 9) return 0;
  family = n.stem;
  return std::stoi(std::string(n.digits));
}

std::string readableAngle(const core::AngleCoeffs& a, const std::string& family, bool latex) {
  // positive terms first, in joint order, then the negative ones: cos(q2 - q1), cos(th2 + th3)
  std::vector<size_t> order;
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] > 0) order.push_back(i);
  for (size_t i = 0; i < a.size(); ++i)
    if (a[i] < 0) order.push_back(i);
  std::string out;
  for (size_t i : order) {
    int k = a[i];
    std::string var = latex ? fmt::format("{}_{{{}}}", family == "th" ? "\\theta" : family, i + 1)
                            : fmt::format("{}{}", family, i + 1);
    std::string mag = std::abs(k) == 1 ? "" : std::to_string(std::abs(k)) + (latex ? "" : "*");
    if (out.empty())
      out += (k < 0 ? "-" : "") + mag + var;
    else
      out += (k < 0 ? " - " : " + ") + mag + var;
  }
  return out;
}

struct Notation {
  bool latex = false;
  bool full = false;
  std::map<std::string, core::symbol> symbols;            // display name -> symbol
  std::vector<std::pair<std::string, std::string>> legend;  // display name -> meaning
  bool roundedExact = false;  // an exact number of more than 15 digits was printed rounded
  int shifting = 0;           // depth of cos/sin rewrites under way

  struct Recurse : GiNaC::map_function {
    Notation* nt;
    explicit Recurse(Notation* n) : nt(n) {}
    ex operator()(const ex& e) override { return nt->convert(e); }
  };
  ex mapChildren(const ex& e) {
    Recurse r(this);
    return e.map(r);
  }

  // cos(x - pi/2) = sin(x), sin(x + pi) = -sin(x), ...: a quarter-turn shift k pi/2 in the argument is taken out
  static std::optional<ex> withoutQuarterTurns(const ex& e, bool isCos) {
    const ex arg = e.op(0);
    // cos(-x) = cos(x), sin(-x) = -sin(x) where the argument prints with a leading minus and its negative not
    // (cos(-1/2*(3*t^2 - 2*t^3)*pi), as the printer writes 1/2*(2*t^3 - 3*t^2)*pi)
    if (GiNaC::is_a<GiNaC::mul>(arg)) {
      if (formatText(arg, 17).rfind('-', 0) == 0 && formatText(-arg, 17).rfind('-', 0) != 0)
        return isCos ? GiNaC::cos(-arg) : -GiNaC::sin(-arg);
      return std::nullopt;
    }
    if (!GiNaC::is_a<GiNaC::add>(arg)) return std::nullopt;
    GiNaC::numeric c = 0;
    for (const auto& term : arg)
      if (term.is_equal(GiNaC::Pi)) c += 1;
      else if (GiNaC::is_a<GiNaC::mul>(term) && term.nops() == 2)
        for (int k = 0; k < 2; ++k)  // Pi times a number, in either order of the product's operands
          if (term.op(k).is_equal(GiNaC::Pi) && GiNaC::is_a<GiNaC::numeric>(term.op(1 - k)) &&
              GiNaC::ex_to<GiNaC::numeric>(term.op(1 - k)).is_rational())
            c += GiNaC::ex_to<GiNaC::numeric>(term.op(1 - k));
    const GiNaC::numeric twice = 2 * c;
    if (c.is_zero() || !twice.is_integer()) {  // no term opens the angle with a plus (cos(-a - b) = cos(a + b),
                                               // sin(-pi/3 - c t) = -sin(c t + pi/3))
      bool allNegative = true;
      for (const auto& term : arg) allNegative = allNegative && formatText(term, 17).rfind('-', 0) == 0;
      if (allNegative) return isCos ? GiNaC::cos(-arg) : -GiNaC::sin(-arg);
      return std::nullopt;
    }
    if (!twice.is_integer()) return std::nullopt;
    const ex x = (arg - c * GiNaC::Pi).expand() == 0 ? ex(0) : arg - c * GiNaC::Pi;
    if (x.is_zero()) return std::nullopt;  // a number: GiNaC's own value
    const int m = static_cast<int>(GiNaC::mod(twice, 4).to_int());  // x + m pi/2
    const ex cx = GiNaC::cos(x), sx = GiNaC::sin(x);
    static const int cosSign[4] = {1, -1, -1, 1}, sinSign[4] = {1, 1, -1, -1};
    if (isCos) return cosSign[m] * (m % 2 ? sx : cx);
    return sinSign[m] * (m % 2 ? cx : sx);
  }

  // cos/sin of an integer combination of q's (or th's) -> a display symbol c12, s_{2-1}.
  ex convert(const ex& e) {
    bool isCos = GiNaC::is_the_function<GiNaC::cos_SERIAL>(e), isSin = GiNaC::is_the_function<GiNaC::sin_SERIAL>(e);
    if ((isCos || isSin) && shifting < 4)  // (bounded: GiNaC may evaluate a form back)
      if (auto shifted = withoutQuarterTurns(e, isCos); shifted && !shifted->is_equal(e)) {
        ++shifting;
        const ex r = convert(*shifted);
        --shifting;
        return r;
      }
    if (!isCos && !isSin) {
      if (e.nops() == 0) return e;
      return mapChildren(e);
    }
    if (full) return mapChildren(e);  // cos(q2 - q1) as it is
    // the joint variables in the argument: all of one family, q1..qn or th1..thn (symbols robosolve made)
    std::string family;
    int top = 0;
    for (const auto& s : core::freeSymbols(e.op(0))) {
      std::string fam;
      int idx = variableIndex(s.get_name(), fam);
      if (idx == 0 || (!family.empty() && fam != family)) return mapChildren(e);
      family = fam;
      top = std::max(top, idx);
    }
    if (family.empty()) return mapChildren(e);
    auto la = core::linearAngle(e.op(0), family == "q" ? core::qSymbols(top) : core::thSymbols(top), 1);
    if (!la || !la->rest.is_zero()) return mapChildren(e);  // cos(2*q1) reads better than a label
    core::AngleCoeffs a = la->a;
    int sign = 1;
    for (size_t i = a.size(); i-- > 0;) {
      if (a[i] == 0) continue;
      if (a[i] < 0) {
        for (int& k : a) k = -k;
        sign = isSin ? -1 : 1;
      }
      break;
    }
    std::string label = core::angleIndexLabel(a);
    bool plain = label.find_first_of("-,*") == std::string::npos;
    std::string stem = isCos ? "c" : "s";
    std::string name = plain ? stem + label : stem + "_{" + label + "}";
    std::string tex = stem + "_{" + label + "}";
    auto it = symbols.find(name);
    if (it == symbols.end()) {
      it = symbols.emplace(name, core::symbol(name, tex)).first;
      std::string fn = isCos ? (latex ? "\\cos" : "cos") : (latex ? "\\sin" : "sin");
      legend.emplace_back(latex ? tex : name, fmt::format("{}({})", fn, readableAngle(a, family, latex)));
    }
    return sign * it->second;
  }

  std::string legendLine() const {
    if (legend.empty()) return "";
    auto sorted = legend;
    std::sort(sorted.begin(), sorted.end());
    std::string out;
    for (const auto& [n, m] : sorted) out += (out.empty() ? "" : ", ") + n + " = " + m;
    return out;
  }
};

std::string textOf(const ex& e, Notation& nt, int decimals) { return formatText(nt.convert(e), decimals, &nt.roundedExact); }
std::string latexOf(const ex& e, Notation& nt, int decimals) { return formatLatex(nt.convert(e), decimals, &nt.roundedExact); }

constexpr const char* kRoundedExactNote = "exact numbers of more than 15 digits are printed rounded (the JSON output has them exact)";


std::string latexRelation(const std::string& rel) {
  if (rel == "!=") return "\\neq";
  if (rel == "<=") return "\\le";
  if (rel == ">=") return "\\ge";
  return rel;
}

std::vector<std::string> cellTexts(const Value& v, const PrintOptions& opt, Notation& nt, bool latex) {
  std::vector<std::string> cells;
  if (v.kind == Value::Kind::Expr) {
    for (const auto& e : v.exprs) cells.push_back(latex ? latexOf(e, nt, opt.precision) : textOf(e, nt, opt.precision));
  } else if (v.kind == Value::Kind::Text) {
    cells = v.texts;
    for (auto& c : cells) c = withNumbers(c, opt.precision);
    if (!latex)  // a name from the case: its control characters escaped (LaTeX: latexProse does it)
      for (auto& c : cells) c = core::oneLine(c);
  } else if (v.kind == Value::Kind::Boolean) {
    cells.push_back(v.numbers(0, 0) != 0 ? "yes" : "no");  // prose: "feasible: yes" (JSON: true)
  } else if (v.kind == Value::Kind::Relation) {
    for (size_t k = 0; k < v.texts.size(); ++k) {
      const ex &lhs = v.exprs[2 * k], &rhs = v.exprs[2 * k + 1];
      cells.push_back(latex ? latexOf(lhs, nt, opt.precision) + " " + latexRelation(v.texts[k]) + " " + latexOf(rhs, nt, opt.precision)
                            : textOf(lhs, nt, opt.precision) + " " + v.texts[k] + " " + textOf(rhs, nt, opt.precision));
    }
  } else {
    const double scale = noiseScale(v.numbers.data(), v.numbers.size());  // 0, not 6.1232e-17, beside 1
    for (int i = 0; i < v.numbers.rows(); ++i)
      for (int j = 0; j < v.numbers.cols(); ++j)
        cells.push_back(v.kind == Value::Kind::Integer ? fmt::format("{}", static_cast<long>(v.numbers(i, j)))
                                                       : formatNumber(v.numbers(i, j), opt.precision, scale));
  }
  return cells;
}

// An aligned matrix; the lower half and "symm" for symmetric ones; one entry a line when too wide.
std::string textMatrix(const std::string& label, int rows, int cols, const std::vector<std::string>& cells,
                       bool symmetric, bool column) {
  std::vector<size_t> width(cols, 0);
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j)
      if (!symmetric || j <= i) width[j] = std::max(width[j], cells[i * cols + j].size());
  if (symmetric) width[cols - 1] = std::max<size_t>(width[cols - 1], 4);
  size_t total = 4;
  for (auto w : width) total += w + 2;
  std::string out;
  if (total > 110 || (column && total > 110)) {
    out += label + ":\n";
    for (int i = 0; i < rows; ++i)
      for (int j = 0; j < cols; ++j) {
        if (symmetric && j > i) continue;
        std::string idx = column ? fmt::format("{}", i + 1) : fmt::format("{},{}", i + 1, j + 1);
        out += fmt::format("  [{}] = {}\n", idx, cells[i * cols + j]);
      }
    if (symmetric) out += "  (symmetric)\n";
    return out;
  }
  out += label + " =\n";
  for (int i = 0; i < rows; ++i) {
    out += "  [ ";
    for (int j = 0; j < cols; ++j) {
      std::string c = (symmetric && j > i) ? ((i == 0 && j == cols - 1) ? "symm" : "") : cells[i * cols + j];
      out += fmt::format("{:<{}}", c, width[j]);
      out += j + 1 < cols ? "  " : " ]\n";
    }
  }
  return out;
}

// "units": "SI": whether every entry has one unit, then the unit after each scalar or vector entry (a shared
// one after the whole vector), and a line after a matrix.
bool sharedUnit(const std::vector<std::string>& u) {
  return !u.empty() && std::all_of(u.begin(), u.end(), [&](const std::string& x) { return x == u[0]; });
}

std::string matrixUnitsText(const Item& item) {
  const auto& u = item.units;
  if (u.empty() || item.value.shape != Value::Shape::Matrix) return "";
  if (sharedUnit(u)) return "  in " + u[0] + "\n";
  std::string rows;
  for (int i = 0; i < item.value.rows; ++i) {
    std::vector<std::string> row(u.begin() + i * item.value.cols, u.begin() + (i + 1) * item.value.cols);
    rows += (i ? "; " : "") + core::join(row, ", ");
  }
  return "  units by entry: [" + rows + "]\n";
}

// kg m^2 -> \mathrm{kg\,m^{2}}
std::string latexUnit(const std::string& u) {
  std::string out;
  for (size_t i = 0; i < u.size(); ++i) {
    if (u[i] == ' ') out += "\\,";
    else if (u[i] == '^' && i + 1 < u.size()) out += std::string("^{") + u[++i] + "}";
    else out += u[i];
  }
  return "\\mathrm{" + out + "}";
}

// The LaTeX of matrixUnitsText: "in $\mathrm{kg\,m^{2}}$", or the units entry by entry in a matrix.
std::string matrixUnitsLatex(const Item& item) {
  const auto& u = item.units;
  if (u.empty() || item.value.shape != Value::Shape::Matrix) return "";
  if (sharedUnit(u)) return "in $" + latexUnit(u[0]) + "$\n\n";
  std::string rows;
  for (int i = 0; i < item.value.rows; ++i)
    for (int j = 0; j < item.value.cols; ++j)
      rows += latexUnit(u[static_cast<size_t>(i * item.value.cols + j)]) +
              (j + 1 < item.value.cols ? " & " : i + 1 < item.value.rows ? " \\\\ " : "");
  return "units by entry: $\\begin{bmatrix} " + rows + " \\end{bmatrix}$\n\n";
}

std::string textValue(const Item& item, const PrintOptions& opt, Notation& nt) {
  const Value& v = item.value;
  std::vector<std::string> cells = cellTexts(v, opt, nt, false);
  const auto& u = item.units;
  const bool shared = sharedUnit(u) && v.shape == Value::Shape::Vector;
  if (!u.empty() && u.size() == cells.size() && !shared && v.shape != Value::Shape::Matrix)
    for (size_t k = 0; k < cells.size(); ++k) cells[k] += " " + u[k];
  switch (v.shape) {
    case Value::Shape::Scalar:  // a sentence reads "check: J qdot = v holds", a value "T = 1.2961"
      return item.label + (v.kind == Value::Kind::Text || v.kind == Value::Kind::Relation || v.kind == Value::Kind::Boolean ? ": " : " = ") + cells[0] + "\n";
    case Value::Shape::List: {
      if (cells.empty()) return item.label + ": none\n";
      std::string out = item.label + ":\n";
      for (size_t k = 0; k < cells.size(); ++k)  // a relation is numbered: "- lhs" would read as a minus sign
        out += (v.kind == Value::Kind::Relation ? fmt::format("  [{}] ", k + 1) : std::string("  - ")) + cells[k] + "\n";
      return out;
    }
    case Value::Shape::Vector:
      if (v.kind != Value::Kind::Expr) {
        std::string out;
        for (const auto& c : cells) out += (out.empty() ? "" : ", ") + c;
        return item.label + " = (" + out + ")" + (shared ? " " + u[0] : "") + "\n";
      }
      return textMatrix(item.label, v.rows, 1, cells, false, true);
    case Value::Shape::Matrix:
      return textMatrix(item.label, v.rows, v.cols, cells, v.symmetric, false);
  }
  return "";
}

// The symbol names of the strings of a JSON value made by jsonValue from expressions.
void addSymbolsOf(const nlohmann::json& j, std::set<std::string>& names) {
  if (j.is_string()) addSymbolNames(j.get_ref<const std::string&>(), names);
  if (j.is_array())
    for (const auto& x : j) addSymbolsOf(x, names);
  if (j.is_object())  // a relation: its two sides
    for (const char* side : {"lhs", "rhs"})
      if (j.contains(side)) addSymbolsOf(j.at(side), names);
}

nlohmann::json jsonValue(const Value& v) {
  using nlohmann::json;
  auto cell = [&](int i, int j) -> json {
    switch (v.kind) {
      case Value::Kind::Expr:
        return sympyString(v.exprs[i * v.cols + j]);
      case Value::Kind::Number:
        return v.numbers(i, j) == 0 ? 0.0 : v.numbers(i, j);  // never -0.0
      case Value::Kind::Integer:
        return static_cast<long>(v.numbers(i, j));
      case Value::Kind::Text:
        return withNumbers(v.texts[i * v.cols + j], -1);
      case Value::Kind::Boolean:
        return v.numbers(i, j) != 0;
      case Value::Kind::Relation:
        return json{{"lhs", sympyString(v.exprs[2 * i])}, {"rel", v.texts[i]}, {"rhs", sympyString(v.exprs[2 * i + 1])}};
    }
    return nullptr;
  };
  switch (v.shape) {
    case Value::Shape::Scalar:
      return cell(0, 0);
    case Value::Shape::Vector:
    case Value::Shape::List: {
      json a = json::array();
      for (int i = 0; i < v.rows; ++i) a.push_back(cell(i, 0));
      return a;
    }
    case Value::Shape::Matrix: {
      json a = json::array();
      for (int i = 0; i < v.rows; ++i) {
        json row = json::array();
        for (int j = 0; j < v.cols; ++j) row.push_back(cell(i, j));
        a.push_back(row);
      }
      return a;
    }
  }
  return nullptr;
}

// ----------------------------------------------------------------------------------------- LaTeX
// Laid out for the 345 pt text width of article at 10 pt: what is wider is broken over lines.
constexpr double kTextWidth = 345.0;
constexpr double kDisplayWidth = kTextWidth - 40.0;  // air for the estimate's errors

std::string latexNumberCell(const std::string& c) {
  if (c == "none" || c == "inf" || c == "-inf") return "\\text{" + c + "}";
  size_t e = c.find('e');  // 1.2346e+09 -> 1.2346 \cdot 10^{+09}
  return e == std::string::npos ? c : c.substr(0, e) + " \\cdot 10^{" + c.substr(e + 1) + "}";
}

std::vector<std::string> latexCells(const Value& v, const PrintOptions& opt, Notation& nt) {
  std::vector<std::string> cells = cellTexts(v, opt, nt, true);
  if (v.kind == Value::Kind::Number || v.kind == Value::Kind::Integer)
    for (auto& c : cells) c = latexNumberCell(c);
  return cells;
}

// The name of a matrix for its entries: "M_dh(theta) = ..." -> M_{dh}; "" when the label has none.
// The whole name counts: "J_e^#(q)" -> J_e^#, "J_e J_e^T" -> J_e J_e^T, "F^T M F" (not just J_e or F).
std::string entryStem(const std::string& label) {
  static const std::regex name(R"(^([A-Za-z][A-Za-z0-9_^#{}]*(?: [A-Za-z][A-Za-z0-9_^#{}]*){0,3})(?:\(| =|$| \())");
  std::smatch m;
  std::string stem;
  if (std::regex_search(label, m, name)) {
    stem = latexMath(m[1].str());
  } else {
    size_t end = 0;
    while (end < label.size() && (std::isalnum(static_cast<unsigned char>(label[end])) || label[end] == '_')) ++end;
    if (end == 0 || !std::isalpha(static_cast<unsigned char>(label[0]))) return "";
    stem = latexMath(label.substr(0, end));
  }
  // the name before the words: "A on the constraint" is entry [A]_{1,1}; "segment 1 [0, 1]: tau(t)" has none
  if (size_t words = stem.find("\\text"); words != std::string::npos) {
    stem.erase(words);
    while (!stem.empty() && stem.back() == ' ') stem.pop_back();
  }
  return stem;
}

// Rows "lhs &= rhs" of an align*, each rhs broken over lines at its terms when it is too wide.
std::string alignRows(const std::vector<std::pair<std::string, std::string>>& rows) {
  std::string out = "\\begin{align*}\n";
  const std::string brk = " \\displaybreak[1]\\\\\n";  // a long formula may continue on the next page
  for (size_t r = 0; r < rows.size(); ++r) {
    const auto& [lhs, rhs] = rows[r];
    double lhsWidth = latexWidth(lhs) + 14;
    bool own = lhsWidth > 0.45 * kDisplayWidth;  // a long name: the formula starts on the next line
    std::vector<std::string> lines = latexLines(rhs, kDisplayWidth - (own ? 20 : lhsWidth + 10));
    if (own) {  // all in the right column, so that the long name does not push the lines right
      out += "&" + lhs + " = \\\\\n";
      for (size_t k = 0; k < lines.size(); ++k) out += "  &\\quad " + lines[k] + (k + 1 < lines.size() ? brk : "");
    } else {
      for (size_t k = 0; k < lines.size(); ++k)
        out += (k ? "  &\\quad " : lhs + " &= ") + lines[k] + (k + 1 < lines.size() ? brk : "");
    }
    if (r + 1 < rows.size()) out += " \\displaybreak[1]\\\\\n";
  }
  return out + "\n\\end{align*}\n";
}

// lhs rel rhs as rows of an align*: with a short lhs as alignRows does; a wide one broken over lines of its
// own, then "rel rhs" below it, broken likewise.
std::string relationRows(const std::string& lhs, const std::string& rel, const std::string& rhs) {
  if (latexWidth(lhs) + 14 <= 0.45 * kDisplayWidth && rel == "=") return alignRows({{lhs, rhs}});
  if (latexWidth(lhs) + latexWidth(rhs) + 30 <= kDisplayWidth)
    return "\\begin{align*}\n" + lhs + " &" + latexRelation(rel) + " " + rhs + "\n\\end{align*}\n";
  const std::string brk = " \\displaybreak[1]\\\\\n";
  std::string out = "\\begin{align*}\n";
  for (const auto& line : latexLines(lhs, kDisplayWidth - 20)) out += "&" + line + brk;
  const std::vector<std::string> lines = latexLines(rhs, kDisplayWidth - 40);
  for (size_t k = 0; k < lines.size(); ++k)
    out += (k ? "  &\\qquad " : "&\\quad " + latexRelation(rel) + " ") + lines[k] + (k + 1 < lines.size() ? brk : "");
  return out + "\n\\end{align*}\n";
}

// A matrix in parentheses; array instead of pmatrix beyond amsmath's 10 columns (MaxMatrixCols).
std::string latexMatrix(int rows, int cols, const std::vector<std::string>& cells, bool symmetric) {
  std::string body = cols > 10 ? "\\left(\\begin{array}{@{}*{" + std::to_string(cols) + "}{c}@{}}\n" : "\\begin{pmatrix}\n";
  for (int i = 0; i < rows; ++i) {
    for (int j = 0; j < cols; ++j) {
      std::string c = (symmetric && j > i) ? ((i == 0 && j == cols - 1) ? "\\text{symm}" : "") : cells[i * cols + j];
      body += (j ? " & " : "  ") + c;
    }
    body += i + 1 < rows ? " \\\\\n" : "\n";
  }
  return body + (cols > 10 ? "\\end{array}\\right)" : "\\end{pmatrix}");
}

double latexMatrixWidth(int rows, int cols, const std::vector<std::string>& cells, bool symmetric) {
  double total = 16 + 10.0 * (cols - 1);  // parentheses, 2 \arraycolsep between columns
  for (int j = 0; j < cols; ++j) {
    double w = symmetric && j == cols - 1 ? 22 : 0;
    for (int i = 0; i < rows; ++i)
      if (!symmetric || j <= i) w = std::max(w, latexWidth(cells[i * cols + j]));
    total += w;
  }
  return total;
}

// One item as display mathematics (or prose for text values).
std::string latexItem(const Item& item, const PrintOptions& opt, Notation& nt) {
  const Value& v = item.value;
  if (v.kind == Value::Kind::Relation) {  // "label:" and one display a relation ("=" ones broken as any formula)
    std::string out = latexProse(item.label) + (v.texts.empty() ? ": none\n\n" : ":\n");
    std::vector<std::string> shortOnes;  // short relations share one display: q_2 = 0, \quad q_3 = \pi
    double width = 0;
    for (size_t k = 0; k < v.texts.size(); ++k) {
      const std::string lhs = latexOf(v.exprs[2 * k], nt, opt.precision), rhs = latexOf(v.exprs[2 * k + 1], nt, opt.precision);
      shortOnes.push_back(lhs + " " + latexRelation(v.texts[k]) + " " + rhs);
      width += latexWidth(shortOnes.back()) + 20;
    }
    if (!v.texts.empty() && width <= kDisplayWidth) return out + "\\[\\textstyle " + core::join(shortOnes, ",\\quad ") + "\\]\n";
    for (size_t k = 0; k < v.texts.size(); ++k) {
      const std::string lhs = latexOf(v.exprs[2 * k], nt, opt.precision), rhs = latexOf(v.exprs[2 * k + 1], nt, opt.precision);
      out += relationRows(lhs, v.texts[k], rhs);
    }
    return out;
  }
  if (v.kind == Value::Kind::Text || v.kind == Value::Kind::Boolean) {
    std::vector<std::string> cells = cellTexts(v, opt, nt, true);
    std::string label = latexProse(item.label);
    if (v.shape != Value::Shape::List) {
      std::string body;
      for (const auto& c : cells) body += (body.empty() ? "" : "; ") + latexValueText(c);
      return "\\begin{sloppypar}\n" + label + ": " + body + "\n\\end{sloppypar}\n\n";  // a long sentence breaks
    }
    if (cells.empty()) return label + ": none\n\n";
    std::string out = label + ":\n\\begin{itemize}\n";
    for (const auto& c : cells) out += "\\item " + latexValueText(c) + "\n";
    return out + "\\end{itemize}\n";
  }
  std::vector<std::string> cells = latexCells(v, opt, nt);
  if (!item.units.empty() && item.units.size() == cells.size() && v.shape != Value::Shape::Matrix)
    for (size_t k = 0; k < cells.size(); ++k) cells[k] += "\\," + latexUnit(item.units[k]);
  const std::string lhs = latexMath(item.label);
  const double lhsWidth = latexWidth(lhs) + 14;
  if (v.shape == Value::Shape::Scalar) {
    if (lhsWidth + latexWidth(cells[0]) <= kDisplayWidth) return "\\[\n" + lhs + " = " + cells[0] + "\n\\]\n";
    return alignRows({{lhs, cells[0]}});
  }
  int rows = v.rows, cols = v.shape == Value::Shape::Matrix ? v.cols : 1;
  if (lhsWidth + latexMatrixWidth(rows, cols, cells, v.symmetric) <= kDisplayWidth)
    return "\\[\n" + lhs + " = " + latexMatrix(rows, cols, cells, v.symmetric) + "\n\\]\n";
  // too wide: one entry a line, as the text output does
  std::string stem = entryStem(item.label);
  std::vector<std::pair<std::string, std::string>> entries;
  for (int i = 0; i < rows; ++i)
    for (int j = 0; j < cols; ++j) {
      if (v.symmetric && j > i) continue;
      std::string idx = cols == 1 ? std::to_string(i + 1) : fmt::format("{},{}", i + 1, j + 1);
      entries.emplace_back("\\bigl[" + (stem.empty() ? "\\,\\cdot\\," : stem) + "\\bigr]_{" + idx + "}", cells[i * cols + j]);
    }
  std::string shape = cols == 1 ? core::counted(rows, "entry", "entries") : fmt::format("${} \\times {}$", rows, cols);
  return "$" + lhs + "$ (" + shape + (v.symmetric ? ", symmetric" : "") + "), entry by entry:\n" + alignRows(entries);
}

// "where $c_{2-1} = \cos(q_{2} - q_{1})$, $c_{3} = \cos(q_{3})$." (one formula each, so that lines can break)
std::string latexLegend(const Notation& nt) {
  if (nt.legend.empty()) return "";
  auto sorted = nt.legend;
  std::sort(sorted.begin(), sorted.end());
  std::string out = "where ";
  for (size_t k = 0; k < sorted.size(); ++k) out += (k ? ", $" : "$") + sorted[k].first + " = " + sorted[k].second + "$";
  return out + ".\n\n";
}

}  // namespace

std::string toText(const Report& r, const PrintOptions& opt) {
  // names, sources and notes may come from the case: one line each, control characters escaped
  const auto line = [&](const std::string& s) { return core::oneLine(withNumbers(s, opt.precision)); };
  std::string out = fmt::format("robosolve {}: {}", r.problem, line(r.name.empty() ? r.source : r.name));
  if (!r.name.empty() && !r.source.empty()) out += fmt::format("  ({})", line(r.source));
  out += "\n";
  for (const auto& n : r.notes) out += "  " + line(n) + "\n";
  for (const auto& s : r.sections) {
    out += "\n" + s.title + "\n" + std::string(s.title.size(), '-') + "\n";
    for (const auto& item : s.items) {
      if (item.jsonOnly) continue;
      Notation nt;
      nt.full = opt.fullNotation;
      out += textValue(item, opt, nt) + matrixUnitsText(item);
      if (std::string legend = nt.legendLine(); !legend.empty()) out += "  where " + legend + "\n";
      if (nt.roundedExact) out += std::string("  ") + kRoundedExactNote + "\n";
      if (!item.note.empty()) out += "  " + line(item.note) + "\n";
    }
    for (const auto& n : s.notes) out += "* " + line(n) + "\n";
  }
  return out;
}

nlohmann::json toJson(const Report& r) {
  using nlohmann::json;
  // The same top-level keys for every case of every kind.
  json j = {{"problem", r.problem}, {"name", r.name},        {"description", r.description},
            {"source", r.source},   {"symbolic", json::object()}, {"numeric", json::object()},
            {"checks", json::object()}, {"steps", json::object()}, {"descriptions", json::object()}};
  std::vector<std::string> notes = r.notes;
  std::set<std::string> symbols;  // every free symbol of the expressions: how a script reads them exactly
  for (const auto& s : r.sections) {
    for (const auto& item : s.items) {
      json* part = item.prose ? &j["descriptions"] : item.numeric ? &j["numeric"] : &j["symbolic"];
      std::string pointer = item.pointer;
      for (const char* p : {"steps", "checks"}) {
        const std::string prefix = std::string("/") + p + "/";
        if (pointer.compare(0, prefix.size(), prefix) == 0) {
          part = &j[p];
          pointer = pointer.substr(prefix.size() - 1);
        }
      }
      json& value = (*part)[json::json_pointer(pointer)] = jsonValue(item.value);
      if (item.value.kind == Value::Kind::Expr || item.value.kind == Value::Kind::Relation) addSymbolsOf(value, symbols);
      if (!item.note.empty()) notes.push_back(item.label + ": " + item.note);
    }
    notes.insert(notes.end(), s.notes.begin(), s.notes.end());
  }
  for (auto& n : notes) n = withNumbers(n, -1);
  j["notes"] = notes;
  j["symbols"] = symbols;
  return j;
}

std::string toLatex(const Report& r, const PrintOptions& opt) {
  std::string title = r.name.empty() ? r.source : r.name;
  // a comment line: the name's newlines escaped, or the rest of it would be LaTeX source
  std::string out = fmt::format("% robosolve {}: {}\n", r.problem, core::oneLine(title));
  out += "% needs \\usepackage{amsmath}; laid out for a 345 pt text width (article, 10 pt)\n";
  // notes are paragraphs with formulas in them: sloppypar rather than a line running into the margin
  auto para = [&](const std::string& n) {
    return "\\begin{sloppypar}\n" + latexProse(withNumbers(n, opt.precision)) + "\n\\end{sloppypar}\n\n";
  };
  for (const auto& n : r.notes) out += para(n);
  for (const auto& s : r.sections) {
    out += "\\subsection*{\\raggedright " + latexProse(s.title) + "}\n";  // a long title breaks between words
    for (const auto& item : s.items) {
      if (item.jsonOnly) continue;
      Notation nt;
      nt.latex = true;
      nt.full = opt.fullNotation;
      out += latexItem(item, opt, nt);
      out += matrixUnitsLatex(item);
      out += latexLegend(nt);
      if (nt.roundedExact) out += para(kRoundedExactNote);
      if (!item.note.empty()) out += para(item.note);
    }
    for (const auto& n : s.notes) out += para(n);
  }
  return out;
}

std::string latexDocumentBegin(const std::string& titleTex) {
  // T1 beside the default OT1: the letters only T1 has (ð, þ) are typeset in it (latexProse)
  return "\\documentclass{article}\n\\usepackage[T1,OT1]{fontenc}\n\\usepackage{amsmath}\n\\title{" + titleTex +
         "}\n\\author{robosolve}\n\\date{}\n\\begin{document}\n\\maketitle\n\n";
}

std::string latexDocumentHeading(const Report& r) { return latexProse(r.name.empty() ? r.source : r.name); }

std::string latexDocumentSection(const Report& r, const PrintOptions& opt) {
  return "\\section*{\\raggedright " + latexDocumentHeading(r) + "}\n" + toLatex(r, opt) + "\n";
}

std::string latexDocumentEnd() { return "\\end{document}\n"; }

std::string toLatexDocument(const std::vector<Report>& reports, const PrintOptions& opt) {
  if (reports.size() != 1) {
    std::string out = latexDocumentBegin("robosolve");
    for (const auto& r : reports) out += latexDocumentSection(r, opt);
    return out + latexDocumentEnd();
  }
  const Report& r = reports[0];
  return latexDocumentBegin(latexDocumentHeading(r)) + toLatex(r, opt) + "\n" + latexDocumentEnd();
}

}  // namespace robosolve::io
