#pragma once
// One Report type for every problem kind: ordered sections of named results (symbolic or numeric),
// and three printers that render any Report as text, JSON or LaTeX.
#include <set>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "robosolve/core/expr.hpp"

namespace robosolve::io {

using core::ex;

/// lhs rel rhs: an equation or a condition ("sin(q2) = 0", "l1*cos(q2) + l2 = 0"); rel is "=", "!=", "<", "<=",
/// ">" or ">=".
struct Relation {
  ex lhs;
  std::string rel = "=";
  ex rhs;
};

/// A scalar, vector or matrix of expressions or numbers, or text, or relations (one or a list).
struct Value {
  // Boolean: JSON true/false; Relation: JSON {"lhs", "rel", "rhs"} (exprs holds lhs, rhs pairs, texts the rels)
  enum class Kind { Expr, Number, Integer, Text, Boolean, Relation };
  enum class Shape { Scalar, Vector, Matrix, List };
  Kind kind = Kind::Expr;
  Shape shape = Shape::Scalar;
  int rows = 1, cols = 1;
  bool symmetric = false;  // text output prints the lower half and "symm"
  std::vector<ex> exprs;   // row-major
  Eigen::MatrixXd numbers;
  std::vector<std::string> texts;

  static Value expr(const ex& e);
  static Value exprVector(const std::vector<ex>& v);
  static Value exprMatrix(int rows, int cols, const std::vector<ex>& rowMajor, bool symmetric = false);
  static Value number(double x);
  static Value numberVector(const Eigen::VectorXd& v);
  static Value numberMatrix(const Eigen::MatrixXd& m, bool symmetric = false);
  static Value integer(long k);
  static Value text(const std::string& s);
  static Value boolean(bool b);
  static Value textList(const std::vector<std::string>& items);
  static Value relation(const Relation& r);
  static Value relationList(const std::vector<Relation>& items);
};

/// One named result. `pointer` is its JSON pointer inside "symbolic" or "numeric" ("/M",
/// "/kinetic_energy/links/0"), or inside the case's "steps" or "checks" when it starts with "/steps/"
/// or "/checks/" (the derivation; verdicts such as "holds" and ranks); `label` is what a person reads.
struct Item {
  std::string pointer;
  std::string label;
  Value value;
  bool numeric = false;
  std::string note;  // printed after the value, e.g. "rank 3 < 4: algorithmic singularity"
  bool jsonOnly = false;  // already said by the labels around it ("joint 1: ..."): kept for scripts only
  bool prose = false;     // words, not an expression: JSON "descriptions", never "symbolic"
  std::vector<std::string> units = {};  // "units": "SI": one per entry ("N m", "kg m^2"), printed after the numbers
};

struct Section {
  std::string title;
  std::vector<Item> items;
  std::vector<std::string> notes;
};

struct Report {
  std::string problem, name, description, source;
  std::vector<Section> sections;
  std::vector<std::string> notes;  // remarks about the whole case
  bool siUnits = false;            // the case asks for units ("units": "SI")
  std::vector<bool> prismatic;     // the joint types, where the kind knows them (units of q, tau, M)

  Section& section(const std::string& title);
  void add(const std::string& sectionTitle, Item item);
};

struct PrintOptions {
  int precision = 4;          // decimals of numbers in text and LaTeX
  bool fullNotation = false;  // cos(q2 - q1) instead of c_{2-1}
};

std::string toText(const Report& r, const PrintOptions& opt);
nlohmann::json toJson(const Report& r);
std::string toLatex(const Report& r, const PrintOptions& opt);

/// An expression as a string that SymPy reads as it is (** powers, pi, sqrt(3)), given its symbols (the names of
/// the "symbols" list of the JSON output: parse_expr(s, local_dict={n: Symbol(n) for n in symbols})).
std::string sympyString(const ex& e);

/// Adds the symbol names of `text`, a string of sympyString, to `names`: its identifiers that are not a function
/// name (followed by '(') and not pi.
void addSymbolNames(const std::string& text, std::set<std::string>& names);

}  // namespace robosolve::io
