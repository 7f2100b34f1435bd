#pragma once
/// \file
/// The closed-loop simulator. One control tick reads top to bottom:
///
///     true state (q, q') -> measurement gives (q_m, q'_m)
///     -> trajectory gives q_d -> reference stage gives q_r -> controller gives tau_nom
///     -> torque stage gives tau -> actuation: saturation, then a delay line, gives
///     tau_applied -> plant advances one control period under tau_applied (zero-order
///     hold) + tau_d(t) -> log
///
/// Either safety stage may be absent (then q_r = q_d, tau = tau_nom). The safety stages and
/// the controller see only (q_m, q'_m); with the default MeasurementSettings q_m = q and
/// q'_m = q' exactly, and with the default ActuationSettings tau_applied = tau exactly.
/// The plant M q'' + C q' + G + F = tau_applied + tau_d is integrated by fixed-step RK4 (or
/// explicit Euler, for comparison) with `substeps` steps per control period; tau_d is
/// evaluated at every stage time. The controller runs at `control_rate`.
///
/// A control rate slower than the plant (issue 4, e.g. 500 Hz control on a 1 kHz plant) is
/// `substeps`: the plant takes `substeps` integrator steps of 1 / (control_rate * substeps)
/// per control period while tau_applied is held, so control_rate = 500, substeps = 2 is a
/// 500 Hz controller on a 1 kHz plant.
///
/// Measurement noise is drawn by standardNormal() (seed.hpp: Box-Muller, written out rather
/// than std::normal_distribution, whose algorithm is implementation-defined) from two
/// std::mt19937_64, seededEngine(settings.seed, kPositionNoiseStream) and
/// seededEngine(settings.seed, kVelocityNoiseStream): per tick, n draws from each stream
/// that is on. Deterministic in the seed, allocation-free, and independent of everything
/// else in the run (each other, the disturbance, the model draws).
///
/// Stopping (issue 7). The episode stops at the first part of the loop that fails: the trajectory
/// or the measurement giving a non-finite value (checked by the simulator), a safety stage or the
/// controller returning an error status (anything but kOk and the warnings kIterationLimit,
/// kInfeasible), or the plant's step failing (its forward dynamics' status, a non-finite state
/// after the step, or kEngineError from a plant stepper whose engine reported an error: its message
/// is in the stop reason). stopReason() then says which part, its status, the tick and the time,
/// and where it could tell the first non-finite entry (which vector, which joint, its value);
/// describe() turns that into a sentence after the run. The log holds every tick that completed,
/// all of it finite: on a stop at tick k, rows 0..k-1, and for a plant stop also row k (logged
/// before the plant's step from t_k failed). After a stop step() does nothing and returns the same
/// status.
///
/// Real-time status: step() is noexcept and allocation-free (the log is preallocated for
/// the whole run at construction; the stop reason is a plain struct).

#include <cstdint>
#include <limits>
#include <memory>
#include <random>
#include <string>
#include <vector>

#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/control/tracking_controller.hpp"
#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/model/plant_stepper.hpp"
#include "safetwist/safety/barrier_group.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/position_barrier.hpp"
#include "safetwist/safety/safety_stage.hpp"
#include "safetwist/sim/disturbance.hpp"
#include "safetwist/sim/seed.hpp"
#include "safetwist/trajectory/trajectory.hpp"

namespace safetwist::sim {

enum class Integrator { kRk4, kEuler };

/// What the controller (and the safety stages) see instead of the true state (issue 4):
///   q_m = Q(q + w_q), w_q ~ N(0, diag(position_noise)^2), Q_i(x) = r_i round(x / r_i)
///   (round half away from zero; Q_i(x) = x where r_i = 0),
///   q'_m = q' + w_v, w_v ~ N(0, diag(velocity_noise)^2), or (q_m(k) - q_m(k-1)) / dt.
/// Each part is off when its vector is empty (or all zeros) / its flag false. Validated by
/// the Simulator: n values each, finite and >= 0 (ConfigError "measurement.<field>").
struct MeasurementSettings {
  Vector position_noise;       ///< n or empty: std dev of Gaussian noise on q [rad]
  Vector velocity_noise;       ///< n or empty: std dev of Gaussian noise on q' [rad/s]
  Vector position_resolution;  ///< n or empty: encoder quantum r_i [rad], 0 = none on joint i
  /// q'_m = (q_m(k) - q_m(k-1)) / dt instead of the measured q' (0 at the first tick);
  /// velocity_noise is then not used.
  bool velocity_from_differences = false;
};

/// What happens between the torque the controller computed and the plant (issue 4):
///   tau_sat,i(k) = clamp(tau_i(k), -limit_i, limit_i),
///   tau_applied(k) = tau_sat(k - delay_ticks) for k >= delay_ticks, 0 before.
/// Validated by the Simulator (ConfigError "actuation.torque_limit": n values, each > 0 or
/// +inf; "actuation.delay_ticks": >= 0).
struct ActuationSettings {
  Vector torque_limit;  ///< n or empty: |tau_i| <= limit_i [N m] (saturation); +inf = no limit
  int delay_ticks = 0;  ///< >= 0: the plant gets the torque of delay_ticks ticks earlier (0 before)
};

struct SimulationSettings {
  double duration = 70.0;        ///< [s], > 0
  double control_rate = 1000.0;  ///< [Hz], > 0; the control period is 1 / control_rate
  Integrator integrator = Integrator::kRk4;
  int substeps = 1;                 ///< integrator steps per control period, >= 1 (see above)
  Vector q0;                        ///< initial joint positions (n)
  Vector q_dot0;                    ///< initial joint velocities (n)
  MeasurementSettings measurement;  ///< default: the exact state
  ActuationSettings actuation;      ///< default: tau as computed, no delay
  std::uint64_t seed = 0;           ///< seeds the measurement noise (see the file comment)
  /// Nonlinear hard constraints h_j(q) >= 0 measured like the linear ones: the log's phi
  /// columns r+1..r+b hold -h_j(q) (<= 0 when held), after the linear constraints' r.
  std::vector<std::shared_ptr<const safety::PositionBarrier>> measured_barriers;
  /// Groups of time-varying barriers h_j(q, t) >= 0 (task-space and self-collision
  /// distances, BarrierGroup), measured after the barriers: one phi column per barrier,
  /// -h_j(q, t), named "phi_" + its name. The simulator measures its own clone of each.
  std::vector<std::shared_ptr<const safety::BarrierGroup>> measured_groups;
  /// >= 1: log every log_decimation-th tick only (t = 0, m dt, 2 m dt, ...), and preallocate
  /// ceil(ticks / m) rows instead of one per tick: for long runs (an hour at 1 kHz is 3.6
  /// million rows). Metrics (metrics.hpp) assume one row per tick, so keep the default 1
  /// for runs whose log is measured. Validated by the Simulator ("log_decimation").
  long log_decimation = 1;
  /// false: the log keeps only the latest row logged (SimulationLog::latestOnly()), for a
  /// caller that reads every row as it is logged (a sweep's runs accumulate their metrics
  /// tick by tick, MetricsAccumulator), so that memory does not grow with the duration.
  bool keep_log = true;
};

/// The number of control ticks of a run with these settings: round(duration x
/// control_rate) + 1 (t = 0 included). Assumes both are finite and > 0 (the Simulator
/// checks them).
long tickCount(const SimulationSettings& settings) noexcept;

/// The part of the loop that stopped a run (Simulator::stopReason()).
enum class LoopPart {
  kNone,            ///< not stopped
  kTrajectory,      ///< q_d, q_d' or q_d'' was not finite
  kMeasurement,     ///< q_m or q'_m was not finite
  kReferenceStage,  ///< the reference stage returned an error status
  kController,      ///< the controller returned an error status (it output tau = 0)
  kTorqueStage,     ///< the torque stage returned an error status
  kPlant,           ///< the plant's step from this tick failed or left a non-finite state
};

/// Why a run stopped: filled by the Simulator in the loop (no allocation), read after it.
struct StopReason {
  LoopPart part = LoopPart::kNone;
  /// What that part returned (kNonFiniteOutput for the trajectory and the measurement).
  Status status = Status::kOk;
  long tick = -1;     ///< the tick at which it happened
  double time = 0.0;  ///< t of that tick [s]
  /// The stage's or the controller's typeName() (a static string), or null.
  const char* component = nullptr;
  /// The first non-finite entry the simulator found in the vectors it checked for that
  /// part (its input, or for the trajectory, the measurement and the plant their output):
  /// the vector's name ("q_d'", "q_m", "q_r''", "q", ...; null if none was found), the
  /// 0-based joint and the value.
  const char* quantity = nullptr;
  int joint = -1;
  double value = 0.0;
  /// For a plant stop with kEngineError: the engine's own message (owned by the plant
  /// stepper, e.g. "MuJoCo: Stack overflow"), else null.
  const char* message = nullptr;
};

/// One sentence for a message, e.g. "stopped at t = 12.345 s (tick 12345): the controller
/// (adaptive_super_twisting) returned non_finite_input: its input was not finite (q_r'
/// joint 2 = nan); it output tau = 0". Empty for LoopPart::kNone. Allocates.
std::string describe(const StopReason& reason);

/// One row per control tick (per log_decimation ticks, SimulationSettings), columns named
/// as in log.csv:
///   t, q1..qn, q_dot1..q_dotn (q'), qd1..qdn (q_d), qr1..qrn (q_r), qr_dot1..qr_dotn (q_r'),
///   e1..en (q - q_r), sigma1..sigman, gamma1..gamman (the gain of the law's discontinuous
///   or integral term used at that tick: TrackingController::gainUsed()), tau1..taun (the
///   torque applied, after the torque stage), phi1..phir (w_i^T q + b_i, hard constraint
///   values), then one phi per measured barrier (-h_j(q), SimulationSettings), then one per
///   barrier of the measured groups (phi_<name>: -h_j(q, t)).
/// Under measurement and actuation faults (the Simulator's settings): q, q_dot, e and phi use
/// the TRUE state (not q_m, q'_m); sigma and gamma are the controller's, computed from the
/// measured state; tau is tau_applied, the torque the plant got over the period that
/// starts at t (after saturation and the delay line), not the one computed at t.
class SimulationLog {
 public:
  /// Room for `rows` rows; latest_only: room for one, which every appendRow() reuses (the
  /// log then holds only the latest row logged; rowsLogged() counts them all).
  /// The last names.size() of the `constraints` phi columns are named "phi_" + name
  /// instead of phiN (the measured groups' barriers).
  SimulationLog(int dof, int constraints, long rows, bool latest_only = false,
                const std::vector<std::string>& names = {});
  const std::vector<std::string>& columns() const noexcept { return columns_; }
  long rows() const noexcept { return rows_used_; }
  /// Rows logged so far: rows(), or for a latest_only log every row it was given.
  long rowsLogged() const noexcept { return rows_logged_; }
  bool latestOnly() const noexcept { return latest_only_; }
  long capacity() const noexcept { return data_.rows(); }
  int dof() const noexcept { return dof_; }
  int constraintCount() const noexcept { return constraints_; }

  /// Column offsets of each block (each block has n entries; phi has r).
  int time() const noexcept { return 0; }
  int q() const noexcept { return 1; }
  int qDot() const noexcept { return 1 + dof_; }
  int qd() const noexcept { return 1 + 2 * dof_; }
  int qr() const noexcept { return 1 + 3 * dof_; }
  int qrDot() const noexcept { return 1 + 4 * dof_; }
  int error() const noexcept { return 1 + 5 * dof_; }
  int sigma() const noexcept { return 1 + 6 * dof_; }
  int gamma() const noexcept { return 1 + 7 * dof_; }
  int tau() const noexcept { return 1 + 8 * dof_; }
  int phi() const noexcept { return 1 + 9 * dof_; }

  double at(long row, int column) const noexcept { return data_(row, column); }

  /// Claims the next row and returns it (columns().size() entries, to be filled by the
  /// caller), or nullptr when the log is full. Real-time safe.
  double* appendRow() noexcept;
  /// Appends a copy of `values` (columns().size() entries); false when the log is full.
  bool append(const double* values) noexcept;
  /// Writes a CSV with a header line; throws std::runtime_error on I/O failure.
  void writeCsv(const std::string& path) const;

 private:
  int dof_;
  int constraints_;
  std::vector<std::string> columns_;
  Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor> data_;
  long rows_used_ = 0;
  long rows_logged_ = 0;
  bool latest_only_ = false;
};

/// The safety stages of a run; either may be null.
struct SafetyStages {
  std::unique_ptr<safety::ReferenceStage> reference;  ///< q_d -> q_r
  std::unique_ptr<safety::TorqueStage> torque;        ///< tau_nom -> tau
};

class Simulator {
 public:
  /// `constraints` are always measured (phi in the log), whatever the safety stages do.
  /// `disturbance` may be null (no disturbance). Sizes are validated against plant->dof();
  /// throws ConfigError.
  Simulator(std::unique_ptr<model::DynamicsModel> plant,
            std::unique_ptr<trajectory::Trajectory> trajectory,
            safety::LinearConstraintSet constraints, SafetyStages safety,
            std::unique_ptr<control::TrackingController> controller,
            std::unique_ptr<Disturbance> disturbance, SimulationSettings settings);

  /// Lets `stepper` advance the plant (e.g. MuJoCo's mj_step) instead of the RK4 / Euler
  /// integration of the plant model: `substeps` calls per control period, each with the
  /// torque plus the disturbance at the start of that sub-step, held. The plant model still
  /// sizes the run (and must describe the same robot). Call before the first step(); throws
  /// ConfigError if the stepper's dof differs. Not real-time.
  void setPlantStepper(std::unique_ptr<model::PlantStepper> stepper);
  bool hasPlantStepper() const noexcept { return stepper_ != nullptr; }
  /// The plant stepper's engineWarnings() (MuJoCo's warnings so far), or -1 without a
  /// stepper or when it reports none.
  long engineWarnings() const noexcept { return stepper_ ? stepper_->engineWarnings() : -1; }

  int dof() const noexcept { return n_; }
  long tickCount() const noexcept { return ticks_; }  ///< ticks 0..ticks-1, t_k = k / rate
  long tick() const noexcept { return k_; }           ///< the next tick to run
  double controlPeriod() const noexcept { return dt_; }
  /// True after the last tick, or after a stop (stopped()).
  bool done() const noexcept { return k_ >= ticks_ || stopped(); }
  /// Whether the run stopped early (see the file comment), and why.
  bool stopped() const noexcept { return stop_.part != LoopPart::kNone; }
  const StopReason& stopReason() const noexcept { return stop_; }
  /// describe(stopReason()): empty unless stopped(). Allocates.
  std::string stopDescription() const { return describe(stop_); }

  /// Runs one control tick (logs it and, except at the last tick, advances the plant).
  /// Returns the first non-ok status of its stages. kIterationLimit and kInfeasible from a
  /// safety stage are warnings (its output is finite and used; counted in
  /// safetyWarnings()); any other status stops the run (stopReason(), file comment).
  Status step() noexcept;
  /// Runs all remaining ticks; stops at the first status that is not ok or a warning
  /// (isWarning()), and returns it (at once, if the run had already stopped).
  Status run() noexcept;

  const SimulationLog& log() const noexcept { return log_; }
  /// When the run ended [s]: the time of the tick that stopped it if stopped() (that tick
  /// is not logged), else that of the last logged tick (0 before the first).
  double stoppedAt() const noexcept {
    if (stopped()) return stop_.time;
    return log_.rows() > 0 ? log_.at(log_.rows() - 1, log_.time()) : 0.0;
  }
  const SimulationSettings& settings() const noexcept { return settings_; }
  const safety::LinearConstraintSet& constraints() const noexcept { return constraints_; }
  const safety::ReferenceStage* referenceStage() const noexcept { return safety_.reference.get(); }
  const safety::TorqueStage* torqueStage() const noexcept { return safety_.torque.get(); }
  control::TrackingController& controller() noexcept { return *controller_; }
  /// The true state (after a step(): at the next tick).
  const Vector& position() const noexcept { return q_; }
  const Vector& velocity() const noexcept { return q_dot_; }
  /// What the controller saw at the last tick run: q_m, q'_m (n; zeros before the first).
  const Vector& measuredPosition() const noexcept { return q_m_; }
  const Vector& measuredVelocity() const noexcept { return q_dot_m_; }
  /// The torque stage's output at the last tick run (tau_nom without a torque stage), before
  /// saturation and delay (n).
  const Vector& computedTorque() const noexcept { return tau_; }
  /// The torque the plant got over the period after the last tick run: saturated, delayed
  /// (n; as in the log's tau columns).
  const Vector& appliedTorque() const noexcept { return tau_applied_; }
  /// Ticks at which a safety stage returned a warning (kIterationLimit, kInfeasible).
  long safetyWarnings() const noexcept { return safety_warnings_; }
  /// True for the statuses a run continues through: kIterationLimit, kInfeasible.
  static bool isWarning(Status s) noexcept {
    return s == Status::kIterationLimit || s == Status::kInfeasible;
  }

 private:
  void measure() noexcept;
  void actuate() noexcept;
  Status advancePlant(double t) noexcept;
  Status derivative(double t, ConstVectorRef q, ConstVectorRef q_dot, VectorRef q_ddot) noexcept;
  // total_torque_ = tau_applied_ + tau_d(t) (tau_d reused when t is the last time asked).
  void formTotalTorque(double t) noexcept;
  // Records the stop (part, status, tick, time t) and returns status.
  Status stop(LoopPart part, Status status, long tick, double t,
              const char* component = nullptr) noexcept;
  // Records the first non-finite entry of v as the stop's quantity (if none is recorded
  // yet); true if v has one.
  bool locateNonFinite(const char* name, const Vector& v) noexcept;

  std::unique_ptr<model::DynamicsModel> plant_;
  std::unique_ptr<model::PlantStepper> stepper_;  // null: RK4 / Euler on plant_
  std::unique_ptr<trajectory::Trajectory> trajectory_;
  safety::LinearConstraintSet constraints_;
  SafetyStages safety_;
  std::unique_ptr<control::TrackingController> controller_;
  std::unique_ptr<Disturbance> disturbance_;
  SimulationSettings settings_;
  int n_;
  double dt_;
  long ticks_;
  long k_ = 0;
  long safety_warnings_ = 0;
  StopReason stop_;
  SimulationLog log_;
  // The simulator's own clones of settings_.measured_groups (they evaluate in their workspace).
  std::vector<std::unique_ptr<safety::BarrierGroup>> measured_groups_;
  // State and per-tick workspace, all sized at construction.
  Vector q_, q_dot_, qd_, qd_dot_, qd_ddot_, qr_, qr_dot_, qr_ddot_, tau_nominal_, tau_, tau_d_,
      phi_;
  Vector rk_q_, rk_v_, k1q_, k1v_, k2q_, k2v_, k3q_, k3v_, k4q_, k4v_, total_torque_;
  // The time of the disturbance value in tau_d_ (NaN: none yet).
  double tau_d_time_ = std::numeric_limits<double>::quiet_NaN();
  // Measurement and actuation (issue 4).
  Vector q_m_, q_dot_m_, q_m_previous_, error_, tau_applied_;
  Vector position_noise_, velocity_noise_, resolution_, torque_limit_;  // n each, 0 / inf = off
  bool position_noise_on_ = false, velocity_noise_on_ = false, quantised_ = false,
       saturated_ = false;
  Matrix delay_line_;  // n x delay_ticks ring buffer of saturated torques, oldest at delay_head_
  int delay_head_ = 0;
  std::mt19937_64 position_engine_, velocity_engine_;
};

}  // namespace safetwist::sim
