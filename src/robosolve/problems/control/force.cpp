// force: a 1-dof force loop on the contact m x'' + b x' + k (x - x0) = F, Fc = k (x - x0),
//   F = ff Fd + kp (Fd - Fc) + ki int(Fd - Fc).
// With y = x - x0: m y'' + b y' + k (1 + kp) y = (ff + kp) Fd (ki = 0), or, differentiated,
// m y''' + b y'' + k (1 + kp) y' + k ki y = ki dFd/dt + ... : the characteristic polynomials
// [m, b, k (1 + kp)] and [m, b, k (1 + kp), k ki]. Steady state: ki = 0: Fc = (ff + kp) Fd / (1 + kp);
// ki != 0: Fc = F = Fd (the integral removes the error). Routh: 2nd order all coefficients > 0; 3rd order
// a0, a1, a3 > 0 and a1 a2 > a0 a3.
#include <Eigen/Dense>
#include <fmt/format.h>

#include "robosolve/core/error.hpp"
#include "robosolve/problems/control/laws.hpp"

namespace robosolve::control {

namespace {

bool positiveNumber(const ex& e) {
  return GiNaC::is_a<GiNaC::numeric>(e) && GiNaC::ex_to<GiNaC::numeric>(e).is_real() && GiNaC::ex_to<GiNaC::numeric>(e).is_positive();
}

}  // namespace

void solveForce(io::Report& rep, const ControlCase& c) {
  const ForceLaw& f = *c.force;
  const core::Values& values = c.common.values;
  const std::string sec = "Force control";
  const bool integral = !values.subs(f.ki).is_zero();
  rep.section(sec).notes.push_back("m x'' + b x' + k (x - x0) = F, Fc = k (x - x0), F = " + std::string(f.ff.is_zero() ? "" : "ff Fd + ") +
                                   "kp (Fd - Fc)" + (integral ? " + ki int(Fd - Fc)" : ""));
  std::vector<ex> poly = {f.m, f.b, (f.k * (1 + f.kp)).expand()};
  if (integral) poly.push_back((f.k * f.ki).expand());
  const io::Value polyShown = io::Value::exprVector(poly);
  rep.add(sec, io::Item{"/char_poly", "characteristic polynomial (highest power first)", polyShown, false,
                        integral ? "m s^3 + b s^2 + k (1 + kp) s + k ki" : "m s^2 + b s + k (1 + kp)"});
  ex inS = 0;
  for (size_t i = 0; i < poly.size(); ++i) inS += poly[i] * GiNaC::pow(core::sym("s"), static_cast<int>(poly.size() - 1 - i));
  rep.add(sec, io::Item{"/steps/char_poly_in_s", "the characteristic polynomial in s", io::Value::expr(inS), false, ""});
  // Routh conditions, in the case's symbols; those that hold as written (a positive number) are left out
  std::vector<ex> conditions = {f.m, f.b, poly[2]};
  if (integral) {
    conditions.push_back(poly[3]);
    conditions.push_back((f.b * poly[2] - f.m * poly[3]).expand());
  }
  std::vector<std::string> routh;
  bool failsAlways = false;  // a condition that is a number <= 0: unstable whatever the symbols
  for (const auto& e : conditions) {
    if (positiveNumber(e)) continue;
    const ex p = e.expand();
    const bool number = GiNaC::is_a<GiNaC::numeric>(p);
    failsAlways = failsAlways || number;
    const GiNaC::numeric content = number ? GiNaC::numeric(1) : p.integer_content();  // 20000 - 1000 ki > 0 is 20 - ki > 0
    routh.push_back(io::sympyString(content.is_positive() ? (p / content).expand() : p) + " > 0");
  }
  rep.add(sec, io::Item{"/stability", "Routh conditions", io::Value::textList(routh), false,
                        routh.empty()  ? "every condition holds: every coefficient is a positive number"
                        : failsAlways ? "a condition is a number that is not positive: the loop is unstable"
                                      : ""});
  const ex Fc = integral ? f.fd : ((f.ff + f.kp) * f.fd / (1 + f.kp)).normal();
  const ex x = f.x0 + (Fc / f.k).normal();
  const std::vector<std::pair<std::string, ex>> steady = {{"Fc", Fc}, {"F", Fc}, {"x", x}, {"error", (f.fd - Fc).normal()}};
  const std::string ss = "Steady state";
  rep.section(ss).notes.push_back(std::string(integral ? "the integral action leaves no error: Fc = F = Fd"
                                                       : "without integral action: Fc = (ff + kp) Fd / (1 + kp), F = Fc") +
                                  (failsAlways ? " (not reached: the loop is unstable)" : ", when the loop is stable"));
  for (const auto& [key, v] : steady) rep.add(ss, io::Item{"/steady_state/" + key, key, io::Value::expr(v), false, ""});
  // numbers with the case's values
  std::vector<double> coefficients;
  for (const auto& e : poly)
    if (auto v = io::number(e, values)) coefficients.push_back(*v);
  if (coefficients.size() != poly.size()) return;
  if (!(coefficients[0] != 0)) throw InputError("system.m", "the mass must not be 0");
  rep.add(sec, io::Item{"/char_poly", "characteristic polynomial", io::Value::numberVector(Eigen::Map<Eigen::VectorXd>(coefficients.data(), static_cast<Eigen::Index>(coefficients.size()))),
                        true, ""});
  for (const auto& [key, v] : steady)
    if (auto n = io::number(v, values)) rep.add(ss, io::Item{"/steady_state/" + key, key, io::Value::number(*n), true, ""});
  bool stable = true;
  for (const auto& e : conditions) {
    const auto v = io::number(e, values);
    stable = stable && v && *v > 0;
  }
  // the roots, the independent check the text gives beside the Routh verdict
  const int order = static_cast<int>(coefficients.size()) - 1;
  Eigen::MatrixXd companion = Eigen::MatrixXd::Zero(order, order);
  for (int j = 0; j < order; ++j) companion(0, j) = -coefficients[static_cast<size_t>(j + 1)] / coefficients[0];
  for (int i = 1; i < order; ++i) companion(i, i - 1) = 1;
  const Eigen::VectorXcd roots = companion.eigenvalues();
  Eigen::MatrixXd rows(order, 2);
  for (int i = 0; i < order; ++i) rows.row(i) << roots[i].real(), roots[i].imag();
  rep.add(sec, io::Item{"/roots", "roots [re, im]", io::Value::numberMatrix(rows), true, ""});
  rep.add(sec, io::Item{"/checks/stable", "stable (Routh)", io::Value::text(stable ? "yes" : "no"), true,
                        stable ? "" : "the steady state is not reached"});
}

}  // namespace robosolve::control
