#include "safetwist/registry/builtin.hpp"

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/control/computed_torque_pd.hpp"
#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"
#include "safetwist/control/sliding_mode_controller.hpp"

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

std::string missingFromBuild(std::string_view name) {
  if (name == "mujoco" && !withMujoco()) {
    return "'mujoco' needs MuJoCo, and this safetwist was built without it "
           "(SAFETWIST_WITH_MUJOCO=OFF)";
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

}  // namespace safetwist::registry
