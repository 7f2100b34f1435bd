#include "safetwist/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "safetwist/safety/polyhedral_projector.hpp"

namespace safetwist::sim {
namespace {

/// In-place iterative radix-2 FFT (size a power of two).
void fft(std::vector<std::complex<double>>& x) {
  const std::size_t n = x.size();
  for (std::size_t i = 1, j = 0; i < n; ++i) {
    std::size_t bit = n >> 1;
    for (; j & bit; bit >>= 1) j ^= bit;
    j ^= bit;
    if (i < j) std::swap(x[i], x[j]);
  }
  for (std::size_t len = 2; len <= n; len <<= 1) {
    const double angle = -2.0 * M_PI / static_cast<double>(len);
    const std::complex<double> wlen(std::cos(angle), std::sin(angle));
    for (std::size_t i = 0; i < n; i += len) {
      std::complex<double> w(1.0);
      for (std::size_t j = 0; j < len / 2; ++j) {
        const std::complex<double> u = x[i + j];
        const std::complex<double> v = x[i + j + len / 2] * w;
        x[i + j] = u + v;
        x[i + j + len / 2] = u - v;
        w *= wlen;
      }
    }
  }
}

/// Adds the signal's power (mean removed) to total_power, and the part above `cutoff` [Hz]
/// to high_power, from the periodogram of the zero-padded signal sampled every `period` s.
void accumulateSpectralPower(const std::vector<double>& signal, double period, double cutoff,
                             double& total_power, double& high_power) {
  std::size_t size = 1;
  while (size < signal.size()) size <<= 1;
  double mean = 0.0;
  for (double v : signal) mean += v;
  mean /= static_cast<double>(signal.size());
  std::vector<std::complex<double>> x(size, 0.0);
  for (std::size_t i = 0; i < signal.size(); ++i) x[i] = signal[i] - mean;
  fft(x);
  const double df = 1.0 / (period * static_cast<double>(size));
  for (std::size_t k = 1; k < size / 2 + 1; ++k) {
    const double p = std::norm(x[k]);
    total_power += p;
    if (static_cast<double>(k) * df > cutoff) high_power += p;
  }
}

}  // namespace

Metrics computeMetrics(const SimulationLog& log, const safety::LinearConstraintSet& constraints,
                       double control_period, double settle_time, double high_frequency_cutoff) {
  const int n = log.dof();
  const int r = log.constraintCount();
  const long rows = log.rows();
  Metrics m;
  m.settle_time = settle_time;
  m.high_frequency_cutoff = high_frequency_cutoff;
  m.ticks = rows;
  m.duration = rows > 0 ? log.at(rows - 1, log.time()) : 0.0;
  m.rms_tracking_error_per_joint = Vector::Zero(n);
  m.max_tracking_error_per_joint = Vector::Zero(n);
  m.gamma_final = Vector::Zero(n);
  m.max_constraint_value = r > 0 ? -std::numeric_limits<double>::infinity() : 0.0;
  m.max_desired_constraint_value =
      constraints.size() > 0 ? -std::numeric_limits<double>::infinity() : 0.0;
  m.gamma_min = rows > 0 ? std::numeric_limits<double>::infinity() : 0.0;

  long settled = 0;
  double sum_sq_error = 0.0, sum_sq_torque = 0.0, variation = 0.0;
  long violating_ticks = 0;
  for (long k = 0; k < rows; ++k) {
    const double t = log.at(k, log.time());
    double worst = -std::numeric_limits<double>::infinity();
    for (int i = 0; i < r; ++i) worst = std::max(worst, log.at(k, log.phi() + i));
    if (r > 0) {
      m.max_constraint_value = std::max(m.max_constraint_value, worst);
      if (worst > 0.0) ++violating_ticks;
    }
    for (int j = 0; j < n; ++j) {
      const double tau = log.at(k, log.tau() + j);
      sum_sq_torque += tau * tau;
      if (k > 0) variation += std::abs(tau - log.at(k - 1, log.tau() + j));
      const double gamma = log.at(k, log.gamma() + j);
      m.gamma_max = std::max(m.gamma_max, std::abs(gamma));
      m.gamma_min = std::min(m.gamma_min, gamma);
    }
    if (t >= settle_time - 1e-12) {
      ++settled;
      double sigma_sq = 0.0;
      for (int j = 0; j < n; ++j) sigma_sq += log.at(k, log.sigma() + j) * log.at(k, log.sigma() + j);
      m.max_sigma_norm = std::max(m.max_sigma_norm, std::sqrt(sigma_sq));
      for (int j = 0; j < n; ++j) {
        const double e = log.at(k, log.error() + j);
        sum_sq_error += e * e;
        m.rms_tracking_error_per_joint[j] += e * e;
        m.max_tracking_error_per_joint[j] =
            std::max(m.max_tracking_error_per_joint[j], std::abs(e));
      }
    }
  }
  m.violation_time = static_cast<double>(violating_ticks) * control_period;
  if (settled > 0) {
    m.rms_tracking_error = std::sqrt(sum_sq_error / static_cast<double>(settled));
    m.rms_tracking_error_per_joint =
        (m.rms_tracking_error_per_joint / static_cast<double>(settled)).cwiseSqrt();
    m.max_tracking_error = m.max_tracking_error_per_joint.maxCoeff();
  }
  if (rows > 0) {
    m.rms_torque = std::sqrt(sum_sq_torque / static_cast<double>(rows));
    m.torque_variation = m.duration > 0.0 ? variation / m.duration : 0.0;
    for (int j = 0; j < n; ++j) m.gamma_final[j] = log.at(rows - 1, log.gamma() + j);
  }

  // The desired trajectory against the linear constraints: phi(q_d), and q_d* = Pi_S(q_d)
  // (the log may hold more phi columns: measured nonlinear barriers, not projected here).
  {
    const int r_linear = constraints.size();
    Vector qd(n), phi_d(r_linear), safe_qd(n);
    safety::PolyhedralProjector projector(constraints.normals(), constraints.tightenedOffsets());
    long safe_settled = 0;
    double sum_sq_safe = 0.0;
    for (long k = 0; k < rows; ++k) {
      for (int j = 0; j < n; ++j) qd[j] = log.at(k, log.qd() + j);
      if (r_linear > 0) {
        constraints.hardValues(qd, phi_d);
        m.max_desired_constraint_value = std::max(m.max_desired_constraint_value, phi_d.maxCoeff());
      }
      if (log.at(k, log.time()) < settle_time - 1e-12) continue;
      projector.solve(qd, safe_qd);
      double sq = 0.0;
      for (int j = 0; j < n; ++j) {
        const double e = log.at(k, log.q() + j) - safe_qd[j];
        sq += e * e;
        m.max_safe_tracking_error = std::max(m.max_safe_tracking_error, std::abs(e));
      }
      sum_sq_safe += sq;
      ++safe_settled;
    }
    if (safe_settled > 0) m.rms_safe_tracking_error = std::sqrt(sum_sq_safe / static_cast<double>(safe_settled));
  }
  if (rows > 1) {
    double total = 0.0, high = 0.0;
    for (int j = 0; j < n; ++j) {
      std::vector<double> signal(static_cast<std::size_t>(rows));
      for (long k = 0; k < rows; ++k) signal[static_cast<std::size_t>(k)] = log.at(k, log.tau() + j);
      accumulateSpectralPower(signal, control_period, high_frequency_cutoff, total, high);
    }
    m.torque_high_frequency_share = total > 0.0 ? high / total : 0.0;
  }
  return m;
}

}  // namespace safetwist::sim
