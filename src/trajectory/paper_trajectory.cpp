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
  if (offset_.size() > 0) q += offset_;
  v = df * amplitude_;
  a = ddf * amplitude_;
}

void PaperTrajectory::setOffset(Vector offset) {
  if (offset.size() != amplitude_.size()) {
    throw ConfigError("PaperTrajectory: offset: expected " + std::to_string(amplitude_.size()) +
                      " values (one per joint), got " + std::to_string(offset.size()));
  }
  for (Eigen::Index i = 0; i < offset.size(); ++i) {
    if (!std::isfinite(offset[i])) {
      throw ConfigError("PaperTrajectory: offset: expected finite values, entry " +
                        std::to_string(i + 1) + " is " + formatNumber(offset[i]));
    }
  }
  offset_ = std::move(offset);
}

std::unique_ptr<Trajectory> PaperTrajectory::clone() const {
  return std::make_unique<PaperTrajectory>(*this);
}

TrajectoryEntry paperTrajectoryEntry() {
  TrajectoryEntry e;
  e.name = "paper";
  e.summary = "the paper's trajectory (Sec. 5), generalised: rest, ramp, oscillation, ramp, rest";
  e.documentation =
      "The trajectory is q_d = 0 up to t0. It ramps up as (1 - cos(omega (t - t0))) q0 for one "
      "half period, then oscillates as -2 cos(omega (t - t0)) q0 for `half_cycles` half "
      "periods. It ramps down the same way and then stays at 0. With the defaults the pieces "
      "run 3-11 s, 11-59 s, 59-67 s. q_d and q_d' are continuous. q_d'' jumps by omega^2 q0 at "
      "t = 3, 11, 59 and 67 s. With `offset` q_d is offset + the same: a motion about "
      "offset, at rest there before t0 and after the ramp-down.";
  e.schema = ParameterSchema({
      {.key = "amplitude",
       .shape = ParameterShape::kJointList,
       .unit = "rad",
       .text = "q0, one per joint"},
      {.key = "start",
       .presence = ParameterPresence::kDefault,
       .default_number = 3.0,
       .unit = "s",
       .text = "t0"},
      {.key = "omega",
       .presence = ParameterPresence::kDefault,
       .default_number = std::numbers::pi / 8.0,
       .range = ParameterRange::positive(),
       .unit = "rad/s",
       .text = "the angular frequency; the default is pi/8"},
      {.key = "half_cycles",
       .shape = ParameterShape::kWholeNumber,
       .presence = ParameterPresence::kDefault,
       .default_number = 6.0,
       .range = ParameterRange::closed(0.0, 1000000.0),
       .text = "H, even: the ramp-down must start where the oscillation ends"},
      {.key = "offset",
       .shape = ParameterShape::kJointList,
       .presence = ParameterPresence::kOptional,
       .unit = "rad",
       .text = "the position the motion is about (e.g. the middle of the joint ranges); "
               "absent: 0"},
  });
  e.example.setVector("amplitude", (Vector(3) << 1.5, 0.6, 0.9).finished());
  e.make = [](const ParameterValues& v, const TrajectoryContext&) -> BuiltTrajectory {
    const int half_cycles = static_cast<int>(v.number("half_cycles"));
    if (half_cycles % 2 != 0) {
      throw ParameterError("half_cycles", 0,
                           "expected an even number (so that the ramp-down starts where the "
                           "oscillation ends, at 2 q0 with zero velocity), got " +
                               std::to_string(half_cycles));
    }
    auto trajectory = std::make_unique<PaperTrajectory>(v.vector("amplitude"), v.number("start"),
                                                        v.number("omega"), half_cycles);
    if (v.has("offset")) trajectory->setOffset(v.vector("offset"));
    return {std::move(trajectory), "paper"};
  };
  return e;
}

}  // namespace safetwist::trajectory
