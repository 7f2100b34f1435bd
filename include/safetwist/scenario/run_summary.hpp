#pragma once
/// \file
/// What a finished run reports: summary.json (the scenario, its settings and the metrics of
/// method.md section 7, metrics at the top level) and a short human-readable text.
/// Not real-time.

#include <string>

#include "safetwist/common/status.hpp"
#include "safetwist/scenario/scenario.hpp"
#include "safetwist/sim/json_writer.hpp"
#include "safetwist/sim/metrics.hpp"

namespace safetwist::scenario {

/// summary.json. `status` is the simulator's final status; `stopped_at` the time [s] of
/// the last logged tick; `stop_reason` (Simulator::stopDescription()) is written as
/// "stop_reason" after "status" when it is not empty (a run that stopped early).
/// `mujoco_warnings` (Simulator::engineWarnings()) is written as "mujoco_warnings" after
/// "substeps" when it is >= 0, i.e. for a plant stepped by MuJoCo only; the other runs'
/// summary.json is as before (no key). A plant that steps itself also gets "plant":
/// {"file_actuators": "disabled" or "kept", "actuators": [the file's actuators by name]}.
/// With a task-space scenario and its log, "task_space" holds every barrier with its
/// minimum distance and violation time (writeTaskSpaceJson).
std::string summaryJson(const Scenario& scenario, const sim::Metrics& metrics, Status status,
                        double stopped_at, const std::string& stop_reason = {},
                        long mujoco_warnings = -1, const sim::SimulationLog* log = nullptr);

/// summary.json's "task_space" (nothing without task-space barriers): "pieces" (name, body,
/// radius, capsule), "obstacles" (name, type, position, rotation as 9 row-major numbers,
/// radius, half_length, half_sizes, moving), and "barriers": name, piece, other, self,
/// margin, tolerance and, from the log's phi_<name> column, min_distance (m: the smallest
/// distance - the hard one is distance >= margin) and violation_time (s with distance <
/// margin). Without a log the last two are null.
void writeTaskSpaceJson(sim::JsonWriter& json, const Scenario& scenario,
                        const sim::SimulationLog* log, double control_period);

/// task_space.csv: per logged row t, then each piece's core end points in the world
/// (<piece>_x0, _y0, _z0, and _x1, _y1, _z1 for a capsule) and each moving obstacle's
/// position (<obstacle>_x, _y, _z), from q of the log (the kinematics of the robot file).
/// For the 3-D figures. Throws std::runtime_error on I/O failure; nothing without
/// task-space barriers (returns false).
bool writeTaskSpaceCsv(const Scenario& scenario, const sim::SimulationLog& log,
                       const std::string& path);

/// An entry's parameters as one JSON object, in its schema's order: a list for a per-joint
/// or list parameter, a number, a word, or null for an absent optional one.
void writeParameters(sim::JsonWriter& json, const ParameterSchema& schema,
                     const ParameterValues& values);

/// One line (without a newline) saying what the plant does with the robot file's own
/// actuators, naming them, e.g. "the robot file's 3 actuators (shoulder, elbow, wrist) are
/// disabled: the controller's torque is the only actuation (...)"; "" when the plant does
/// not step itself or the file declares none. The CLI prints it once per command.
std::string fileActuatorsNotice(const Scenario& scenario);

/// A few lines for stdout; after the first, modelLimitsText() when the scenario took limits
/// from the robot's file.
std::string summaryText(const Scenario& scenario, const sim::Metrics& metrics, Status status);

/// What the scenario took from the robot's file (Scenario::model_limits), one line per joint
/// with the numbers applied: the position interval (after the margin), the velocity limit
/// (after the scale) and its stage, the torque limit; "" when it took nothing. `run` and
/// `check` print it.
std::string modelLimitsText(const Scenario& scenario);

/// The task-space and self-collision barriers, one line each ("    hand-table  hand vs
/// obstacle table, distance >= 0.02 m (kept: 0.025 m)"); "" when there are none. `check`
/// prints it.
std::string taskSpaceText(const Scenario& scenario);

}  // namespace safetwist::scenario
