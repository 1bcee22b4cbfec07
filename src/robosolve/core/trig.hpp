#pragma once
// Trigonometric polynomials in canonical form:  sum_k  c_k * dq^r_k * {1 | cos | sin}(a_k . q),
// with a_k an integer combination of the angle variables, dq^r_k a monomial in the joint rates
// dq1..dqn, and c_k an expanded GiNaC polynomial in the parameters (and in non-angle variables such as
// prismatic joint positions). Angles and rate monomials live in the key, so differentiation and
// multiplication by a rate never touch the coefficients' algebra.
// Canonical form: no two terms share an angle, the last non-zero entry of a_k is positive, zero
// coefficients are dropped. Products use product-to-sum formulas, derivatives act term by term, so
// results never need re-expansion or trigonometric simplification afterwards.
#include <map>
#include <optional>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/expr.hpp"

namespace robosolve::core {

using AngleCoeffs = std::vector<int>;
enum class Wave : unsigned char { Cos = 0, Sin = 1 };  // a constant is Cos of the zero angle

using RateExponents = std::vector<unsigned char>;  // empty: no rate factor

struct TrigKey {
  AngleCoeffs angle;
  Wave wave = Wave::Cos;
  RateExponents rates;
  bool isConstant() const;  // no angle (rates may be present)
  bool operator<(const TrigKey& o) const;
  bool operator==(const TrigKey& o) const { return wave == o.wave && angle == o.angle && rates == o.rates; }
  /// The same key times dq_k.
  TrigKey timesRate(int k, int n) const;
};

class TrigPoly {
 public:
  using Terms = std::map<TrigKey, ex>;

  TrigPoly() = default;
  explicit TrigPoly(int nAngles) : n_(nAngles) {}
  static TrigPoly constant(int nAngles, const ex& c);
  /// dq_k as a polynomial.
  static TrigPoly rate(int nAngles, int k);
  /// c * cos(angle) / c * sin(angle), canonicalized.
  static TrigPoly wave(const AngleCoeffs& angle, Wave w, const ex& c);
  /// c * cos(angle + offset) with a constant offset, expanded as cos(offset) cos(angle) - sin(offset) sin(angle).
  static TrigPoly shiftedWave(const AngleCoeffs& angle, const ex& offset, Wave w, const ex& c);

  int angles() const { return n_; }
  const Terms& terms() const { return terms_; }
  bool isZero() const { return terms_.empty(); }

  TrigPoly& operator+=(const TrigPoly& o);
  TrigPoly& operator-=(const TrigPoly& o);
  TrigPoly operator+(const TrigPoly& o) const;
  TrigPoly operator-(const TrigPoly& o) const;
  TrigPoly operator-() const;
  /// Every coefficient times a factor (re-expanded).
  TrigPoly scaled(const ex& factor) const;
  /// The polynomial times dq_k.
  TrigPoly timesRate(int k) const;
  /// Product by product-to-sum formulas.
  TrigPoly operator*(const TrigPoly& o) const;

  /// d/d(variable j), with `var` its symbol. Angle variables never appear in coefficients (they live in
  /// the keys), so coefficients are differentiated only when `inCoefficients` says var may be there
  /// (a prismatic joint position, say).
  TrigPoly diff(int j, const symbol& var, bool inCoefficients = true) const;
  /// factor * d/d(variable j): the factor joins the one multiplication each term needs anyway.
  TrigPoly diff(int j, const symbol& var, bool inCoefficients, const GiNaC::numeric& factor) const;

  /// Change of angle variables q = T theta: a.q = (T^T a).theta.
  TrigPoly changeAngles(const Eigen::MatrixXi& T) const;
  /// Applies f to every coefficient (e.g. substituting values); zero results are dropped.
  template <class F>
  TrigPoly mapCoefficients(F&& f) const {
    TrigPoly out(n_);
    for (const auto& [k, c] : terms_) {
      ex v = f(c);
      if (!v.is_zero()) out.terms_.emplace(k, v);
    }
    return out;
  }

  /// The same polynomial with cos^2 + sin^2 = 1 of constant angles used in every coefficient: sin(x)^2 ->
  /// 1 - cos(x)^2 for every constant x (a symbolic twist beta, a numeric 7/10), so that each coefficient is at
  /// most linear in each such sine and equal constants are equal expressions.
  TrigPoly withConstantPhasesReduced() const;

  /// The plain expression sum c dq^r cos(a.vars) ... in the given angle symbols.
  ex toEx(const std::vector<symbol>& vars) const;
  /// Value of the angle part at numeric angles, coefficients kept symbolic: sum c * cos(a.values).
  ex atAngles(const std::vector<ex>& angleValues) const;

  /// Reads an expression that is a polynomial in cos/sin of integer combinations of `vars` (and in any
  /// other symbols). Throws std::domain_error when it is not of that form.
  static TrigPoly fromEx(const ex& e, const std::vector<symbol>& vars);

  /// Accumulates many coefficient pieces per key, then sums each once (GiNaC adds are costly one by one).
  class Builder {
   public:
    explicit Builder(int nAngles) : n_(nAngles) {}
    void add(const TrigKey& canonicalKey, const ex& c);
    /// c * wave(angle) (times the current rate monomial), canonicalizing the sign of the angle.
    void addWave(AngleCoeffs angle, Wave w, const ex& c);
    /// The rate monomial that addWave attaches (empty: none).
    void setRates(RateExponents r) { rates_ = std::move(r); }
    void add(const TrigPoly& p, const ex& factor = 1);
    /// p * dq_k (rates in the key: no coefficient algebra).
    void addTimesRate(const TrigPoly& p, int k);
    TrigPoly build();

   private:
    int n_;
    RateExponents rates_;
    std::map<TrigKey, GiNaC::exvector> pieces_;
  };

 private:
  int n_ = 0;
  Terms terms_;
};

/// cos(a.vars) or sin(a.vars) of a key (1 for a constant), without its rates.
ex waveOf(const TrigKey& k, const std::vector<symbol>& vars);

/// e with sin(x)^2 -> 1 - cos(x)^2 for every x, expanded (e itself when it has no sine).
ex reduceConstantPhases(const ex& e);

/// dq^r as an expression.
ex rateMonomial(const RateExponents& r);

/// (cos(offset), sin(offset)) in a canonical form: quarter turns of pi folded into signs, the remaining
/// phase with a canonical sign, so that equal constants are equal expressions.
std::pair<ex, ex> constantPhase(const ex& offset);

/// The angle combination printed in exam notation: "1", "12", "2-1", "{1,10}".
std::string angleIndexLabel(const AngleCoeffs& a);

/// The argument of a cos/sin split as a . vars + rest (rest free of vars), with integer |a_i| <= maxCoeff;
/// nullopt when it is not of that form. The one reader of trigonometric arguments.
struct LinearAngle {
  AngleCoeffs a;
  ex rest;
};
std::optional<LinearAngle> linearAngle(const ex& arg, const std::vector<symbol>& vars, int maxCoeff = 1000);

}  // namespace robosolve::core

namespace robosolve::core {

/// A dense matrix of trigonometric polynomials (row-major).
struct TrigMatrix {
  int rows = 0, cols = 0;
  std::vector<TrigPoly> data;
  TrigMatrix() = default;
  TrigMatrix(int r, int c, int nAngles) : rows(r), cols(c), data(static_cast<size_t>(r) * c, TrigPoly(nAngles)) {}
  TrigPoly& operator()(int i, int j) { return data[static_cast<size_t>(i) * cols + j]; }
  const TrigPoly& operator()(int i, int j) const { return data[static_cast<size_t>(i) * cols + j]; }
};

}  // namespace robosolve::core
