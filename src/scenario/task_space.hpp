#pragma once
// The task-space and self-collision sections of a scenario (internal to src/scenario):
// robot_geometry, obstacles, collision, self_collision. Keys: docs/scenario.md.

#include <yaml-cpp/yaml.h>

#include "safetwist/scenario/scenario.hpp"

#include "yaml_reader.hpp"

namespace safetwist::scenario::detail {

/// The names of the four top-level keys.
inline const char* const kTaskSpaceKeys[] = {"robot_geometry", "obstacles", "collision",
                                             "self_collision"};

/// Reads the four sections of `top` (a map reader of the document) into s.task_space,
/// s.task_space_hard and s.task_space_kept, and adds the hard group to the measured ones.
/// Needs s.robot, s.robot_type and s.robot_file. Fails (ScenarioError at the key) on an
/// unknown name (listing the names that exist, with a did-you-mean), a radius <= 0, a pair
/// of adjacent bodies, an obstacle type it cannot do, a robot without a file or a build
/// without MuJoCo.
void readTaskSpace(const Context& ctx, MapReader& top, Scenario& s);

/// Refuses an initial configuration q0 (t = 0) at which a barrier is violated, naming the
/// pair and its distance; nothing when allow_outside.
void checkTaskSpaceStart(const Context& ctx, const YAML::Node& at, const Scenario& s,
                         bool allow_outside);

}  // namespace safetwist::scenario::detail
