#include "robosolve/problems/control/gains.hpp"

#include <regex>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"

namespace robosolve::control {

std::vector<ex> Gain::times(const std::vector<ex>& v) const {
  std::vector<ex> out;
  for (int i = 0; i < n; ++i) {
    ex s = 0;
    for (int j = 0; j < n; ++j)
      if (!(*this)(i, j).is_zero()) s += (*this)(i, j) * v[static_cast<size_t>(j)];
    out.push_back(s);
  }
  return out;
}

io::Value Gain::value() const {
  bool symmetric = true;
  for (int i = 0; i < n; ++i)
    for (int j = i + 1; j < n; ++j) symmetric = symmetric && ((*this)(i, j) - (*this)(j, i)).expand().is_zero();
  return io::Value::exprMatrix(n, n, cells, symmetric);
}

Gain Gain::diagonalOf(const std::vector<ex>& d) {
  Gain g;
  g.n = static_cast<int>(d.size());
  g.cells.assign(static_cast<size_t>(g.n * g.n), ex(0));
  for (int i = 0; i < g.n; ++i) g.cells[static_cast<size_t>(i * g.n + i)] = d[static_cast<size_t>(i)];
  return g;
}

namespace {

ex gainEntry(const io::Node& n) {
  const ex e = io::parameter(n);
  for (const auto& s : core::freeSymbols(e))
    if (s.get_name() == "t") throw InputError(n.path(), "t is the time of the desired motion, not a gain");
  return e;
}

InputError shapeError(const io::Node& node, int n) {
  return InputError(node.path(), fmt::format("expected a scalar, {} entries or a {} x {} matrix", n, n, n));
}

// A pole: a real scalar or a string with I ("-1 + 2*I").
ex readPole(const io::Node& node) {
  if (node.json().is_string()) {
    static const std::regex unit("\\bI\\b");
    const std::string text = node.json().get<std::string>();
    if (std::regex_search(text, unit)) {
      const nlohmann::json renamed = std::regex_replace(text, unit, "imaginary_unit_");
      return gainEntry(io::Node(renamed, node.path())).subs(core::sym("imaginary_unit_") == GiNaC::I);
    }
  }
  return gainEntry(node);
}

// Kp_i = p1 p2, Kd_i = -(p1 + p2) per joint; numeric poles are checked (Re < 0, a complex pair conjugate).
void gainsFromPoles(const io::Node& poles, int n, const core::Values& values, std::vector<ex>& kp, std::vector<ex>& kd) {
  poles.requireArray();
  const bool onePair = poles.size() == 2 && !poles.at(0).json().is_array() && !poles.at(1).json().is_array();
  if (!onePair && static_cast<int>(poles.size()) != n)
    throw InputError(poles.path(), fmt::format("expected {} pairs of poles (one pair per joint)", n));
  for (int i = 0; i < n; ++i) {
    const io::Node pair = onePair ? poles : poles.at(static_cast<size_t>(i));
    if (!pair.json().is_array() || pair.size() != 2)
      throw InputError(pair.path(), "expected a pair of poles [p1, p2]: the roots of s^2 + Kd_i s + Kp_i");
    const ex p1 = readPole(pair.at(0)), p2 = readPole(pair.at(1));
    const ex n1 = values.subs(p1).evalf(), n2 = values.subs(p2).evalf();
    if (GiNaC::is_a<GiNaC::numeric>(n1) && GiNaC::is_a<GiNaC::numeric>(n2)) {
      const auto a = GiNaC::ex_to<GiNaC::numeric>(n1), b = GiNaC::ex_to<GiNaC::numeric>(n2);
      if (!(GiNaC::real(a) < 0) || !(GiNaC::real(b) < 0)) throw InputError(pair.path(), "the poles must have negative real part");
      const double scale = std::max(1.0, std::abs(GiNaC::abs(a).to_double()));
      const GiNaC::numeric gap = a - GiNaC::ex_to<GiNaC::numeric>(b.conjugate());
      const bool conjugate = std::abs(GiNaC::real(gap).to_double()) <= 1e-12 * scale &&
                             std::abs(GiNaC::imag(gap).to_double()) <= 1e-12 * scale;
      if ((!GiNaC::imag(a).is_zero() || !GiNaC::imag(b).is_zero()) && !conjugate)
        throw InputError(pair.path(), "complex poles must be conjugate");
    } else if (p1.has(GiNaC::I) || p2.has(GiNaC::I)) {  // conjugate for real symbols: I -> -I
      if (!(p1 - p2.subs(GiNaC::I == -GiNaC::I)).expand().is_zero()) throw InputError(pair.path(), "complex poles must be conjugate");
    }
    kp.push_back((p1 * p2).expand());
    kd.push_back((-(p1 + p2)).expand());
  }
}

// `positive`: a numeric entry must be > 0 (`what` in the message).
std::vector<ex> perJoint(const io::Node& node, int n, const core::Values& values, const char* what = nullptr) {
  std::vector<ex> out;
  for (const auto& e : io::jointEntries(node, n, {.oneForAll = true})) {
    out.push_back(gainEntry(*e));
    if (what)
      if (auto x = io::number(out.back(), values); x && !(*x > 0)) throw InputError(e->path(), std::string(what) + " must be positive");
  }
  return out;
}


}  // namespace

// A gain matrix that is inverted (Kd in Lambda = Kd^-1 Kp): not singular, symbolically or with the case's values.
void requireInvertible(const Gain& k, const core::Values& values, const std::string& path, const char* why) {
  GiNaC::matrix m(static_cast<unsigned>(k.n), static_cast<unsigned>(k.n));
  for (int i = 0; i < k.n; ++i)
    for (int j = 0; j < k.n; ++j) m(static_cast<unsigned>(i), static_cast<unsigned>(j)) = k(i, j);
  const ex det = m.determinant().normal();
  const auto v = io::number(det, values);
  if (det.is_zero() || (v && *v == 0)) throw InputError(path, std::string("the matrix is singular (det = 0): ") + why);
}

Gain readGain(const io::Node& node, int n) {
  if (!node.json().is_array()) return Gain::diagonalOf(std::vector<ex>(static_cast<size_t>(n), gainEntry(node)));
  if (node.size() != static_cast<size_t>(n)) throw shapeError(node, n);
  bool rows = false, scalars = false;
  for (size_t i = 0; i < node.size(); ++i) (node.at(i).json().is_array() ? rows : scalars) = true;
  if (rows && scalars) throw shapeError(node, n);
  if (scalars) {
    std::vector<ex> d;
    for (size_t i = 0; i < node.size(); ++i) d.push_back(gainEntry(node.at(i)));
    return Gain::diagonalOf(d);
  }
  Gain g;
  g.n = n;
  for (size_t i = 0; i < node.size(); ++i) {
    const io::Node row = node.at(i);
    if (row.size() != static_cast<size_t>(n)) throw shapeError(node, n);
    for (size_t j = 0; j < row.size(); ++j) g.cells.push_back(gainEntry(row.at(j)));
  }
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      if (i != j && !g(i, j).is_zero()) g.diagonal = false;
      if (j > i && !(g(i, j) - g(j, i)).expand().is_zero())
        throw InputError(fmt::format("{}[{}][{}]", node.path(), i, j), "a gain matrix must be symmetric");
    }
  return g;
}

Gain inverseTimes(const Gain& kd, const Gain& kp) {
  const int n = kd.n;
  GiNaC::matrix D(static_cast<unsigned>(n), static_cast<unsigned>(n)), P(static_cast<unsigned>(n), static_cast<unsigned>(n));
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      D(static_cast<unsigned>(i), static_cast<unsigned>(j)) = kd(i, j);
      P(static_cast<unsigned>(i), static_cast<unsigned>(j)) = kp(i, j);
    }
  const GiNaC::matrix L = D.inverse().mul(P);
  Gain g;
  g.n = n;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) {
      g.cells.push_back(L(static_cast<unsigned>(i), static_cast<unsigned>(j)).normal());
      if (i != j && !g.cells.back().is_zero()) g.diagonal = false;
    }
  return g;
}

TrackingGains readTrackingGains(const io::Node& root, Law law, int n, const core::Values& values) {
  TrackingGains g;
  const bool kp = root.has("kp"), kd = root.has("kd"), poles = root.has("poles"), omega = root.has("omega");
  if (law == Law::Fbl || law == Law::Impedance) {
    if (kp + poles + omega == 0)
      throw InputError(root.childPath("kp"), "missing field (give \"kp\" and \"kd\", \"poles\" or \"omega\" and \"zeta\")");
    if (kp + poles + omega > 1)
      throw InputError(root.childPath("kp"), "give exactly one of \"kp\" (with \"kd\"), \"poles\" or \"omega\" (with \"zeta\")");
    if (kd && !kp) throw InputError(root.childPath("kd"), "not with \"poles\" or \"omega\" (the gains follow from them)");
    if (root.has("zeta") && !omega) throw InputError(root.childPath("zeta"), "applies with \"omega\" (Kd = 2 zeta omega)");
    if (poles) {
      std::vector<ex> p, d;
      gainsFromPoles(root.at("poles"), n, values, p, d);
      g.kp = Gain::diagonalOf(p);
      g.kd = Gain::diagonalOf(d);
      g.from = "poles";
      return g;
    }
    if (omega) {
      if (!root.has("zeta")) throw InputError(root.childPath("zeta"), "missing field (with omega)");
      const std::vector<ex> w = perJoint(root.at("omega"), n, values, "the natural frequency"),
                            z = perJoint(root.at("zeta"), n, values, "the damping ratio (zeta = 0: poles on the imaginary axis)");
      std::vector<ex> p, d;
      for (int i = 0; i < n; ++i) {
        p.push_back(GiNaC::pow(w[static_cast<size_t>(i)], 2));
        d.push_back(2 * z[static_cast<size_t>(i)] * w[static_cast<size_t>(i)]);
      }
      g.kp = Gain::diagonalOf(p);
      g.kd = Gain::diagonalOf(d);
      g.from = "omega and zeta";
      return g;
    }
  }
  if (law == Law::SlotineLi || law == Law::Adaptive) {
    const bool lambda = root.has("lambda");
    if (!root.has("kd")) throw InputError(root.childPath("kd"), "missing field (the gain Kd of tau = tau_r + Kd s)");
    if (lambda == kp)
      throw InputError(root.childPath("lambda"), "give exactly one of \"lambda\" or \"kp\" (then Lambda = Kd^-1 Kp)");
    g.kd = readGain(root.at("kd"), n);
    if (lambda) {
      g.lambda = readGain(root.at("lambda"), n);
      g.kp = Gain::diagonalOf(std::vector<ex>(static_cast<size_t>(n), ex(0)));  // not used: Kd s carries Lambda
      g.from = "lambda and kd";
    } else {
      g.kp = readGain(root.at("kp"), n);
      requireInvertible(g.kd, values, root.childPath("kd"), "Lambda = Kd^-1 Kp needs Kd^-1");
      g.lambda = inverseTimes(g.kd, g.kp);
      g.lambdaFromKp = true;
      g.from = "kp and kd";
    }
    return g;
  }
  if (!kp) throw InputError(root.childPath("kp"), "missing field (the proportional gain Kp)");
  if (!kd && law != Law::IterativeGravity) throw InputError(root.childPath("kd"), "missing field (with kp)");
  g.kp = readGain(root.at("kp"), n);
  g.kd = kd ? readGain(root.at("kd"), n) : Gain::diagonalOf(std::vector<ex>(static_cast<size_t>(n), ex(0)));
  g.from = "kp and kd";
  return g;
}

}  // namespace robosolve::control
