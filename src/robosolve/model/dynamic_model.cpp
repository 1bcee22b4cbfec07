#include "robosolve/model/dynamic_model.hpp"

#include "robosolve/model/dynamics.hpp"

namespace robosolve::model {

DynamicTerms lagrangianTerms(const core::TrigMatrix& M, const std::vector<bool>& inCoefficients,
                             std::optional<core::TrigPoly> U) {
  DynamicTerms d;
  CoriolisTerms cs = coriolisTerms(M, inCoefficients);
  d.c = std::move(cs.c);
  d.S = std::move(cs.S);
  if (U) {
    d.g = gradient(*U, inCoefficients);
    d.U = std::move(U);
    d.gNote = "g = (dU/dq)^T";
  } else {
    d.g.assign(M.rows, core::TrigPoly(M.rows));
    d.gNote = "no \"gravity\" in the robot: it moves in a horizontal plane, g(q) = 0";
  }
  return d;
}

GravityTerms GravityTerms::fromRobot(const Robot& robot) {
  GravityTerms t{coefficientVariables(robot), potentialEnergy(robot), {}};
  t.g = gradient(t.U, t.prismatic);
  return t;
}

GravityTerms GravityTerms::fromDH(const DHRobot& robot, const DHKinematics& kin) {
  GravityTerms t{robot.prismatic(), potentialEnergy(robot, kin), {}};
  t.g = gradient(t.U, t.prismatic);
  return t;
}

DynamicModel DynamicModel::fromRobot(const Robot& robot) { return fromRobot(robot, linkInertiaMatrices(robot)); }

DynamicModel DynamicModel::fromRobot(const Robot& robot, const std::vector<core::TrigMatrix>& links) {
  DynamicModel m;
  m.M = sumMatrices(links);
  m.prismatic = coefficientVariables(robot);
  m.terms = lagrangianTerms(m.M, m.prismatic, robot.gravity ? std::optional(potentialEnergy(robot)) : std::nullopt);
  return m;
}

DynamicModel DynamicModel::fromDH(const DHRobot& robot, const DHKinematics& kin) {
  return fromDH(robot, kin, linkInertiaMatrices(robot, kin));
}

DynamicModel DynamicModel::fromDH(const DHRobot& robot, const DHKinematics& kin,
                                  const std::vector<core::TrigMatrix>& links) {
  DynamicModel m;
  m.M = sumMatrices(links);
  m.prismatic = robot.prismatic();
  m.terms = lagrangianTerms(m.M, m.prismatic,
                            robot.gravity ? std::optional(potentialEnergy(robot, kin)) : std::nullopt);
  if (!robot.gravity) m.terms.gNote = "no \"gravity\" in the robot: U = 0, g(q) = 0";
  return m;
}

DynamicModel DynamicModel::fromGiven(const core::TrigMatrix& M, const std::vector<bool>& prismatic,
                                     const std::optional<std::vector<core::TrigPoly>>& g) {
  DynamicModel m;
  m.M = M;
  m.prismatic = prismatic;
  CoriolisTerms cs = coriolisTerms(M, prismatic);
  m.terms.c = std::move(cs.c);
  m.terms.S = std::move(cs.S);
  if (g) {
    m.terms.g = *g;
    m.terms.gNote = "as given";
  } else {
    m.terms.g.assign(M.rows, core::TrigPoly(M.rows));
    m.terms.gNote = "no \"g\" in the model: g(q) = 0";
  }
  return m;
}

}  // namespace robosolve::model
