#include "robosolve/problems/pdgain/pdgain.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/pdgain/simulate.hpp"
#include "robosolve/problems/pdgain/structure.hpp"

namespace robosolve::pdgain {

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

namespace {

std::string childPath(const std::string& root, const std::string& key) { return root.empty() ? key : root + "." + key; }

/// The word "unbounded" as a symbol, so that it sits in expression vectors (JSON: "unbounded").
const core::symbol& unboundedSymbol() {
  static const core::symbol s("unbounded", "\\text{unbounded}");
  return s;
}

std::string fmtNumber(double x) { return fmt::format("{:.6g}", x); }

/// dg/dq with the case's values as a numeric trigonometric matrix; nullopt (and the symbols without a
/// value in `missing`) when a coefficient is not a number once the prismatic positions are factored out.
std::optional<NumericTrigMatrix> numericMatrix(const TrigMatrix& H, const core::Values& values,
                                               const std::vector<bool>& inCoef, std::vector<std::string>& missing) {
  const int n = H.rows;
  std::map<std::tuple<core::AngleCoeffs, bool, std::vector<int>>, Eigen::MatrixXd> acc;
  bool ok = true;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < H.cols; ++j)
      for (const auto& [key, c] : H(i, j).terms()) {
        ex v = values.subs(c).expand();
        GiNaC::exvector terms;
        if (GiNaC::is_a<GiNaC::add>(v))
          for (size_t k = 0; k < v.nops(); ++k) terms.push_back(v.op(k));
        else
          terms.push_back(v);
        for (const ex& t : terms) {
          ex rest = t;
          std::vector<int> powers(n, 0);
          for (int p = 0; p < n; ++p) {
            if (!inCoef[p]) continue;
            int d = rest.degree(core::q(p));
            if (d > 0) {
              rest = rest.coeff(core::q(p), d);
              powers[p] = d;
            }
          }
          double x;
          if (!core::toDouble(rest, x)) {
            ok = false;
            for (const auto& s : core::freeSymbols(rest))
              if (std::find(missing.begin(), missing.end(), s.get_name()) == missing.end()) missing.push_back(s.get_name());
            continue;
          }
          auto k = std::make_tuple(key.angle, key.wave == core::Wave::Sin, powers);
          auto it = acc.find(k);
          if (it == acc.end()) it = acc.emplace(k, Eigen::MatrixXd::Zero(n, H.cols)).first;
          it->second(i, j) += x;
        }
      }
  std::sort(missing.begin(), missing.end());
  if (!ok) return std::nullopt;
  NumericTrigMatrix out;
  out.variables = n;
  out.rows = n;
  out.cols = H.cols;
  for (auto& [k, C] : acc) out.terms.push_back({std::get<0>(k), std::get<1>(k), std::get<2>(k), C});
  return out;
}

}  // namespace

PdgainCase readPdgainCase(const io::Node& root) {
  root.allowOnly({"problem", "name", "description", "values", "coordinates", "robot", "q", "qdot", "qd", "limits", "kp",
                  "kd", "q0", "qdot0", "duration"});
  PdgainCase c;
  c.path = root.path();
  c.common = io::readCommon(root);
  io::Node rn = root.at("robot");
  c.robot = io::readRobot(rn, io::readCoordinates(root), /*needMasses=*/true);
  if (!c.robot.gravity)
    throw InputError(rn.childPath("gravity"),
                     "missing field: pdgain needs the acceleration of gravity in the base frame, e.g. [0, \"-g0\"]");
  const int n = c.robot.dof();
  // Masses and inertias are nonnegative: a negative one makes U and M meaningless (and sqrt(c^2 + s^2) complex).
  auto nonnegative = [&](const ex& e, const std::string& where, const char* what) {
    auto x = io::number(e, c.common.values);
    if (x && (!(*x >= 0) || !std::isfinite(*x)))
      throw InputError(where, fmt::format("expected a nonnegative finite {}, got {}", what, fmtNumber(*x)));
  };
  for (int i = 0; i < n; ++i) {
    const auto& j = c.robot.joints[static_cast<size_t>(i)];
    const std::string jp = fmt::format("{}.joints[{}]", rn.path(), i);
    if (j.m) nonnegative(*j.m, jp + ".m", "mass");
    nonnegative(j.I, jp + ".I", "inertia");
  }
  if (c.robot.payload) {
    nonnegative(c.robot.payload->m, rn.childPath("payload") + ".m", "mass");
    nonnegative(c.robot.payload->I, rn.childPath("payload") + ".I", "inertia");
  }
  problems::checkJointVectors(c.common, n, root);
  auto jointVector = [&](const char* key, bool scalarForAll) -> std::optional<std::vector<ex>> {
    auto node = root.find(key);
    if (!node) return std::nullopt;
    if (scalarForAll && !node->json().is_array()) return std::vector<ex>(static_cast<size_t>(n), node->scalar());
    if (!node->json().is_array())
      throw InputError(node->path(), fmt::format("expected an array of {} entries (one per joint), got {}", n,
                                                 io::describe(node->json())));
    auto v = node->scalars();
    if (static_cast<int>(v.size()) != n)
      throw InputError(node->path(), fmt::format("expected {} entries (one per joint), got {}", n, v.size()));
    return v;
  };
  // An entry without symbols must be a finite double ("1e400" is not); symbolic entries stay symbolic.
  auto finiteEntries = [&](const std::optional<std::vector<ex>>& v, const char* key) {
    if (!v) return;
    io::Node node = root.at(key);
    for (size_t i = 0; i < v->size(); ++i) {
      const ex e = c.common.values.subs((*v)[i]);
      if (!core::freeSymbols(e).empty()) continue;
      double x;
      if (!core::toDouble(e, x) || !std::isfinite(x)) {
        const bool scalar = !node.json().is_array();
        throw InputError(scalar ? node.path() : node.at(i).path(),
                         "expected a finite real number, got " + (scalar ? node.json() : node.json()[i]).dump());
      }
    }
  };
  c.qd = jointVector("qd", false);
  c.kp = jointVector("kp", true);
  c.kd = jointVector("kd", true);
  c.q0 = jointVector("q0", false);
  c.qdot0 = jointVector("qdot0", false);
  finiteEntries(c.qd, "qd");
  finiteEntries(c.kp, "kp");
  finiteEntries(c.kd, "kd");
  finiteEntries(c.q0, "q0");
  finiteEntries(c.qdot0, "qdot0");
  if (auto d = root.find("duration")) {
    double T = d->number();
    if (!(T > 0)) throw InputError(d->path(), "expected a positive duration in seconds, got " + io::describe(d->json()));
    c.duration = T;
  }
  if (auto lim = root.find("limits")) {
    lim->requireObject();
    static const std::regex key("^q([1-9][0-9]*)$");
    static const std::regex ident("^[A-Za-z_][A-Za-z0-9_]*$");
    for (auto it = lim->json().begin(); it != lim->json().end(); ++it) {
      // A key that is not a name is quoted (JSON-escaped) in the path, so the message stays on one line.
      const std::string where = std::regex_match(it.key(), ident) ? lim->childPath(it.key())
                                                                 : lim->path() + "[" + nlohmann::json(it.key()).dump() + "]";
      io::Node ln(it.value(), where);
      std::smatch m;
      if (!std::regex_match(it.key(), m, key))
        throw InputError(ln.path(), "expected a joint variable name q1..q" + std::to_string(n));
      const std::string digits = m[1];
      const long j = digits.size() > 9 ? std::numeric_limits<long>::max() : std::stol(digits) - 1;  // no stoi overflow
      if (j >= n) throw InputError(ln.path(), fmt::format("the robot has {} joints", n));
      if (c.robot.joints[j].type != model::JointType::Prismatic)
        throw InputError(ln.path(), fmt::format("joint {} is revolute: limits apply to prismatic joints (the angles "
                                                "range over the whole circle)",
                                                j + 1));
      if (!ln.json().is_array() || ln.size() != 2)
        throw InputError(ln.path(), "expected [lo, hi], got " + io::describe(ln.json()));
      ex lo = ln.at(0).scalar(), hi = ln.at(1).scalar();
      auto a = io::number(lo, c.common.values), b = io::number(hi, c.common.values);
      // Without symbols a limit must be a finite double ("1e400" is not one).
      const auto notFinite = [&](const ex& e, const std::optional<double>& x) {
        return x ? !std::isfinite(*x) : core::freeSymbols(c.common.values.subs(e)).empty();
      };
      if (notFinite(lo, a) || notFinite(hi, b))
        throw InputError(ln.path(), "expected finite limits, got " + ln.json().dump());
      if (a && b && !(*a < *b))
        throw InputError(ln.path(), fmt::format("expected lo < hi, got [{}, {}]", fmtNumber(*a), fmtNumber(*b)));
      c.limits[j] = {lo, hi};
    }
  }
  return c;
}

problems::Solution solvePdgain(const PdgainCase& c, const PdgainOptions& opt) {
  problems::Solution out;
  const model::Robot& robot = c.robot;
  const int n = robot.dof();
  const core::Values& values = c.common.values;
  io::Report rep = problems::newReport("pdgain", c.common);
  problems::Presenter pr(robot);
  problems::Evaluator ev(c.common, n);
  const auto inCoef = model::coefficientVariables(robot);
  const TrigPoly U = model::potentialEnergy(robot);
  const std::vector<TrigPoly> g = model::gradient(U, inCoef);
  const TrigMatrix H = model::jacobianOf(g, inCoef);
  const auto qs = core::qSymbols(n);

  rep.notes.push_back(fmt::format("{} joints ({}), coordinates {}", n, problems::jointTypes(robot),
                                  robot.coordinates == model::Coordinates::Absolute ? "q (absolute link angles)"
                                                                                     : "q (DH joint variables)"));
  rep.notes.push_back("control law tau = K_P (qd - q) - K_D qdot + g(qd), K_P and K_D diagonal and positive; qd is "
                      "globally asymptotically stable when K_P,min > alpha >= ||dg/dq|| for all q");
  if (robot.payload) rep.notes.push_back("the payload at the tip of link " + std::to_string(n) + " is part of U");

  // ---- gravity ----
  const std::string secG = "Gravity";
  rep.add(secG, Item{"/U", "U(q)", pr.scalar(U), false, "U = -sum_i m_i g^T p_ci (payload included)"});
  rep.add(secG, Item{"/g", "g(q)", pr.vector(g), false, "g = (dU/dq)^T"});
  std::optional<std::vector<ex>> qdv;
  if (c.qd) {
    qdv.emplace();
    for (const auto& e : *c.qd) qdv->push_back(values.subs(e));
  }
  {
    std::vector<ex> gqd;
    GiNaC::exmap prism;
    for (int p = 0; p < n; ++p)
      if (inCoef[p]) prism[core::q(p)] = qdv ? (*qdv)[p] : ex(core::qd(p));
    std::vector<core::symbol> qdSyms;
    for (int i = 0; i < n; ++i) qdSyms.push_back(core::qd(i));
    for (const auto& gi : g) {
      TrigPoly p = gi.mapCoefficients([&](const ex& x) { return x.subs(prism).expand(); });
      if (!qdv)
        gqd.push_back(core::presentTrig(p, qdSyms, pr.groupBy()));
      else
        gqd.push_back(core::presentPolynomial(p.atAngles(*qdv).expand(), pr.groupBy()));
    }
    rep.add(secG, Item{"/g_qd", "g(qd)", Value::exprVector(gqd), false,
                       qdv ? "the feedforward at the case's qd" : "the feedforward, in the desired values qd1..qdn"});
    if (qdv) {
      GiNaC::exmap at = values.map;
      for (int i = 0; i < n; ++i) at[qs[i]] = (*qdv)[i];
      Eigen::VectorXd num(n);
      bool ok = true;
      for (int i = 0; i < n && ok; ++i) {
        double x;
        ok = core::toDouble(g[i].toEx(qs).subs(at, GiNaC::subs_options::no_pattern), x);
        num[i] = x;
      }
      if (ok) rep.add(secG, Item{"/g_qd", "g(qd)", Value::numberVector(num), true, ""});
    }
  }
  if (ev.hasQ())
    if (auto v = ev.vector(g)) rep.add(secG, Item{"/g", "g at q", Value::numberVector(*v), true, ev.qNote()});

  // ---- dg/dq ----
  const std::string secH = "Hessian of the potential";
  rep.add(secH, Item{"/dg_dq", "dg/dq", pr.matrix(H, true), false, "d^2U/dq^2, symmetric"});
  if (ev.hasQ())
    if (auto v = ev.matrix(H)) {
      rep.add(secH, Item{"/dg_dq", "dg/dq at q", Value::numberMatrix(*v, true), true, ev.qNote()});
      rep.add(secH, Item{"/dg_dq_norm", "||dg/dq|| at q", Value::number(spectralNorm(*v, true)), true, ""});
    }

  // ---- alpha ----
  const std::string secA = "Bound alpha >= max_q ||dg/dq||";
  SymbolicAlpha sa = symbolicAlpha(U, H, inCoef, c.limits, pr.groupBy(), &values);
  const bool unbounded = sa.kind == AlphaKind::Unbounded;
  rep.add(secA, Item{"/alpha_kind", "alpha_kind", Value::text(alphaKindName(sa.kind)), false, ""});
  if (unbounded)
    rep.add(secA, Item{"/alpha", "alpha", Value::text("unbounded"), false, sa.method});
  else
    rep.add(secA, Item{"/alpha", sa.kind == AlphaKind::Exact ? "alpha" : "alpha (upper bound)", Value::expr(sa.value), false,
                       sa.method});
  if (sa.assumesNonnegative) rep.section(secA).notes.push_back(
        "signs of symbolic coefficients decided with the case's values, assuming nonnegative parameters (masses, "
        "lengths, g0) where there is none");
  if (sa.C) rep.add(secA, Item{"/alpha_matrix", "C (alpha = lambda_max(C))", Value::exprMatrix(n, n, *sa.C, true), false, ""});
  std::vector<std::string> absent;  // joints whose variable does not enter dg/dq
  for (int j = 0; j < n; ++j) {
    bool in = false;
    for (const auto& e : H.data)
      for (const auto& [k, cf] : e.terms()) in = in || k.angle[j] != 0 || (inCoef[j] && cf.has(core::q(j)));
    if (!in) absent.push_back(fmt::format("q{}", j + 1));
  }
  const std::string absentNote = absent.empty() ? "" : core::join(absent, ", ") + " do not enter dg/dq (any value; 0 shown)";
  if (sa.at) rep.add(secA, Item{"/alpha_at", "alpha attained at q", Value::exprVector(*sa.at), false, absentNote});

  std::optional<double> alphaNum, alphaUpper;
  if (!unbounded) {
    std::vector<std::string> missing;
    auto Hn = numericMatrix(H, values, inCoef, missing);
    std::vector<std::optional<std::array<double, 2>>> ranges(static_cast<size_t>(n));
    bool rangesOk = true;
    for (int p : sa.prismaticInH) {
      const auto& lim = c.limits.at(p);
      auto lo = io::number(lim[0], values), hi = io::number(lim[1], values);
      if (!lo || !hi) {
        rangesOk = false;
        for (const auto& e : {lim[0], lim[1]})
          for (const auto& s : core::freeSymbols(values.subs(e))) missing.push_back(s.get_name());
        continue;
      }
      ranges[p] = std::array<double, 2>{*lo, *hi};
    }
    if (Hn && rangesOk) {
      TrigAlphaResult r;
      const std::string numbersPath = childPath(c.path, sa.prismaticInH.empty() ? "robot" : "limits");
      std::optional<std::string> tooLarge;  // more search coordinates than the branch and bound handles
      try {
        r = maximizeTrigNorm(*Hn, ranges, opt.alpha);
      } catch (const TooManyCoordinatesError& e) {
        tooLarge = e.what();
      } catch (const std::invalid_argument& e) {  // curvature bounds that overflow: numbers too large
        throw InputError(numbersPath, std::string("the numeric search for alpha fails with these numbers: ") + e.what());
      }
      if (tooLarge) {
        // The structure still gives the exact maximum: alpha = lambda_max(C) (see structure.hpp).
        std::optional<Eigen::MatrixXd> Cn;
        if (sa.C) {
          Cn = Eigen::MatrixXd(n, n);
          for (int i = 0; i < n && Cn; ++i)
            for (int j = 0; j < n && Cn; ++j)
              if (auto x = io::number((*sa.C)[static_cast<size_t>(i * n + j)], values))
                (*Cn)(i, j) = *x;
              else
                Cn.reset();
        }
        if (Cn && Cn->allFinite()) {
          const double lam = Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd>(*Cn, Eigen::EigenvaluesOnly).eigenvalues().maxCoeff();
          alphaNum = alphaUpper = lam;
          rep.add(secA, Item{"/alpha", "alpha", Value::number(lam), true,
                             "lambda_max(C) with the case's numbers, the exact maximum of ||dg/dq|| by the structure "
                             "above (the branch and bound was not run: " + *tooLarge + ")"});
        } else {
          rep.section(secA).notes.push_back("numeric alpha: not computed (" + *tooLarge + "); the symbolic alpha holds");
        }
      } else {
        if (!std::isfinite(r.search.alpha) || !std::isfinite(r.search.upperBound))
          throw InputError(numbersPath, "||dg/dq|| overflows floating point with these numbers (they are too large)");
        alphaNum = r.search.alpha;
        alphaUpper = r.search.upperBound;
        std::vector<std::string> free;
        for (int j = 0; j < n; ++j)
          if (!r.relevant[j]) free.push_back(fmt::format("q{}", j + 1));
        rep.add(secA, Item{"/alpha", "alpha", Value::number(r.search.alpha), true,
                           fmt::format("global maximum of ||dg/dq|| over {}{}", sa.prismaticInH.empty() ? "all q" : "q within the limits",
                                       r.dimension ? fmt::format(" ({} search coordinates{})", r.dimension,
                                                                 r.angleCoordinates ? ": the independent angles a_t.q" : "")
                                                   : "")});
        std::string atNote = free.empty() ? "" : core::join(free, ", ") + " do not enter dg/dq (any value; 0 shown)";
        if (r.blocks > 1)
          atNote += fmt::format("{}dg/dq is block diagonal ({} blocks on disjoint variables): the variables of the other "
                                "blocks are set to 0",
                                atNote.empty() ? "" : "; ", r.blocks);
        rep.add(secA, Item{"/alpha_at", "alpha attained at q", Value::numberVector(r.q), true, atNote});
        rep.add(secA, Item{"/alpha_upper", "certified upper bound", Value::number(r.search.upperBound), true,
                           fmt::format("||dg/dq|| <= this for every q: branch and bound, {} boxes{}", r.search.boxes,
                                       r.search.converged ? "" : " (stopped at its evaluation budget)")});
        rep.add(secA, Item{"/alpha_evaluations", "evaluations of dg/dq", Value::integer(r.search.evaluations), true, ""});
      }
      if (auto sv = io::number(sa.value, values); sv && alphaNum) {
        const double tol = 1e-7 * std::max(1.0, std::fabs(*alphaNum));
        if (sa.kind == AlphaKind::Exact && std::fabs(*sv - *alphaNum) > tol)
          rep.section(secA).notes.push_back(fmt::format("WARNING: the exact symbolic alpha evaluates to {} but the search "
                                                        "found {}",
                                                        fmtNumber(*sv), fmtNumber(*alphaNum)));
        if (sa.kind == AlphaKind::Bound)
          rep.section(secA).notes.push_back(fmt::format("the closed-form bound evaluates to {} (the true maximum is {})",
                                                        fmtNumber(*sv), fmtNumber(*alphaNum)));
      }
    } else if (missing.empty()) {  // every symbol has a value, yet a coefficient is not a finite number
      throw InputError(childPath(c.path, "robot"),
                       "the coefficients of dg/dq are not finite real numbers with the case's values (too large "
                       "for floating point, or not real)");
    } else {
      std::sort(missing.begin(), missing.end());
      missing.erase(std::unique(missing.begin(), missing.end()), missing.end());
      rep.section(secA).notes.push_back("numeric alpha: needs a value for " + core::join(missing, ", "));
    }
  }

  // ---- gains ----
  const std::string secK = "Proportional gains";
  bool anySupport = false;
  for (bool s : sa.support) anySupport = anySupport || s;
  const ex alphaSym = unbounded ? ex(unboundedSymbol()) : sa.value;
  std::vector<ex> condSym;
  for (int i = 0; i < n; ++i) condSym.push_back(sa.support[i] ? alphaSym : ex(0));
  if (unbounded) {
    rep.add(secK, Item{"/kp_min", "kp_min", Value::text("unbounded"), false, "no constant K_P satisfies the condition"});
    // a script reading "numeric" finds every key
    rep.add(secA, Item{"/alpha", "alpha", Value::text("unbounded"), true, ""});
    rep.add(secK, Item{"/kp_min", "kp_min", Value::text("unbounded"), true, ""});
    rep.add(secK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::exprVector(condSym), true, ""});
  } else {
    std::vector<std::string> relaxed;  // joints whose row and column of dg/dq vanish: K_P,i > 0 is enough
    for (int i = 0; i < n; ++i)
      if (!sa.support[i]) relaxed.push_back(std::to_string(i + 1));
    std::string note = "sufficient: K_P,min > kp_min (K_P,min the smallest diagonal element of K_P)";
    if (anySupport && !relaxed.empty())
      note += fmt::format("; by the per-joint conditions below, joint{} {} need{} only K_P,i > 0", relaxed.size() > 1 ? "s" : "",
                          core::join(relaxed, ", "), relaxed.size() > 1 ? "" : "s");
    rep.add(secK, Item{"/kp_min", "kp_min", Value::expr(anySupport ? alphaSym : ex(0)), false, note});
  }
  rep.add(secK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::exprVector(condSym), false, ""});
  Eigen::VectorXd condNum = Eigen::VectorXd::Zero(n);
  if (alphaNum) {
    for (int i = 0; i < n; ++i) condNum[i] = sa.support[i] ? *alphaNum : 0.0;
    rep.add(secK, Item{"/kp_min", "kp_min", Value::number(anySupport ? *alphaNum : 0.0), true, ""});
    rep.add(secK, Item{"/kp_conditions", "lower bounds (K_P,i > entry i)", Value::numberVector(condNum), true, ""});
  }
  for (int i = 0; i < n; ++i) {
    std::string what = sa.support[i] ? (unbounded ? "unbounded: no global bound" : "alpha")
                                     : fmt::format("0: row and column {} of dg/dq vanish identically", i + 1);
    rep.section(secK).notes.push_back(fmt::format("K_P,{} > {}", i + 1, what));
  }
  if (!sa.prismaticInH.empty() && !unbounded)
    rep.section(secK).notes.push_back("the conditions hold for q within the limits only");

  if (c.kp) {
    std::string verdict = "holds";
    std::vector<std::string> details;
    for (int i = 0; i < n; ++i) {
      auto k = io::number((*c.kp)[i], values);
      std::optional<double> bound;
      if (!sa.support[i])
        bound = 0.0;
      else if (alphaUpper)
        bound = *alphaUpper;  // the certified bound (alpha to within the search tolerance)
      else if (!unbounded)
        bound = io::number(sa.value, values);
      if (sa.support[i] && unbounded) {
        verdict = "fails";
        details.push_back(fmt::format("K_P,{}: no global bound exists", i + 1));
      } else if (!k || !bound) {
        if (verdict == "holds") verdict = "undecided";
        details.push_back(fmt::format("K_P,{}: {} (not a number)", i + 1, !k ? "the gain" : "the bound"));
      } else if (!(*k > *bound)) {
        verdict = "fails";
        details.push_back(fmt::format("K_P,{} = {} is not > {}", i + 1, fmtNumber(*k), fmtNumber(*bound)));
      }
    }
    if (auto kpv = io::numbers(*c.kp, values)) rep.add(secK, Item{"/kp", "K_P (diagonal)", Value::numberVector(*kpv), true, ""});
    rep.add(secK, Item{"/checks/kp", "the condition on K_P", Value::text(verdict), false, core::join(details, ", ")});
  }
  if (c.kd) {
    std::string verdict = "holds";
    for (int i = 0; i < n; ++i) {
      auto k = io::number((*c.kd)[i], values);
      if (!k) {
        if (verdict == "holds") verdict = "undecided";
      } else if (!(*k > 0)) {
        verdict = "fails";
      }
    }
    rep.add(secK, Item{"/checks/kd", "K_D > 0", Value::text(verdict), false, ""});
  }

  // ---- simulation ----
  if (opt.simulate || !opt.plot.empty() || !opt.csv.empty()) {
    const std::string secS = "Closed-loop simulation";
    auto need = [&](bool ok, const char* key, const std::string& what) {
      if (!ok) throw InputError(childPath(c.path, key), "missing field: --simulate needs " + what);
    };
    need(c.kp.has_value(), "kp", "the gains kp and kd");
    need(c.kd.has_value(), "kd", "the gains kp and kd");
    need(c.qd.has_value(), "qd", "the desired configuration qd");
    need(c.q0.has_value(), "q0", "the initial configuration q0");
    auto nr = io::numericRobot(robot, values);
    if (!nr) {
      std::vector<std::string> names;
      for (const auto& j : robot.joints)
        for (const ex& e : {j.l, j.offset, j.dc, j.dcy, j.I, j.m.value_or(0)})
          for (const auto& s : core::freeSymbols(values.subs(e))) names.push_back(s.get_name());
      for (const ex& e : {(*robot.gravity)[0], (*robot.gravity)[1]})
        for (const auto& s : core::freeSymbols(values.subs(e))) names.push_back(s.get_name());
      if (robot.payload)
        for (const ex& e : {robot.payload->m, robot.payload->I})
          for (const auto& s : core::freeSymbols(values.subs(e))) names.push_back(s.get_name());
      std::sort(names.begin(), names.end());
      names.erase(std::unique(names.begin(), names.end()), names.end());
      throw InputError(childPath(c.path, "values"), "--simulate needs a value for every parameter (missing: " + core::join(names, ", ") + ")");
    }
    auto vec = [&](const std::optional<std::vector<ex>>& v, const char* key) {
      auto x = io::numbers(*v, values);
      if (!x) throw InputError(childPath(c.path, key), "--simulate needs numbers");
      return *x;
    };
    SimulationSpec spec;
    spec.qd = vec(c.qd, "qd");
    spec.kp = vec(c.kp, "kp");
    spec.kd = vec(c.kd, "kd");
    spec.q0 = vec(c.q0, "q0");
    if (c.qdot0) spec.qdot0 = vec(c.qdot0, "qdot0");
    if (c.duration) spec.duration = *c.duration;
    Simulation sim;
    try {
      sim = simulatePdGravity(*nr, spec);
    } catch (const SimulationBudgetError& e) {
      throw InputError(childPath(c.path, "duration"), e.what());
    } catch (const std::domain_error& e) {
      throw UnsolvableError(std::string("simulation: ") + e.what());
    } catch (const std::invalid_argument& e) {  // non-finite numbers in qd, kp, kd, q0 (sizes are checked above)
      throw InputError(c.path, std::string("simulation: ") + e.what());
    }
    const double scale = std::max(1.0, spec.qd.norm());
    const bool settled = sim.finalError <= 1e-6 * scale && sim.finalSpeed <= 1e-6 * scale;
    rep.add(secS, Item{"/simulation/duration", "duration [s]", Value::number(spec.duration), true,
                       fmt::format("{} samples, dopri5 (abs/rel tolerance {:g})", sim.t.size(), spec.absTol)});
    rep.add(secS, Item{"/simulation/final_q", "q(T)", Value::numberVector(sim.q.back()), true, ""});
    rep.add(secS, Item{"/simulation/final_error", "||q(T) - qd||", Value::number(sim.finalError), true,
                       settled ? "converged to qd" : "not settled at qd within 1e-6 at the final time"});
    rep.add(secS, Item{"/simulation/final_speed", "||qdot(T)||", Value::number(sim.finalSpeed), true, ""});
    rep.add(secS, Item{"/simulation/max_error", "max_t ||q(t) - qd||", Value::number(sim.maxError), true, ""});
    rep.add(secS, Item{"/simulation/rhs_evaluations", "forward-dynamics evaluations", Value::integer(sim.rhsEvaluations), true, ""});
    if (!opt.csv.empty())
      out.files.push_back({opt.csv, trajectoryCsv(sim), fmt::format("q(t) ({} samples)", sim.t.size())});
    if (!opt.plot.empty()) {
      std::vector<std::string> units;
      for (const auto& j : robot.joints) units.push_back(j.type == model::JointType::Revolute ? "rad" : "m");
      out.files.push_back({opt.plot,
                           trajectoryPlotSvg(sim, spec.qd, units,
                                             c.common.name.empty() ? "PD + gravity compensation" : c.common.name),
                           "plot of q(t) against qd"});
    }
  }
  out.report = std::move(rep);
  return out;
}

namespace {

std::vector<problems::Flag> pdgainFlags(PdgainOptions& o) {
  return {{"--simulate", "simulate the closed loop from the case's q0 (needs kp, kd)", &o.simulate, ""},
          {"--plot", "with --simulate: plot q(t) against qd into this SVG file", &o.plot, ""},
          {"--csv", "with --simulate: write t, q(t) into this CSV file", &o.csv, ""}};
}

}  // namespace

problems::Kind& kind() {
  static problems::KindOf<PdgainCase, PdgainOptions> k{
      "pdgain", "PD + gravity compensation: g(q), alpha >= ||dg/dq||, minimum K_P", "docs/pdgain.md", readPdgainCase,
      solvePdgain, pdgainFlags};
  return k;
}

}  // namespace robosolve::pdgain
