#include "safetwist/sim/simulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <stdexcept>

#include "safetwist/common/error.hpp"
#include "safetwist/sim/csv_number.hpp"

namespace safetwist::sim {

long tickCount(const SimulationSettings& settings) noexcept {
  return std::lround(settings.duration * settings.control_rate) + 1;
}

// ---- SimulationLog ---------------------------------------------------------------------

SimulationLog::SimulationLog(int dof, int constraints, long rows, bool latest_only,
                             const std::vector<std::string>& names)
    : dof_(dof), constraints_(constraints), latest_only_(latest_only) {
  if (latest_only_) rows = std::min(rows, 1L);
  columns_.push_back("t");
  for (const char* block : {"q", "q_dot", "qd", "qr", "qr_dot", "e", "sigma", "gamma", "tau"}) {
    for (int i = 1; i <= dof; ++i) columns_.push_back(block + std::to_string(i));
  }
  const int numbered = constraints - static_cast<int>(names.size());
  for (int i = 1; i <= numbered; ++i) columns_.push_back("phi" + std::to_string(i));
  for (const std::string& name : names) columns_.push_back("phi_" + name);
  data_.resize(rows, static_cast<Eigen::Index>(columns_.size()));
}

double* SimulationLog::appendRow() noexcept {
  if (latest_only_ && data_.rows() == 1) {
    rows_used_ = 1;
    ++rows_logged_;
    return data_.row(0).data();
  }
  if (rows_used_ >= data_.rows()) return nullptr;
  ++rows_logged_;
  return data_.row(rows_used_++).data();
}

bool SimulationLog::append(const double* values) noexcept {
  double* row = appendRow();
  if (!row) return false;
  std::copy(values, values + data_.cols(), row);
  return true;
}

void SimulationLog::writeCsv(const std::string& path) const {
  std::ofstream out(path, std::ios::binary);
  if (!out) throw std::runtime_error("cannot open " + path + " for writing");
  // Rows are formatted into one buffer that goes to the stream in blocks of about 1 MiB.
  constexpr std::size_t kBlock = std::size_t{1} << 20;
  std::string buffer;
  buffer.reserve(kBlock + 4096);
  for (std::size_t j = 0; j < columns_.size(); ++j) {
    if (j) buffer += ',';
    buffer += columns_[j];
  }
  buffer += '\n';
  for (long r = 0; r < rows_used_; ++r) {
    for (Eigen::Index j = 0; j < data_.cols(); ++j) {
      if (j) buffer += ',';
      appendShortestDouble(buffer, data_(r, j));
    }
    buffer += '\n';
    if (buffer.size() >= kBlock) {
      out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
      buffer.clear();
    }
  }
  out.write(buffer.data(), static_cast<std::streamsize>(buffer.size()));
  out.flush();
  if (!out) throw std::runtime_error("failed writing " + path);
}

// ---- StopReason ------------------------------------------------------------------------

namespace {

// "nan", "inf", "-inf" or the shortest round-trip form.
std::string valueText(double v) {
  if (std::isnan(v)) return "nan";
  if (std::isinf(v)) return v > 0 ? "inf" : "-inf";
  std::string out;
  appendShortestDouble(out, v);
  return out;
}

// What a status means, said of the part that returned it.
const char* statusMeaning(Status s) noexcept {
  switch (s) {
    case Status::kNonFiniteInput:
      return "its input was not finite";
    case Status::kNonFiniteOutput:
      return "a value it computed was not finite";
    case Status::kSingularMatrix:
      return "a mass matrix was not positive definite or not finite";
    case Status::kSizeMismatch:
      return "a vector had the wrong number of entries";
    case Status::kInfeasible:
      return "its constraints had no feasible point";
    case Status::kIterationLimit:
      return "its solver stopped at its iteration limit";
    case Status::kInvalidPeriod:
      return "its period dt was not finite and > 0, or too long";
    case Status::kNonFiniteState:
      return "its state update would not have been finite (it kept its state)";
    case Status::kEngineError:
      return "the physics engine reported an error";
    case Status::kOk:
      return "ok";
  }
  return "unknown status";
}

}  // namespace

std::string describe(const StopReason& r) {
  if (r.part == LoopPart::kNone) return "";
  char head[96];
  std::snprintf(head, sizeof head, "stopped at t = %.9g s (tick %ld): ", r.time, r.tick);
  std::string text = head;
  const std::string status(toString(r.status));
  const std::string name = r.component ? std::string(" (") + r.component + ")" : "";
  switch (r.part) {
    case LoopPart::kTrajectory:
      text += "the trajectory's output was not finite";
      break;
    case LoopPart::kMeasurement:
      text += "the measured state was not finite";
      break;
    case LoopPart::kReferenceStage:
      text += "the reference stage" + name + " returned " + status + ": " + statusMeaning(r.status);
      break;
    case LoopPart::kController:
      text += "the controller" + name + " returned " + status + ": ";
      text += r.status == Status::kNonFiniteOutput ? "the torque it computed was not finite"
                                                   : statusMeaning(r.status);
      break;
    case LoopPart::kTorqueStage:
      text += "the torque stage" + name + " returned " + status + ": " + statusMeaning(r.status);
      break;
    case LoopPart::kPlant:
      text += "the plant's step from this tick returned " + status + ": ";
      text += r.status == Status::kNonFiniteOutput ? "its state was not finite"
                                                   : statusMeaning(r.status);
      break;
    case LoopPart::kNone:
      break;
  }
  if (r.message && r.message[0] != '\0') text += std::string(" (") + r.message + ")";
  if (r.quantity) {
    text += std::string(" (") + r.quantity + " joint " + std::to_string(r.joint + 1) + " = " +
            valueText(r.value) + ")";
  }
  if (r.part == LoopPart::kController) text += "; it output tau = 0";
  return text;
}

// ---- Simulator -------------------------------------------------------------------------

namespace {

/// A per-joint setting that is empty (off: zeros) or n finite values >= 0.
Vector nonNegativePerJoint(const std::string& what, const Vector& given, int n) {
  if (given.size() == 0) return Vector::Zero(n);
  checkSize(what, given.size(), n, "one per joint");
  for (int i = 0; i < n; ++i) {
    if (!std::isfinite(given[i]) || given[i] < 0.0) {
      throw ConfigError(what + ": expected finite numbers >= 0, got " + formatNumber(given[i]) +
                        " for joint " + std::to_string(i + 1));
    }
  }
  return given;
}

}  // namespace

Simulator::Simulator(std::unique_ptr<model::DynamicsModel> plant,
                     std::unique_ptr<trajectory::Trajectory> trajectory,
                     safety::LinearConstraintSet constraints, SafetyStages safety,
                     std::unique_ptr<control::TrackingController> controller,
                     std::unique_ptr<Disturbance> disturbance, SimulationSettings settings)
    : plant_(std::move(plant)),
      trajectory_(std::move(trajectory)),
      constraints_(std::move(constraints)),
      safety_(std::move(safety)),
      controller_(std::move(controller)),
      disturbance_(std::move(disturbance)),
      settings_(std::move(settings)),
      n_(plant_ ? plant_->dof() : 0),
      dt_(0.0),
      ticks_(0),
      log_(0, 0, 0),
      position_engine_(seededEngine(settings_.seed, kPositionNoiseStream)),
      velocity_engine_(seededEngine(settings_.seed, kVelocityNoiseStream)) {
  if (!plant_) throw ConfigError("simulator: no plant given");
  if (!trajectory_) throw ConfigError("simulator: no trajectory given");
  if (!controller_) throw ConfigError("simulator: no controller given");
  checkSize("trajectory (joints)", trajectory_->dof(), n_);
  checkSize("controller model (joints)", controller_->dof(), n_);
  checkSize("constraints (joints)", constraints_.dof(), n_);
  if (safety_.reference) checkSize("safety reference stage (joints)", safety_.reference->dof(), n_);
  if (safety_.torque) checkSize("safety torque stage (joints)", safety_.torque->dof(), n_);
  if (disturbance_) checkSize("disturbance (joints)", disturbance_->dof(), n_);
  checkSize("initial_state.q", settings_.q0.size(), n_);
  checkSize("initial_state.q_dot", settings_.q_dot0.size(), n_);
  if (!settings_.q0.allFinite() || !settings_.q_dot0.allFinite()) {
    throw ConfigError("initial_state: expected finite numbers");
  }
  if (!(settings_.duration > 0.0) || !std::isfinite(settings_.duration)) {
    throw ConfigError("duration: expected a finite number > 0, got " +
                      formatNumber(settings_.duration));
  }
  if (!(settings_.control_rate > 0.0) || !std::isfinite(settings_.control_rate)) {
    throw ConfigError("control_rate: expected a finite number > 0, got " +
                      formatNumber(settings_.control_rate));
  }
  if (settings_.substeps < 1) {
    throw ConfigError("integrator.substeps: expected >= 1, got " +
                      std::to_string(settings_.substeps));
  }
  if (settings_.log_decimation < 1) {
    throw ConfigError("log_decimation: expected a whole number >= 1 (log every m-th tick), got " +
                      std::to_string(settings_.log_decimation));
  }
  // Measurement and actuation faults (issue 4).
  const MeasurementSettings& m = settings_.measurement;
  position_noise_ = nonNegativePerJoint("measurement.position_noise", m.position_noise, n_);
  velocity_noise_ = nonNegativePerJoint("measurement.velocity_noise", m.velocity_noise, n_);
  resolution_ = nonNegativePerJoint("measurement.position_resolution", m.position_resolution, n_);
  position_noise_on_ = (position_noise_.array() > 0.0).any();
  velocity_noise_on_ = (velocity_noise_.array() > 0.0).any() && !m.velocity_from_differences;
  quantised_ = (resolution_.array() > 0.0).any();
  const ActuationSettings& a = settings_.actuation;
  torque_limit_ = Vector::Constant(n_, std::numeric_limits<double>::infinity());
  if (a.torque_limit.size() != 0) {
    checkSize("actuation.torque_limit", a.torque_limit.size(), n_, "one per joint");
    for (int i = 0; i < n_; ++i) {
      if (!(a.torque_limit[i] > 0.0)) {
        throw ConfigError("actuation.torque_limit: expected numbers > 0 (.inf = no limit), got " +
                          formatNumber(a.torque_limit[i]) + " for joint " + std::to_string(i + 1));
      }
    }
    torque_limit_ = a.torque_limit;
  }
  saturated_ = (torque_limit_.array() < std::numeric_limits<double>::infinity()).any();
  if (a.delay_ticks < 0) {
    throw ConfigError("actuation.delay_ticks: expected >= 0, got " + std::to_string(a.delay_ticks));
  }
  dt_ = 1.0 / settings_.control_rate;
  ticks_ = sim::tickCount(settings_);
  int r = constraints_.size() + static_cast<int>(settings_.measured_barriers.size());
  for (const auto& barrier : settings_.measured_barriers) {
    if (!barrier) throw ConfigError("simulator: a measured barrier is null");
    checkSize("measured barrier (joints)", barrier->dof(), n_);
  }
  std::vector<std::string> group_names;
  for (const auto& group : settings_.measured_groups) {
    if (!group) throw ConfigError("simulator: a measured barrier group is null");
    checkSize("measured barrier group (joints)", group->dof(), n_);
    for (int j = 0; j < group->size(); ++j) group_names.push_back(group->name(j));
    r += group->size();
    measured_groups_.push_back(group->clone());
  }
  log_ = SimulationLog(n_, r, (ticks_ - 1) / settings_.log_decimation + 1, !settings_.keep_log,
                       group_names);
  q_ = settings_.q0;
  q_dot_ = settings_.q_dot0;
  qd_ = qd_dot_ = qd_ddot_ = qr_ = qr_dot_ = qr_ddot_ = tau_nominal_ = tau_ = tau_d_ =
      Vector::Zero(n_);
  rk_q_ = rk_v_ = k1q_ = k1v_ = k2q_ = k2v_ = k3q_ = k3v_ = k4q_ = k4v_ = total_torque_ =
      Vector::Zero(n_);
  phi_ = Vector::Zero(r);
  q_m_ = q_dot_m_ = q_m_previous_ = error_ = tau_applied_ = Vector::Zero(n_);
  // A delay of >= ticks_ ticks never delivers: ticks_ slots give the same zeros.
  delay_line_ = Matrix::Zero(n_, std::min<long>(a.delay_ticks, ticks_));
}

void Simulator::measure() noexcept {
  // q_m = Q(q + w_q): noise, then the encoder quantum (MeasurementSettings)
  q_m_ = q_;
  if (position_noise_on_) {
    for (int i = 0; i < n_; ++i) {
      q_m_[i] += position_noise_[i] * standardNormal(position_engine_);
    }
  }
  if (quantised_) {
    for (int i = 0; i < n_; ++i) {
      const double r = resolution_[i];
      if (r > 0.0) q_m_[i] = r * std::round(q_m_[i] / r);
    }
  }
  if (settings_.measurement.velocity_from_differences) {
    // q'_m(k) = (q_m(k) - q_m(k-1)) / dt, 0 at the first tick
    if (k_ == 0) {
      q_dot_m_.setZero();
    } else {
      q_dot_m_ = (q_m_ - q_m_previous_) / dt_;
    }
    q_m_previous_ = q_m_;
    return;
  }
  q_dot_m_ = q_dot_;
  if (velocity_noise_on_) {
    for (int i = 0; i < n_; ++i) {
      q_dot_m_[i] += velocity_noise_[i] * standardNormal(velocity_engine_);
    }
  }
}

void Simulator::actuate() noexcept {
  // tau_applied(k) = sat(tau(k - d)), 0 for k < d (ActuationSettings)
  if (delay_line_.cols() == 0) {
    tau_applied_ = tau_;
    if (saturated_) tau_applied_ = tau_applied_.cwiseMax(-torque_limit_).cwiseMin(torque_limit_);
    return;
  }
  tau_applied_ = delay_line_.col(delay_head_);
  auto slot = delay_line_.col(delay_head_);
  slot = tau_;
  if (saturated_) slot = slot.cwiseMax(-torque_limit_).cwiseMin(torque_limit_);
  delay_head_ = (delay_head_ + 1) % static_cast<int>(delay_line_.cols());
}

Status Simulator::derivative(double t, ConstVectorRef q, ConstVectorRef q_dot,
                             VectorRef q_ddot) noexcept {
  formTotalTorque(t);
  const Status status = plant_->forwardDynamics(q, q_dot, total_torque_, q_ddot);
  // A non-finite acceleration (which forwardDynamics reports) is judged as before, by the
  // state after the step (advancePlant), where the stop reason finds the entry.
  if (status == Status::kNonFiniteInput || status == Status::kNonFiniteOutput) return Status::kOk;
  return status;
}

void Simulator::formTotalTorque(double t) noexcept {
  if (!disturbance_) {
    total_torque_ = tau_applied_;
    return;
  }
  // tau_d is a function of t alone (Disturbance::evaluate), so an evaluation at the time of
  // the last one is skipped: RK4 asks twice at its midpoint, and often at the end of a
  // period for the time that the next period starts at. Bit-identical to evaluating.
  if (t != tau_d_time_) {
    disturbance_->evaluate(t, tau_d_);
    tau_d_time_ = t;
  }
  total_torque_ = tau_applied_ + tau_d_;
}

void Simulator::setPlantStepper(std::unique_ptr<model::PlantStepper> stepper) {
  if (stepper) checkSize("plant stepper (joints)", stepper->dof(), n_);
  stepper_ = std::move(stepper);
}

Status Simulator::advancePlant(double t) noexcept {
  const double h = dt_ / settings_.substeps;
  if (stepper_) {
    for (int s = 0; s < settings_.substeps; ++s) {
      formTotalTorque(t + s * h);
      const Status st = stepper_->step(h, total_torque_, q_, q_dot_);
      if (st != Status::kOk) return st;
    }
    if (!q_.allFinite() || !q_dot_.allFinite()) return Status::kNonFiniteOutput;
    return Status::kOk;
  }
  for (int s = 0; s < settings_.substeps; ++s) {
    const double ts = t + s * h;
    Status st = derivative(ts, q_, q_dot_, k1v_);
    if (st != Status::kOk) return st;
    if (settings_.integrator == Integrator::kEuler) {
      q_ += h * q_dot_;
      q_dot_ += h * k1v_;
      continue;
    }
    // Classical RK4 on x = (q, q'), x' = (q', FD(q, q', tau + tau_d(t))).
    k1q_ = q_dot_;
    rk_q_ = q_ + 0.5 * h * k1q_;
    rk_v_ = q_dot_ + 0.5 * h * k1v_;
    k2q_ = rk_v_;
    if ((st = derivative(ts + 0.5 * h, rk_q_, rk_v_, k2v_)) != Status::kOk) return st;
    rk_q_ = q_ + 0.5 * h * k2q_;
    rk_v_ = q_dot_ + 0.5 * h * k2v_;
    k3q_ = rk_v_;
    if ((st = derivative(ts + 0.5 * h, rk_q_, rk_v_, k3v_)) != Status::kOk) return st;
    rk_q_ = q_ + h * k3q_;
    rk_v_ = q_dot_ + h * k3v_;
    k4q_ = rk_v_;
    if ((st = derivative(ts + h, rk_q_, rk_v_, k4v_)) != Status::kOk) return st;
    q_ += (h / 6.0) * (k1q_ + 2.0 * k2q_ + 2.0 * k3q_ + k4q_);
    q_dot_ += (h / 6.0) * (k1v_ + 2.0 * k2v_ + 2.0 * k3v_ + k4v_);
  }
  if (!q_.allFinite() || !q_dot_.allFinite()) return Status::kNonFiniteOutput;
  return Status::kOk;
}

Status Simulator::stop(LoopPart part, Status status, long tick, double t,
                       const char* component) noexcept {
  stop_ = StopReason{};
  stop_.part = part;
  stop_.status = status;
  stop_.tick = tick;
  stop_.time = t;
  stop_.component = component;
  return status;
}

bool Simulator::locateNonFinite(const char* name, const Vector& v) noexcept {
  if (stop_.quantity) return true;
  for (Eigen::Index j = 0; j < v.size(); ++j) {
    if (!std::isfinite(v[j])) {
      stop_.quantity = name;
      stop_.joint = static_cast<int>(j);
      stop_.value = v[j];
      return true;
    }
  }
  return false;
}

Status Simulator::step() noexcept {
  if (stopped()) return stop_.status;
  if (done()) return Status::kOk;
  const double t = static_cast<double>(k_) * dt_;
  Status status = Status::kOk;

  // 0. the controller and the safety stages see the measured state
  measure();
  if (!q_m_.allFinite() || !q_dot_m_.allFinite()) {
    stop(LoopPart::kMeasurement, Status::kNonFiniteOutput, k_, t);
    if (!locateNonFinite("q_m", q_m_)) locateNonFinite("q_m'", q_dot_m_);
    return stop_.status;
  }
  // 1. trajectory gives q_d
  trajectory_->sample(t, qd_, qd_dot_, qd_ddot_);
  if (!qd_.allFinite() || !qd_dot_.allFinite() || !qd_ddot_.allFinite()) {
    stop(LoopPart::kTrajectory, Status::kNonFiniteOutput, k_, t);
    if (!locateNonFinite("q_d", qd_) && !locateNonFinite("q_d'", qd_dot_)) {
      locateNonFinite("q_d''", qd_ddot_);
    }
    return stop_.status;
  }
  // 2. the reference stage gives q_r (its outputs are finite, whatever it returns)
  if (safety_.reference) {
    safety_.reference->setTime(t);
    status = safety_.reference->shape(qd_, qd_dot_, qd_ddot_, qr_, qr_dot_, qr_ddot_);
    if (isWarning(status)) {
      ++safety_warnings_;
    } else if (status != Status::kOk) {
      return stop(LoopPart::kReferenceStage, status, k_, t, safety_.reference->typeName());
    }
  } else {
    qr_ = qd_;
    qr_dot_ = qd_dot_;
    qr_ddot_ = qd_ddot_;
  }
  // 3. the controller gives tau_nom, the torque stage tau
  const Status control_status = controller_->step(
      control::TrackingInput{q_m_, q_dot_m_, qr_, qr_dot_, qr_ddot_}, dt_, tau_nominal_);
  if (control_status != Status::kOk) {
    tau_ = tau_nominal_;  // the controller's safe torque (0), for computedTorque()
    stop(LoopPart::kController, control_status, k_, t, controller_->typeName());
    if (control_status == Status::kNonFiniteInput) {
      const Vector* inputs[] = {&q_m_, &q_dot_m_, &qr_, &qr_dot_, &qr_ddot_};
      const char* names[] = {"q_m", "q_m'", "q_r", "q_r'", "q_r''"};
      for (int i = 0; i < 5 && !locateNonFinite(names[i], *inputs[i]); ++i) {
      }
    }
    return stop_.status;
  }
  if (safety_.torque) {
    safety_.torque->setTime(t);
    const Status filter_status = safety_.torque->filter(q_m_, q_dot_m_, tau_nominal_, tau_);
    if (isWarning(filter_status)) {
      ++safety_warnings_;
      if (status == Status::kOk) status = filter_status;
    } else if (filter_status != Status::kOk) {
      return stop(LoopPart::kTorqueStage, filter_status, k_, t, safety_.torque->typeName());
    }
  } else {
    tau_ = tau_nominal_;
  }

  // 4. saturation and delay give the applied torque
  actuate();

  // 5. log the tick (every log_decimation-th), straight into its preallocated row (layout:
  // SimulationLog's offsets); q, q', e and phi from the true state, tau as applied
  if (k_ % settings_.log_decimation == 0) {
    if (double* row = log_.appendRow()) {
      constraints_.hardValues(q_, phi_.head(constraints_.size()));
      for (std::size_t j = 0; j < settings_.measured_barriers.size(); ++j) {
        phi_[constraints_.size() + static_cast<Eigen::Index>(j)] =
            -settings_.measured_barriers[j]->value(q_);
      }
      Eigen::Index column = constraints_.size() + std::ssize(settings_.measured_barriers);
      for (const auto& group : measured_groups_) {
        auto h = phi_.segment(column, group->size());
        group->values(q_, t, h);
        h = -h;
        column += group->size();
      }
      error_ = q_ - qr_;
      auto put = [row](int offset, const Vector& v) {
        std::copy(v.begin(), v.end(), row + offset);
      };
      row[log_.time()] = t;
      put(log_.q(), q_);
      put(log_.qDot(), q_dot_);
      put(log_.qd(), qd_);
      put(log_.qr(), qr_);
      put(log_.qrDot(), qr_dot_);
      put(log_.error(), error_);
      put(log_.sigma(), controller_->slidingVariable());
      put(log_.gamma(), controller_->gainUsed());
      put(log_.tau(), tau_applied_);
      put(log_.phi(), phi_);
    }
  }

  // 6. the plant advances one control period (not after the last tick)
  ++k_;
  if (!done()) {
    const Status plant_status = advancePlant(t);
    if (plant_status != Status::kOk) {
      stop(LoopPart::kPlant, plant_status, k_ - 1, t);
      if (plant_status == Status::kEngineError && stepper_) stop_.message = stepper_->engineError();
      if (!locateNonFinite("q", q_)) locateNonFinite("q'", q_dot_);
      return stop_.status;
    }
  }
  return status;
}

Status Simulator::run() noexcept {
  if (stopped()) return stop_.status;
  while (!done()) {
    const Status s = step();
    if (s != Status::kOk && !isWarning(s)) return s;
  }
  return Status::kOk;
}

}  // namespace safetwist::sim
