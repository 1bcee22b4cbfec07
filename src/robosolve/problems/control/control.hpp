#pragma once
// `control`: the control laws of the course for a given robot (docs/control.md). One field `law` picks the law;
// each law is one file of this folder that composes the dynamic model (M, c, S, g of model::DynamicModel):
//   fbl         tau = M (ddqd + Kd de + Kp e) + c + g + Fv dq                 (e = qd - q, de = dqd - dq)
//   lyapunov    tau = M ddqd + S dqd + g + Fv dqd + Kp e + Kd de
//   slotine_li  tau = M ddqr + S dqr + g + Fv dqr + Kd s,  dqr = dqd + Lambda e, s = dqr - dq
//   energy      tau = g + Fv dq - (gamma/2) M dq (dT/dt = -gamma T), or the fastest decrease of E under |tau| <= tau_max
//   force       the 1-dof force loop F = ff Fd + kp (Fd - Fc) + ki int(Fd - Fc) on m x'' + b x' + k (x - x0) = F
//   ibvs        the interaction matrix of point features and the command V = k J^# (s_d - s)
#include <optional>
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/problems/cartesian/point.hpp"
#include "robosolve/problems/kind.hpp"

namespace robosolve::control {

using core::ex;

enum class Law { Fbl, Lyapunov, SlotineLi, Adaptive, Energy, Impedance, Force, Ibvs, IterativeGravity };

/// A gain matrix of n joints: a scalar (times I), a list (diagonal) or an n x n matrix.
struct Gain {
  int n = 0;
  std::vector<ex> cells = {};  // n x n, row-major
  bool diagonal = true;
  ex operator()(int i, int j) const { return cells[static_cast<size_t>(i * n + j)]; }
  std::vector<ex> times(const std::vector<ex>& v) const;
  io::Value value() const;
  static Gain diagonalOf(const std::vector<ex>& d);
};

/// The desired motion qd(t), dqd(t), ddqd(t) (the symbols qd_i, dqd_i, ddqd_i where not given).
struct Desired {
  std::vector<ex> q, dq, ddq;
  bool inTime = false;  // some entry depends on t
};

/// What every joint-space law reads: the robot or model, viscous friction, the desired motion, the time.
struct JointSpace {
  cartesian::Source source;
  std::vector<ex> fv;  // F_v, one per joint (0 without friction)
  bool friction = false;
  Desired desired;
  std::optional<ex> t;
};

/// The gains of fbl, lyapunov and slotine_li.
struct TrackingGains {
  Gain kp, kd;
  std::optional<Gain> lambda;  // slotine_li: Lambda (given, or Kd^-1 Kp)
  bool lambdaFromKp = false;   // slotine_li with kp: Kd s = Kp e + Kd de
  std::string from;            // "kp and kd", "poles", "omega and zeta"
};

struct EnergyLaw {
  bool kinetic = true;  // target "kinetic", else "max_decrease"
  ex gamma = 0;
  std::vector<ex> tauMax = {};
};

struct AdaptiveLaw {
  std::optional<std::vector<core::symbol>> known;  // absent: lengths, offsets and gravity of a robot; none for a model
};

struct ImpedanceLaw {
  std::optional<Gain> md;  // absent: M(q)
  bool mdForGains = false; // no md, poles placed with the robot's constant diagonal M (K = M Kp, D = M Kd)
  std::vector<ex> force;   // F (the symbols F1..Fn where not given)
  bool forceGiven = false;
};

struct IterativeGravityLaw {
  std::vector<ex> qd, q0, u0;  // q0: where the first PD starts from rest (default 0); u0: u_{-1} (default 0)
  std::string qdPath = "qd";
  double tolerance = 0.01;
};

struct ForceLaw {
  ex m, b, k, x0 = 0;
  ex kp = 0, ki = 0, ff = 0, fd = 0;
};

struct Feature {
  ex u, v, Z;
};
struct IbvsLaw {
  ex focal;
  std::vector<Feature> features;
  bool average = false;  // combine "average": the mean J_p (the barycenter feature)
  std::optional<std::vector<ex>> twist;
  std::optional<std::vector<Feature>> desired;  // the desired features (u, v); Z unused
  ex gain = 1;
};

/// "simulate": the closed loop's start, length, adaptation gain and the plant's own values (--simulate).
struct SimulationFields {
  std::optional<std::vector<ex>> q0, qdot0, aHat0;
  std::optional<ex> duration;
  std::optional<std::vector<ex>> gamma;  // Gamma: one entry for all, or one per coefficient (diagonal)
  std::vector<std::pair<core::symbol, ex>> plant;  // values that differ for the simulated robot
};

struct ControlCase {
  io::CaseCommon common;
  Law law = Law::Fbl;
  std::string lawName;
  std::optional<JointSpace> joint;
  std::optional<TrackingGains> gains;
  std::optional<EnergyLaw> energy;
  std::optional<AdaptiveLaw> adaptive;
  std::optional<ImpedanceLaw> impedance;
  std::optional<IterativeGravityLaw> iterative;
  std::optional<ForceLaw> force;
  std::optional<IbvsLaw> ibvs;
  SimulationFields simulation;
};

struct ControlOptions {
  bool steps = false;
  bool simulate = false;  // the closed loop of a joint-space law (also implied by plot or csv)
  std::string plot;       // SVG of e(t)
  std::string csv;        // t, q, qd, e (, e_model, a_hat)
};

const io::Table& caseTable();
ControlCase readControlCase(const io::Node& root);
problems::Solution solveControl(const ControlCase& c, const ControlOptions& opt);

problems::Kind& kind();

}  // namespace robosolve::control
