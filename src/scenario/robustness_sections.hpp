#pragma once
// The scenario sections of issue 4 (internal to src/scenario): disturbance, measurement,
// actuation and uncertainty. Keys: docs/scenario.md.

#include <functional>

#include <yaml-cpp/yaml.h>

#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/scenario/scenario.hpp"

#include "yaml_reader.hpp"

namespace safetwist::scenario::detail {

/// `disturbance`: fills s.disturbance_spec, s.disturbance (nominal: scale 1, the scenario's
/// seed is applied later by makeSimulator) and s.disturbance_description.
void readDisturbance(const Context& ctx, const YAML::Node& node, int n, Scenario& s);
/// `measurement`: noise, encoder resolution, velocity by differences.
void readMeasurement(const Context& ctx, const YAML::Node& node, int n,
                     sim::MeasurementSettings& out);
/// `actuation`: torque limits and delay. `torque_limit: from_model` is the robot file's
/// effort limits, which `from_model` returns (called with the key's node; it reports what
/// is wrong, e.g. a joint without an effort limit).
void readActuation(const Context& ctx, const YAML::Node& node, int n, sim::ActuationSettings& out,
                   const std::function<Vector(const YAML::Node&)>& from_model);
/// `uncertainty`: the draws of a sweep; parameter names are checked against `model` (the
/// controller's model).
void readUncertainty(const Context& ctx, const YAML::Node& node, const model::DynamicsModel& model,
                     UncertaintySpec& out);

}  // namespace safetwist::scenario::detail
