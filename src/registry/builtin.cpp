#include "safetwist/registry/builtin.hpp"

#include "safetwist/control/adaptive_super_twisting.hpp"
#include "safetwist/control/computed_torque_pd.hpp"
#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"
#include "safetwist/control/sliding_mode_controller.hpp"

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

}  // namespace safetwist::registry
