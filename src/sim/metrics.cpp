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
                             Fft& fft, std::vector<std::complex<double>>& x, double& total_power,
                             double& high_power) {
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

/// What MetricsAccumulator keeps between rows: the running sums and extremes, the previous
/// row's torque and the torque columns for the spectrum.
struct MetricsAccumulator::State {
  State(const SimulationLog& layout, const safety::LinearConstraintSet& set, double period,
        double settle, double cutoff)
      : constraints(set),
        projector(set.normals(), set.tightenedOffsets()),
        n(layout.dof()),
        r(layout.constraintCount()),
        r_linear(set.size()),
        control_period(period),
        settle_time(settle),
        high_frequency_cutoff(cutoff),
        qd(n),
        phi_d(r_linear),
        safe_qd(n),
        gamma_final(Vector::Zero(n)),
        torques(static_cast<std::size_t>(n)) {}

  const safety::LinearConstraintSet constraints;  // a copy: the run's may go first
  safety::PolyhedralProjector projector;
  int n, r, r_linear;
  double control_period, settle_time, high_frequency_cutoff;
  Metrics m;
  long rows = 0, settled = 0, violating_ticks = 0, safe_settled = 0;
  double sum_sq_error = 0.0, sum_sq_torque = 0.0, variation = 0.0, sum_sq_safe = 0.0;
  double last_time = 0.0;
  Vector qd, phi_d, safe_qd, gamma_final;
  // The torque columns, joint by joint, for the spectrum at finish().
  std::vector<std::vector<double>> torques;
};

MetricsAccumulator::MetricsAccumulator(const SimulationLog& layout,
                                       const safety::LinearConstraintSet& constraints,
                                       double control_period, double settle_time,
                                       double high_frequency_cutoff, long expected_rows)
    : state_(std::make_unique<State>(layout, constraints, control_period, settle_time,
                                     high_frequency_cutoff)) {
  State& s = *state_;
  Metrics& m = s.m;
  m.settle_time = settle_time;
  m.high_frequency_cutoff = high_frequency_cutoff;
  m.rms_tracking_error_per_joint = Vector::Zero(s.n);
  m.max_tracking_error_per_joint = Vector::Zero(s.n);
  m.max_constraint_value = s.r > 0 ? -std::numeric_limits<double>::infinity() : 0.0;
  m.max_desired_constraint_value = s.r_linear > 0 ? -std::numeric_limits<double>::infinity() : 0.0;
  m.gamma_min = std::numeric_limits<double>::infinity();  // 0 if no row comes (finish())
  for (auto& column : s.torques)
    column.reserve(static_cast<std::size_t>(std::max(expected_rows, 0L)));
}

MetricsAccumulator::~MetricsAccumulator() = default;

void MetricsAccumulator::add(const SimulationLog& log, long k) {
  State& s = *state_;
  Metrics& m = s.m;
  const int n = s.n;
  const double t = log.at(k, log.time());
  double worst = -std::numeric_limits<double>::infinity();
  for (int i = 0; i < s.r; ++i) worst = std::max(worst, log.at(k, log.phi() + i));
  if (s.r > 0) {
    m.max_constraint_value = std::max(m.max_constraint_value, worst);
    if (worst > 0.0) ++s.violating_ticks;
  }
  for (int j = 0; j < n; ++j) {
    const double tau = log.at(k, log.tau() + j);
    std::vector<double>& column = s.torques[static_cast<std::size_t>(j)];
    s.sum_sq_torque += tau * tau;
    if (!column.empty()) s.variation += std::abs(tau - column.back());
    column.push_back(tau);
    const double gamma = log.at(k, log.gamma() + j);
    m.gamma_max = std::max(m.gamma_max, std::abs(gamma));
    m.gamma_min = std::min(m.gamma_min, gamma);
    s.gamma_final[j] = gamma;
  }
  const bool after_settling = t >= s.settle_time - 1e-12;
  if (after_settling) {
    ++s.settled;
    double sigma_sq = 0.0;
    for (int j = 0; j < n; ++j) sigma_sq += log.at(k, log.sigma() + j) * log.at(k, log.sigma() + j);
    m.max_sigma_norm = std::max(m.max_sigma_norm, std::sqrt(sigma_sq));
    for (int j = 0; j < n; ++j) {
      const double e = log.at(k, log.error() + j);
      s.sum_sq_error += e * e;
      m.rms_tracking_error_per_joint[j] += e * e;
      m.max_tracking_error_per_joint[j] = std::max(m.max_tracking_error_per_joint[j], std::abs(e));
    }
  }
  // The desired trajectory against the linear constraints: phi(q_d), and q_d* = Pi_S(q_d)
  // (the log may hold more phi columns: measured nonlinear barriers, not projected here).
  for (int j = 0; j < n; ++j) s.qd[j] = log.at(k, log.qd() + j);
  if (s.r_linear > 0) {
    s.constraints.hardValues(s.qd, s.phi_d);
    m.max_desired_constraint_value = std::max(m.max_desired_constraint_value, s.phi_d.maxCoeff());
  }
  if (after_settling) {
    s.projector.solve(s.qd, s.safe_qd);
    double sq = 0.0;
    for (int j = 0; j < n; ++j) {
      const double e = log.at(k, log.q() + j) - s.safe_qd[j];
      sq += e * e;
      m.max_safe_tracking_error = std::max(m.max_safe_tracking_error, std::abs(e));
    }
    s.sum_sq_safe += sq;
    ++s.safe_settled;
  }
  s.last_time = t;
  ++s.rows;
}

Metrics MetricsAccumulator::finish() {
  State& s = *state_;
  Metrics m = s.m;
  const long rows = s.rows;
  m.ticks = rows;
  m.duration = rows > 0 ? s.last_time : 0.0;
  if (rows == 0) m.gamma_min = 0.0;
  m.gamma_final = rows > 0 ? s.gamma_final : Vector::Zero(s.n);
  m.violation_time = static_cast<double>(s.violating_ticks) * s.control_period;
  if (s.settled > 0) {
    m.rms_tracking_error = std::sqrt(s.sum_sq_error / static_cast<double>(s.settled));
    m.rms_tracking_error_per_joint =
        (m.rms_tracking_error_per_joint / static_cast<double>(s.settled)).cwiseSqrt();
    m.max_tracking_error = m.max_tracking_error_per_joint.maxCoeff();
  }
  if (rows > 0) {
    m.rms_torque = std::sqrt(s.sum_sq_torque / static_cast<double>(rows));
    m.torque_variation = m.duration > 0.0 ? s.variation / m.duration : 0.0;
  }
  if (s.safe_settled > 0) {
    m.rms_safe_tracking_error = std::sqrt(s.sum_sq_safe / static_cast<double>(s.safe_settled));
  }
  if (rows > 1) {
    double total = 0.0, high = 0.0;
    Fft fft;
    std::vector<std::complex<double>> buffer;
    for (auto& column : s.torques) {
      accumulateSpectralPower(column.data(), rows, s.control_period, s.high_frequency_cutoff, fft,
                              buffer, total, high);
      std::vector<double>().swap(column);  // done with it: its memory goes before the next
    }
    m.torque_high_frequency_share = total > 0.0 ? high / total : 0.0;
  }
  return m;
}

Metrics computeMetrics(const SimulationLog& log, const safety::LinearConstraintSet& constraints,
                       double control_period, double settle_time, double high_frequency_cutoff) {
  MetricsAccumulator accumulator(log, constraints, control_period, settle_time,
                                 high_frequency_cutoff, log.rows());
  for (long k = 0; k < log.rows(); ++k) accumulator.add(log, k);
  return accumulator.finish();
}

}  // namespace safetwist::sim
