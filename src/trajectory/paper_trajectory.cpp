#include "safetwist/trajectory/paper_trajectory.hpp"

#include <cmath>
#include <numbers>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::trajectory {

PaperTrajectory::PaperTrajectory(Vector amplitude, double start, double omega, int half_cycles)
    : amplitude_(std::move(amplitude)), start_(start), omega_(omega), half_cycles_(half_cycles) {
  const std::string where = "PaperTrajectory: ";
  if (amplitude_.size() == 0) {
    throw ConfigError(where + "amplitude q0: expected at least 1 value (one per joint), got 0");
  }
  for (Eigen::Index i = 0; i < amplitude_.size(); ++i) {
    if (!std::isfinite(amplitude_[i])) {
      throw ConfigError(where + "amplitude q0: expected finite values, entry " +
                        std::to_string(i + 1) + " is " + formatNumber(amplitude_[i]));
    }
  }
  if (!std::isfinite(start_)) {
    throw ConfigError(where + "start time t0: expected a finite value, got " +
                      formatNumber(start_));
  }
  if (!std::isfinite(omega_) || !(omega_ > 0.0)) {
    throw ConfigError(where + "omega: expected a finite value > 0 (rad/s), got " +
                      formatNumber(omega_));
  }
  if (half_cycles_ < 0 || half_cycles_ % 2 != 0) {
    throw ConfigError(where +
                      "half_cycles: expected an even number >= 0 (so that the "
                      "ramp-down starts where the oscillation ends, at 2 q0 with zero "
                      "velocity), got " +
                      std::to_string(half_cycles_));
  }
  const double half_period = std::numbers::pi / omega_;
  ramp_up_end_ = start_ + half_period;
  ramp_down_start_ = start_ + (half_cycles_ + 1) * half_period;
  ramp_down_end_ = start_ + (half_cycles_ + 2) * half_period;
}

void PaperTrajectory::sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept {
  if (!outputsValid(t, dof(), q, v, a)) return;
  // Scalar profile f(t) with q_d = f q0, q_d' = f' q0, q_d'' = f'' q0.
  double f = 0.0;
  double df = 0.0;
  double ddf = 0.0;
  if (t > start_ && t <= ramp_down_end_) {
    const double phase = omega_ * (t - start_);
    const double cosine = std::cos(phase);
    const double sine = std::sin(phase);
    if (t <= ramp_up_end_ || t > ramp_down_start_) {  // ramp: (1 - cos) q0
      f = 1.0 - cosine;
      df = omega_ * sine;
      ddf = omega_ * omega_ * cosine;
    } else {  // oscillation: -2 cos q0
      f = -2.0 * cosine;
      df = 2.0 * omega_ * sine;
      ddf = 2.0 * omega_ * omega_ * cosine;
    }
  }
  q = f * amplitude_;
  v = df * amplitude_;
  a = ddf * amplitude_;
}

std::unique_ptr<Trajectory> PaperTrajectory::clone() const {
  return std::make_unique<PaperTrajectory>(*this);
}

}  // namespace safetwist::trajectory
