// Results on the constraint, as an exam writes them: where a constraint is linear in the joint angles
// (h = a.q - beta, a_j = +-1 for some j), h = 0 and A qdot = 0 give q_j = (beta - sum_{i != j} a_i q_i) / a_j and
// dq_j = -(sum_{i != j} a_i dq_i) / a_j, so cos(q1 + q2 + q3) = cos(beta) and (dq1 + dq2 + dq3) = 0 in A, v, F,
// qdd_d and the multiplier; then cos^2 + sin^2 = 1 of the constant angles. Valid on the constraint only.

#include <fmt/format.h>

#include "robosolve/core/text.hpp"
#include "robosolve/io/format.hpp"
#include "robosolve/problems/constrained/parts.hpp"

namespace robosolve::constrained {

using core::ex;
using io::Item;

namespace {

/// e with sin(x)^2 -> 1 - cos(x)^2 for the angles free of joint variables, when that prints shorter.
ex withPythagoras(const ex& e, int n) {
  GiNaC::exmap squares;
  const auto qs = core::qSymbols(n);
  for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end(); ++it)
    if (GiNaC::is_a<GiNaC::power>(*it) && it->op(1).is_equal(2) && GiNaC::is_a<GiNaC::function>(it->op(0)) &&
        GiNaC::ex_to<GiNaC::function>(it->op(0)).get_name() == "sin") {
      const ex x = it->op(0).op(0);
      bool constant = true;
      for (const auto& q : qs) constant = constant && !x.has(q);
      if (constant) squares[*it] = 1 - GiNaC::pow(GiNaC::cos(x), 2);
    }
  if (squares.empty()) return e;
  const ex r = e.subs(squares).expand();
  return core::shorterPrinted(e, r);
}

/// Polynomials in the rates expanded wherever they stand alone (2 (dq1 + dq2) dq1 + ... - (dq1 + dq2)^2 is 0 once
/// dq3 = -dq1 - dq2), the rest of the expression kept as it is.
struct ExpandRates : GiNaC::map_function {
  ex operator()(const ex& e) override {
    bool plain = !GiNaC::is_a<GiNaC::function>(e);
    for (GiNaC::const_preorder_iterator it = e.preorder_begin(); it != e.preorder_end() && plain; ++it)
      plain = !GiNaC::is_a<GiNaC::function>(*it);
    if (plain && (GiNaC::is_a<GiNaC::add>(e) || GiNaC::is_a<GiNaC::mul>(e) || GiNaC::is_a<GiNaC::power>(e))) return e.expand();
    return e.map(*this);
  }
};

}  // namespace

void addOnConstraint(io::Report& rep, const std::vector<core::TrigPoly>& h, int n) {
  GiNaC::exmap onH;
  std::vector<std::string> used;
  for (const auto& hi : h) {
    ex sum = 0;
    bool linear = true;
    for (const auto& [k, c] : hi.terms()) {
      linear = linear && k.isConstant() && k.rates.empty();
      sum += c;
    }
    if (!linear) continue;
    sum = sum.subs(onH).expand();
    int j = -1;
    ex rest = sum;
    std::vector<ex> a(static_cast<std::size_t>(n));
    for (int i = 0; i < n; ++i) {
      a[static_cast<std::size_t>(i)] = sum.coeff(core::q(i), 1);
      if (!GiNaC::is_a<GiNaC::numeric>(a[static_cast<std::size_t>(i)])) linear = false;
      rest -= a[static_cast<std::size_t>(i)] * core::q(i);
      if (a[static_cast<std::size_t>(i)].is_equal(1) || a[static_cast<std::size_t>(i)].is_equal(-1)) j = i;
    }
    rest = rest.expand();
    for (int i = 0; i < n; ++i) linear = linear && !rest.has(core::q(i));
    if (!linear || j < 0) continue;
    ex qj = -rest, dqj = 0;
    for (int i = 0; i < n; ++i)
      if (i != j) {
        qj -= a[static_cast<std::size_t>(i)] * core::q(i);
        dqj -= a[static_cast<std::size_t>(i)] * core::dq(i);
      }
    qj = (qj / a[static_cast<std::size_t>(j)]).expand();
    dqj = (dqj / a[static_cast<std::size_t>(j)]).expand();
    for (auto& [key, value] : onH) value = value.subs(core::q(j) == qj).subs(core::dq(j) == dqj);
    onH[core::q(j)] = qj;
    onH[core::dq(j)] = dqj;
    used.push_back(fmt::format("q{} = {}, dq{} = {}", j + 1, io::formatText(qj), j + 1, io::formatText(dqj)));
  }
  if (onH.empty()) return;
  const std::string sec = "On the constraint";
  static const std::vector<std::pair<std::string, std::string>> shown = {
      {"/A", "A"}, {"/v", "v"}, {"/F", "F"}, {"/reduced_inertia", "F^T M F"}, {"/qddot_d", "qdd_d"}, {"/lambda", "lambda"}};
  std::vector<Item> items;
  for (const auto& [pointer, label] : shown)
    for (const auto& s : rep.sections)
      for (const auto& it : s.items) {
        if (it.pointer != pointer || it.numeric || it.value.kind != io::Value::Kind::Expr) continue;
        Item on = it;
        on.pointer = "/on_constraint" + pointer;
        on.label = label + " on the constraint";
        on.note = "";
        bool changed = false;
        for (auto& e : on.value.exprs) {
          ExpandRates tidy;
          const ex r = withPythagoras(tidy(e.subs(onH)), n);
          changed = changed || !(r - e).expand().is_zero();
          e = r;
        }
        if (changed && std::none_of(items.begin(), items.end(), [&](const Item& x) { return x.pointer == on.pointer; }))
          items.push_back(on);
      }
  if (items.empty()) return;
  for (auto& it : items) rep.add(sec, it);
  rep.section(sec).notes.push_back("h = 0 and A qdot = 0 used (" + core::join(used, "; ") +
                                   "): these forms hold on the constraint only");
}

}  // namespace robosolve::constrained
