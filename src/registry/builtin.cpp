#include "safetwist/registry/builtin.hpp"

#include <algorithm>
#include <string>

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/control/computed_torque_pd.hpp"
#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"
#include "safetwist/control/sliding_mode_controller.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"
#include "safetwist/safety/cbf_qp_filter.hpp"
#include "safetwist/safety/reference_clamp.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/safety/reference_shaper.hpp"
#if SAFETWIST_WITH_MUJOCO
#include "safetwist/mujoco/mujoco_model.hpp"
#endif
#if SAFETWIST_WITH_PINOCCHIO
#include "safetwist/pinocchio/pinocchio_model.hpp"
#endif
#include "safetwist/trajectory/csv_trajectory.hpp"
#include "safetwist/trajectory/paper_trajectory.hpp"

namespace safetwist::registry {

// SAFETWIST_WITH_MUJOCO (1 or 0, CMakeLists.txt): whether src/mujoco is built. Whatever
// names it (its headers, the registration of the MuJoCo model type) sits inside
// `#if SAFETWIST_WITH_MUJOCO`.
bool withMujoco() noexcept {
#if SAFETWIST_WITH_MUJOCO
  return true;
#else
  return false;
#endif
}

// Likewise SAFETWIST_WITH_PINOCCHIO for src/pinocchio and the `pinocchio` model type.
bool withPinocchio() noexcept {
#if SAFETWIST_WITH_PINOCCHIO
  return true;
#else
  return false;
#endif
}

std::string missingFromBuild(std::string_view name) {
  if (name == "mujoco" && !withMujoco()) {
    return "'mujoco' needs MuJoCo, and this safetwist was built without it "
           "(SAFETWIST_WITH_MUJOCO=OFF)";
  }
  if (name == "pinocchio" && !withPinocchio()) {
    return "'pinocchio' needs Pinocchio, and this safetwist was built without it "
           "(SAFETWIST_WITH_PINOCCHIO=OFF)";
  }
  return "";
}

const Registry<control::TrackingLawEntry>& trackingLaws() {
  static const Registry<control::TrackingLawEntry> laws = [] {
    Registry<control::TrackingLawEntry> r("controller type");
    r.add(control::adaptiveSuperTwistingEntry());
    r.add(control::superTwistingEntry());
    r.add(control::shtesselAdaptiveSuperTwistingEntry());
    r.add(control::slidingModeEntry());
    r.add(control::computedTorquePdEntry());
    return r;
  }();
  return laws;
}

std::vector<const control::LawPreset*> lawPresets() {
  std::vector<const control::LawPreset*> out;
  for (const control::TrackingLawEntry& law : trackingLaws().entries()) {
    for (const control::LawPreset& p : law.presets) out.push_back(&p);
  }
  return out;
}

const Registry<safety::SafetyStageEntry>& safetyStages() {
  static const Registry<safety::SafetyStageEntry> stages = [] {
    Registry<safety::SafetyStageEntry> r("safety method");
    r.add(safety::noStageEntry());
    r.add(safety::referenceShapingEntry());
    r.add(safety::clampEntry());
    r.add(safety::referenceGovernorEntry());
    r.add(safety::cbfQpEntry());
    return r;
  }();
  return stages;
}

std::vector<const safety::StagePreset*> stagePresets() {
  // The order of compare's messages and documentation, kept from before the registry: the
  // paper's layer first, the baselines last. A preset not listed here follows them.
  static const std::vector<std::string> kCompareOrder = {
      "reference_shaping", "reference_governor", "cbf_qp", "cbf_qp_acceleration", "clamp", "none"};
  std::vector<const safety::StagePreset*> all, out;
  for (const safety::SafetyStageEntry& stage : safetyStages().entries()) {
    for (const safety::StagePreset& p : stage.presets) all.push_back(&p);
  }
  for (const std::string& name : kCompareOrder) {
    for (const safety::StagePreset* p : all) {
      if (p->name == name) out.push_back(p);
    }
  }
  for (const safety::StagePreset* p : all) {
    if (std::find(out.begin(), out.end(), p) == out.end()) out.push_back(p);
  }
  return out;
}

const Registry<model::ModelEntry>& models() {
  static const Registry<model::ModelEntry> entries = [] {
    Registry<model::ModelEntry> r("robot type");
    r.add(model::planar3rLumpedEntry());
    r.add(model::planarArmEntry());
#if SAFETWIST_WITH_MUJOCO
    r.add(mujoco::mujocoEntry());
#endif
#if SAFETWIST_WITH_PINOCCHIO
    r.add(pinocchio::pinocchioEntry());
#endif
    return r;
  }();
  return entries;
}

const Registry<trajectory::TrajectoryEntry>& trajectories() {
  static const Registry<trajectory::TrajectoryEntry> entries = [] {
    Registry<trajectory::TrajectoryEntry> r("trajectory type");
    r.add(trajectory::paperTrajectoryEntry());
    r.add(trajectory::csvTrajectoryEntry());
    return r;
  }();
  return entries;
}

}  // namespace safetwist::registry
