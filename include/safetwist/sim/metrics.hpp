#pragma once
/// \file
/// Per-run metrics of method.md section 7, computed from a finished SimulationLog.
/// Not real-time (reads the whole log once).

#include <memory>

#include "safetwist/common/types.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/sim/simulator.hpp"

namespace safetwist::sim {

struct Metrics {
  /// max over ticks and i of phi_i(q) = w_i^T q + b_i; <= 0 means the hard constraints held.
  double max_constraint_value = 0.0;
  /// Total time [s] with max_i phi_i(q) > 0 (ticks in violation times the control period).
  double violation_time = 0.0;
  /// max over ticks and i of phi_i(q_d): how far the desired trajectory leaves the set.
  double max_desired_constraint_value = 0.0;
  /// sqrt(mean over ticks with t >= settle_time of ||q - q_r||^2) [rad].
  double rms_tracking_error = 0.0;
  /// max over those ticks and joints of |q_i - q_r,i| [rad].
  double max_tracking_error = 0.0;
  Vector rms_tracking_error_per_joint;  ///< n, sqrt(mean of e_i^2) over t >= settle_time
  Vector max_tracking_error_per_joint;  ///< n, max |e_i| over t >= settle_time
  /// The same two over the error to the safe desired trajectory, q - q_d*, with q_d* the
  /// point of the tightened set S nearest to q_d (q_d* = q_d inside S): the yardstick that
  /// is the same for every safety stage (for reference shaping q_d* = q_r, so these equal
  /// the two above; a torque filter tracks q_r = q_d and is measured against q_d* here).
  double rms_safe_tracking_error = 0.0;
  double max_safe_tracking_error = 0.0;
  /// sqrt(mean over all ticks of ||tau||^2) [N m].
  double rms_torque = 0.0;
  /// sum over ticks and joints of |tau(k) - tau(k-1)|, divided by the duration [N m / s]:
  /// a chattering measure.
  double torque_variation = 0.0;
  /// Share of the power of tau (mean removed, summed over joints) above
  /// `high_frequency_cutoff` [Hz]: another chattering measure, in [0, 1].
  double torque_high_frequency_share = 0.0;
  double high_frequency_cutoff = 0.0;
  /// max over ticks with t >= settle_time of ||sigma||_2: the size of the sliding-mode
  /// transients (at active-set changes of the reference, for instance).
  double max_sigma_norm = 0.0;
  double gamma_max = 0.0;  ///< max over ticks and i of |gamma_i|
  double gamma_min = 0.0;  ///< min over ticks and i of gamma_i
  Vector gamma_final;      ///< n, gamma at the last tick
  double settle_time = 1.0;
  double duration = 0.0;
  long ticks = 0;
};

/// Computes the metrics; `settle_time` [s] excludes the initial transient from the tracking
/// error metrics (issue 2: t >= 1 s), `high_frequency_cutoff` [Hz] (default 50 Hz).
/// `constraints` are the ones the log's phi columns were measured against.
Metrics computeMetrics(const SimulationLog& log, const safety::LinearConstraintSet& constraints,
                       double control_period, double settle_time = 1.0,
                       double high_frequency_cutoff = 50.0);

/// The same metrics one log row at a time, as a run logs them (a run whose log keeps only
/// its latest row, SimulationSettings::keep_log): add() every row in order, then finish().
/// computeMetrics() is this over the rows of a whole log, so both give the same numbers,
/// bit for bit. Memory: the torque columns (for the spectrum), n doubles per row, and the
/// spectrum's buffers at finish(). Not real-time (add() may allocate past expected_rows).
class MetricsAccumulator {
 public:
  /// `layout` gives the columns (its dof and constraint count); `constraints` (copied) are
  /// the ones the phi columns were measured against; `expected_rows` (if known) reserves
  /// the torque columns.
  MetricsAccumulator(const SimulationLog& layout, const safety::LinearConstraintSet& constraints,
                     double control_period, double settle_time = 1.0,
                     double high_frequency_cutoff = 50.0, long expected_rows = 0);
  ~MetricsAccumulator();
  MetricsAccumulator(const MetricsAccumulator&) = delete;
  MetricsAccumulator& operator=(const MetricsAccumulator&) = delete;

  /// Row k of `log` (laid out as `layout`), the next in time.
  void add(const SimulationLog& log, long k);
  /// The metrics of the rows added; call once.
  Metrics finish();

 private:
  struct State;
  std::unique_ptr<State> state_;
};

}  // namespace safetwist::sim
