#include "safetwist/safety/position_barrier.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

PlanarTipHalfPlaneBarrier::PlanarTipHalfPlaneBarrier(Vector lengths, const Eigen::Vector2d& normal,
                                                     double offset, double margin)
    : lengths_(std::move(lengths)), normal_(normal), limit_(0.0) {
  const std::string what = "PlanarTipHalfPlaneBarrier: ";
  if (lengths_.size() < 1) throw ConfigError(what + "expected at least one link length, got 0");
  bool any_positive = false;
  for (Eigen::Index i = 0; i < lengths_.size(); ++i) {
    if (!std::isfinite(lengths_(i)) || lengths_(i) < 0.0) {
      throw ConfigError(what + "link length " + std::to_string(i + 1) +
                        ": expected a finite value >= 0, got " + formatNumber(lengths_(i)));
    }
    any_positive = any_positive || lengths_(i) > 0.0;
  }
  if (!any_positive) throw ConfigError(what + "expected at least one link length > 0");
  const double norm = normal.norm();
  if (!normal.allFinite() || !(norm > 0.0) || !std::isfinite(norm)) {
    throw ConfigError(what + "expected a finite nonzero plane normal, got (" +
                      formatNumber(normal.x()) + ", " + formatNumber(normal.y()) + ")");
  }
  if (!std::isfinite(offset)) {
    throw ConfigError(what + "expected a finite plane offset, got " + formatNumber(offset));
  }
  if (!std::isfinite(margin) || margin < 0.0) {
    throw ConfigError(what + "expected a finite margin >= 0, got " + formatNumber(margin));
  }
  normal_ = normal / norm;
  limit_ = (offset - margin) / norm;
}

Eigen::Vector2d PlanarTipHalfPlaneBarrier::tip(ConstVectorRef q) const noexcept {
  Eigen::Vector2d p = Eigen::Vector2d::Zero();
  double theta = 0.0;
  for (Eigen::Index i = 0; i < lengths_.size(); ++i) {
    theta += q(i);
    p.x() += lengths_(i) * std::cos(theta);
    p.y() += lengths_(i) * std::sin(theta);
  }
  return p;
}

double PlanarTipHalfPlaneBarrier::value(ConstVectorRef q) const noexcept {
  return limit_ - normal_.dot(tip(q));
}

void PlanarTipHalfPlaneBarrier::gradient(ConstVectorRef q, VectorRef g) const noexcept {
  // g_j = sum_{i >= j} l_i (n_x sin theta_i - n_y cos theta_i): one forward pass for the
  // angles and terms, one backward pass for the suffix sums.
  const Eigen::Index n = lengths_.size();
  double theta = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) {
    theta += q(i);
    g(i) = lengths_(i) * (normal_.x() * std::sin(theta) - normal_.y() * std::cos(theta));
  }
  for (Eigen::Index j = n - 2; j >= 0; --j) g(j) += g(j + 1);
}

double PlanarTipHalfPlaneBarrier::curvature(ConstVectorRef q, ConstVectorRef q_dot) const noexcept {
  // c = sum_i l_i theta_i'^2 (n_x cos theta_i + n_y sin theta_i).
  double theta = 0.0;
  double theta_dot = 0.0;
  double c = 0.0;
  for (Eigen::Index i = 0; i < lengths_.size(); ++i) {
    theta += q(i);
    theta_dot += q_dot(i);
    c += lengths_(i) * theta_dot * theta_dot *
         (normal_.x() * std::cos(theta) + normal_.y() * std::sin(theta));
  }
  return c;
}

std::unique_ptr<PositionBarrier> PlanarTipHalfPlaneBarrier::clone() const {
  return std::make_unique<PlanarTipHalfPlaneBarrier>(*this);
}

}  // namespace safetwist::safety
