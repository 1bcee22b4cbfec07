#pragma once
// The planar chain of a case ("robot": {"joints": [...]}, README): its reader, its schema tables and its numbers.
// The DH form of "robot" is io/dh_table.
#include <optional>
#include <string>
#include <vector>

#include "robosolve/io/case.hpp"
#include "robosolve/model/robot.hpp"

namespace robosolve::io {

/// The "robot" block, its joints and its payload.
const Table& robotTable();
const Table& jointTable();
const Table& payloadTable();

/// "type": "R" or "P" (lowercase accepted); InputError naming the node otherwise.
model::JointType readJointType(const Node& type);
/// The schema's "type" field that readJointType reads (one description for both robot forms).
Field jointTypeField();

/// Reads the "robot" block; `coordinates` comes from the case's "coordinates" field.
/// `needMasses`: a missing m is an error naming the joint's path.
model::Robot readRobot(const Node& robot, model::Coordinates coordinates, bool needMasses);
model::Coordinates readCoordinates(const Node& root);

/// Masses and inertias (joints and payload) are nonnegative and finite where they have a numeric value:
/// a negative one makes M and U meaningless. InputError naming the field (`robot.joints[1].m`).
void checkMassesAndInertias(const model::Robot& robot, const core::Values& values, const Node& robotNode);

/// The robot with every parameter evaluated; nullopt when some symbol has no value.
std::optional<model::NumericRobot> numericRobot(const model::Robot& robot, const core::Values& values);
/// The symbols of the robot's parameters (lengths, offsets, masses, CoMs, inertias, gravity, payload) that
/// have no value, sorted and unique: what numericRobot misses.
std::vector<std::string> missingRobotValues(const model::Robot& robot, const core::Values& values);

}  // namespace robosolve::io
