#pragma once
/// \file
/// What a safety stage registers (registry/builtin.hpp): its `safety.method`, where it sits
/// in the loop, its parameter schema (the `safety.*` keys besides `method`), a factory, its
/// comparison presets and its documentation. Adding a stage is its own header and source (the
/// class, its settings struct with a StructSchema, an entry function) plus one line in
/// src/registry/builtin.cpp. Not real-time.

#include <functional>
#include <memory>
#include <string>
#include <vector>

#include "safetwist/common/parameters.hpp"
#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/safety_stage.hpp"

namespace safetwist::safety {

/// Where a stage sits in the loop (safety_stage.hpp).
enum class StageKind {
  kNone,       ///< no stage: q_r = q_d, tau = the controller's torque
  kReference,  ///< a ReferenceStage between the trajectory and the controller
  kTorque,     ///< a TorqueStage between the controller and the plant
};

/// What a stage's factory may use, all owned by the caller for the duration of the call.
struct StageContext {
  /// The scenario's linear position constraints (`constraints`, may be empty).
  const LinearConstraintSet& constraints;
  /// The same with the scenario's workspace barriers (`workspace`): what a stage that keeps
  /// the general constraints is built on (its own joint limits come from its parameters).
  const ReferenceConstraintSet& general;
  /// The controller's model (of this run: a sweep's drawn one); a stage clones it.
  const model::DynamicsModel& model;
  /// dt [s], the control period (1 / control_rate).
  double control_period;
};

/// The stage a factory built: one of the two (or neither, for `none`).
struct BuiltStage {
  std::unique_ptr<ReferenceStage> reference;  ///< q_d -> q_r
  std::unique_ptr<TorqueStage> torque;        ///< tau_nom -> tau
};

/// One named safety stage of `safetwist compare` (the SAFETY of CONTROLLER+SAFETY).
struct StagePreset {
  std::string name;
  /// One line for the documentation: the settings and why.
  std::string text;
  /// The `safety` block as flow YAML, e.g. "{method: cbf_qp, metric: acceleration}".
  std::string block;
};

struct SafetyStageEntry {
  std::string name;  ///< `safety.method`; the stage's typeName()
  StageKind kind = StageKind::kNone;
  std::string summary;        ///< one line: what the stage does (the docs table's row)
  std::string documentation;  ///< Markdown: notes on the stage, before its key table
  ParameterSchema schema;     ///< its `safety.*` keys (without `method`)
  /// Whether it keeps the general constraints: workspace barriers, and joint velocity and
  /// acceleration limits (the paper's Problem 2), besides the linear `constraints`.
  bool keeps_general_constraints = false;
  /// Whether it needs something to keep: at least one entry in `constraints`, or, for a
  /// stage that keeps the general constraints, a workspace entry or one of
  /// `constraint_parameters`.
  bool needs_constraints = false;
  /// Keys of its schema that are constraints of their own (joint limits).
  std::vector<std::string> constraint_parameters = {};
  /// The stage with complete, valid values (ParameterSchema::complete()). Allocates; throws
  /// ParameterError for a check across parameters or against the control period (e.g.
  /// k1^2 >= 4 k0), ConfigError for constraints or a model the stage cannot use.
  std::function<BuiltStage(const ParameterValues&, const StageContext&)> make;
  std::vector<StagePreset> presets;  ///< at least one
};

/// The entry of `none` (no stage). The other shipped stages declare theirs beside their
/// class (reference_shaper.hpp, reference_clamp.hpp, reference_governor.hpp,
/// cbf_qp_filter.hpp).
SafetyStageEntry noStageEntry();

}  // namespace safetwist::safety
