#include "safetwist/safety/stage_entry.hpp"

namespace safetwist::safety {

SafetyStageEntry noStageEntry() {
  SafetyStageEntry e;
  e.name = "none";
  e.kind = StageKind::kNone;
  e.summary = "q_r = q_d, tau = the controller's torque";
  e.documentation =
      "No stage: the constraints are only measured. Also what an absent `safety` block "
      "means.";
  e.make = [](const ParameterValues&, const StageContext&) { return BuiltStage{}; };
  e.presets = {{"none", "no safety stage", "{method: none}"}};
  return e;
}

}  // namespace safetwist::safety
