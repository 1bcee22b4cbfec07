// The report sections of the redundancy requests: numeric.redundancy.<name>.* (docs/redundancy.md, 5.2).
#include <utility>

#include <fmt/format.h>

#include "robosolve/core/linalg.hpp"
#include "robosolve/core/text.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/task_space/redundancy_report.hpp"

namespace robosolve::tasks {

using io::Item;
using io::Value;

namespace {

struct Names {  // qdot / qddot spelled for the level
  std::string x, t, x0;
};

Names namesOf(Level level) {
  return level == Level::Velocity ? Names{"qdot", "v", "qdot0"} : Names{"qddot", "a", "qddot0"};
}

Value integers(const std::vector<int>& zeroBased) {
  Eigen::VectorXd v(static_cast<Eigen::Index>(zeroBased.size()));
  for (std::size_t k = 0; k < zeroBased.size(); ++k) v[static_cast<Eigen::Index>(k)] = zeroBased[k] + 1;
  Value out = Value::numberVector(v);
  out.kind = Value::Kind::Integer;
  return out;
}

std::string methodTitle(const Request& r, Level level) {
  switch (r.method) {
    case Method::Pg: return "projected gradient";
    case Method::Rg: return "reduced gradient";
    case Method::Sns: return level == Level::Velocity ? "saturation in the null space (SNS)"
                                                      : "saturation in the null space (SNS), accelerations";
    case Method::Pinv:
      return r.minimize == Minimize::Qddot ? "weighted pseudoinverse of the accelerations"
                                           : "minimum " + std::string(r.minimize == Minimize::Torque ? "|tau|^2"
                                                                      : r.minimize == Minimize::TorqueMinv ? "tau^T M^-1 tau"
                                                                                                           : "tau^T M^-2 tau");
  }
  return "";
}

/// The formula of the command, in the exam's notation.
std::string formula(const Request& r, const RequestResult& res, Level level) {
  const std::string inv = res.W ? (r.damping > 0 ? "dls_W" : "pinv_W") : (r.damping > 0 ? "dls" : "pinv");
  const std::string pinv = res.W ? "pinv_W" : "pinv";
  if (level == Level::Velocity) {
    if (r.method == Method::Pg) {
      const std::string s = res.bounds && res.scale < 1 ? "s " : "";
      return fmt::format("qdot = {}{}(J) v + (I - {}(J) J) qdot0", s, inv, pinv);
    }
    if (r.method == Method::Rg) return "qdot_b = F^T qdot0, qdot_a = J_a^-1 (v - J_b qdot_b), F = (-J_a^-1 J_b; I)";
    return "SNS: qdot = qdot_N + pinv(J W) (s v - J qdot_N), W: 0 on the saturated joints, qdot_N: their bounds";
  }
  switch (r.minimize) {
    case Minimize::Torque: return "tau = pinv(J M^-1) (a - Jdot qdot + J M^-1 (c + g)), qddot = M^-1 (tau - c - g)";
    case Minimize::TorqueMinv:
      return "tau = J^T (J M^-1 J^T)^-1 (a - Jdot qdot + J M^-1 (c + g)), qddot = M^-1 (tau - c - g)";
    case Minimize::TorqueMinv2: return "tau = M pinv(J) (a - Jdot qdot + J M^-1 (c + g)), qddot = M^-1 (tau - c - g)";
    case Minimize::Qddot: break;
  }
  if (r.method == Method::Sns)
    return "SNS: qddot = qddot_N + pinv(J W) (s a - Jdot qdot - J qddot_N), W: 0 on the saturated joints";
  return fmt::format("qddot = qddot0 + {0}(J) (a - Jdot qdot - J qddot0)", pinv);
}

/// Whether the primary task is executed: the verdict ("holds" or "fails") and, when it fails, why in words.
std::pair<std::string, std::string> taskCheck(const Request& r, const RequestResult& res, const Names& nm) {
  const Eigen::VectorXd e = res.t - res.J * res.x - res.h;
  const double tol = 1e-9 * std::max(1.0, res.t.lpNorm<Eigen::Infinity>());
  if (e.lpNorm<Eigen::Infinity>() <= tol) return {"holds", ""};
  if (res.scale < 1 && (r.method == Method::Sns || res.bounds)) {
    if (!res.feasible) return {"fails", "no scale s in [0, 1] satisfies the bounds (s = 0)"};
    return {"fails", fmt::format("only scaled: the task is executed at s = {} of the desired {}", io::proseNumber(res.scale), nm.t)};
  }
  if (r.damping > 0) return {"fails", fmt::format("approximately only (damped least squares, |error| = {})", io::proseNumber(e.norm()))};
  return {"fails", fmt::format("{} is not in the range of J (rank {} < {}): least squares, |error| = {}", nm.t,
                               core::numericalRank(res.J, res.tol), core::counted(res.J.rows(), "row"), io::proseNumber(e.norm()))};
}

void addSteps(io::Report& rep, const std::string& sec, const std::string& base, const RequestResult& res, const Names& nm) {
  rep.add(sec, Item{"/steps" + base + "/J", "J (stacked primary task)", Value::numberMatrix(res.J), true, ""});
  if (nm.x == "qddot") rep.add(sec, Item{"/steps" + base + "/h", "h = Jdot qdot", Value::numberVector(res.h), true, ""});
  if (res.sns) {
    for (std::size_t k = 0; k < res.sns->iterations.size(); ++k) {
      const SnsIteration& it = res.sns->iterations[k];
      const std::string b = fmt::format("/steps{}/iterations/{}", base, k);
      rep.add(sec, Item{b + "/" + nm.x, fmt::format("iteration {}: {}", k + 1, nm.x), Value::numberVector(it.x), true,
                        it.saturated < 0 ? "within the bounds (or the best scaling returned)"
                                         : fmt::format("scaling factor {}; joint {} saturated next", io::proseNumber(it.factor),
                                                       it.saturated + 1)});
    }
  }
}

void addRequest(io::Report& rep, const LevelContext& ctx, const Request& r, const RequestResult& res, bool steps) {
  const Names nm = namesOf(ctx.level);
  const std::string sec = fmt::format("Redundancy \"{}\": {} (task {})", r.name, methodTitle(r, ctx.level), r.task.text);
  const std::string base = "/redundancy/" + r.name;
  auto num = [&](const std::string& key, const std::string& label, Value v, const std::string& note = "") {
    rep.add(sec, Item{base + "/" + key, label, std::move(v), true, note});
  };
  num("method", "method", Value::text(methodName(r.method)));
  num("task", "primary task", Value::text(r.task.text));
  if (r.minimize != Minimize::Qddot) num("minimize", "minimize", Value::text(minimizeName(r.minimize)));
  if (steps) addSteps(rep, sec, base, res, nm);
  if (res.objective) {
    rep.add(sec, Item{base + "/H", "H(q)", Value::expr(res.objective->H), false, ""});
    rep.add(sec, Item{base + "/grad_H", "grad H(q)", Value::exprVector(res.objective->grad), false, ""});
    num("H", "H at q", Value::number(res.objective->value));
    num("grad_H", "grad H at q", Value::numberVector(res.objective->gradient));
  }
  if (res.W) num("weights", "W", Value::numberMatrix(*res.W, true));
  if (res.rank) num("rank", "rank J W^(-1/2)", Value::integer(*res.rank));
  if (res.x0) num(nm.x0, nm.x0 + " (preferred)", Value::numberVector(*res.x0));
  if (res.rg) {
    num("split/a", "q_a (joints of J_a)", integers(res.rg->a));
    num("split/b", "q_b", integers(res.rg->b));
    num("det_Ja", "det J_a", Value::number(res.rg->detJa));
    num("qdot_b", "qdot_b = F^T qdot0", Value::numberVector(res.rg->xb));
    if (res.reducedGradient) num("reduced_gradient", "F^T grad H (reduced gradient)", Value::numberVector(*res.reducedGradient));
  }
  if (res.P) num("projector", "P = I - J_W# J", Value::numberMatrix(*res.P));
  if (res.xTask) num(nm.x + "_task", nm.x + "_task", Value::numberVector(*res.xTask));
  if (res.xNull) num(nm.x + "_null", nm.x + "_null (in ker J)", Value::numberVector(*res.xNull));
  if (res.bounds) {
    num("bounds/min", nm.x + " min (effective)", Value::numberVector(res.bounds->lo));
    num("bounds/max", nm.x + " max (effective)", Value::numberVector(res.bounds->hi));
    num("scale", "task scale s", Value::number(res.scale));
    num("feasible", "feasible", Value::boolean(res.feasible));
  }
  if (res.sns) num("saturated", "saturated joints", integers(res.sns->saturated));
  num(nm.x, nm.x, Value::numberVector(res.x), formula(r, res, ctx.level));
  num(nm.x + "_norm", "|" + nm.x + "|", Value::number(res.x.norm()));
  if (res.tau) {
    num("tau", "tau = M " + nm.x + " + c + g", Value::numberVector(*res.tau));
    num("tau_norm", "|tau|", Value::number(res.tau->norm()));
  }
  for (const auto& t : ctx.tasks) {
    const std::string lbl = ctx.level == Level::Velocity ? fmt::format("e_{0} = v_{0} - J_{0} qdot", t.name)
                                                         : fmt::format("e_{0} = a_{0} - J_{0} qddot - Jdot_{0} qdot", t.name);
    num("errors/" + t.name, lbl, Value::numberVector(res.errors.at(t.name)));
  }
  for (const auto& t : ctx.tasks)
    num("error_norms/" + t.name, "|e_" + t.name + "|", Value::number(res.errors.at(t.name).norm()));
  const auto [verdict, why] = taskCheck(r, res, nm);
  rep.add(sec, Item{"/checks" + base + "/task", nm.x == "qdot" ? "check J qdot = v" : "check J qddot + Jdot qdot = a",
                    Value::text(verdict), true, why});
}

}  // namespace

void addRedundancy(io::Report& rep, const LevelContext& ctx, bool steps) {
  for (const auto& r : ctx.c->requests) addRequest(rep, ctx, r, solveRequest(r, ctx), steps);
}

}  // namespace robosolve::tasks
