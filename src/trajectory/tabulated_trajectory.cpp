#include "safetwist/trajectory/tabulated_trajectory.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::trajectory {
namespace {

const std::string kWhere = "TabulatedTrajectory: ";

// Rows are samples k = 0..K-1 (0-based, as in the class documentation); columns joints 1..n.
void checkTable(const std::string& name, const Matrix& table, Eigen::Index rows,
                Eigen::Index columns) {
  if (table.rows() != rows || table.cols() != columns) {
    throw ConfigError(kWhere + name + ": expected " + std::to_string(rows) + " x " +
                      std::to_string(columns) + " (samples x joints, as positions), got " +
                      std::to_string(table.rows()) + " x " + std::to_string(table.cols()));
  }
  for (Eigen::Index k = 0; k < table.rows(); ++k) {
    for (Eigen::Index j = 0; j < table.cols(); ++j) {
      if (!std::isfinite(table(k, j))) {
        throw ConfigError(kWhere + name + ": expected finite values, sample " +
                          std::to_string(k + 1) + " joint " + std::to_string(j + 1) + " is " +
                          formatNumber(table(k, j)));
      }
    }
  }
}

}  // namespace

const char* toString(TabulatedTrajectory::Interpolation interpolation) noexcept {
  switch (interpolation) {
    case TabulatedTrajectory::Interpolation::kNaturalCubicSpline:
      return "natural_cubic_spline";
    case TabulatedTrajectory::Interpolation::kCubicHermite:
      return "cubic_hermite";
    case TabulatedTrajectory::Interpolation::kQuinticHermite:
      return "quintic_hermite";
  }
  return "unknown";
}

TabulatedTrajectory::TabulatedTrajectory(Vector times, Matrix positions,
                                         std::optional<Matrix> velocities,
                                         std::optional<Matrix> accelerations)
    : times_(std::move(times)) {
  const Eigen::Index sample_count = times_.size();
  if (sample_count < 2) {
    throw ConfigError(kWhere +
                      "times: expected at least 2 samples (a cubic spline needs two "
                      "knots), got " +
                      std::to_string(sample_count));
  }
  for (Eigen::Index k = 0; k < sample_count; ++k) {
    if (!std::isfinite(times_[k])) {
      throw ConfigError(kWhere + "times: expected finite values, sample " + std::to_string(k + 1) +
                        " is " + formatNumber(times_[k]));
    }
    if (k > 0 && !(times_[k] > times_[k - 1])) {
      throw ConfigError(kWhere + "times: expected strictly increasing values, sample " +
                        std::to_string(k + 1) + " (t = " + formatNumber(times_[k]) +
                        ") is not greater than sample " + std::to_string(k) +
                        " (t = " + formatNumber(times_[k - 1]) + ")");
    }
  }
  if (positions.rows() != sample_count) {
    throw ConfigError(kWhere + "positions: expected " + std::to_string(sample_count) +
                      " rows (one per time), got " + std::to_string(positions.rows()));
  }
  if (positions.cols() < 1) {
    throw ConfigError(kWhere + "positions: expected at least 1 column (one per joint), got 0");
  }
  checkTable("positions", positions, sample_count, positions.cols());
  if (accelerations && !velocities) {
    throw ConfigError(kWhere +
                      "accelerations were given without velocities; a quintic "
                      "Hermite needs both (give velocities too, or neither)");
  }
  if (velocities) checkTable("velocities", *velocities, sample_count, positions.cols());
  if (accelerations) checkTable("accelerations", *accelerations, sample_count, positions.cols());

  dof_ = static_cast<int>(positions.cols());
  inverse_step_.resize(sample_count - 1);
  for (Eigen::Index k = 0; k + 1 < sample_count; ++k) {
    const double step = times_[k + 1] - times_[k];
    if (!(step > 0.0) || !std::isfinite(1.0 / step)) {
      throw ConfigError(kWhere + "times: samples " + std::to_string(k + 1) + " and " +
                        std::to_string(k + 2) + " are too close (t = " + formatNumber(times_[k]) +
                        ", " + formatNumber(times_[k + 1]) + ")");
    }
    inverse_step_[k] = 1.0 / step;
  }
  first_position_ = positions.row(0).transpose();
  last_position_ = positions.row(sample_count - 1).transpose();
  coefficients_.setZero(kCoefficientsPerInterval * (sample_count - 1), dof_);

  if (accelerations) {
    interpolation_ = Interpolation::kQuinticHermite;
    degree_ = 5;
    buildQuinticHermite(positions, *velocities, *accelerations);
  } else if (velocities) {
    interpolation_ = Interpolation::kCubicHermite;
    degree_ = 3;
    buildCubicHermite(positions, *velocities);
  } else {
    interpolation_ = Interpolation::kNaturalCubicSpline;
    degree_ = 3;
    buildNaturalCubicSpline(positions);
  }
  // Finite tables can still give a non-finite interpolation (knots 1e-300 s apart: the
  // acceleration overflows; values near the largest double: the coefficients do), at a knot
  // or only between two. Refuse it now rather than at some tick: on interval k, with
  // s in [0, 1] and p(s) = sum_i c_i s^i, |p| <= sum |c_i|, |p'| <= sum i |c_i| and
  // |p''| <= sum i (i - 1) |c_i|, and Horner's partial sums in sample() obey the same bounds;
  // so if these bounds, times the interval's 1/h and 1/h^2 and a factor 2 for rounding, are
  // finite, q, v and a are finite at every t. Outside the table the end samples are held.
  if (!coefficients_.allFinite()) {
    throw ConfigError(kWhere + "the " + toString(interpolation_) +
                      " through these samples has non-finite coefficients (hint: samples too "
                      "close in time, or values too large)");
  }
  for (Eigen::Index k = 0; k + 1 < sample_count; ++k) {
    for (int j = 0; j < dof_; ++j) {
      const double* c = coefficients_.col(j).data() + kCoefficientsPerInterval * k;
      double value = 0.0, first = 0.0, second = 0.0;
      for (int i = 0; i <= degree_; ++i) {
        value += std::abs(c[i]);
        first += i * std::abs(c[i]);
        second += i * (i - 1) * std::abs(c[i]);
      }
      const double h = inverse_step_[k];
      if (!std::isfinite(2.0 * value) || !std::isfinite(2.0 * first * h) ||
          !std::isfinite(2.0 * second * h * h)) {
        throw ConfigError(kWhere + "the " + toString(interpolation_) +
                          " is not finite between t = " + formatNumber(times_[k]) + " and " +
                          formatNumber(times_[k + 1]) + " (joint " + std::to_string(j + 1) +
                          "; hint: samples too close in time, or values too large)");
      }
    }
  }
}

// Natural cubic spline: second derivatives m_k at the knots with m_0 = m_K-1 = 0 and, for the
// interior knots (C2 condition),
//   h_k-1 m_k-1 + 2 (h_k-1 + h_k) m_k + h_k m_k+1 = 6 ((y_k+1 - y_k)/h_k - (y_k - y_k-1)/h_k-1),
// solved by the Thomas algorithm (the system is strictly diagonally dominant). On interval k,
// with tau = t - t_k = h s:
//   q = y_k + b tau + m_k tau^2 / 2 + (m_k+1 - m_k) tau^3 / (6 h),
//   b = (y_k+1 - y_k) / h - h (2 m_k + m_k+1) / 6.
void TabulatedTrajectory::buildNaturalCubicSpline(const Matrix& positions) {
  const Eigen::Index sample_count = times_.size();
  const Eigen::Index interior = sample_count - 2;
  Vector second_derivative(sample_count);
  Vector diagonal(std::max<Eigen::Index>(interior, 0));
  Vector right_hand_side(std::max<Eigen::Index>(interior, 0));
  for (int j = 0; j < dof_; ++j) {
    second_derivative.setZero();
    if (interior > 0) {
      // Forward elimination; row i of the system is knot i + 1.
      for (Eigen::Index i = 0; i < interior; ++i) {
        const Eigen::Index k = i + 1;
        const double h_left = times_[k] - times_[k - 1];
        const double h_right = times_[k + 1] - times_[k];
        diagonal[i] = 2.0 * (h_left + h_right);
        right_hand_side[i] = 6.0 * ((positions(k + 1, j) - positions(k, j)) / h_right -
                                    (positions(k, j) - positions(k - 1, j)) / h_left);
        if (i > 0) {
          const double factor = h_left / diagonal[i - 1];  // sub-diagonal entry is h_left
          diagonal[i] -= factor * h_left;                  // super-diagonal of row i-1
          right_hand_side[i] -= factor * right_hand_side[i - 1];
        }
      }
      // Back substitution; the super-diagonal entry of row i is h_right of knot i + 1.
      for (Eigen::Index i = interior - 1; i >= 0; --i) {
        const Eigen::Index k = i + 1;
        const double h_right = times_[k + 1] - times_[k];
        second_derivative[k] =
            (right_hand_side[i] - h_right * second_derivative[k + 1]) / diagonal[i];
      }
    }
    for (Eigen::Index k = 0; k + 1 < sample_count; ++k) {
      const double h = times_[k + 1] - times_[k];
      const double m0 = second_derivative[k];
      const double m1 = second_derivative[k + 1];
      const double slope = (positions(k + 1, j) - positions(k, j)) / h - h * (2.0 * m0 + m1) / 6.0;
      double* c = coefficients_.col(j).data() + kCoefficientsPerInterval * k;
      c[0] = positions(k, j);
      c[1] = slope * h;
      c[2] = 0.5 * m0 * h * h;
      c[3] = (m1 - m0) * h * h / 6.0;
    }
  }
}

// Cubic Hermite in s in [0, 1], with d = q' h (derivative with respect to s):
//   c0 = y0, c1 = d0, c2 = 3 (y1 - y0) - 2 d0 - d1, c3 = 2 (y0 - y1) + d0 + d1.
void TabulatedTrajectory::buildCubicHermite(const Matrix& positions, const Matrix& velocities) {
  for (int j = 0; j < dof_; ++j) {
    for (Eigen::Index k = 0; k + 1 < times_.size(); ++k) {
      const double h = times_[k + 1] - times_[k];
      const double y0 = positions(k, j);
      const double y1 = positions(k + 1, j);
      const double d0 = velocities(k, j) * h;
      const double d1 = velocities(k + 1, j) * h;
      double* c = coefficients_.col(j).data() + kCoefficientsPerInterval * k;
      c[0] = y0;
      c[1] = d0;
      c[2] = 3.0 * (y1 - y0) - 2.0 * d0 - d1;
      c[3] = 2.0 * (y0 - y1) + d0 + d1;
    }
  }
}

// Quintic Hermite in s in [0, 1], with d = q' h and e = q'' h^2: c0 = y0, c1 = d0,
// c2 = e0 / 2, and c3..c5 solve  c3 + c4 + c5 = P,  3 c3 + 4 c4 + 5 c5 = D,
// 6 c3 + 12 c4 + 20 c5 = E  with P = y1 - y0 - d0 - e0/2, D = d1 - d0 - e0, E = e1 - e0:
//   c3 = 10 P - 4 D + E/2,   c4 = -15 P + 7 D - E,   c5 = 6 P - 3 D + E/2.
void TabulatedTrajectory::buildQuinticHermite(const Matrix& positions, const Matrix& velocities,
                                              const Matrix& accelerations) {
  for (int j = 0; j < dof_; ++j) {
    for (Eigen::Index k = 0; k + 1 < times_.size(); ++k) {
      const double h = times_[k + 1] - times_[k];
      const double y0 = positions(k, j);
      const double y1 = positions(k + 1, j);
      const double d0 = velocities(k, j) * h;
      const double d1 = velocities(k + 1, j) * h;
      const double e0 = accelerations(k, j) * h * h;
      const double e1 = accelerations(k + 1, j) * h * h;
      const double p = y1 - y0 - d0 - 0.5 * e0;
      const double d = d1 - d0 - e0;
      const double e = e1 - e0;
      double* c = coefficients_.col(j).data() + kCoefficientsPerInterval * k;
      c[0] = y0;
      c[1] = d0;
      c[2] = 0.5 * e0;
      c[3] = 10.0 * p - 4.0 * d + 0.5 * e;
      c[4] = -15.0 * p + 7.0 * d - e;
      c[5] = 6.0 * p - 3.0 * d + 0.5 * e;
    }
  }
}

void TabulatedTrajectory::sample(double t, VectorRef q, VectorRef v, VectorRef a) const noexcept {
  if (!outputsValid(t, dof_, q, v, a)) return;
  const Eigen::Index sample_count = times_.size();
  if (t < times_[0]) {
    q = first_position_;
    v.setZero();
    a.setZero();
    return;
  }
  if (t > times_[sample_count - 1]) {
    q = last_position_;
    v.setZero();
    a.setZero();
    return;
  }
  // Interval k with t_k <= t <= t_k+1: the last knot not greater than t, capped at K - 2.
  const double* begin = times_.data();
  const double* end = begin + sample_count;
  Eigen::Index k = (std::upper_bound(begin, end, t) - begin) - 1;
  k = std::clamp<Eigen::Index>(k, 0, sample_count - 2);
  const double inverse_step = inverse_step_[k];
  const double s = (t - times_[k]) * inverse_step;
  for (int j = 0; j < dof_; ++j) {
    const double* c = coefficients_.col(j).data() + kCoefficientsPerInterval * k;
    // Horner's scheme for p(s), p'(s) and p''(s) together.
    double value = c[degree_];
    double first = 0.0;
    double second = 0.0;
    for (int power = degree_ - 1; power >= 0; --power) {
      second = second * s + 2.0 * first;
      first = first * s + value;
      value = value * s + c[power];
    }
    q[j] = value;
    v[j] = first * inverse_step;
    a[j] = second * inverse_step * inverse_step;
  }
}

std::unique_ptr<Trajectory> TabulatedTrajectory::clone() const {
  return std::make_unique<TabulatedTrajectory>(*this);
}

}  // namespace safetwist::trajectory
