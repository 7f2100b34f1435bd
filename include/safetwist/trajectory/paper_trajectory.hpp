#pragma once
/// \file
/// The desired trajectory of the paper's scenario (paper Sec. 5, method.md section 6),
/// generalised to any amplitude q0 in R^n, start time t0, angular frequency omega and an even
/// number H of oscillation half periods. With tau = t - t0 and T = pi / omega:
///
///     q_d(t) = 0                          for t <= t0 and t > t0 + (H + 2) T     (rest)
///     q_d(t) = (1 - cos(omega tau)) q0    for t0 < t <= t0 + T                   (ramp-up)
///     q_d(t) = -2 cos(omega tau) q0       for t0 + T < t <= t0 + (H + 1) T       (oscillation)
///     q_d(t) = (1 - cos(omega tau)) q0    for t0 + (H + 1) T < t <= t0 + (H + 2) T (ramp-down)
///
/// and, differentiating each piece,
///
///     ramp:         q_d' =  omega sin(omega tau) q0,   q_d'' =   omega^2 cos(omega tau) q0
///     oscillation:  q_d' = 2 omega sin(omega tau) q0,  q_d'' = 2 omega^2 cos(omega tau) q0
///
/// The paper's values (the defaults except q0): q0 = [1.5, 0.6, 0.9], t0 = 3, omega = pi/8,
/// H = 6, so T = 8 s: rest until 3 s, ramp-up 3..11 s, oscillation 11..59 s (six half
/// periods), ramp-down 59..67 s, rest after 67 s. This is exactly method.md section 6 and the
/// paper's printed formula (the paper's "else" branch is both ramps). The paper's sum
/// q1 + q2 + q3 swings between -2 * 3 = -6 and +6 (maxima at t = 11, 27, 43, 59 s, minima at
/// 19, 35, 51 s), so it leaves the constraint band |q1 + q2 + q3| <= 3 periodically.
///
/// Continuity, derived by hand at each junction (left limit | right limit):
///
///     t0:            q 0 | 0,       q' 0 | 0,  q''         0 | omega^2 q0    jump +omega^2 q0
///     t0 + T:        q 2q0 | 2q0,   q' 0 | 0,  q'' -omega^2 q0 | -2 omega^2 q0 jump -omega^2 q0
///     t0 + (H+1) T:  q 2q0 | 2q0,   q' 0 | 0,  q'' -2 omega^2 q0 | -omega^2 q0 jump +omega^2 q0
///     t0 + (H+2) T:  q 0 | 0,       q' 0 | 0,  q''  omega^2 q0 | 0           jump -omega^2 q0
///
/// (at t0 + (H+1) T, omega tau = (H+1) pi with H even, so cos = -1 and sin = 0; at
/// t0 + (H+2) T, cos = +1). So q_d is C1 everywhere and q_d'' jumps by omega^2 q0 in size at
/// all four junctions: method.md names the jumps at 11 s and 59 s, the ones at 3 s and 67 s
/// (start and end of motion) are there too. For the paper, omega^2 q0 = (pi^2/64) q0
/// = [0.2313, 0.0925, 0.1388] rad/s^2. For an odd H the ramp-down would start at -2 q0 while
/// the ramp formula gives 0 there (a jump of 2 q0 in q_d), which is why H must be even.
/// H = 0 is allowed: the two ramps then meet at t0 + T with equal q_d'' (one full period of
/// 1 - cos).
///
/// Each interval is closed on the right, as in the paper: sample(t0 + T) is evaluated on the
/// ramp-up, so sample() returns left limits at the junctions.

#include <memory>
#include <numbers>

#include "safetwist/trajectory/trajectory.hpp"
#include "safetwist/trajectory/trajectory_entry.hpp"

namespace safetwist::trajectory {

/// The registry entry of `trajectory.type: paper` (keys amplitude, start, omega, half_cycles).
TrajectoryEntry paperTrajectoryEntry();

class PaperTrajectory final : public Trajectory {
 public:
  /// amplitude: q0, n >= 1 finite entries (n = dof()). start: t0 in seconds, finite.
  /// omega: rad/s, finite and > 0. half_cycles: H, even and >= 0.
  /// Throws ConfigError naming the offending argument otherwise.
  explicit PaperTrajectory(Vector amplitude, double start = 3.0,
                           double omega = std::numbers::pi / 8, int half_cycles = 6);

  int dof() const noexcept override { return static_cast<int>(amplitude_.size()); }

  /// q, v, a: dof() entries each. Real-time safe (see Trajectory::sample).
  void sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept override;

  std::unique_ptr<Trajectory> clone() const override;

  /// q_d = offset + the profile above (q_d' and q_d'' unchanged): a motion about `offset`,
  /// dof() finite values. Without it (the default) q_d is the profile itself, bit for bit.
  /// Throws ConfigError for a wrong size or a non-finite entry.
  void setOffset(Vector offset);
  /// The offset; empty when none was set.
  const Vector& offset() const noexcept { return offset_; }

  /// t0 + (H + 2) pi / omega: the motion has ended (q_d = 0) after this time.
  double endTime() const noexcept { return ramp_down_end_; }
  /// t0 + pi / omega: end of the ramp-up, start of the oscillation.
  double rampUpEndTime() const noexcept { return ramp_up_end_; }
  /// t0 + (H + 1) pi / omega: end of the oscillation, start of the ramp-down.
  double rampDownStartTime() const noexcept { return ramp_down_start_; }

  const Vector& amplitude() const noexcept { return amplitude_; }
  double startTime() const noexcept { return start_; }
  double omega() const noexcept { return omega_; }
  int halfCycles() const noexcept { return half_cycles_; }

 private:
  Vector amplitude_;
  double start_;
  double omega_;
  int half_cycles_;
  Vector offset_;  ///< empty: none
  double ramp_up_end_;
  double ramp_down_start_;
  double ramp_down_end_;
};

}  // namespace safetwist::trajectory
