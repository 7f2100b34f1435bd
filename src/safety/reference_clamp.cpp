#include "safetwist/safety/reference_clamp.hpp"

#include <memory>
#include <utility>

namespace safetwist::safety {

ReferenceClamp::ReferenceClamp(LinearConstraintSet constraints)
    : shaper_(std::move(constraints)) {}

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
