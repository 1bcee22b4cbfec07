#pragma once
// Where trigonometric polynomials vanish: a factorization into exam factors (l1*l2*sin(q2), a2*cos(q2) +
// a3*cos(q2 + q3)), the closed-form zeros of a factor in one joint variable, and the common zeros of a
// system (the maximal minors of a Jacobian, the gravity vector) as branches q_i = value and f = 0.
// Singularity conditions and equilibria are both built on it.
#include <optional>
#include <string>
#include <vector>

#include "robosolve/core/trig.hpp"

namespace robosolve::core {

struct TrigFactor {
  TrigPoly poly;  // depends on a joint variable; its sign as GiNaC's factorization gives it
  int power = 1;
};

/// p = constant * prod factors[k].poly ^ power, constant free of joint variables (parameters, numbers).
struct TrigFactorization {
  ex constant = 1;
  std::vector<TrigFactor> factors;
};

/// Factors p as a polynomial in c_i = cos(q_i), s_i = sin(q_i) (and the prismatic positions among vars,
/// which appear in coefficients) modulo c_i^2 + s_i^2 = 1, with GiNaC's factor over the rationals; the
/// product is checked to equal p, otherwise p is returned as one factor. Angle combinations come back in
/// canonical form (c2 c3 - s2 s3 -> cos(q2 + q3)). Factors that share an angle may stay merged (their
/// product's normal form can hide them: sin(q1) (l2 + l1 cos(q1))); the product is exact either way.
/// Larger polynomials (terms in c_i, s_i, or symbols) get only their common monomial taken out.
constexpr std::size_t kMaxFactoredTerms = 120;
constexpr std::size_t kMaxFactoredSymbols = 12;
TrigFactorization factorTrig(const TrigPoly& p, const std::vector<symbol>& vars);

/// The joint variables that p depends on (0-based): angles in its keys and positions in its coefficients.
std::vector<int> jointsOf(const TrigPoly& p, const std::vector<symbol>& vars);

/// The zeros of a factor that depends on one joint variable, when they have a closed form:
/// a + b c_j + d s_j with one of a, b, d zero (sin(q2) = 0 -> q2 in {0, pi}; l1 cos(q2) + l2 = 0 ->
/// q2 = +-acos(-l2/l1)), or a polynomial of degree 1 in a prismatic position. Numeric values are
/// wrapped into (-pi, pi]; `domain` holds what the parameters must satisfy for the zeros to exist
/// (|l2| <= |l1|), empty when nothing. nullopt: no closed form (or more than one variable).
/// lhs rel rhs on the parameters: abs(l2) <= abs(l1).
struct ParameterCondition {
  ex lhs;
  std::string rel;
  ex rhs;
};
struct FactorZeros {
  int joint = -1;
  std::vector<ex> values;  // the zeros; none when `never`
  std::vector<ParameterCondition> domain;
  bool never = false;      // numeric parameters for which the factor has no real zero (l1 cos(q2) + 3 l1)
};
std::optional<FactorZeros> closedFormZeros(const TrigPoly& f, const std::vector<symbol>& vars);

/// p with joint variable j set to the constant `value` (cos(q2 + q3) at q3 = pi -> -cos(q2)).
TrigPoly substituteJoint(const TrigPoly& p, int j, const ex& value, const std::vector<symbol>& vars);

/// One branch of the common zeros of a system: the factor conditions chosen on the way (each = 0, as they
/// read once the earlier joints are fixed), the joints solved in closed form, and the members left unsolved.
struct ZeroBranch {
  std::vector<TrigPoly> conditions;           // f = 0, in the order they were chosen
  std::vector<std::pair<int, ex>> fixed;      // q_joint = value
  std::vector<TrigPoly> unsolved;             // conditions without a closed form, at the fixed joints
  std::vector<ParameterCondition> domain;     // what the parameters must satisfy for the closed forms
};

/// All common zeros of `system` (each member = 0), as branches: the member with the fewest factors is split
/// on its factors; a factor with closed-form zeros fixes its joint in every other member, one that has none
/// becomes a condition and the members it leaves are kept as conditions. Factors free of joint variables are
/// taken as nonzero (their product goes to `assumedNonzero`). Branches that fix the same joints to the same
/// values are merged. At most `maxBranches` (then std::length_error).
struct CommonZeros {
  std::vector<ZeroBranch> branches;
  std::vector<ex> assumedNonzero;  // parameter factors (l1, l2 - l3) taken as nonzero
};
CommonZeros commonZeros(const std::vector<TrigPoly>& system, const std::vector<symbol>& vars, int maxBranches = 64);

}  // namespace robosolve::core
