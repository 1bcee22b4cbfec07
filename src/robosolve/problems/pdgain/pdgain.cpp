#include "robosolve/problems/pdgain/sections.hpp"

#include <cmath>
#include <fstream>
#include <limits>
#include <regex>
#include <stdexcept>

#include <Eigen/Eigenvalues>
#include <fmt/format.h>

#include "robosolve/core/budget.hpp"
#include "robosolve/core/compiled_trig.hpp"
#include "robosolve/core/error.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/core/trig_algebra.hpp"
#include "robosolve/core/present.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/model/dynamics.hpp"
#include "robosolve/problems/model_sections.hpp"
#include "robosolve/model/kinematics.hpp"
#include "robosolve/model/size.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/pdgain/simulate.hpp"
#include "robosolve/problems/pdgain/structure.hpp"

namespace robosolve::pdgain {

using core::TrigMatrix;
using core::TrigPoly;
using io::Item;
using io::Value;

std::string childPath(const std::string& root, const std::string& key) { return root.empty() ? key : root + "." + key; }

const core::symbol& unboundedSymbol() { return core::sym("unbounded"); }

std::string fmtNumber(double x) { return fmt::format("{:.6g}", x); }

std::optional<NumericTrigMatrix> numericMatrix(const TrigMatrix& H, const core::Values& values,
                                               std::vector<std::string>& missing) {
  const int n = H.rows;
  // the entries compiled (core/compiled_trig), their terms grouped by harmonic and prismatic powers
  std::map<std::tuple<core::AngleCoeffs, bool, std::vector<int>>, Eigen::MatrixXd> acc;
  bool ok = true;
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < H.cols; ++j) {
      const auto entry = core::compile(H(i, j), values, &missing);
      if (!entry) {
        ok = false;
        continue;
      }
      for (const core::CompiledTerm& t : entry->terms) {
        core::AngleCoeffs angle(n, 0);
        for (const auto& [v, a] : t.angle) angle[v] = static_cast<int>(std::lround(a));
        std::vector<int> powers(n, 0);
        for (const auto& [v, e] : t.qPowers) powers[v] = e;  // prismatic positions (canonical form)
        auto k = std::make_tuple(angle, t.wave == 2, powers);
        auto it = acc.find(k);
        if (it == acc.end()) it = acc.emplace(k, Eigen::MatrixXd::Zero(n, H.cols)).first;
        it->second(i, j) += t.c;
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

// ---------------------------------------------------------------------------------------- solving

bool isPureNumber(const ex& e) { return core::freeSymbols(e).empty(); }

GravityModel gravityModel(const PdgainCase& c) {
  model::GravityTerms t = c.dh ? model::GravityTerms::fromDH(*c.dh, model::dhKinematics(*c.dh))
                               : model::GravityTerms::fromRobot(c.robot);
  GravityModel m{std::move(t.prismatic), std::move(t.U), std::move(t.g), {}};
  m.H = core::jacobian(m.g, m.inCoef);  // dg/dq, the Hessian of U
  return m;
}

namespace {
problems::Solution solveWithinBudget(const PdgainCase& c, const PdgainOptions& opt);
}  // namespace

/// pdgain's size limit: dg/dq of an n-joint chain has ~n^3 terms, all of them presented and searched; 16
/// joints take a fraction of a second, 50 joints in numbers ~40 s. Above it the case is refused at once.
constexpr int kPdgainJoints = 16;

problems::Solution solvePdgain(const PdgainCase& c, const PdgainOptions& opt) {
  if (c.dof() > kPdgainJoints)
    throw InputError(childPath(c.path, c.dh ? "robot.dh" : "robot.joints"),
                     fmt::format("{} joints: pdgain is solved for chains of at most {} joints (dg/dq has about n^3 "
                                 "terms); use at most {} joints",
                                 c.dof(), kPdgainJoints, kPdgainJoints));
  return solveWithinBudget(c, opt);  // within the registry's term budget
}

namespace {

/// A DH robot's alpha is numeric only (docs/spatial.md, section 7): the support of dg/dq and its prismatic
/// positions, unbounded when one of them has no limits; no closed form, no structured C.
SymbolicAlpha numericOnlyAlpha(const GravityModel& m, const std::map<int, std::array<ex, 2>>& limits, int n) {
  SymbolicAlpha sa;
  sa.numericOnly = true;
  sa.kind = AlphaKind::Bound;
  sa.method = "numeric only for a DH robot: the certified branch and bound";
  sa.support.assign(n, false);
  for (int i = 0; i < n; ++i)
    for (int j = 0; j < n; ++j) sa.support[i] = sa.support[i] || !m.H(i, j).isZero();
  for (int p = 0; p < n; ++p) {
    if (!m.inCoef[p]) continue;
    bool in = false;
    for (const auto& e : m.H.data)
      for (const auto& [k, cf] : e.terms()) in = in || cf.has(core::q(p));
    if (!in) continue;
    sa.prismaticInH.push_back(p);
    if (!limits.count(p)) {
      sa.kind = AlphaKind::Unbounded;
      sa.method = fmt::format("q{} enters dg/dq and has no limits: ||dg/dq|| is unbounded", p + 1);
    }
  }
  return sa;
}

problems::Solution solveWithinBudget(const PdgainCase& c, const PdgainOptions& opt) {
  problems::Solution out;
  const int n = c.dof();
  io::Report rep = problems::newReport("pdgain", c.common);
  const problems::Presenter pr = c.dh ? problems::Presenter::forJoints(c.prismatic()) : problems::Presenter(c.robot);
  const problems::Evaluator ev(c.common, n);
  const GravityModel m = gravityModel(c);

  addIntroNotes(rep, c);
  const SymbolicAlpha sa = c.dh ? numericOnlyAlpha(m, c.limits, n)
                                : symbolicAlpha(m.U, m.H, m.inCoef, c.limits, pr.groupBy(), &c.common.values);
  if (opt.steps) addDerivation(rep, c, m, sa, pr);
  addGravitySection(rep, c, m, pr, ev);
  if (c.equilibria || opt.equilibria) problems::addEquilibria(rep, pr, c.common.values, m.g, c.limits, opt.steps);
  addHessianSection(rep, m, pr, ev);
  addSymbolicAlpha(rep, sa, m, n);
  if (sa.kind == AlphaKind::Unbounded) addAffineAlpha(rep, c, m, sa, pr, opt.alpha, opt.steps);
  const NumericAlpha num = sa.kind == AlphaKind::Unbounded ? NumericAlpha{} : addNumericAlpha(rep, c, m, sa, opt.alpha);
  addGainConditions(rep, sa, num, n);
  if (c.kp) addKpCheck(rep, c, sa, num);
  if (c.kd) addKdCheck(rep, c);
  problems::runSimulation(opt.simulate, opt.plot, opt.csv, [&] { addSimulationSection(rep, out.files, c, opt); });
  out.report = std::move(rep);
  return out;
}

std::vector<problems::Flag> pdgainFlags(PdgainOptions& o) {
  return {{"--steps", "show the derivation: U_i, U, g, g(qd), dg/dq, the argument for alpha, the gain conditions", &o.steps, ""},
          {"--equilibria", "also the equilibria: every q where g(q) = 0", &o.equilibria, ""},
          {"--simulate", "simulate the closed loop from the case's q0 (needs kp, kd)", &o.simulate, ""},
          {"--plot", "with --simulate: plot q(t) against qd into this SVG file", &o.plot, "", ".svg"},
          {"--csv", "with --simulate: write t, q(t) into this CSV file", &o.csv, "", ".csv"}};
}

}  // namespace

problems::Kind& kind() {
  static problems::KindOf<PdgainCase, PdgainOptions> k{
      "pdgain", "PD + gravity compensation: g(q), alpha >= ||dg/dq||, minimum K_P", "docs/pdgain.md", readPdgainCase,
      solvePdgain, pdgainFlags, &caseTable()};
  return k;
}

}  // namespace robosolve::pdgain
