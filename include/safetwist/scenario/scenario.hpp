#pragma once
/// \file
/// Scenario files (YAML): the whole description of one closed-loop run. The keys are a
/// public interface, documented in docs/scenario.md.
///
/// Loading validates every key once (type, size against the number of joints, range);
/// unknown keys are errors, so a typo never silently falls back to a default. Errors are
/// ScenarioError with "FILE:LINE:COLUMN: KEY: expected ..., got ... (hint)".
/// Not real-time: loading allocates and throws.

#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "safetwist/common/error.hpp"
#include "safetwist/common/parameters.hpp"
#include "safetwist/control/law_entry.hpp"
#include "safetwist/control/tracking_controller.hpp"
#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/model_entry.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/stage_entry.hpp"
#include "safetwist/sim/disturbance.hpp"
#include "safetwist/sim/simulator.hpp"
#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::scenario {

class ScenarioError : public ConfigError {
 public:
  using ConfigError::ConfigError;
};

/// The `compare:` block: what `safetwist compare` runs when no --methods are given, and
/// named controller / safety blocks that methods may refer to (comparison.hpp).
struct ComparisonSettings {
  std::vector<std::string> methods;                ///< compare.methods
  std::map<std::string, std::string> controllers;  ///< compare.controllers: name -> YAML block
  std::map<std::string, std::string> safety;       ///< compare.safety: name -> YAML block
};

/// The `disturbance` block, kept as a description so that a sweep can rebuild it with its
/// own seed and scale (issue 4). Every part is optional; the parts add up.
struct DisturbanceSpec {
  std::vector<sim::SineTerm> sines;  ///< `sines`
  std::vector<sim::StepTerm> steps;  ///< `steps`
  Vector random_rms;                 ///< `random.rms`, n (empty: no random torque) [N m]
  double random_bandwidth = 0.0;     ///< `random.bandwidth` [Hz]
  int random_components = 32;        ///< `random.components`
  std::optional<double> bound;       ///< `bound`: ||tau_d||_2 <= eps_d (eq. 1) [N m]

  bool empty() const { return sines.empty() && steps.empty() && random_rms.size() == 0; }
  /// The disturbance with every amplitude multiplied by `scale` (the bound is not scaled),
  /// the random part seeded by `seed`; null when empty(). Allocates.
  std::unique_ptr<sim::Disturbance> build(int dof, double scale, std::uint64_t seed) const;
  /// E.g. "1 sine term(s) + random 10 Hz, bounded by 2 N m".
  std::string describe() const;
};

/// The `uncertainty` block: what a sweep draws for each run (issue 4). Absent parts are
/// not drawn.
struct UncertaintySpec {
  enum class Distribution { kUniform, kNormal };
  /// Relative error of each controller-model parameter: uniform in [-r, r] or normal with
  /// standard deviation r clipped to +-3r (`controller_model.relative`).
  double model_relative = 0.0;
  Distribution model_distribution = Distribution::kUniform;
  /// The parameters drawn (names of DynamicsModel::parameterNames()); empty: all.
  std::vector<std::string> model_parameters;
  /// `disturbance_scale: {min, max}`: the disturbance's amplitudes are multiplied by a
  /// factor drawn uniformly in [min, max].
  std::optional<std::pair<double, double>> disturbance_scale;

  bool drawsModel() const { return model_relative > 0.0; }
};

/// What one run of a sweep changes against the scenario: drawn by drawVariation(), applied
/// by makeSimulator(). The default is the scenario itself.
struct RunVariation {
  std::uint64_t seed = 0;  ///< seeds the measurement noise and the random disturbance
  /// Per controller-model parameter (DynamicsModel::parameters() order): its relative error
  /// epsilon (the value used is p (1 + epsilon)); empty: the model as loaded.
  Vector model_errors;
  double disturbance_scale = 1.0;
  /// If set: every constraint's tolerance delta for this run (`safetwist margin`).
  std::optional<double> tolerance;
  /// The drawn values as (column name, value), for runs.csv: "mismatch.NAME" per drawn
  /// parameter and "disturbance_scale" when drawn.
  std::vector<std::pair<std::string, double>> drawn;
  /// false: the run's log keeps only its latest row (SimulationSettings::keep_log), for a
  /// caller that accumulates the metrics as the run goes (runSweep()).
  bool keep_log = true;
};

/// One `workspace` entry: the tip of a planar arm kept on one side of a line (a table, a
/// wall): normal^T p(q) <= offset, tightened by tolerance for the safety stage (issue 5).
struct WorkspacePlane {
  Vector lengths;          ///< link lengths [m], n
  Eigen::Vector2d normal;  ///< outward normal of the forbidden side (any length)
  double offset = 0.0;     ///< [m, in units of the normal]
  double tolerance = 0.0;  ///< margin of the safety stage, >= 0
};

/// One task-space or self-collision barrier as the scenario gave it (docs/scenario.md,
/// "Task-space and self-collision barriers"): h = distance - margin >= 0 is the hard
/// constraint (measured), h - tolerance >= 0 what the safety stage keeps.
struct TaskSpaceBarrierSpec {
  std::string name;        ///< "<piece>-<obstacle>" or "<piece>-<piece>": the log's phi_<name>
  std::string piece;       ///< the robot piece
  std::string other;       ///< the obstacle, or the other piece
  bool self = false;       ///< other is a piece of the robot (self-collision)
  double margin = 0.0;     ///< m, >= 0
  double tolerance = 0.0;  ///< m, >= 0
};

/// What the scenario took from the robot's file (ModelEntry::describe): the entries
/// `constraints: [{from_model: position_limits | velocity_limits, ...}]` and
/// `actuation.torque_limit: from_model` (docs/scenario.md, "Limits from the robot file").
/// summary.json ("limits_from_model") and the printed summary show it; empty() when the
/// scenario took nothing from the file.
struct ModelLimits {
  std::string file;                 ///< the robot's file, as opened
  std::vector<std::string> joints;  ///< its joint names, in the order of q
  /// One `from_model: position_limits` entry: lower_i + margin <= q_i <= upper_i - margin
  /// for each of its joints, as two linear constraints (upper, then lower) from
  /// first_constraint on, each with `tolerance`.
  struct Position {
    int entry = 0;  ///< 1-based: constraints[entry]
    double margin = 0.0;
    double tolerance = 0.0;
    std::vector<int> joints;   ///< 0-based joint indices
    Vector lower, upper;       ///< the file's limits of those joints
    int first_constraint = 0;  ///< 0-based index into Scenario::constraints
  };
  std::vector<Position> position;
  /// The `from_model: velocity_limits` entry: the stage's velocity_limit = scale x the file's.
  struct Velocity {
    int entry = 0;  ///< 1-based: constraints[entry]
    double scale = 1.0;
    Vector limit;  ///< scale x the file's limits, n
    /// The stage that keeps them (its `velocity_limit`); "none" when safety.method is none.
    std::string kept_by;
  };
  std::optional<Velocity> velocity;
  /// `actuation.torque_limit: from_model`: the file's effort limits, n.
  std::optional<Vector> torque_limit;

  bool empty() const { return position.empty() && !velocity && !torque_limit; }
};

/// The `controller` block: a registered tracking law (registry/builtin.hpp) and the values
/// of its parameters, complete (defaults filled in) and validated.
struct ControllerSpec {
  const control::TrackingLawEntry* law = nullptr;
  ParameterValues parameters;

  /// `controller.type`, e.g. "adaptive_super_twisting".
  const std::string& type() const { return law->name; }
  /// The law with these parameters on `model` (the scenario's, or a sweep's drawn one).
  /// Allocates; throws ConfigError only for a model the law cannot use.
  std::unique_ptr<control::TrackingController> build(
      std::unique_ptr<model::DynamicsModel> model) const {
    return law->make(std::move(model), parameters);
  }
};

/// The `safety` block: a registered safety stage (registry/builtin.hpp) and the values of its
/// parameters, complete (defaults filled in) and validated. A null stage is `none`.
struct SafetySpec {
  const safety::SafetyStageEntry* stage = nullptr;
  ParameterValues parameters;

  /// `safety.method`, e.g. "reference_shaping"; "none" for a null stage.
  const std::string& method() const {
    static const std::string kNone = "none";
    return stage ? stage->name : kNone;
  }
  safety::StageKind kind() const { return stage ? stage->kind : safety::StageKind::kNone; }
  /// The stage with these parameters in `context` (a null stage builds nothing).
  /// Allocates; throws ConfigError for constraints or a model the stage cannot use.
  safety::BuiltStage build(const safety::StageContext& context) const {
    return stage ? stage->make(parameters, context) : safety::BuiltStage{};
  }
};

struct Scenario {
  std::string name;         ///< `name`, or the file's stem
  std::string source_path;  ///< the file it was loaded from
  /// Every other file the scenario read (MJCF/URDF models, CSV trajectories), as opened
  /// (relative paths resolved against the scenario's directory), in reading order.
  std::vector<std::string> input_files;
  /// The scenario document after every --set, as YAML text (yaml-cpp's emitter): what was
  /// actually run, e.g. for a sweep's identity.
  std::string resolved_text;
  sim::SimulationSettings settings;
  std::unique_ptr<model::DynamicsModel> robot;             ///< the plant
  std::unique_ptr<model::DynamicsModel> controller_model;  ///< (M^, C^, G^, F^)
  std::string robot_description;                           ///< e.g. "planar3r_lumped"
  std::string robot_file;  ///< the robot's model file when its type reads one (mujoco)
  /// The robot's registered type (registry::models(): `robot.type`).
  const model::ModelEntry* robot_type = nullptr;
  /// `integrator.method` names the robot's type (`mujoco`): the plant steps itself, by
  /// robot_type->plant_stepper (MuJoCo's mj_step from robot_file).
  bool mujoco_plant = false;
  /// `integrator.file_actuators` (a plant that steps itself only): what the plant does with
  /// the actuators the robot file declares; disabled unless the scenario says `keep`.
  model::FileActuators file_actuators = model::FileActuators::kDisable;
  /// Those actuators (PlantStepper::fileActuators(): names in the file's order) when the
  /// plant steps itself, else empty: the run's notice (fileActuatorsNotice) and summary.json.
  std::vector<std::string> plant_actuators;
  std::string controller_model_description;  ///< e.g. "constant_inertia(diag) + robot bias"
  std::unique_ptr<trajectory::Trajectory> trajectory;
  std::string trajectory_description;
  ControllerSpec controller;  ///< `controller`
  std::vector<safety::LinearConstraint> constraints;
  /// Where each of `constraints` comes from, for messages: "" for an entry written as
  /// {w, b}, or for one generated from the file "constraints[1] (from_model: joint
  /// 'panda_joint3', q3 <= 2.8473)" (its limit less the margin).
  std::vector<std::string> constraint_origins;
  /// What was taken from the robot's file (constraints, velocity and torque limits).
  ModelLimits model_limits;
  /// `workspace` (kept by the stages that keep the general constraints: reference_governor
  /// and cbf_qp)
  std::vector<WorkspacePlane> workspace;
  /// `robot_geometry`, `obstacles`, `collision`, `self_collision`: the task-space and
  /// self-collision barriers (empty: none). task_space_hard measures h = D - margin (log,
  /// summary); task_space_kept, h = D - margin - tolerance, is what the stages keep
  /// (generalConstraints). Both are mujoco::TaskSpaceBarriers on the robot file.
  std::vector<TaskSpaceBarrierSpec> task_space;
  std::shared_ptr<const safety::BarrierGroup> task_space_hard;
  std::shared_ptr<const safety::BarrierGroup> task_space_kept;
  SafetySpec safety;  ///< `safety`
  ComparisonSettings comparison;
  std::unique_ptr<sim::Disturbance> disturbance;  ///< null: none (built from disturbance_spec)
  std::string disturbance_description;
  DisturbanceSpec disturbance_spec;
  UncertaintySpec uncertainty;
  std::uint64_t seed = 0;  ///< `seed`: the run's noise and random disturbance

  /// A fresh simulator for this scenario (the models, trajectory and disturbance are
  /// cloned, so the scenario can make many).
  std::unique_ptr<sim::Simulator> makeSimulator() const { return makeSimulator(nominal()); }
  /// The same with a run's variation applied (drawn model, disturbance scale and seeds).
  /// Throws ConfigError if a drawn model is invalid.
  std::unique_ptr<sim::Simulator> makeSimulator(const RunVariation& variation) const;
  /// `set` with the scenario's workspace barriers (tightened by their tolerance): what a
  /// stage that keeps the general constraints is built on (StageContext::general; its own
  /// joint limits come from its parameters).
  safety::ReferenceConstraintSet generalConstraints(const safety::LinearConstraintSet& set) const;
  /// The variation that changes nothing, with the scenario's seed.
  RunVariation nominal() const;
  /// Run `run_seed`'s draws from the uncertainty block (deterministic in run_seed).
  RunVariation drawVariation(std::uint64_t run_seed) const;
};

/// Loads and validates a scenario file. `overrides` are "dotted.key=YAML value" strings
/// (the CLI's --set) applied to the document before validation, e.g.
/// "safety.method=none" or "controller.gamma_min=0".
Scenario loadScenario(const std::string& path, const std::vector<std::string>& overrides = {});

/// The same from text (for tests); `name_for_messages` stands in for the path in errors.
Scenario loadScenarioFromString(const std::string& yaml, const std::string& name_for_messages,
                                const std::vector<std::string>& overrides = {});

}  // namespace safetwist::scenario
