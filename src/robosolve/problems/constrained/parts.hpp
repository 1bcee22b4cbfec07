#pragma once
// The constrained kind's own pieces between reading and solving (case_model.cpp, report.cpp, motion.cpp);
// private to the kind.
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/present.hpp"
#include "robosolve/core/trig.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/model/dynamic_model.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/constrained/constrained.hpp"
#include "robosolve/problems/constrained/reduced_model.hpp"
#include "robosolve/problems/constrained/simulate.hpp"

namespace robosolve::constrained {

using core::TrigMatrix;
using core::TrigPoly;

// A number for a polynomial at the case's q (or a generic configuration) with every other symbol given a
// generic value: enough to tell which completion rows keep [A; D] nonsingular.
class GenericPoint {
 public:
  GenericPoint(const ConstrainedCase& c, const problems::Evaluator& ev) : n_(c.dof), values_(c.common.values) {
    auto qn = ev.qNumbers();
    for (int j = 0; j < n_; ++j) subs_[core::q(j)] = qn ? (*qn)[j] : 0.31 + 0.47 * j;
    atQ_ = qn.has_value();
  }
  double operator()(const TrigPoly& p) const {
    ex e = values_.subs(p.toEx(core::qSymbols(n_))).subs(subs_);
    int i = 0;
    GiNaC::exmap rest;
    for (const auto& s : core::freeSymbols(e)) rest[s] = 1.1 + 0.1 * i++;
    double x = 0;
    core::toDouble(e.subs(rest), x);
    return x;
  }
  Eigen::MatrixXd operator()(const TrigMatrix& m) const {
    Eigen::MatrixXd out(m.rows, m.cols);
    for (int i = 0; i < m.rows; ++i)
      for (int j = 0; j < m.cols; ++j) out(i, j) = (*this)(m(i, j));
    return out;
  }
  bool atQ() const { return atQ_; }

 private:
  int n_;
  const core::Values& values_;
  GiNaC::exmap subs_;
  bool atQ_ = false;
};

struct Completion {
  TrigMatrix D;
  std::vector<std::string> meaning;  // one per row ("" when unknown)
  std::string note;
};

// The tracked coordinate y(q) (a point's x or y) and its Jacobian row, or the unit row of a joint.
struct Tracked {
  std::optional<TrigPoly> y;
  TrigMatrix Jy, Jydot;
  std::string name, description;  // "p_y", "the y coordinate of the tip of link 2"
  int joint = -1;
};

// case_model.cpp
const char* axisName(int axis);
std::string pointName(int link, const LinkPointSpec& at);
bool hasGeometry(const ConstrainedCase& c);
// The dynamics: M, c (Christoffel), g from the model, or derived from the robot.
model::DynamicTerms dynamicsOf(const ConstrainedCase& c, TrigMatrix& M);
std::vector<TrigPoly> constraintFunctions(const ConstrainedCase& c);
// The default completion: greedily the known rows that raise rank [A; D] at q (or at a generic point).
Completion chooseCompletion(const ConstrainedCase& c, const TrigMatrix& A, const GenericPoint& at);
// The meaning of each row of a given D, when it is one of the known rows (up to sign).
std::vector<std::string> meaningOf(const ConstrainedCase& c, const TrigMatrix& D);
Tracked trackedCoordinate(const ConstrainedCase& c);

// What the report needs of a solved case besides the model.
struct Context {
  const ConstrainedCase& c;
  const problems::Presenter& pr;
  const problems::Evaluator& ev;
  core::ExamForm form;
  std::vector<core::symbol> qs;
  ex detShown;
};

// report.cpp
void addConstraint(io::Report& rep, const Context& x, const ConstrainedModel& m);
void addCompletion(io::Report& rep, const Context& x, const ConstrainedModel& m, const Completion& comp);
// F^T M F = adjF^T M adjF / det^2, each entry in the shorter of product and canonical form.
void addReducedInertia(io::Report& rep, const Context& x, const ConstrainedModel& m);
void addControlLaw(io::Report& rep, const Context& x, const ConstrainedModel& m);
// lambda(q, qdot, u) and the reduced dynamics with u (multiplier.hpp); numbers at (q, qdot) with the case's u.
void addConstraintForce(io::Report& rep, const Context& x, const ConstrainedModel& m);
// --steps: the derivation in the exam's order (each step's intermediate result).
void addSteps(io::Report& rep, const Context& x, const ConstrainedModel& m, const model::DynamicTerms& dyn);
void addProfile(io::Report& rep, const Context& x, const ConstrainedModel& m, const Tracked& t);
// Where a constraint is linear in the angles: A, v, F, F^T M F, qdd_d, lambda with h = 0 and A qdot = 0 used.
void addOnConstraint(io::Report& rep, const std::vector<core::TrigPoly>& h, int n);

struct Motion {
  NumericSystem system;
  QuinticProfile profile;
  SimulationSpec spec;
  Eigen::VectorXd q0;
};

// motion.cpp
core::Values simulationValues(const ConstrainedCase& c);
// The numbers of the motion, its start on the constraint and its scan (min |det [A; D]|, workspace).
Motion scanTrajectory(io::Report& rep, const ConstrainedCase& c, const ConstrainedModel& m, const Tracked& t);
ConstrainedSimulation addSimulation(io::Report& rep, const Motion& mo);

}  // namespace robosolve::constrained
