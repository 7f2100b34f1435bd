#include "safetwist/registry/builtin.hpp"

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/control/computed_torque_pd.hpp"
#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"
#include "safetwist/control/sliding_mode_controller.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"
#include "safetwist/mujoco/mujoco_model.hpp"
#include "safetwist/trajectory/csv_trajectory.hpp"
#include "safetwist/trajectory/paper_trajectory.hpp"

namespace safetwist::registry {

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

const Registry<model::ModelEntry>& models() {
  static const Registry<model::ModelEntry> entries = [] {
    Registry<model::ModelEntry> r("robot type");
    r.add(model::planar3rLumpedEntry());
    r.add(model::planarArmEntry());
    r.add(mujoco::mujocoEntry());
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
