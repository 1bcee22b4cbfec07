#pragma once
// The pdgain kind's own pieces between reading and solving: its gravity model, the report sections (one file
// per group: gravity_report, alpha_report, simulation_report) and small shared helpers. Private to the kind.
#include <optional>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "robosolve/core/trig.hpp"
#include "robosolve/io/report.hpp"
#include "robosolve/problems/common.hpp"
#include "robosolve/problems/pdgain/alpha.hpp"
#include "robosolve/problems/pdgain/pdgain.hpp"
#include "robosolve/problems/pdgain/structure.hpp"

namespace robosolve::pdgain {

inline const char* const kSecG = "Gravity";
inline const char* const kSecH = "Hessian of the potential";
inline const char* const kSecA = "Bound alpha >= max_q ||dg/dq||";
inline const char* const kSecK = "Proportional gains";
inline const char* const kSecS = "Closed-loop simulation";
inline const char* const kSecD = "Derivation";

/// "root.key" (or "key" at the case's root).
std::string childPath(const std::string& root, const std::string& key);
/// The word "unbounded" as a symbol, so that it sits in expression vectors (JSON: "unbounded").
const core::symbol& unboundedSymbol();
std::string fmtNumber(double x);
/// An expression without symbols (a robot given in numbers): printed as its number, the exact form in --steps.
bool isPureNumber(const ex& e);

/// U(q), g = (dU/dq)^T and dg/dq = d^2U/dq^2 (prismatic positions may sit in the coefficients).
struct GravityModel {
  std::vector<bool> inCoef;  // q_p may appear in coefficients (prismatic joints)
  core::TrigPoly U;
  std::vector<core::TrigPoly> g;
  core::TrigMatrix H;  // dg/dq
};
GravityModel gravityModel(const PdgainCase& c);

/// alpha with the case's numbers: the search's value (attained) and its certified upper bound.
struct NumericAlpha {
  std::optional<double> value, upper;
};

// gravity_report.cpp
void addIntroNotes(io::Report& rep, const PdgainCase& c);
/// U = -sum_i m_i g^T p_ci, g = (dU/dq)^T, the feedforward g(qd), and g at the case's q.
void addGravitySection(io::Report& rep, const PdgainCase& c, const GravityModel& m, const problems::Presenter& pr,
                       const problems::Evaluator& ev);
/// dg/dq = d^2U/dq^2 (symmetric), at the case's q with its spectral norm.
void addHessianSection(io::Report& rep, const GravityModel& m, const problems::Presenter& pr, const problems::Evaluator& ev);
/// U_i, U = sum U_i, g = (dU/dq)^T, g(qd), dg/dq, the argument for alpha, the gain conditions.
void addDerivation(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                   const problems::Presenter& pr);

// alpha_report.cpp
void addSymbolicAlpha(io::Report& rep, const SymbolicAlpha& sa, const GravityModel& m, int n);
/// C of the structured bound with the case's numbers (nullopt when a value is missing).
std::optional<Eigen::MatrixXd> numericC(const SymbolicAlpha& sa, const core::Values& values, int n);
/// max_q ||dg/dq|| with the case's numbers: the certified branch and bound, or lambda_max(C).
NumericAlpha addNumericAlpha(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                             const AlphaOptions& opt);
void addGainConditions(io::Report& rep, const SymbolicAlpha& sa, const NumericAlpha& num, int n);
void addKpCheck(io::Report& rep, const PdgainCase& c, const SymbolicAlpha& sa, const NumericAlpha& num);
void addKdCheck(io::Report& rep, const PdgainCase& c);
/// The search's options for dg/dq's size (a DH robot's many terms: a smaller evaluation budget).
AlphaOptions searchOptions(const NumericTrigMatrix& H, AlphaOptions opt);

// alpha_affine.cpp
/// A prismatic position in dg/dq without limits: ||dg/dq|| <= alpha + sum_p beta_p |q_p| (alpha_affine),
/// symbolic (not for a DH robot) and certified with the case's numbers.
void addAffineAlpha(io::Report& rep, const PdgainCase& c, const GravityModel& m, const SymbolicAlpha& sa,
                    const problems::Presenter& pr, const AlphaOptions& opt, bool steps);

// simulation_report.cpp
/// With --simulate (or --plot, --csv): the closed loop's final error and speed; the CSV and the plot as files.
void addSimulationSection(io::Report& rep, std::vector<problems::OutputFile>& files, const PdgainCase& c,
                          const PdgainOptions& opt);

}  // namespace robosolve::pdgain
