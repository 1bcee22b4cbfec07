#include <map>

#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/core/expr.hpp"
#include "robosolve/io/dh_table.hpp"
#include "robosolve/problems/collision/collision.hpp"

namespace robosolve::collision {

namespace {

const io::Table& contactTable() {
  static const io::Table t{"contact", "a contact force F on a point of the chain", {
      {"name", io::String, "the contact's name (default c1, c2, ...)"},
      {"link", io::Integer, "the link (1..n) hit"},
      {"at", io::Scalar | io::ScalarArray, "the distance along the link from its joint (default: the tip); DH: [x, y, z] in frame k"},
      {"p", io::ScalarArray, "the contact point as expressions in q (instead of link and at)"},
      io::Field{"F", io::ScalarArray, "the contact force in the base frame: 2 entries (3 for a DH robot)"}.required(),
  }};
  return t;
}

const io::Table& cartesianPDTable() {
  static const io::Table t{"cartesian_pd", "tau = J^T (K_P (p_d - p) - K_D J qdot) + g(q)", {
      io::Field{"p_d", io::ScalarArray, "the desired position of the point"}.required(),
      io::Field{"kp", io::Scalar | io::ScalarArray, "the proportional gains (one scalar for both axes)"}.required(),
      {"kd", io::Scalar | io::ScalarArray, "the derivative gains (no effect at rest)"},
      io::Field{"point", io::Object, "the controlled point (default: the tip)"}.of(cartesian::pointTable()),
  }};
  return t;
}

const io::Table& tauObjectTable() {
  static const io::Table t{"collision_tau", "the torque of a Cartesian PD law", {
      io::Field{"cartesian_pd", io::Object, "tau = J^T (K_P (p_d - p) - K_D J qdot) + g(q)"}.required().of(cartesianPDTable()),
  }};
  return t;
}

const io::Table& estimateTable() {
  static const io::Table t{"estimate", "the contact force estimated from r on link k", {
      {"link", io::Integer, "the link of the contact (default: the isolated link)"},
      {"at", io::Scalar | io::String, "the distance along the link (default: the tip), or \"unknown\""},
  }};
  return t;
}

const io::Table& faultTable() {
  static const io::Table t{"fault", "actuator j delivers u_j - u_f", {
      io::Field{"joint", io::Integer, "the faulty joint (1..n)"}.required(),
      {"u_f", io::Scalar, "the torque lost (default: the symbol u_f)"},
  }};
  return t;
}

const io::Table& simulationTable() {
  static const io::Table t{"collision_simulation", "the residual observed on a simulated robot hit by a contact force", {
      {"contact", io::String, "the contact whose force acts (default: the first)"},
      {"t_c", io::Scalar, "when the force starts, in s (default 0.2)"},
      {"duration", io::Scalar, "the simulated time in s (default t_c + 6/k_min)"},
      {"kp", io::Scalar | io::ScalarArray, "the joint PD holding q(0): tau = g(q) + K_P (q(0) - q) - K_D qdot (default 0)"},
      {"kd", io::Scalar | io::ScalarArray, "its derivative gains (default 0)"},
  }};
  return t;
}

int numberIn(const io::Node& node, int n, const char* what) {
  const long k = node.integer();
  if (k < 1 || k > n) throw InputError(node.path(), fmt::format("expected a {} number from 1 to {}, got {}", what, n, k));
  return static_cast<int>(k - 1);
}

std::vector<Contact> readContacts(const io::Node& list, const cartesian::Source& s) {
  list.requireArray();
  std::vector<Contact> out;
  std::map<std::string, std::string> seen;
  for (size_t i = 0; i < list.size(); ++i) {
    const io::Node cn = list.at(i);
    cn.requireObject();
    cn.allowOnly(contactTable());
    Contact c;
    c.path = cn.path();
    c.name = cn.has("name") ? cn.at("name").string() : fmt::format("c{}", i + 1);
    if (!core::isIdentifier(c.name))
      throw InputError(cn.childPath("name"), fmt::format("expected a name of letters, digits and _, got \"{}\"", c.name));
    if (auto it = seen.find(c.name); it != seen.end())
      throw InputError(cn.childPath("name"), fmt::format("contact '{}' is given twice (also {})", c.name, it->second));
    seen[c.name] = cn.path();
    const int d = s.dimensions();
    if (!cn.has("F")) throw InputError(cn.childPath("F"), fmt::format("missing field (the contact force, {} entries in the base frame)", d));
    c.point = cartesian::readPoint(cn, s, /*withRows=*/false, /*ownFields=*/false);
    if (c.point.given && static_cast<int>(c.point.p.size()) != d)
      throw InputError(cn.childPath("p"), fmt::format("expected {} coordinates (a point of the {})", d, d == 2 ? "plane" : "space"));
    c.F = cartesian::readEntries(cn.at("F"), d, false, "the force in the base frame");
    out.push_back(std::move(c));
  }
  return out;
}

}  // namespace

const io::Table& caseTable() {
  static const io::Table t = io::rootTable("collision", "momentum-residual collision detection, isolation and force estimation", {
      io::common("problem"), io::common("name"), io::common("description"), io::common("values"), io::common("q"),
      io::common("qdot"), io::common("coordinates"), io::anyRobotField(), problems::modelField(),
      {"gains", io::Scalar | io::ScalarArray, "K = diag(k_1..k_n), the residual's gains (default: the symbols k1..kn)"},
      io::Field{"contacts", io::ArrayOf, "contact forces on the chain"}.of(contactTable()),
      {"r", io::ScalarArray, "a residual vector, for isolation and estimation"},
      io::Field{"tau", io::ScalarArray | io::Object, "the torque at a static equilibrium (qdot = 0): a list, or {\"cartesian_pd\": ...}"}
          .of(tauObjectTable()),
      io::Field{"estimate", io::Object, "the contact force estimated from r"}.of(estimateTable()),
      io::Field{"fault", io::Object, "an actuator fault"}.of(faultTable()),
      io::Field{"simulate", io::Object, "the residual simulation (--simulate): contact, t_c, duration, kp, kd"}.of(simulationTable()),
  });
  return t;
}

CollisionCase readCollisionCase(const io::Node& root) {
  root.allowOnly(caseTable());
  CollisionCase c;
  c.common = io::readCommon(root);
  c.source = cartesian::readSource(root, c.common, "collision");
  const int n = c.source.dof();
  for (int i = 0; i < n; ++i) c.gains.push_back(core::sym(fmt::format("k{}", i + 1)));
  if (auto g = root.find("gains")) {
    c.gains = cartesian::readEntries(*g, n, true, "one per joint");
    for (size_t i = 0; i < c.gains.size(); ++i) {  // r_dot = K (tau_ext - r) converges to tau_ext only for k_i > 0
      const ex k = c.common.values.subs(c.gains[i]).evalf();
      if (GiNaC::is_a<GiNaC::numeric>(k) && !(GiNaC::ex_to<GiNaC::numeric>(k).to_double() > 0))
        throw InputError(g->json().is_array() ? fmt::format("{}[{}]", g->path(), i) : g->path(),
                         fmt::format("expected positive gains: k{} = {} (r_dot = K (tau_ext - r) converges to tau_ext only for k_i > 0)",
                                     i + 1, GiNaC::ex_to<GiNaC::numeric>(k).to_double()));
    }
  }
  if (auto cs = root.find("contacts")) c.contacts = readContacts(*cs, c.source);
  if (auto r = root.find("r")) c.r = cartesian::readEntries(*r, n, false, "one per joint");
  if (auto tau = root.find("tau")) {
    if (c.r) throw InputError(tau->path(), "give either r (the residual) or tau (the torque at a static equilibrium), not both");
    if (tau->json().is_object()) {
      tau->allowOnly(tauObjectTable());
      const io::Node pd = tau->at("cartesian_pd");
      pd.requireObject();
      pd.allowOnly(cartesianPDTable());
      CartesianPD law;
      law.point = pd.has("point") ? cartesian::readPoint(pd.at("point"), c.source, /*withRows=*/false)
                                  : cartesian::lastTip(c.source, pd.childPath("point"));
      const int d = c.source.dimensions();
      if (law.point.given && static_cast<int>(law.point.p.size()) != d)
        throw InputError(pd.at("point").childPath("p"), fmt::format("expected {} coordinates", d));
      const char* axes = d == 2 ? "x and y" : "x, y and z";
      law.pd = cartesian::readEntries(pd.at("p_d"), d, false, axes);
      law.kp = cartesian::readEntries(pd.at("kp"), d, true, axes);
      law.kd = pd.has("kd") ? cartesian::readEntries(pd.at("kd"), d, true, axes) : std::vector<ex>(static_cast<size_t>(d), ex(0));
      c.cartesianPD = law;
    } else {
      c.tau = cartesian::readEntries(*tau, n, false, "one per joint");
    }
    if (c.common.qdot)
      for (size_t i = 0; i < c.common.qdot->size(); ++i)
        if (!c.common.values.subs((*c.common.qdot)[i]).is_zero())
          throw InputError(root.childPath("qdot"), "a static equilibrium has qdot = 0");
    if (!c.common.qdot) c.common.qdot = std::vector<ex>(static_cast<size_t>(n), ex(0));
  }
  if (auto e = root.find("estimate")) {
    e->requireObject();
    e->allowOnly(estimateTable());
    if (!c.r && !c.tau && !c.cartesianPD)
      throw InputError(e->path(), "needs the residual: give r, or tau at a static equilibrium");
    if (!c.source.hasGeometry()) throw InputError(e->path(), "needs a robot: the force is estimated on a link");
    Estimate est;
    est.path = e->path();
    if (auto l = e->find("link")) est.link = numberIn(*l, n, "link");
    if (auto at = e->find("at")) {
      if (at->json().is_string() && at->string() == "unknown") {
        if (c.source.dh)
          throw InputError(at->path(), "the location along a link is a planar chain's unknown: with a DH robot give the point [x, y, z] in frame k");
        est.unknownAt = true;
        const int joints = est.link ? *est.link + 1 : n;  // the joints up to the link (at most n)
        if (joints < 3)
          throw InputError(at->path(), fmt::format("the contact location cannot be determined from r: link {} has {} joint{} up to it "
                                                   "({} equation{} for 3 unknowns F_x, F_y, at); give the distance",
                                                   est.link ? *est.link + 1 : n, joints, joints == 1 ? "" : "s", joints,
                                                   joints == 1 ? "" : "s"));
      } else if (c.source.dh) {
        if (!at->json().is_array() || at->size() != 3)
          throw InputError(at->path(), fmt::format("expected 3 entries [x, y, z] in the link's frame (a DH robot), got {}", at->json().dump()));
        model::Vector3 v;
        for (size_t i = 0; i < 3; ++i) v[i] = io::parameter(at->at(i));
        est.inFrame = v;
      } else {
        est.at = io::parameter(*at);
      }
    }
    c.estimate = est;
  }
  if (auto f = root.find("fault")) {
    f->requireObject();
    f->allowOnly(faultTable());
    Fault fault;
    fault.joint = numberIn(f->at("joint"), n, "joint");
    fault.uf = f->has("u_f") ? io::parameter(f->at("u_f")) : ex(core::sym("u_f"));
    c.fault = fault;
  }
  if (auto sn = root.find("simulate")) {
    sn->requireObject();
    sn->allowOnly(simulationTable());
    if (auto k = sn->find("contact")) {
      const std::string name = k->string();
      bool found = false;
      for (const auto& ct : c.contacts) found = found || ct.name == name;
      if (!found) throw InputError(k->path(), fmt::format("no contact named '{}' in contacts", name));
      c.simulation.contact = name;
    }
    if (auto t = sn->find("t_c")) c.simulation.tc = io::parameter(*t);
    if (auto t = sn->find("duration")) c.simulation.duration = io::parameter(*t);
    if (auto k = sn->find("kp")) c.simulation.kp = cartesian::readEntries(*k, n, true, "one per joint");
    if (auto k = sn->find("kd")) c.simulation.kd = cartesian::readEntries(*k, n, true, "one per joint");
  }
  return c;
}

}  // namespace robosolve::collision
