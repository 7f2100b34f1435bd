#pragma once
/// \file
/// The built-in registries: every tracking law, safety stage, model type and trajectory type
/// the scenario files, `compare`, summary.json, the documentation, the fuzz dictionaries and
/// the Python bindings know. Each is assembled once (thread-safe static initialisation) in
/// src/registry/builtin.cpp, one registration line per entry; read-only afterwards.
/// Not real-time.

#include <string>
#include <string_view>

#include "safetwist/common/registry.hpp"
#include "safetwist/control/law_entry.hpp"
#include "safetwist/model/model_entry.hpp"
#include "safetwist/safety/stage_entry.hpp"
#include "safetwist/trajectory/trajectory_entry.hpp"

namespace safetwist::registry {

/// True if this build has MuJoCo (CMake option SAFETWIST_WITH_MUJOCO, default ON): the
/// `mujoco` robot and controller-model type and `integrator.method: mujoco`. Without it
/// src/mujoco is not built, the type is not registered and a scenario naming it is refused
/// with missingFromBuild("mujoco").
bool withMujoco() noexcept;
/// True if this build has Pinocchio (CMake option SAFETWIST_WITH_PINOCCHIO, default ON): the
/// `pinocchio` robot and controller-model type. Without it src/pinocchio is not built and a
/// scenario naming the type is refused with missingFromBuild("pinocchio").
bool withPinocchio() noexcept;
/// If `name` is a type this build leaves out ("mujoco" without MuJoCo, "pinocchio" without
/// Pinocchio), why, for the loader's message in place of "expected one of ..."; else "".
std::string missingFromBuild(std::string_view name);

/// `controller.type`: adaptive_super_twisting, super_twisting,
/// shtessel_adaptive_super_twisting, sliding_mode, pd.
const Registry<control::TrackingLawEntry>& trackingLaws();

/// Every comparison preset of every law, in registration order (compare's default order).
std::vector<const control::LawPreset*> lawPresets();

/// `safety.method`: none, reference_shaping, clamp, reference_governor, cbf_qp.
const Registry<safety::SafetyStageEntry>& safetyStages();

/// Every comparison preset of every stage: compare's order (reference_shaping,
/// reference_governor, cbf_qp, cbf_qp_acceleration, clamp, none), then any other in
/// registration order.
std::vector<const safety::StagePreset*> stagePresets();
/// `robot.type` (also `controller_model.type` and `controller_model.bias_model.type` of a
/// robot type): planar3r_lumped, planar_arm, mujoco.
const Registry<model::ModelEntry>& models();

/// `trajectory.type`: paper, csv.
const Registry<trajectory::TrajectoryEntry>& trajectories();

}  // namespace safetwist::registry
