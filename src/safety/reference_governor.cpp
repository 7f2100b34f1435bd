#include "safetwist/safety/reference_governor.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

// ||a - b||_inf <= tolerance (false for non-finite differences).
bool isWithin(const Vector& a, const Vector& b, double tolerance) noexcept {
  for (Eigen::Index j = 0; j < a.size(); ++j) {
    if (!(std::abs(a(j) - b(j)) <= tolerance)) return false;
  }
  return true;
}

// A rate r of (G3) with r dt <= max_rate_times_dt (its bound r > 0 is the schema's).
void requireRate(const std::string& key, double rate, double max_rate_times_dt, double dt) {
  if (rate * dt > max_rate_times_dt) {
    throw ParameterError("safety." + key, 0,
                         "expected " + key +
                             " * control_period <= " + formatNumber(max_rate_times_dt) + ", got " +
                             formatNumber(rate) + " (control_period " + formatNumber(dt) + " s)",
                         "lower " + key + " or raise control_rate");
  }
}

void requireTolerance(const std::string& what, double tolerance) {
  if (!std::isfinite(tolerance) || tolerance < 0.0) {
    throw ConfigError("ReferenceGovernor: " + what + ": expected a finite value >= 0, got " +
                      formatNumber(tolerance));
  }
}

std::vector<int> limitedJoints(const Vector& limits) {
  std::vector<int> joints;
  for (Eigen::Index j = 0; j < limits.size(); ++j) {
    if (std::isfinite(limits(j))) joints.push_back(static_cast<int>(j));
  }
  return joints;
}

double validPeriod(double dt) {
  if (!std::isfinite(dt) || !(dt > 0.0)) {
    throw ConfigError("ReferenceGovernor: control_period: expected a finite value > 0 (s), got " +
                      formatNumber(dt));
  }
  return dt;
}

int rowCount(const ReferenceConstraintSet& constraints) {
  return constraints.positionCount() +
         2 * static_cast<int>(limitedJoints(constraints.velocityLimits()).size()) +
         2 * static_cast<int>(limitedJoints(constraints.accelerationLimits()).size());
}

}  // namespace

const StructSchema<ReferenceGovernorSettings>& ReferenceGovernorSettings::schema() {
  using S = ReferenceGovernorSettings;
  using Shape = ParameterShape;
  using Presence = ParameterPresence;
  static const StructSchema<S> schema = [] {
    StructSchema<S> s;
    s.list(&S::stiffness,
           {.key = "stiffness",
            .shape = Shape::kPerJoint,
            .presence = Presence::kDefault,
            .default_number = 400.0,
            .range = ParameterRange::nonNegative(),
            .unit = "1/s^2",
            .text = "Kp of the nominal acceleration q_d'' + Kp (q_d - q_r) + Kd (q_d' - q_r')"});
    s.list(&S::damping,
           {.key = "damping",
            .shape = Shape::kPerJoint,
            .presence = Presence::kDefault,
            .default_number = 40.0,
            .range = ParameterRange::nonNegative(),
            .unit = "1/s",
            .text = "Kd of the nominal acceleration (400 and 40: critically damped at 20/s)"});
    s.number(&S::position_rate, {.key = "position_rate",
                                 .presence = Presence::kDefault,
                                 .default_number = 10.0,
                                 .range = ParameterRange::positive(),
                                 .unit = "1/s",
                                 .text = "lambda of the barrier conditions; lambda dt <= 2"});
    s.number(&S::braking_rate, {.key = "braking_rate",
                                .presence = Presence::kDefault,
                                .default_number = 10.0,
                                .range = ParameterRange::positive(),
                                .unit = "1/s",
                                .text = "mu of the barrier conditions; mu dt <= 1"});
    s.number(&S::velocity_recovery,
             {.key = "velocity_recovery",
              .presence = Presence::kDefault,
              .default_number = 1.0,
              .range = ParameterRange::leftOpen(0.0, 1.0),
              .text = "how fast an excess over the velocity limit is removed (1: in one tick)"});
    s.list(&S::velocity_limit,
           {.key = "velocity_limit",
            .shape = Shape::kPerJoint,
            .presence = Presence::kOptional,
            .range = ParameterRange::positive(),
            .unit = "rad/s",
            .text = "|q_r,i'| <= limit (the paper's Problem 2, relative degree one)",
            .hint = "omit the key for no limit"});
    s.list(&S::acceleration_limit, {.key = "acceleration_limit",
                                    .shape = Shape::kPerJoint,
                                    .presence = Presence::kOptional,
                                    .range = ParameterRange::positive(),
                                    .unit = "rad/s^2",
                                    .text = "|q_r,i''| <= limit",
                                    .hint = "omit the key for no limit"});
    s.number(&S::relaxation_weight,
             {.key = "relaxation_weight",
              .presence = Presence::kDefault,
              .default_number = 1e8,
              .range = ParameterRange::positive(),
              .text = "the slack weight of the fallback QP when the conditions conflict"});
    return s;
  }();
  return schema;
}

ReferenceGovernorSettings ReferenceGovernorSettings::defaults(double control_period) {
  ReferenceGovernorSettings settings = schema().build(schema().schema().defaults(1));
  settings.control_period = control_period;
  return settings;
}

ReferenceGovernorSettings ReferenceGovernor::validated(const ReferenceGovernorSettings& settings,
                                                       int n) {
  const double dt = validPeriod(settings.control_period);
  ReferenceGovernorSettings out =
      ReferenceGovernorSettings::schema().normalized(settings, n, "safety");
  requireRate("position_rate", out.position_rate, 2.0, dt);
  requireRate("braking_rate", out.braking_rate, 1.0, dt);
  requireTolerance("sync_position_tolerance", out.sync_position_tolerance);
  requireTolerance("sync_velocity_tolerance", out.sync_velocity_tolerance);
  return out;
}

ReferenceConstraintSet ReferenceGovernor::withLimits(ReferenceConstraintSet constraints,
                                                     const ReferenceGovernorSettings& settings) {
  constraints.tightenLimits(settings.velocity_limit, settings.acceleration_limit);
  return constraints;
}

ReferenceGovernor::ReferenceGovernor(ReferenceConstraintSet constraints,
                                     const ReferenceGovernorSettings& settings)
    : settings_(validated(settings, constraints.dof())),
      constraints_(withLimits(std::move(constraints), settings_)),
      dt_(settings_.control_period),
      stiffness_(settings_.stiffness),
      damping_(settings_.damping),
      velocity_joints_(limitedJoints(constraints_.velocityLimits())),
      acceleration_joints_(limitedJoints(constraints_.accelerationLimits())),
      qp_(constraints_.dof(), rowCount(constraints_), settings_.relaxation_weight),
      rows_(Matrix::Zero(rowCount(constraints_), constraints_.dof())),
      bounds_(Vector::Zero(rowCount(constraints_))) {
  const int n = constraints_.dof();
  terms_.resize(constraints_.positionCount(), n);
  for (Vector* v :
       {&gradient_, &qd_, &qd_dot_, &qd_ddot_, &q_, &v_, &a_, &q_next_, &v_next_, &a_nominal_}) {
    *v = Vector::Zero(n);
  }
  // Linear rows do not depend on the state: G_i = w_i^T (-g^T with g = -w_i).
  const int r_linear = constraints_.linear().size();
  rows_.topRows(r_linear) = constraints_.linear().normals();
  int row = constraints_.positionCount();
  for (int j : velocity_joints_) {
    rows_(row++, j) = 1.0;
    rows_(row++, j) = -1.0;
  }
  for (int j : acceleration_joints_) {
    rows_(row++, j) = 1.0;
    rows_(row++, j) = -1.0;
  }
}

void ReferenceGovernor::reset() noexcept {
  initialized_ = false;
  synchronized_ = false;
  relaxed_ = false;
  active_count_ = 0;
  non_finite_events_ = 0;
  q_.setZero();
  v_.setZero();
  a_.setZero();
  a_nominal_.setZero();
}

bool ReferenceGovernor::isSafeState(const Vector& q, const Vector& v) noexcept {
  const double lambda = settings_.position_rate;
  constraints_.evaluatePositions(q, v, time_, terms_);
  for (int i = 0; i < constraints_.positionCount(); ++i) {
    const double h = terms_.value(i);
    gradient_ = terms_.gradient.row(i).transpose();  // contiguous: the same dot as ever
    const double h_dot = gradient_.dot(v) + terms_.time_rate(i);
    if (!(h >= 0.0) || !(h_dot + lambda * h >= 0.0)) return false;
  }
  const Vector& v_max = constraints_.velocityLimits();
  for (int j : velocity_joints_) {
    if (!(std::abs(v(j)) <= v_max(j))) return false;
  }
  return true;
}

bool ReferenceGovernor::buildRows() noexcept {
  const double lambda = settings_.position_rate;
  const double mu = settings_.braking_rate;
  const double scale = 1.0 / (1.0 + 0.5 * lambda * dt_);
  const int r_linear = constraints_.linear().size();
  constraints_.evaluatePositions(q_, v_, time_, terms_);
  for (int i = 0; i < constraints_.positionCount(); ++i) {
    // h' = g^T v + h_t and c = h'' - g^T a (barrier_group.hpp; h_t = 0 unless a barrier
    // moves): the rows below need only these.
    const double h = terms_.value(i);
    gradient_ = terms_.gradient.row(i).transpose();  // contiguous: the same dot as ever
    const double h_dot = gradient_.dot(v_) + terms_.time_rate(i);
    const double c = terms_.curvature(i);
    const double psi = h_dot + lambda * h;
    // (G3a) and (G3b) as bounds on -g^T a (u = g^T a + c).
    const double braking = (mu * psi + lambda * h_dot) * scale;
    const double position = (2.0 / dt_) * (lambda * h * scale + h_dot);
    bounds_(i) = std::min(braking, position) + c;
    if (i >= r_linear) rows_.row(i) = -gradient_.transpose();
  }
  int row = constraints_.positionCount();
  const double recovery = settings_.velocity_recovery / dt_;
  const Vector& v_max = constraints_.velocityLimits();
  for (int j : velocity_joints_) {
    bounds_(row++) = recovery * (v_max(j) - v_(j));  // (G4)
    bounds_(row++) = recovery * (v_max(j) + v_(j));
  }
  const Vector& a_max = constraints_.accelerationLimits();
  for (int j : acceleration_joints_) {
    bounds_(row++) = a_max(j);  // (G5)
    bounds_(row++) = a_max(j);
  }
  return bounds_.allFinite() && rows_.allFinite();
}

Status ReferenceGovernor::shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot,
                                VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) noexcept {
  const int n = dof();
  if (qd.size() != n || qd_dot.size() != n || qd_ddot.size() != n || qr.size() != n ||
      qr_dot.size() != n || qr_ddot.size() != n) {
    if (qr.size() == n) qr = q_;
    if (qr_dot.size() == n) qr_dot = v_;
    if (qr_ddot.size() == n) qr_ddot.setZero();
    return Status::kSizeMismatch;
  }
  // Copies first: each output may be the same vector as its input.
  qd_ = qd;
  qd_dot_ = qd_dot;
  qd_ddot_ = qd_ddot;
  const bool finite_input = qd_.allFinite() && qd_dot_.allFinite() && qd_ddot_.allFinite();
  synchronized_ = false;
  relaxed_ = false;
  if (!initialized_) {
    if (!finite_input) {
      active_count_ = 0;
      qr.setZero();
      qr_dot.setZero();
      qr_ddot.setZero();
      ++non_finite_events_;
      return Status::kNonFiniteInput;
    }
    q_ = qd_;
    v_ = qd_dot_;
    initialized_ = true;
    synchronized_ = true;
  } else {
    // (G1), then the snap (G6).
    const double half_dt_squared = 0.5 * dt_ * dt_;
    q_next_ = q_ + dt_ * v_ + half_dt_squared * a_;
    v_next_ = v_ + dt_ * a_;
    if (finite_input && isWithin(qd_, q_next_, settings_.sync_position_tolerance) &&
        isWithin(qd_dot_, v_next_, settings_.sync_velocity_tolerance) &&
        isSafeState(qd_, qd_dot_)) {
      q_ = qd_;
      v_ = qd_dot_;
      synchronized_ = true;
    } else if (q_next_.allFinite() && v_next_.allFinite()) {
      q_ = q_next_;
      v_ = v_next_;
    } else {
      v_.setZero();  // hold at the last finite q_r
      a_.setZero();
      active_count_ = 0;
      writeState(qr, qr_dot, qr_ddot);
      ++non_finite_events_;
      return Status::kNonFiniteOutput;
    }
  }
  // (G2); when synchronized the differences are exactly 0 and a_nom = q_d''. Without a
  // valid input: brake.
  if (finite_input) {
    a_nominal_ = qd_ddot_ + stiffness_.cwiseProduct(qd_ - q_) + damping_.cwiseProduct(qd_dot_ - v_);
  } else {
    a_nominal_ = -damping_.cwiseProduct(v_);
  }
  Status status = Status::kNonFiniteOutput;
  if (a_nominal_.allFinite() && buildRows()) status = qp_.solve(rows_, bounds_, a_nominal_);
  if (status == Status::kOk || status == Status::kInfeasible || status == Status::kIterationLimit) {
    a_ = qp_.solution();
    relaxed_ = qp_.relaxed();
    if (relaxed_) {
      const Vector& a_max = constraints_.accelerationLimits();
      for (int j : acceleration_joints_) a_(j) = std::clamp(a_(j), -a_max(j), a_max(j));
    }
    active_count_ = qp_.activeCount();
  }
  if (status != Status::kOk && status != Status::kInfeasible && status != Status::kIterationLimit) {
    status = Status::kNonFiniteOutput;
  }
  if (status == Status::kNonFiniteOutput || !a_.allFinite()) {
    v_.setZero();  // hold: q_r is the state of this tick (finite), at rest
    a_.setZero();
    active_count_ = 0;
    status = Status::kNonFiniteOutput;
  } else if (!finite_input) {
    status = Status::kNonFiniteInput;
  }
  writeState(qr, qr_dot, qr_ddot);
  if (status == Status::kNonFiniteInput || status == Status::kNonFiniteOutput) {
    ++non_finite_events_;
  }
  return status;
}

void ReferenceGovernor::writeState(VectorRef qr, VectorRef qr_dot,
                                   VectorRef qr_ddot) const noexcept {
  qr = q_;
  qr_dot = v_;
  qr_ddot = a_;
}

std::unique_ptr<ReferenceStage> ReferenceGovernor::clone() const {
  return std::make_unique<ReferenceGovernor>(*this);
}

}  // namespace safetwist::safety

namespace safetwist::safety {

SafetyStageEntry referenceGovernorEntry() {
  SafetyStageEntry e;
  e.name = "reference_governor";
  e.kind = StageKind::kReference;
  e.summary =
      "a C1 reference: the state (q_r, q_r') advances each tick by an exact double integrator "
      "under an acceleration a_r, the one closest to q_d'' + Kp (q_d - q_r) + Kd (q_d' - q_r') "
      "that keeps every constraint invariant for the reference in discrete time. q_r = q_d bit "
      "for bit while no constraint is near; q_r' is continuous, only q_r'' jumps";
  e.documentation =
      "Besides `constraints` it keeps the `workspace` barriers, the task-space and "
      "self-collision barriers (`collision`, `self_collision`, with obstacles that move) and "
      "the joint limits of its keys, on the reference; the arm follows it through the "
      "tracking controller. With a limit, a workspace entry or a barrier it may run without "
      "`constraints`. The conditions: include/safetwist/safety/reference_governor.hpp.";
  e.schema = ReferenceGovernorSettings::schema().schema();
  e.keeps_general_constraints = true;
  e.needs_constraints = true;
  e.constraint_parameters = {"velocity_limit", "acceleration_limit"};
  e.make = [](const ParameterValues& v, const StageContext& c) {
    ReferenceGovernorSettings base;  // the settings a scenario does not set: their defaults
    base.control_period = c.control_period;
    BuiltStage out;
    out.reference = std::make_unique<ReferenceGovernor>(
        c.general, ReferenceGovernorSettings::schema().build(v, base));
    return out;
  };
  e.presets = {{"reference_governor", "the default settings", "{method: reference_governor}"}};
  return e;
}

}  // namespace safetwist::safety
