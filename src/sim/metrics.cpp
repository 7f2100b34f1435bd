#include "safetwist/sim/metrics.hpp"

#include <algorithm>
#include <cmath>
#include <complex>
#include <limits>
#include <vector>

#include "safetwist/safety/polyhedral_projector.hpp"

namespace safetwist::sim {
namespace {

/// In-place iterative radix-2 FFT of x (size n, a power of two), with the twiddle factors
/// w_k = exp(-2 pi i k / n), k < n/2, from a table (computed once per size, each factor
/// from its own sine and cosine: no recurrence, so no rounding accumulates along a stage).
class Fft {
 public:
  void operator()(std::vector<std::complex<double>>& x) {
    const std::size_t n = x.size();
    if (n < 2) return;
    if (stage_twiddles_.size() != n - 1) computeTwiddles(n);
    for (std::size_t i = 1, j = 0; i < n; ++i) {  // bit-reversal permutation
      std::size_t bit = n >> 1;
      for (; j & bit; bit >>= 1) j ^= bit;
      j ^= bit;
      if (i < j) std::swap(x[i], x[j]);
    }
    // Stage len uses w_{j n / len}, j < len / 2: stored contiguously from offset len / 2 - 1
    // of stage_twiddles_ (the stages' tables one after the other, n - 1 factors in all), so
    // the butterflies read them in order, as they read x.
    // The butterflies work on the real and imaginary parts as doubles (std::complex<double>
    // is an array of two, [complex.numbers]): GCC 12 otherwise copies each complex through
    // the stack and stalls on store forwarding.
    double* data = reinterpret_cast<double*>(x.data());
    for (std::size_t len = 2; len <= n; len <<= 1) {
      const std::size_t half = len / 2;
      const std::complex<double>* w = stage_twiddles_.data() + (half - 1);
      for (std::size_t i = 0; i < n; i += len) {
        for (std::size_t j = 0; j < half; ++j) {
          double* top = data + 2 * (i + j);
          double* bottom = top + 2 * half;
          const double wr = w[j].real(), wi = w[j].imag();
          const double vr = bottom[0] * wr - bottom[1] * wi;  // v = x_bottom w
          const double vi = bottom[0] * wi + bottom[1] * wr;
          const double ur = top[0], ui = top[1];
          top[0] = ur + vr;
          top[1] = ui + vi;
          bottom[0] = ur - vr;
          bottom[1] = ui - vi;
        }
      }
    }
  }

 private:
  void computeTwiddles(std::size_t n) {
    std::vector<std::complex<double>> twiddles(n / 2, 0.0);
    // w_k for k <= n/4 from cos and sin of 2 pi k / n; w_{n/2-k} = (-cos, -sin) of the same
    // angle (pi - theta).
    const std::size_t quarter = n / 4;
    for (std::size_t k = 0; k <= quarter && k < n / 2; ++k) {
      const double theta = 2.0 * M_PI * static_cast<double>(k) / static_cast<double>(n);
      const double c = std::cos(theta), s = std::sin(theta);
      twiddles[k] = {c, -s};
      if (k > 0 && n / 2 - k != k) twiddles[n / 2 - k] = {-c, -s};
    }
    stage_twiddles_.clear();
    stage_twiddles_.reserve(n - 1);
    for (std::size_t len = 2; len <= n; len <<= 1) {
      for (std::size_t j = 0; j < len / 2; ++j) stage_twiddles_.push_back(twiddles[j * (n / len)]);
    }
  }
  std::vector<std::complex<double>> stage_twiddles_;
};

/// Adds the power (mean removed) of the signal (rows samples, every `period` s) to
/// total_power, and the part above `cutoff` [Hz] to high_power, from the periodogram of the
/// zero-padded signal. fft and its buffer x are reused across calls (x's size is set here):
/// one allocation and one twiddle table for all joints.
void accumulateSpectralPower(const double* signal, long rows, double period, double cutoff,
                             Fft& fft, std::vector<std::complex<double>>& x,
                             double& total_power, double& high_power) {
  std::size_t size = 1;
  while (size < static_cast<std::size_t>(rows)) size <<= 1;
  double mean = 0.0;
  for (long k = 0; k < rows; ++k) mean += signal[k];
  mean /= static_cast<double>(rows);
  x.assign(size, 0.0);
  for (long k = 0; k < rows; ++k) x[static_cast<std::size_t>(k)] = signal[k] - mean;
  fft(x);
  const double df = 1.0 / (period * static_cast<double>(size));
  for (std::size_t k = 1; k < size / 2 + 1; ++k) {
    const double p = x[k].real() * x[k].real() + x[k].imag() * x[k].imag();  // |X_k|^2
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

  // The torque columns, joint by joint, for the spectrum below: copied in the one pass over
  // the log's rows (a column read from the row-major log costs a pass over all of it).
  std::vector<double> torques(static_cast<std::size_t>(n) * static_cast<std::size_t>(rows));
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
      torques[static_cast<std::size_t>(j) * static_cast<std::size_t>(rows) +
              static_cast<std::size_t>(k)] = tau;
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
    Fft fft;
    std::vector<std::complex<double>> buffer;
    for (int j = 0; j < n; ++j) {
      accumulateSpectralPower(torques.data() + static_cast<std::size_t>(j) * static_cast<std::size_t>(rows),
                              rows, control_period, high_frequency_cutoff, fft, buffer, total,
                              high);
    }
    m.torque_high_frequency_share = total > 0.0 ? high / total : 0.0;
  }
  return m;
}

}  // namespace safetwist::sim
