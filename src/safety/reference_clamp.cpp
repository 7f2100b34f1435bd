#include "safetwist/safety/reference_clamp.hpp"

#include <memory>
#include <utility>

namespace safetwist::safety {

ReferenceClamp::ReferenceClamp(LinearConstraintSet constraints) : shaper_(std::move(constraints)) {}

Status ReferenceClamp::shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot,
                             VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) noexcept {
  const int n = dof();
  if (qd.size() != n || qd_dot.size() != n || qd_ddot.size() != n || qr.size() != n ||
      qr_dot.size() != n || qr_ddot.size() != n) {
    shaper_.writeHeld(qr, qr_dot, qr_ddot);
    return Status::kSizeMismatch;
  }
  if (!qd_dot.allFinite() || !qd_ddot.allFinite()) {
    shaper_.writeHeld(qr, qr_dot, qr_ddot);
    ++non_finite_events_;
    return Status::kNonFiniteInput;
  }
  // q_r: the projection of q_d onto S (or the held reference), exactly as the shaper's.
  const Status status = shaper_.project(qd, qr);
  if (status == Status::kNonFiniteInput || status == Status::kNonFiniteOutput) {
    shaper_.writeHeld(qr, qr_dot, qr_ddot);
    ++non_finite_events_;
    return status;
  }
  // The naive part: the derivatives are passed through untouched.
  qr_dot = qd_dot;
  qr_ddot = qd_ddot;
  return status;
}

std::unique_ptr<ReferenceStage> ReferenceClamp::clone() const {
  return std::make_unique<ReferenceClamp>(*this);
}

}  // namespace safetwist::safety

namespace safetwist::safety {

SafetyStageEntry clampEntry() {
  SafetyStageEntry e;
  e.name = "clamp";
  e.kind = StageKind::kReference;
  e.summary =
      "the naive saturation many stacks use: q_r as for reference_shaping, but q_r' = q_d' and "
      "q_r'' = q_d'' (no derivative handling)";
  e.documentation =
      "It projects onto the linear `constraints` only and takes no keys besides `method`.";
  e.needs_constraints = true;
  e.make = [](const ParameterValues&, const StageContext& c) {
    BuiltStage out;
    out.reference = std::make_unique<ReferenceClamp>(c.constraints);
    return out;
  };
  e.presets = {
      {"clamp", "the naive saturation, the baseline of reference shaping", "{method: clamp}"}};
  return e;
}

}  // namespace safetwist::safety
