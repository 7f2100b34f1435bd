#pragma once
// The scenario sections of issue 4 (internal to src/scenario): disturbance, measurement,
// actuation and uncertainty. Keys: docs/scenario.md.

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
/// `actuation`: torque limits and delay.
void readActuation(const Context& ctx, const YAML::Node& node, int n, sim::ActuationSettings& out);
/// `uncertainty`: the draws of a sweep; parameter names are checked against `model` (the
/// controller's model).
void readUncertainty(const Context& ctx, const YAML::Node& node, const model::DynamicsModel& model,
                     UncertaintySpec& out);

}  // namespace safetwist::scenario::detail
