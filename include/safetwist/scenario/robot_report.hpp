#pragma once
/// \file
/// `safetwist robot FILE [--type TYPE] [--scenario]`: what a robot file declares, as the
/// registered model type that reads it describes it (ModelEntry::describe): its joints with
/// their position, velocity and effort limits, its bodies with their masses, its sites and
/// actuators; and a starting scenario for the file that `safetwist check` accepts and
/// `safetwist run` runs. Not real-time.

#include <string>

#include "safetwist/model/model_entry.hpp"
#include "safetwist/model/robot_description.hpp"

namespace safetwist::scenario {

/// The registered model type that reads `file`: `type` when it is not empty (it must have a
/// describe()), else the one its extension names: `.xml` (MJCF) and `.urdf` are read by
/// `mujoco`. Throws ConfigError naming what is wrong (an unknown type, a type without a
/// file, an extension that names none, a type this build leaves out).
const model::ModelEntry& describingType(const std::string& file, const std::string& type);

/// What `file` declares, read by `type`. Throws ConfigError naming the file: missing, not a
/// regular file, or rejected by the type's reader.
model::RobotDescription describeRobot(const std::string& file, const model::ModelEntry& type);

/// The text `safetwist robot` prints: the joints (q1..qn in the scenario's order) with
/// their ranges, velocity and effort limits ("none" where the file has none), the bodies
/// with their parents and masses, the sites and the actuators.
std::string robotText(const model::RobotDescription& description, const std::string& type);

/// A starting scenario for the file (`safetwist robot --scenario`): robot.file as an
/// absolute path (the text may be saved anywhere); the joint position limits from the file
/// with a margin (`constraints: [{from_model: position_limits}]`, only the joints that have
/// limits), its velocity limits when every joint has one, `actuation.torque_limit:
/// from_model` when every joint has an effort limit; the paper's trajectory about the middle
/// of each range (`offset`), swinging over half of it, at most half of the velocity limit;
/// the paper's controller with gamma_min = 0 and reference_governor. 10 s at 1 kHz.
std::string startingScenario(const model::RobotDescription& description, const std::string& type);

}  // namespace safetwist::scenario
