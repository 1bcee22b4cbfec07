#include "robosolve/problems/trajectory/motion.hpp"

#include <algorithm>
#include <cmath>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"

namespace robosolve::trajectory {

namespace {

std::string shortNumber(double x) { return fmt::format("{}", x); }

void requireDuration(double T, const std::string& where) {
  if (!(T > 0)) throw InputError(where, fmt::format("expected a positive duration, got {}", shortNumber(T)));
  io::requireDurationRange(T, where);
}

}  // namespace

const core::symbol& timeSymbol() { return core::sym("t"); }

JointMotion cubicProfile(const ex& qi, const ex& qf, const ex& T) {
  const ex s = timeSymbol() / T;
  return {"cubic", {{0, T, qi + (qf - qi) * (3 * GiNaC::pow(s, 2) - 2 * GiNaC::pow(s, 3))}}, qf, T};
}

JointMotion quinticProfile(const ex& qi, const ex& qf, const ex& T) {
  const ex s = timeSymbol() / T;
  return {"quintic",
          {{0, T, qi + (qf - qi) * (10 * GiNaC::pow(s, 3) - 15 * GiNaC::pow(s, 4) + 6 * GiNaC::pow(s, 5))}},
          qf,
          T};
}

// a1 = 2 Delta/(ts T) on [0, ts], a2 = 2 Delta/((T - ts) T) on [ts, T]
JointMotion bangBangProfile(const ex& qi, const ex& qf, const ex& T, const ex& ts) {
  const ex& t = timeSymbol();
  const ex D = qf - qi, a1 = 2 * D / (ts * T), a2 = 2 * D / ((T - ts) * T);
  return {"bang-bang",
          {{0, ts, qi + a1 * GiNaC::pow(t, 2) / 2}, {ts, T, qf - a2 * GiNaC::pow(T - t, 2) / 2}},
          qf,
          T};
}

// V = Delta/(T - Ts), A = V/Ts
JointMotion trapezoidalProfile(const ex& qi, const ex& qf, const ex& T, const ex& Ts, bool coast) {
  const ex& t = timeSymbol();
  const ex V = (qf - qi) / (T - Ts), A = V / Ts;
  JointMotion j{"trapezoidal", {}, qf, T};
  j.phases.push_back({0, Ts, qi + A * GiNaC::pow(t, 2) / 2});
  if (coast) j.phases.push_back({Ts, T - Ts, qi + A * GiNaC::pow(Ts, 2) / 2 + V * (t - Ts)});
  j.phases.push_back({T - Ts, T, qf - A * GiNaC::pow(T - t, 2) / 2});
  return j;
}

JointMotion bangCoastBang(const ex& qi, const ex& qf, const ex& T, const ex& t1, const ex& t2, const ex& v,
                          bool coast) {
  const ex& t = timeSymbol();
  const ex a1 = v / t1, a2 = v / (T - t2);
  JointMotion j{"minimum-time", {}, qf, T};
  j.phases.push_back({0, t1, qi + a1 * GiNaC::pow(t, 2) / 2});
  if (coast) j.phases.push_back({t1, t2, qi + a1 * GiNaC::pow(t1, 2) / 2 + v * (t - t1)});
  j.phases.push_back({t2, T, qf - a2 * GiNaC::pow(T - t, 2) / 2});
  return j;
}

namespace {

void checkMotionExpression(const ex& e, const std::string& where) {
  std::vector<std::string> joints;
  for (const auto& s : core::freeSymbols(e))
    if (core::isJointVariable(s.get_name())) joints.push_back("'" + s.get_name() + "'");
  if (!joints.empty()) {
    std::string list;
    for (const auto& j : joints) list += (list.empty() ? "" : ", ") + j;
    throw InputError(where, "joint variables [" + list + "] in a motion expression (use t)");
  }
  // q(t), qdot and qddot must exist on [0, T]: abs and sign of t have kinks and jumps (GiNaC would even
  // differentiate them through conjugate(t))
  for (auto it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::function>(*it) && it->has(timeSymbol())) {
      const std::string name = GiNaC::ex_to<GiNaC::function>(*it).get_name();
      if (name == "abs" || name == "sign")
        throw InputError(where, name + " of t in a motion: a motion is smooth on [0, T] (write its pieces as "
                                       "separate cases, or use a profile)");
    }
}

// "expected ... in (lo, hi], got x" when the numbers are known.
void checkRange(const io::Node& n, const ex& x, const ex& lo, const ex& hi, bool closedHi, const core::Values& v,
                const std::string& what) {
  auto xv = io::number(x, v), lv = io::number(lo, v), hv = io::number(hi, v);
  if (!xv || !lv || !hv) return;
  const double tol = 1e-12 * std::max(1.0, std::fabs(*hv));
  bool ok = *xv > *lv + tol && (closedHi ? *xv <= *hv + tol : *xv < *hv - tol);
  if (!ok) throw InputError(n.path(), fmt::format("expected {}, got {}", what, shortNumber(*xv)));
}

struct ProfileTables {
  io::Table polynomial, bangBang, trapezoidal;
};

const ProfileTables& profileTables() {
  auto table = [](const char* key, std::vector<std::string> names, const char* what, std::vector<io::Field> more) {
    io::Table t{key, what, {
        io::Field{"profile", io::String, "the timing law"}.oneOfStrings(std::move(names)).required(),
        io::Field{"q_i", io::Scalar, "the initial position"}.required(),
        io::Field{"q_f", io::Scalar, "the final position"}.required(),
        {"T", io::Scalar, "the profile's duration (default: the trajectory's T)"},
    }};
    t.fields.insert(t.fields.end(), more.begin(), more.end());
    return t;
  };
  static const ProfileTables t{
      table("profile.polynomial", {"cubic", "quintic"}, "a rest-to-rest cubic or quintic", {}),
      table("profile.bang-bang", {"bang-bang"}, "constant acceleration, then constant deceleration",
            {{"t_switch", io::Scalar, "the switching instant in (0, T) (default T/2)"}}),
      table("profile.trapezoidal", {"trapezoidal"}, "a trapezoidal velocity: give exactly one of t_acc, t_acc_ratio, v_cruise",
            {{"t_acc", io::Scalar, "the acceleration time in (0, T/2]"},
             {"t_acc_ratio", io::Scalar, "the ratio t_acc / T in (0, 1/2]"},
             {"v_cruise", io::Scalar, "the cruise speed"}}),
  };
  return t;
}

const io::Table& profileTable(const std::string& name) {
  if (name == "bang-bang") return profileTables().bangBang;
  if (name == "trapezoidal") return profileTables().trapezoidal;
  return profileTables().polynomial;
}

JointMotion readProfile(const io::Node& jn, const ex& trajT, bool trajTGiven, const core::Values& v) {
  const std::string name = jn.at("profile").string();
  static const std::vector<std::string> names = {"cubic", "quintic", "bang-bang", "trapezoidal"};
  if (std::find(names.begin(), names.end(), name) == names.end())
    throw InputError(jn.childPath("profile"), "expected one of cubic, quintic, bang-bang, trapezoidal");
  const io::Table& allowed = profileTable(name);
  for (const char* other : {"t_switch", "t_acc", "t_acc_ratio", "v_cruise"})
    if (jn.has(other) && !allowed.find(other))
      throw InputError(jn.childPath(other), "not a parameter of the " + name + " profile");
  jn.allowOnly(allowed);
  const ex qi = jn.at("q_i").scalar(), qf = jn.at("q_f").scalar();
  checkMotionExpression(qi, jn.childPath("q_i"));
  checkMotionExpression(qf, jn.childPath("q_f"));
  ex T = trajT;
  if (auto tn = jn.find("T")) {
    T = tn->scalar();
    auto Tv = io::number(T, v);
    if (Tv) requireDuration(*Tv, tn->path());
    if (trajTGiven) {
      auto Ttraj = io::number(trajT, v);
      if (Tv && Ttraj && *Tv > *Ttraj * (1 + 1e-12)) throw InputError(tn->path(), "longer than the trajectory T");
    }
  } else if (!trajTGiven) {
    throw InputError(jn.childPath("T"), "missing field (the profile's duration, or the trajectory's \"T\")");
  }
  if (name == "cubic") return cubicProfile(qi, qf, T);
  if (name == "quintic") return quinticProfile(qi, qf, T);
  if (name == "bang-bang") {
    ex ts = T / 2;
    if (auto s = jn.find("t_switch")) {
      ts = s->scalar();
      checkRange(*s, ts, 0, T, false, v, "a switching instant in (0, T)");
    }
    return bangBangProfile(qi, qf, T, ts);
  }
  int given = jn.has("t_acc") + jn.has("t_acc_ratio") + jn.has("v_cruise");
  if (given != 1) throw InputError(jn.path(), "trapezoidal: give exactly one of t_acc, t_acc_ratio, v_cruise");
  ex Ts;
  if (auto a = jn.find("t_acc")) {
    Ts = a->scalar();
    checkRange(*a, Ts, 0, T / 2, true, v, "an acceleration time in (0, T/2]");
  } else if (auto r = jn.find("t_acc_ratio")) {
    ex ratio = r->scalar();
    checkRange(*r, ratio, 0, GiNaC::numeric(1, 2), true, v, "a ratio T_s/T in (0, 1/2]");
    Ts = ratio * T;
  } else {
    auto vn = jn.at("v_cruise");
    ex V = vn.scalar();
    auto Vv = io::number(V, v);
    if (Vv && *Vv <= 0) throw InputError(vn.path(), fmt::format("expected a positive cruise speed, got {}", shortNumber(*Vv)));
    auto Dv = io::number(qf - qi, v);
    ex absD = Dv ? (*Dv < 0 ? ex(qi - qf) : ex(qf - qi)) : ex(GiNaC::abs(qf - qi));
    Ts = T - absD / V;
    checkRange(vn, V, absD / T, 2 * absD / T, true, v, "a cruise speed in (|q_f - q_i|/T, 2 |q_f - q_i|/T]");
  }
  auto Tsv = io::number(Ts, v), Tv = io::number(T, v);
  bool coast = !(Tsv && Tv && std::fabs(*Tsv - *Tv / 2) <= 1e-12 * *Tv) && !(Ts - T / 2).expand().is_zero();
  return trapezoidalProfile(qi, qf, T, Ts, coast);
}

}  // namespace

const io::Table& motionTable() {
  static const io::Table t{"trajectory.motion", "the joint motion: expressions in t or timing profiles", {
      {"T", io::Scalar, "the duration (required with expression joints; default: the longest profile)"},
      io::Field{"joints", io::ArrayOf, "one entry per joint: an expression in t or a profile object"}
          .oneOf({&profileTables().polynomial, &profileTables().bangBang, &profileTables().trapezoidal})
          .entries(io::Scalar | io::Object)
          .required(),
  }};
  return t;
}

Motion readMotion(const io::Node& node, int n, const core::Values& values) {
  node.allowOnly(motionTable());
  io::Node jn = node.at("joints");
  io::requireJointEntries(jn, n);
  Motion m;
  bool anyExpression = false;
  for (size_t i = 0; i < jn.size(); ++i) anyExpression = anyExpression || !jn.at(i).json().is_object();
  auto Tn = node.find("T");
  if (!Tn && anyExpression) throw InputError(node.childPath("T"), "missing field (needed by expression joints)");
  if (Tn) {
    m.T = Tn->scalar();
    checkMotionExpression(m.T, Tn->path());
    if (m.T.has(timeSymbol())) throw InputError(Tn->path(), "the duration cannot depend on t");
    auto Tv = io::number(m.T, values);
    if (Tv) requireDuration(*Tv, Tn->path());
  }
  for (int i = 0; i < n; ++i) {
    io::Node j = jn.at(i);
    if (j.json().is_object()) {
      m.joints.push_back(readProfile(j, m.T, Tn.has_value(), values));
    } else {
      ex q = j.scalar();
      checkMotionExpression(q, j.path());
      m.joints.push_back({"expression", {{0, m.T, q}}, q.subs(timeSymbol() == m.T), m.T});
    }
  }
  if (!Tn) {  // the largest profile duration
    m.T = m.joints[0].duration;
    std::optional<double> best = io::number(m.T, values);
    for (const auto& j : m.joints) {
      if (j.duration.is_equal(m.T)) continue;
      auto d = io::number(j.duration, values);
      if (!d || !best)
        throw InputError(node.path(), "the switching instants need numeric values (\"values\") to be ordered");
      if (*d > *best) {
        best = d;
        m.T = j.duration;
      }
    }
  }
  buildSegments(m, values, node.path());
  return m;
}

void buildSegments(Motion& m, const core::Values& values, const std::string& where) {
  m.segments.clear();
  struct Instant {
    ex e;
    double x;
  };
  std::vector<Instant> instants;
  bool numeric = true;
  auto push = [&](const ex& e) {
    auto x = io::number(e, values);
    if (!x) numeric = false;
    instants.push_back({e, x ? *x : 0.0});
  };
  push(0);
  push(m.T);
  for (const auto& j : m.joints)
    for (const auto& p : j.phases) {
      push(p.from);
      push(p.to);
    }
  if (!numeric) {
    bool simple = true;
    for (const auto& j : m.joints) simple = simple && j.phases.size() == 1 && (j.duration - m.T).expand().is_zero();
    if (!simple) throw InputError(where, "the switching instants need numeric values (\"values\") to be ordered");
    m.numericInstants = false;
    Segment s{0, m.T, 0, 0, {}};
    for (const auto& j : m.joints) s.q.push_back(j.phases[0].q);
    m.segments.push_back(s);
    return;
  }
  const double T = instants[1].x;
  std::stable_sort(instants.begin(), instants.end(), [](const Instant& a, const Instant& b) { return a.x < b.x; });
  std::vector<Instant> merged;
  for (const auto& in : instants) {
    if (in.x > T * (1 + 1e-12)) continue;
    if (!merged.empty() && std::fabs(in.x - merged.back().x) <= 1e-12 * T) continue;
    merged.push_back(in);
  }
  for (size_t k = 0; k + 1 < merged.size(); ++k) {
    Segment s{merged[k].e, merged[k + 1].e, merged[k].x, merged[k + 1].x, {}};
    const double mid = 0.5 * (s.a + s.b);
    for (const auto& j : m.joints) {
      ex q = j.hold;
      for (const auto& p : j.phases) {
        double a = *io::number(p.from, values), b = *io::number(p.to, values);
        if (mid >= a && mid <= b) {
          q = p.q;
          break;
        }
      }
      s.q.push_back(q);
    }
    m.segments.push_back(s);
  }
}

}  // namespace robosolve::trajectory
