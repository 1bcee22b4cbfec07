#pragma once
// Case files: JSON reading with JSON-path errors, scalars and values, q (the robot blocks: io/robot, io/dh_table).
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/io/fields.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::io {

using core::ex;

/// A JSON value and its path in the case file ("robot.joints[2].m"). Every accessor throws
/// InputError naming the path.
class Node {
 public:
  Node(const nlohmann::json& j, std::string path) : j_(&j), path_(std::move(path)) {}
  const std::string& path() const { return path_; }
  const nlohmann::json& json() const { return *j_; }

  bool has(const std::string& key) const;
  Node at(const std::string& key) const;                 // required field
  std::optional<Node> find(const std::string& key) const;  // optional field
  Node at(size_t i) const;
  size_t size() const;  // array length (requires an array)
  std::string childPath(const std::string& key) const;

  /// Fails on any field not in `allowed` (typos must not be silently ignored).
  void allowOnly(const std::vector<std::string>& allowed) const;
  /// The same with a field table: a field whose `needs` is absent is unknown too.
  void allowOnly(const Table& table) const;
  void requireObject() const;
  void requireArray() const;

  ex scalar() const;  // a number or an expression string
  double number() const;  // a number, or an expression that evaluates to one (no free symbols)
  std::string string() const;
  bool boolean() const;
  long integer() const;
  std::vector<ex> scalars() const;                  // an array of scalars
  std::vector<std::vector<ex>> scalarMatrix() const;  // an array of equal-length arrays of scalars

 private:
  const nlohmann::json* j_;
  std::string path_;
};

/// "got true", "got an object", ... for messages.
std::string describe(const nlohmann::json& j);

/// The one message for a per-joint list of the wrong length, "expected 3 entries (one per joint), got 2"
/// (`noun` "columns" for a matrix's columns; `oneForAll`: "... or one for all" where a single scalar is allowed).
InputError jointCountError(const std::string& path, int joints, std::size_t got, bool oneForAll = false,
                           const std::string& noun = "entries");
/// The same for a node: its length, or what it is when it is no array ("expected an array of 3 entries ...").
InputError jointCountError(const Node& n, int joints, bool oneForAll = false);
/// Throws jointCountError unless n is an array of `joints` entries.
void requireJointEntries(const Node& n, int joints);
/// A case's number of joints n (from `where`: robot.joints, q, a J's columns, model.M) is at most
/// core::kMaxJoints: InputError "at most 1000 joints, got 3500" naming `where` otherwise.
void requireJointCount(std::size_t n, const std::string& where);
/// A robot motion's duration (trajectory's T, constrained's period) lies in [1e-6, 1e6] s: beyond, its derivatives
/// (T^-2) or t^2 leave double precision. InputError naming `where` otherwise, `note` appended to the message.
void requireDurationRange(double T, const std::string& where, const std::string& note = "");
/// A list of instants where a kind evaluates its symbolic results (trajectory `at`, regressor `motion.times`): an
/// array of at most kMaxInstants entries, each a symbolic evaluation (100,000 took 20 s and 700 MB).
inline constexpr std::size_t kMaxInstants = 1000;
void requireInstantList(const Node& n);
/// What a per-joint field may be besides an array of one entry per joint.
struct JointEntriesAllow {
  bool oneForAll = false;  // one scalar for every joint
  bool nulls = false;      // null entries, or null for all: nullopt (no bound, not counted)
};
/// The entries of a per-joint field, one per joint (the one scalar repeated where oneForAll); the caller reads
/// each as it needs (a number, a parameter). jointCountError otherwise.
std::vector<std::optional<Node>> jointEntries(const Node& n, int joints, JointEntriesAllow allow = {});

/// A robot parameter or a value: a scalar that is not a joint variable (its derivatives would be
/// silently missed). InputError naming the node otherwise.
ex parameter(const Node& n);

/// The fields every problem kind shares.
struct CaseCommon {
  std::string problem, name, description;
  bool siUnits = false;  // "units": "SI"
  core::Values values;
  std::optional<std::vector<ex>> q, qdot;
};

/// The fields a case's root may take from here: problem, name, description, values, q, qdot, coordinates,
/// robot, expect, units (a kind's table picks those it uses with common("q")).
const Table& commonTable();
Field common(const std::string& name);
/// A kind's root table: `fields`, and the fields every case may have ("expect") appended.
Table rootTable(std::string kind, std::string description, std::vector<Field> fields);
/// The entries of a state vector (q, qdot, qddot): scalars without joint variables, except that entry i may be
/// own(i) itself, the variable kept symbolic (q: ["pi/3", "q2"]). InputError naming the entry otherwise.
std::vector<ex> stateEntries(const Node& n, const core::symbol& (*own)(int));

/// Reads "problem", "name", "values", "q", "qdot" (other fields are the problem's). A joint-variable name
/// is no key of "values", except those in `desiredNames` (pdgain: the names qd1..qdn that its "qd" gives
/// as entries, their numbers in "values").
CaseCommon readCommon(const Node& root, const std::vector<std::string>& desiredNames = {});

/// A physical coefficient (a mass, an inertia, a friction coefficient) is nonnegative and finite where it has a
/// numeric value with the case's values: InputError naming `where` ("expected a nonnegative finite mass, got -1").
void requireNonnegative(const ex& e, const core::Values& values, const std::string& where, const char* what);

/// "every length, offset and mass needs a value to draw the robot (missing: l1, m2)": `what` + the list.
std::string missingValuesMessage(const std::string& what, const std::vector<std::string>& missing);

/// Evaluates a scalar (a vector of scalars) to numbers with the case's values; nullopt when symbolic.
std::optional<double> number(const ex& e, const core::Values& values);
std::optional<Eigen::VectorXd> numbers(const std::vector<ex>& v, const core::Values& values);

/// After an evaluation error escaped a solver (GiNaC's "division by zero" while substituting values):
/// the first field of the case whose expression fails the same way with the case's values, as an
/// InputError naming the field, the column and the zero values; nullopt when no field does.
std::optional<InputError> findFailingField(const Node& root);

/// After the term budget was exceeded: the JSON path of the case's expression field whose expansion is the
/// largest (at least 10 terms: one that multiplies out), else "robot.joints" (a chain too long), else "".
std::string largestExpressionField(const Node& root);

/// After a numeric result overflowed: the JSON path of the case's number of the largest size (a JSON number,
/// a number inside an expression string, a value), and that size; nullopt when the case has no number.
std::optional<std::pair<std::string, double>> largestNumberField(const Node& root);

/// A file's cases: a JSON object or an array of them, each with the JSON path of its root ("" or "[2]").
struct CaseFile {
  std::string path;
  nlohmann::json json;
};
/// The largest case file (or standard input) read by default: /dev/zero is no case (`--max-input-mb` raises it).
inline constexpr std::size_t kMaxCaseBytes = 64u << 20;
CaseFile loadCaseFile(const std::string& path, std::size_t maxBytes = kMaxCaseBytes);
/// The text of a case file or of standard input, refused (InputError) beyond maxBytes.
std::string readCaseText(std::istream& in, std::size_t maxBytes = kMaxCaseBytes);
/// The same from text already read (standard input): `path` is the name errors give.
CaseFile parseCaseFile(const std::string& path, const std::string& text);
std::vector<Node> casesOf(const CaseFile& file);

}  // namespace robosolve::io
