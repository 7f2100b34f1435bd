#include "safetwist/safety/reference_shaper.hpp"

#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

bool isAllFinite(ConstVectorRef v) noexcept {
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (!std::isfinite(v(j))) return false;
  }
  return true;
}

}  // namespace

ReferenceShaper::ReferenceShaper(LinearConstraintSet constraints)
    : constraints_(std::move(constraints)),
      projector_(constraints_.normals(), constraints_.tightenedOffsets()),
      held_reference_(Vector::Zero(constraints_.dof())) {
  // Initial held reference: the point of S nearest to the origin.
  const Status status = projector_.solve(held_reference_, held_reference_);
  if (status != Status::kOk || !isAllFinite(held_reference_)) {
    throw ConfigError(
        "ReferenceShaper: could not project the origin onto the safe set S (solver status '" +
        std::string(toString(status)) + "'); expected a well-conditioned nonempty set");
  }
}

Status ReferenceShaper::shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot,
                              VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) noexcept {
  const int n = dof();
  if (qd.size() != n || qd_dot.size() != n || qd_ddot.size() != n || qr.size() != n ||
      qr_dot.size() != n || qr_ddot.size() != n) {
    writeHeld(qr, qr_dot, qr_ddot);
    return Status::kSizeMismatch;
  }
  if (!isAllFinite(qd) || !isAllFinite(qd_dot) || !isAllFinite(qd_ddot)) {
    writeHeld(qr, qr_dot, qr_ddot);
    ++non_finite_events_;
    return Status::kNonFiniteInput;
  }
  // q_r = projection of q_d onto S (eq. 32, via the dual active-set solver).
  const Status status = projector_.solve(qd);
  if (status == Status::kNonFiniteOutput || !isAllFinite(projector_.solution())) {
    writeHeld(qr, qr_dot, qr_ddot);
    ++non_finite_events_;
    return Status::kNonFiniteOutput;
  }
  // q_r' = P q_d', q_r'' = P q_d'' with P the tangent projector of the active set (eq. 32).
  projector_.projectOntoActiveTangent(qd_dot, qr_dot);
  projector_.projectOntoActiveTangent(qd_ddot, qr_ddot);
  if (!isAllFinite(qr_dot) || !isAllFinite(qr_ddot)) {
    writeHeld(qr, qr_dot, qr_ddot);
    ++non_finite_events_;
    return Status::kNonFiniteOutput;
  }
  qr = projector_.solution();
  if (status == Status::kOk) held_reference_ = projector_.solution();
  return status;
}

Status ReferenceShaper::project(ConstVectorRef qd, VectorRef qr) noexcept {
  const int n = dof();
  if (qd.size() != n || qr.size() != n) {
    writeHeld(qr);
    return Status::kSizeMismatch;
  }
  if (!isAllFinite(qd)) {
    writeHeld(qr);
    ++non_finite_events_;
    return Status::kNonFiniteInput;
  }
  const Status status = projector_.solve(qd);
  if (status == Status::kNonFiniteOutput || !isAllFinite(projector_.solution())) {
    writeHeld(qr);
    ++non_finite_events_;
    return Status::kNonFiniteOutput;
  }
  qr = projector_.solution();
  if (status == Status::kOk) held_reference_ = projector_.solution();
  return status;
}

std::unique_ptr<ReferenceStage> ReferenceShaper::clone() const {
  return std::make_unique<ReferenceShaper>(*this);
}

void ReferenceShaper::writeHeld(VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) const noexcept {
  writeHeld(qr);
  if (qr_dot.size() == dof()) qr_dot.setZero();
  if (qr_ddot.size() == dof()) qr_ddot.setZero();
}

void ReferenceShaper::writeHeld(VectorRef qr) const noexcept {
  if (qr.size() == dof()) qr = held_reference_;
}

}  // namespace safetwist::safety

namespace safetwist::safety {

SafetyStageEntry referenceShapingEntry() {
  SafetyStageEntry e;
  e.name = "reference_shaping";
  e.kind = StageKind::kReference;
  e.summary =
      "the paper's layer: q_r = the point of the tightened set S nearest to q_d, q_r' = P "
      "q_d', q_r'' = P q_d'' (eq. 32)";
  e.documentation =
      "It projects onto the linear `constraints` only (the `workspace` barriers are kept by "
      "reference_governor and cbf_qp) and takes no keys besides `method`.";
  e.needs_constraints = true;
  e.make = [](const ParameterValues&, const StageContext& c) {
    BuiltStage out;
    out.reference = std::make_unique<ReferenceShaper>(c.constraints);
    return out;
  };
  e.presets = {{"reference_shaping", "the paper's layer", "{method: reference_shaping}"}};
  return e;
}

}  // namespace safetwist::safety
