#pragma once
// The DH form of "robot": {"dh": [rows], "gravity": [gx, gy, gz]} (docs/spatial.md). A row's joint
// variable is q_i with coefficient 1 in its own field (theta for R, d for P); any other joint symbol in
// the table is refused naming the field.
#include "robosolve/io/case.hpp"
#include "robosolve/model/dh_chain.hpp"
#include "robosolve/model/dh_numeric.hpp"

namespace robosolve::io {

const Table& dhRobotTable();
const Table& dhRowTable();
/// The root field "robot" of a kind that takes either robot form.
Field anyRobotField();

/// True when the robot node gives a DH table ("dh"); InputError when it gives both forms.
bool isDHRobot(const Node& robot);

/// Reads the DH form. `needMasses`: a row without m is an error naming robot.dh[i].m.
/// Masses and the inertia's diagonal are checked nonnegative where `values` make them numbers.
model::DHRobot readDHRobot(const Node& robot, bool needMasses, const core::Values& values);

/// The case's DH robot `robot` (a child of `root`), where a `coordinates` field, if any, must say "dh".
model::DHRobot readCaseDHRobot(const Node& root, const Node& robot, bool needMasses, const core::Values& values);

/// The robot with every parameter a number (for the CAS-free model/dh_numeric); nullopt when a symbol has no value.
std::optional<model::NumericDHRobot> numericDHRobot(const model::DHRobot& robot, const core::Values& values);

/// The symbols of a DH robot's parameters that have no value (sorted, unique).
std::vector<std::string> missingDHValues(const model::DHRobot& robot, const core::Values& values);

}  // namespace robosolve::io
