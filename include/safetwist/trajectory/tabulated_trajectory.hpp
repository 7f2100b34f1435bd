#pragma once
/// \file
/// A desired trajectory given as a table of samples (t_k, q_k [, v_k [, a_k]]), k = 0..K-1,
/// with strictly increasing times, interpolated per joint and per interval [t_k, t_k+1]:
///
///   - positions only: natural cubic spline (q'' = 0 at t_0 and t_K-1). C2. Reproduces
///     linear motion exactly. The error is O(h^4) in q when the true q'' vanishes at both
///     ends (e.g. motion that starts and ends at rest with zero acceleration), and O(h^2)
///     near the ends otherwise (the natural end condition is then wrong there).
///   - positions and velocities: cubic Hermite per interval, matching q and q' at both knots.
///     C1; q'' is the derivative of the Hermite cubic and jumps at the knots. Reproduces any
///     cubic exactly.
///   - positions, velocities and accelerations: quintic Hermite per interval, matching q, q'
///     and q'' at both knots. C2 and exact at the knots. Reproduces any quintic exactly.
///
/// Outside the table the first / last sample is held: for t < t_0, q = q_0 and q' = q'' = 0;
/// for t > t_K-1, q = q_K-1 and q' = q'' = 0. At t = t_0 and t = t_K-1 the interpolant is used
/// (so with tabulated velocities, sample(t_0) returns v_0). If the table does not start and
/// end at rest, q_d' and q_d'' therefore jump when t crosses t_0 or t_K-1; the table's author
/// decides that (a table that starts and ends with v = a = 0 gives a smooth hold).
///
/// Implementation: at construction every interval is turned into a polynomial in the local
/// coordinate s = (t - t_k) / (t_k+1 - t_k) in [0, 1] (degree 3 or 5); sample() finds the
/// interval by binary search (O(log K)) and evaluates q, q', q'' by Horner's scheme.
/// Real-time status: sample() is noexcept and allocation-free; construction allocates
/// O(K n) memory.

#include <memory>
#include <optional>

#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::trajectory {

class TabulatedTrajectory final : public Trajectory {
 public:
  /// How the table is interpolated; chosen by which columns were given.
  enum class Interpolation {
    kNaturalCubicSpline,  ///< positions only
    kCubicHermite,        ///< positions and velocities
    kQuinticHermite,      ///< positions, velocities and accelerations
  };

  /// times: K >= 2 finite, strictly increasing values (seconds).
  /// positions: K x n (row k is q_k), n >= 1, finite.
  /// velocities, accelerations (optional): K x n, finite. Accelerations require velocities.
  /// Throws ConfigError with the offending argument, row and value otherwise.
  TabulatedTrajectory(Vector times, Matrix positions, std::optional<Matrix> velocities = {},
                      std::optional<Matrix> accelerations = {});

  int dof() const noexcept override { return dof_; }

  /// q, v, a: dof() entries each. Real-time safe (see Trajectory::sample and the file
  /// comment for the behaviour outside [startTime(), endTime()]).
  void sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept override;

  std::unique_ptr<Trajectory> clone() const override;

  /// t_0, the first tabulated time.
  double startTime() const noexcept { return times_[0]; }
  /// t_K-1, the last tabulated time.
  double endTime() const noexcept { return times_[times_.size() - 1]; }

  /// K, the number of samples.
  int sampleCount() const noexcept { return static_cast<int>(times_.size()); }
  Interpolation interpolation() const noexcept { return interpolation_; }
  /// The tabulated times t_0..t_K-1.
  const Vector& times() const noexcept { return times_; }

 private:
  static constexpr int kCoefficientsPerInterval = 6;  // up to degree 5

  void buildNaturalCubicSpline(const Matrix& positions);
  void buildCubicHermite(const Matrix& positions, const Matrix& velocities);
  void buildQuinticHermite(const Matrix& positions, const Matrix& velocities,
                           const Matrix& accelerations);

  int dof_;
  Interpolation interpolation_;
  int degree_;             // 3 or 5
  Vector times_;           // K
  Vector inverse_step_;    // K - 1 entries, 1 / (t_k+1 - t_k)
  Vector first_position_;  // q_0, held before t_0
  Vector last_position_;   // q_K-1, held after t_K-1
  // Column j holds joint j; rows 6k .. 6k+5 are the coefficients c_0..c_5 of interval k in
  // q_j(t) = sum_p c_p s^p, s = (t - t_k) / (t_k+1 - t_k). Unused high coefficients are 0.
  Matrix coefficients_;
};

/// A short lowercase name ("natural_cubic_spline", "cubic_hermite", "quintic_hermite").
const char* toString(TabulatedTrajectory::Interpolation interpolation) noexcept;

}  // namespace safetwist::trajectory
