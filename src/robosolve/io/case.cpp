#include "robosolve/io/case.hpp"

#include <algorithm>
#include <climits>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <regex>
#include <set>
#include <sstream>
#include <stdexcept>

#include <fmt/format.h>
#include <unistd.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/robot.hpp"

namespace robosolve::io {

namespace {
constexpr std::size_t kMaxJsonDepth = 256;        // levels of objects and arrays in a case file
}  // namespace

using nlohmann::json;

std::string describe(const json& j) {
  switch (j.type()) {
    case json::value_t::null: return "null";
    case json::value_t::boolean: return j.get<bool>() ? "true" : "false";
    case json::value_t::object: return "an object";
    case json::value_t::array: return "an array";
    case json::value_t::string: return fmt::format("\"{}\"", j.get<std::string>());
    default: return j.dump();
  }
}

std::string Node::childPath(const std::string& key) const { return path_.empty() ? key : path_ + "." + key; }

void Node::requireObject() const {
  if (!j_->is_object()) throw InputError(path_, "expected an object, got " + describe(*j_));
}
InputError jointCountError(const std::string& path, int joints, std::size_t got, bool oneForAll,
                           const std::string& noun) {
  const std::string what = joints != 1 ? noun : noun == "entries" ? "entry" : noun == "columns" ? "column" : noun;
  return InputError(path, fmt::format("expected {} {} (one per joint){}, got {}", joints, what,
                                      oneForAll ? " or one for all" : "", got));
}

InputError jointCountError(const Node& n, int joints, bool oneForAll) {
  if (n.json().is_array()) return jointCountError(n.path(), joints, n.size(), oneForAll);
  return InputError(n.path(), fmt::format("expected an array of {} (one per joint){}, got {}", core::counted(joints, "entry", "entries"),
                                          oneForAll ? " or one for all" : "", describe(n.json())));
}

void requireJointEntries(const Node& n, int joints) {
  if (!n.json().is_array() || static_cast<int>(n.size()) != joints) throw jointCountError(n, joints);
}

void requireJointCount(std::size_t n, const std::string& where) {
  if (n > static_cast<std::size_t>(core::kMaxJoints))
    throw InputError(where, fmt::format("at most {} joints, got {}", core::kMaxJoints, n));
}

void requireDurationRange(double T, const std::string& where, const std::string& note) {
  if (!(T >= 1e-6 && T <= 1e6)) throw InputError(where, fmt::format("expected a duration in [1e-6, 1e6] s, got {}{}", T, note));
}

void requireInstantList(const Node& n) {
  n.requireArray();
  if (n.size() > kMaxInstants)
    throw InputError(n.path(), fmt::format("at most {} instants, got {} (each is a symbolic evaluation)", kMaxInstants, n.size()));
}

std::vector<std::optional<Node>> jointEntries(const Node& n, int joints, JointEntriesAllow allow) {
  const std::size_t count = static_cast<std::size_t>(std::max(joints, 0));
  if (!n.json().is_array()) {
    if (allow.nulls && n.json().is_null()) return std::vector<std::optional<Node>>(count);
    if (allow.oneForAll && !n.json().is_object()) return std::vector<std::optional<Node>>(count, n);
    throw jointCountError(n, joints, allow.oneForAll);
  }
  if (n.size() != count) throw jointCountError(n, joints, allow.oneForAll);
  std::vector<std::optional<Node>> out;
  for (std::size_t i = 0; i < count; ++i) {
    Node e = n.at(i);
    if (allow.nulls && e.json().is_null())
      out.emplace_back(std::nullopt);
    else
      out.emplace_back(e);
  }
  return out;
}

void Node::requireArray() const {
  if (!j_->is_array()) throw InputError(path_, "expected an array, got " + describe(*j_));
}

bool Node::has(const std::string& key) const { return j_->is_object() && j_->contains(key); }

Node Node::at(const std::string& key) const {
  requireObject();
  auto it = j_->find(key);
  if (it == j_->end()) throw InputError(childPath(key), "missing field");
  return Node(*it, childPath(key));
}

std::optional<Node> Node::find(const std::string& key) const {
  requireObject();
  auto it = j_->find(key);
  if (it == j_->end()) return std::nullopt;
  return Node(*it, childPath(key));
}

Node Node::at(size_t i) const {
  requireArray();
  return Node((*j_)[i], fmt::format("{}[{}]", path_, i));
}

size_t Node::size() const {
  requireArray();
  return j_->size();
}

void Node::allowOnly(const std::vector<std::string>& allowed) const {
  requireObject();
  for (auto it = j_->begin(); it != j_->end(); ++it) {
    if (std::find(allowed.begin(), allowed.end(), it.key()) != allowed.end()) continue;
    throw InputError(childPath(it.key()),
                     "unknown field" + core::didYouMean(it.key(), allowed) + " (expected one of: " + core::join(allowed, ", ") + ")");
  }
}

void Node::allowOnly(const Table& table) const {
  requireObject();
  std::vector<std::string> allowed;
  for (const Field& f : table.fields)
    if (f.needs.empty() || j_->contains(f.needs)) allowed.push_back(f.name);
  allowOnly(allowed);
}

const Table& commonTable() {
  static const Table t{"common", "the fields a case's root may take", {
      Field{"problem", String, "the problem kind (the subcommand)"}.required(),
      {"name", String, "a title for the output"},
      {"description", String, "free text, kept in the output"},
      Field{"values", Map, "symbol values: numbers or expressions of other symbols, resolved in any order"}.entries(Scalar),
      {"q", ScalarArray, "the joint configuration, one scalar per joint"},
      {"qdot", ScalarArray, "the joint velocities, one scalar per joint"},
      Field{"coordinates", String, "how the robot's angles are measured: relative (dh, the default) or from the base axis x0"}
          .oneOfStrings({"dh", "absolute"}),
      Field{"robot", Object, "a planar serial chain"}.of(robotTable()),
      {"expect", AnyObject, "an answer to compare with (a student's, an exam's)"},
      Field{"units", String, "SI: the text and LaTeX answers give each number its unit (N m, kg m^2, rad/s, ...); "
                             "absent: numbers alone"}.oneOfStrings({"SI"}),
  }};
  return t;
}

Field common(const std::string& name) {
  const Field* f = commonTable().find(name);
  if (!f) throw std::logic_error("no common field " + name);
  return *f;
}

Table rootTable(std::string kind, std::string description, std::vector<Field> fields) {
  Table t{std::move(kind), std::move(description), std::move(fields)};
  for (const char* always : {"expect", "units"})
    if (!t.find(always)) t.fields.push_back(common(always));
  return t;
}

ex Node::scalar() const {
  if (j_->is_number_integer()) return core::exactNumber(static_cast<long long>(j_->get<long long>()));
  if (j_->is_number_unsigned()) return core::parseExpression(j_->dump(), path_);  // beyond long long
  if (j_->is_number_float()) return core::exactNumber(j_->get<double>());
  if (j_->is_string()) {
    const auto& s = j_->get_ref<const std::string&>();
    if (s.find_first_not_of(" \t") == std::string::npos) throw InputError(path_, "empty expression");
    ex e = core::parseExpression(s, path_);
    // a number must be real and finite: asin(2) and exp(1000) would silently drop numeric results
    if (std::string why = core::numberProblem(e); !why.empty()) throw InputError(path_, "'" + s + "': " + why);
    return e;
  }
  throw InputError(path_, "expected a number or expression, got " + describe(*j_));
}

double Node::number() const {
  ex e = scalar();
  double x;
  if (!core::toDouble(e, x)) throw InputError(path_, "expected a number, got " + describe(*j_));
  return x;
}

std::string Node::string() const {
  if (!j_->is_string()) throw InputError(path_, "expected a string, got " + describe(*j_));
  return j_->get<std::string>();
}

bool Node::boolean() const {
  if (!j_->is_boolean()) throw InputError(path_, "expected true or false, got " + describe(*j_));
  return j_->get<bool>();
}

long Node::integer() const {
  if (!j_->is_number_integer() && !j_->is_number_unsigned())
    throw InputError(path_, "expected an integer, got " + describe(*j_));
  if (j_->is_number_unsigned() && j_->get<unsigned long long>() > static_cast<unsigned long long>(LONG_MAX))
    throw InputError(path_, "integer out of range: " + j_->dump());
  return j_->get<long>();
}

std::vector<ex> Node::scalars() const {
  requireArray();
  std::vector<ex> out;
  for (size_t i = 0; i < j_->size(); ++i) out.push_back(at(i).scalar());
  return out;
}

std::vector<std::vector<ex>> Node::scalarMatrix() const {
  requireArray();
  std::vector<std::vector<ex>> out;
  for (size_t i = 0; i < j_->size(); ++i) {
    Node row = at(i);
    if (!row.json().is_array()) throw InputError(row.path(), "expected a row (an array), got " + describe(row.json()));
    out.push_back(row.scalars());
    if (out.back().size() != out.front().size())
      throw InputError(row.path(), fmt::format("expected {} entries like row 0, got {}", out.front().size(), out.back().size()));
  }
  if (out.empty() || out.front().empty()) throw InputError(path_, "expected a non-empty matrix");
  return out;
}

ex parameter(const Node& n) {
  ex e = n.scalar();
  for (const auto& s : core::freeSymbols(e))
    if (core::isJointVariable(s.get_name()))
      throw InputError(n.path(), s.get_name() + " is a joint variable, not a parameter");
  return e;
}

std::vector<ex> stateEntries(const Node& n, const core::symbol& (*own)(int)) {
  std::vector<ex> v = n.scalars();
  for (size_t i = 0; i < v.size(); ++i)
    for (const auto& s : core::freeSymbols(v[i]))
      if (core::isJointVariable(s.get_name()) && !(v[i].is_equal(own(static_cast<int>(i)))))
        throw InputError(fmt::format("{}[{}]", n.path(), i),
                         fmt::format("{} is a joint variable here: entry {} is a number, an expression of the parameters "
                                     "and t, or {} itself (kept symbolic)",
                                     s.get_name(), i, own(static_cast<int>(i)).get_name()));
  return v;
}

CaseCommon readCommon(const Node& root, const std::vector<std::string>& desiredNames) {
  CaseCommon c;
  c.problem = root.at("problem").string();
  if (auto n = root.find("name")) c.name = n->string();
  if (auto d = root.find("description")) c.description = d->string();
  if (auto u = root.find("units")) {
    if (u->string() != "SI") throw InputError(u->path(), "expected \"SI\" (numbers with their SI units) or no field (numbers alone), got \"" + u->string() + "\"");
    c.siUnits = true;
  }
  if (auto v = root.find("values")) {
    v->requireObject();
    std::vector<std::pair<std::string, ex>> raw;
    for (auto it = v->json().begin(); it != v->json().end(); ++it) {
      std::string where = v->childPath(it.key());
      if (std::string why = core::parameterNameProblem(it.key()); !why.empty()) throw InputError(where, why);
      const bool desired = std::find(desiredNames.begin(), desiredNames.end(), it.key()) != desiredNames.end();
      if (core::isJointVariable(it.key()) && !desired)
        throw InputError(where, it.key() + " is a joint variable: give it in \"q\" (or \"qdot\", \"qd\")");
      raw.emplace_back(it.key(), parameter(Node(it.value(), where)));
    }
    c.values = core::resolveValues(raw, v->path());
    for (const auto& [name, value] : c.values.map)  // a = 2, b = "asin(a)": b is no real number
      if (std::string why = core::numberProblem(value); !why.empty())
        throw InputError(v->childPath(GiNaC::ex_to<core::symbol>(name).get_name()),
                         "'" + core::toString(value) + "' with the other values: " + why);
  }
  if (auto q = root.find("q")) c.q = stateEntries(*q, core::q);
  if (auto qd = root.find("qdot")) c.qdot = stateEntries(*qd, core::dq);
  if (c.q && c.qdot && c.q->size() != c.qdot->size()) {
    // the one of the two that does not match the robot's joints is at fault (a short q, not qdot)
    const nlohmann::json& j = root.json();
    std::optional<std::size_t> joints;
    if (j.contains("robot") && j["robot"].is_object())
      for (const char* key : {"joints", "dh"})
        if (j["robot"].contains(key) && j["robot"][key].is_array()) joints = j["robot"][key].size();
    if (j.contains("model") && j["model"].is_object() && j["model"].contains("M") && j["model"]["M"].is_array())
      joints = j["model"]["M"].size();
    if (joints && *joints > 0 && c.q->size() != *joints)  // (no joints: the robot's reader says so)
      throw jointCountError(root.childPath("q"), static_cast<int>(*joints), c.q->size());
    throw InputError(root.childPath("qdot"), fmt::format("expected {} like q, got {}", core::counted(static_cast<long>(c.q->size()), "entry", "entries"),
                                                         c.qdot->size()));
  }
  return c;
}

void requireNonnegative(const ex& e, const core::Values& values, const std::string& where, const char* what) {
  auto x = number(e, values);
  if (x && (!(*x >= 0) || !std::isfinite(*x)))
    throw InputError(where, fmt::format("expected a nonnegative finite {}, got {}", what, fmt::format("{:.6g}", *x)));
}

namespace {

// The first string or number field under `n` whose expression throws when the values are substituted.
// Case fields nest a few levels deep; `depth` bounds the recursion on hostile nesting.
std::optional<InputError> failingField(const Node& n, const core::Values& values, int depth = 0) {
  const nlohmann::json& j = n.json();
  if (depth > 32) return std::nullopt;
  if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (auto e = failingField(Node(it.value(), n.childPath(it.key())), values, depth + 1)) return e;
    return std::nullopt;
  }
  if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i)
      if (auto e = failingField(n.at(i), values, depth + 1)) return e;
    return std::nullopt;
  }
  if (!j.is_string()) return std::nullopt;
  const std::string& text = j.get_ref<const std::string&>();
  ex e;
  try {
    e = core::parseExpression(text, n.path());
  } catch (const std::exception&) {
    return std::nullopt;  // not an expression (a name, a kind)
  }
  try {
    (void)values.subs(e).evalf();
    return std::nullopt;
  } catch (const std::exception& err) {
    const std::string msg = core::evaluationFailure(err);
    // the column of the first symbol whose value is 0 (1/a with a = 0), else of the first '/'
    std::vector<std::string> zeros;
    std::size_t at = std::string::npos;
    for (const auto& s : core::freeSymbols(e)) {
      const auto v = values.map.find(s);
      if (v == values.map.end() || !v->second.is_zero()) continue;
      zeros.push_back(s.get_name() + " = 0");
      static const std::regex word("[A-Za-z_][A-Za-z0-9_]*");
      for (auto w = std::sregex_iterator(text.begin(), text.end(), word); w != std::sregex_iterator(); ++w)
        if (w->str() == s.get_name()) {
          at = std::min(at, static_cast<std::size_t>(w->position()));
          break;
        }
    }
    if (at == std::string::npos && msg.find("division by zero") == std::string::npos)  // no place to point at
      return InputError(n.path(), fmt::format("cannot evaluate expression '{}' with the values: {}", text, msg));
    if (at == std::string::npos) at = std::min(text.find('/'), text.size());
    return InputError(n.path(),
                      fmt::format("cannot evaluate expression '{}' with the values{}: {} at column {}", text,
                                  zeros.empty() ? "" : " (" + core::join(zeros, ", ") + ")", msg,
                                  core::columnOf(text, at)),
                      core::caretExcerpt(text, at));
  }
}

}  // namespace

std::optional<InputError> findFailingField(const Node& root) {
  try {
    const core::Values values = readCommon(root).values;
    for (auto it = root.json().begin(); it != root.json().end(); ++it)
      if (it.key() != "values")
        if (auto e = failingField(Node(it.value(), root.childPath(it.key())), values)) return e;
  } catch (const std::exception&) {  // readCommon refuses the case: no answer from here
  }
  return std::nullopt;
}

namespace {
// Every leaf of the case outside "expect": a JSON number as itself, an expression string parsed (names and
// keywords that are no expression are skipped).
void forEachLeaf(const Node& n, const std::function<void(const Node&, const ex&)>& visit) {
  const nlohmann::json& j = n.json();
  if (j.is_number()) {
    visit(n, core::exactNumber(j.get<double>()));
  } else if (j.is_string()) {
    ex e;
    try {
      e = core::parseExpression(j.get<std::string>(), n.path());
    } catch (const std::exception&) {  // a name or a keyword, not an expression
      return;
    }
    visit(n, e);
  } else if (j.is_array()) {
    for (std::size_t i = 0; i < j.size(); ++i) forEachLeaf(n.at(i), visit);
  } else if (j.is_object()) {
    for (auto it = j.begin(); it != j.end(); ++it)
      if (it.key() != "expect") forEachLeaf(Node(it.value(), n.childPath(it.key())), visit);
  }
}
}  // namespace

std::optional<std::pair<std::string, double>> largestNumberField(const Node& root) {
  std::optional<std::pair<std::string, double>> best;
  const std::function<void(const ex&, const std::string&)> inExpression = [&](const ex& e, const std::string& path) {
    if (GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_real()) {
      const double size = std::fabs(GiNaC::ex_to<GiNaC::numeric>(e).to_double());
      if (std::isfinite(size) && (!best || size > best->second)) best = {path, size};
    }
    for (size_t i = 0; i < e.nops(); ++i) inExpression(e.op(i), path);
  };
  forEachLeaf(root, [&](const Node& n, const ex& e) { inExpression(e, n.path()); });
  return best;
}

std::string largestExpressionField(const Node& root) {
  std::string where;
  if (auto r = root.find("robot"); r && r->json().is_object())
    where = r->has("dh") ? r->childPath("dh") : r->childPath("joints");
  double largest = 9;
  forEachLeaf(root, [&](const Node& n, const ex& e) {
    if (!n.json().is_string()) return;
    if (const double t = core::estimatedTerms(e); t > largest) {
      largest = t;
      where = n.path();
    }
  });
  return where;
}

std::optional<double> number(const ex& e, const core::Values& values) {
  double x;
  if (!core::toDouble(values.subs(e), x)) return std::nullopt;
  return x;
}

std::optional<Eigen::VectorXd> numbers(const std::vector<ex>& v, const core::Values& values) {
  Eigen::VectorXd out(static_cast<Eigen::Index>(v.size()));
  for (size_t i = 0; i < v.size(); ++i) {
    auto x = number(v[i], values);
    if (!x) return std::nullopt;
    out[static_cast<Eigen::Index>(i)] = *x;
  }
  return out;
}

std::string missingValuesMessage(const std::string& what, const std::vector<std::string>& missing) {
  return missing.empty() ? what : what + " (missing: " + core::join(missing, ", ") + ")";
}

namespace {

// nlohmann keeps the last of duplicate keys; a case file must not say two things about one field. The
// parser's callback sees every key; the stack of open containers gives the duplicate's JSON path.
class DuplicateKeyGuard {
 public:
  bool operator()(int /*depth*/, json::parse_event_t event, json& parsed) {
    using E = json::parse_event_t;
    switch (event) {
      case E::object_start:
      case E::array_start:
        // a case nests a few levels; 100,000 would overflow the stack of nlohmann's recursive destructor
        if (open_.size() >= kMaxJsonDepth)
          throw InputError(path(), fmt::format("nested too deeply (more than {} levels of objects and arrays)",
                                               kMaxJsonDepth));
        open_.push_back({event == E::array_start, {}, {}, 0});
        break;
      case E::object_end:
      case E::array_end:
        open_.pop_back();
        elementDone();
        break;
      case E::key: {
        Container& top = open_.back();
        top.key = parsed.get<std::string>();
        if (!top.keys.insert(top.key).second) throw InputError(path(), "duplicate key (a field may be given once)");
        break;
      }
      case E::value: elementDone(); break;
    }
    return true;
  }

 private:
  struct Container {
    bool array;
    std::set<std::string> keys;
    std::string key;
    std::size_t count;
  };
  void elementDone() {
    if (!open_.empty() && open_.back().array) ++open_.back().count;
  }
  std::string path() const {
    std::string out;
    for (const auto& c : open_) {
      if (c.array)
        out += fmt::format("[{}]", c.count);
      else
        out += (out.empty() ? "" : ".") + (core::isIdentifier(c.key) ? c.key : "[" + json(c.key).dump() + "]");
    }
    return out;
  }
  std::vector<Container> open_;
};

}  // namespace

std::string readCaseText(std::istream& in, std::size_t maxBytes) {
  std::string text;
  char buf[65536];
  while (in.read(buf, sizeof buf) || in.gcount() > 0) {
    if (text.size() + static_cast<std::size_t>(in.gcount()) > maxBytes)  // /dev/zero, a runaway pipe
      throw InputError("", fmt::format("larger than {} MB: a case file is at most that (--max-input-mb raises it)",
                                       maxBytes >> 20));
    text.append(buf, static_cast<std::size_t>(in.gcount()));
  }
  return text;
}

CaseFile loadCaseFile(const std::string& path, std::size_t maxBytes) {
  std::error_code ec;
  if (std::filesystem::is_directory(path, ec))
    throw InputError("", ::access(path.c_str(), R_OK | X_OK) != 0 ? "cannot read the directory (permission denied)"
                                                                  : "is a directory, not a case file");
  if (!std::filesystem::exists(path, ec)) throw InputError("", "no such file");
  std::ifstream in(path, std::ios::binary);
  if (!in) throw InputError("", "cannot open the file");
  return parseCaseFile(path, readCaseText(in, maxBytes));
}

CaseFile parseCaseFile(const std::string& path, const std::string& text) {
  CaseFile f{path, {}};
  try {
    DuplicateKeyGuard guard;
    f.json = json::parse(text, std::ref(guard));
  } catch (const json::exception& e) {  // parse_error, and out_of_range for numbers such as 1e400
    std::string msg = e.what();
    for (const char* k : {"parse error", "number overflow"})
      if (auto p = msg.find(k); p != std::string::npos) {
        msg = msg.substr(p);
        break;
      }
    throw InputError("", "not valid JSON: " + msg);
  }
  if (!f.json.is_object() && !f.json.is_array())
    throw InputError("", "expected a case object or an array of cases, got " + describe(f.json));
  return f;
}

std::vector<Node> casesOf(const CaseFile& file) {
  std::vector<Node> out;
  if (file.json.is_object()) {
    out.emplace_back(file.json, "");
  } else {
    for (size_t i = 0; i < file.json.size(); ++i) out.emplace_back(file.json[i], fmt::format("[{}]", i));
    if (out.empty()) throw InputError("", "the file holds no case");
  }
  return out;
}

}  // namespace robosolve::io
