#include "safetwist/safety/cbf_qp_filter.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

// The settings checked for n joints (schema()'s bounds, then k1^2 >= 4 k0), per-joint
// entries broadcast to n.
CbfQpSettings validated(const CbfQpSettings& settings, int n) {
  CbfQpSettings out = CbfQpSettings::schema().normalized(settings, n, "safety");
  if (out.k1 * out.k1 < 4.0 * out.k0) {
    throw ParameterError("safety.k1", 0,
                         "expected k1^2 >= 4 k0 (real roots of s^2 + k1 s + k0, which the "
                         "barrier's forward invariance needs), got k1 = " +
                             formatNumber(out.k1) + ", k0 = " + formatNumber(out.k0),
                         "k1 = 2 lambda, k0 = lambda^2");
  }
  return out;
}

ReferenceConstraintSet withLimits(ReferenceConstraintSet constraints,
                                  const CbfQpSettings& settings) {
  constraints.tightenLimits(settings.velocity_limit, settings.acceleration_limit);
  return constraints;
}

}  // namespace

const StructSchema<CbfQpSettings>& CbfQpSettings::schema() {
  using S = CbfQpSettings;
  using Shape = ParameterShape;
  using Presence = ParameterPresence;
  static const StructSchema<S> schema = [] {
    StructSchema<S> s;
    s.number(&S::k0, {.key = "k0",
                      .presence = Presence::kDefault,
                      .default_number = 100.0,
                      .range = ParameterRange::positive(),
                      .unit = "1/s^2",
                      .text = "h'' + k1 h' + k0 h >= 0 for every constraint"});
    s.number(&S::k1, {.key = "k1",
                      .presence = Presence::kDefault,
                      .default_number = 20.0,
                      .range = ParameterRange::positive(),
                      .unit = "1/s",
                      .text = "with k1^2 >= 4 k0 (real roots, so h does not oscillate through "
                              "0); the defaults put both roots at -10/s"});
    s.number(&S::relaxation_weight,
             {.key = "relaxation_weight",
              .presence = Presence::kDefault,
              .default_number = 1e6,
              .range = ParameterRange::positive(),
              .text = "when the conditions cannot all hold, the filter solves min ||tau - "
                      "tau_nom||^2 + relaxation_weight ||s||^2 with every condition relaxed "
                      "by s >= 0, returns that torque, and counts a warning"});
    s.choice(&S::metric,
             {.key = "metric",
              .shape = Shape::kChoice,
              .presence = Presence::kDefault,
              .default_word = "torque",
              .choices = {"torque", "acceleration"},
              .text = "torque: minimise ||tau - tau_nom||^2. acceleration: minimise ||a - "
                      "a_nom||^2 with a = M^^-1 (tau - bias^), so that the correction changes "
                      "the acceleration only along the constraint normals (what reference "
                      "shaping does to q_r''). Same conditions, different torque"},
             std::vector<CbfQpMetric>{CbfQpMetric::kTorque, CbfQpMetric::kAcceleration});
    s.list(&S::velocity_limit,
           {.key = "velocity_limit",
            .shape = Shape::kPerJoint,
            .presence = Presence::kOptional,
            .range = ParameterRange::positive(),
            .unit = "rad/s",
            .text = "|q_i'| <= limit on the measured velocity: h' + k1 h >= 0 on h = v_max -+ "
                    "q_i'",
            .hint = "omit the key for no limit"});
    s.list(&S::acceleration_limit, {.key = "acceleration_limit",
                                    .shape = Shape::kPerJoint,
                                    .presence = Presence::kOptional,
                                    .range = ParameterRange::positive(),
                                    .unit = "rad/s^2",
                                    .text = "|q_i''| <= limit",
                                    .hint = "omit the key for no limit"});
    return s;
  }();
  return schema;
}

CbfQpSettings CbfQpSettings::defaults() { return schema().build(schema().schema().defaults(1)); }

int CbfQpFilter::rowCount(const ReferenceConstraintSet& c) noexcept {
  int rows = c.positionCount();
  for (int i = 0; i < c.dof(); ++i) {
    rows += 2 * std::isfinite(c.velocityLimits()[i]) + 2 * std::isfinite(c.accelerationLimits()[i]);
  }
  return rows;
}

CbfQpFilter::CbfQpFilter(LinearConstraintSet constraints,
                         std::unique_ptr<model::DynamicsModel> model, CbfQpSettings settings)
    : CbfQpFilter(ReferenceConstraintSet(std::move(constraints)), std::move(model), settings) {}

CbfQpFilter::CbfQpFilter(ReferenceConstraintSet constraints,
                         std::unique_ptr<model::DynamicsModel> model, CbfQpSettings settings)
    : settings_(validated(settings, constraints.dof())),
      constraints_(withLimits(std::move(constraints), settings_)),
      model_(std::move(model)),
      qp_(constraints_.dof(), rowCount(constraints_), settings_.relaxation_weight) {
  const int n = constraints_.dof(), r = rowCount(constraints_);
  if (!model_) throw ConfigError("CbfQpFilter: expected a model, got none");
  if (model_->dof() != n) {
    throw ConfigError("CbfQpFilter: the model has " + std::to_string(model_->dof()) +
                      " joints, expected " + std::to_string(n) + " (the constraints' dof)");
  }
  mass_ = Matrix::Zero(n, n);
  bias_ = Vector::Zero(n);
  column_ = Vector::Zero(n);
  work_ = Vector::Zero(n);
  target_ = Vector::Zero(n);
  condition_matrix_ = Matrix::Zero(r, n);
  condition_bound_ = Vector::Zero(r);
  barrier_ = Vector::Zero(constraints_.positionCount());
  terms_.resize(constraints_.positionCount(), constraints_.dof());
  gradient_ = Vector::Zero(n);
  // The initial fallback factor (see the header): M(0).
  model_->massMatrix(Vector::Zero(n), mass_);
  // compute() sizes factor 0 and the copy below factor 1. (Not `= Eigen::LLT<Matrix>(n)`:
  // Eigen 3.4's LLT(size) leaves its ComputationInfo uninitialised, and moving it is UB.)
  if (!mass_.allFinite() || mass_factors_[0].compute(mass_).info() != Eigen::Success) {
    throw ConfigError(
        "CbfQpFilter: the model's mass matrix M(0) is not positive definite; "
        "expected a model with M(q) symmetric positive definite");
  }
  mass_factors_[1] = mass_factors_[0];
}

CbfQpFilter::CbfQpFilter(const CbfQpFilter& other)
    : TorqueStage(other),
      settings_(other.settings_),
      constraints_(other.constraints_),
      model_(other.model_->clone()),
      qp_(other.qp_),
      mass_(other.mass_),
      mass_factors_{other.mass_factors_[0], other.mass_factors_[1]},
      good_factor_(other.good_factor_),
      bias_(other.bias_),
      column_(other.column_),
      work_(other.work_),
      target_(other.target_),
      condition_matrix_(other.condition_matrix_),
      condition_bound_(other.condition_bound_),
      barrier_(other.barrier_),
      gradient_(other.gradient_),
      terms_(other.terms_),
      time_(other.time_),
      infeasible_count_(other.infeasible_count_),
      singular_count_(other.singular_count_),
      non_finite_events_(other.non_finite_events_) {}

std::unique_ptr<TorqueStage> CbfQpFilter::clone() const {
  return std::unique_ptr<TorqueStage>(new CbfQpFilter(*this));
}

void CbfQpFilter::writeFallback(ConstVectorRef tau_nominal, VectorRef tau) const noexcept {
  if (tau.size() != dof()) return;
  if (tau_nominal.size() == dof() && tau_nominal.allFinite()) {
    tau = tau_nominal;
  } else {
    tau.setZero();
  }
}

Status CbfQpFilter::filter(ConstVectorRef q, ConstVectorRef q_dot, ConstVectorRef tau_nominal,
                           VectorRef tau) noexcept {
  const int n = dof();
  if (q.size() != n || q_dot.size() != n || tau_nominal.size() != n || tau.size() != n) {
    writeFallback(tau_nominal, tau);
    return Status::kSizeMismatch;
  }
  if (!q.allFinite() || !q_dot.allFinite() || !tau_nominal.allFinite()) {
    writeFallback(tau_nominal, tau);
    ++non_finite_events_;
    return Status::kNonFiniteInput;
  }
  target_ = tau_nominal;  // tau may alias tau_nominal

  // The model at the measured state: M(q), bias(q, q') and the Cholesky factor of M. A
  // failed factorisation keeps the last positive-definite one (see the header).
  model_->massMatrix(q, mass_);
  model_->bias(q, q_dot, bias_);
  if (!bias_.allFinite()) {
    writeFallback(target_, tau);
    ++non_finite_events_;
    return Status::kNonFiniteOutput;
  }
  Status model_status = Status::kOk;
  const int trial = 1 - good_factor_;
  if (mass_.allFinite() && mass_factors_[trial].compute(mass_).info() == Eigen::Success) {
    good_factor_ = trial;
  } else {
    model_status = Status::kSingularMatrix;
    ++singular_count_;
  }
  const Eigen::LLT<Matrix>& factor = mass_factors_[good_factor_];

  // Every row as d^T q'' <= beta (setAccelerationRow turns it into (3) for the torque
  // metric). Position constraints: d = -grad h, beta = c + k1 h' + k0 h (linear: d = w,
  // c = 0, h' = -w^T q'); velocity limits: d = +-e_i, beta = k1 (v_max -+ q_i');
  // acceleration limits: d = +-e_i, beta = a_max.
  const bool in_acceleration = settings_.metric == CbfQpMetric::kAcceleration;
  const LinearConstraintSet& linear = constraints_.linear();
  const Matrix& normals = linear.normals();
  const Vector& tightened = linear.tightenedOffsets();
  int row = 0;
  for (int i = 0; i < linear.size(); ++i, ++row) {
    barrier_(i) = -(normals.row(i).dot(q) + tightened(i));
    const double barrier_terms =
        -settings_.k1 * normals.row(i).dot(q_dot) + settings_.k0 * barrier_(i);
    gradient_ = normals.row(i).transpose();  // a contiguous copy: no temporary in the Ref
    setAccelerationRow(row, gradient_, barrier_terms);
  }
  if (constraints_.positionCount() > linear.size()) {
    constraints_.evaluatePositions(q, q_dot, time_, terms_);
  }
  for (int i = linear.size(); i < constraints_.positionCount(); ++i, ++row) {
    const double h = terms_.value(i);
    barrier_(i) = h;
    gradient_ = terms_.gradient.row(i).transpose();
    const double beta = terms_.curvature(i) +
                        settings_.k1 * (gradient_.dot(q_dot) + terms_.time_rate(i)) +
                        settings_.k0 * h;
    gradient_ = -gradient_;
    setAccelerationRow(row, gradient_, beta);
  }
  for (int pass = 0; pass < 2; ++pass) {  // velocity limits, then acceleration limits
    const Vector& limits =
        pass == 0 ? constraints_.velocityLimits() : constraints_.accelerationLimits();
    for (int i = 0; i < n; ++i) {
      if (!std::isfinite(limits[i])) continue;
      for (double sign : {1.0, -1.0}) {
        gradient_.setZero();
        gradient_[i] = sign;
        setAccelerationRow(row++, gradient_,
                           pass == 0 ? settings_.k1 * (limits[i] - sign * q_dot[i]) : limits[i]);
      }
    }
  }
  if (in_acceleration) {  // the QP's target is a_nom = M^-1 (tau_nom - bias)
    column_ = target_ - bias_;
    factor.solveInPlace(column_);
  }

  // (4) / (4a), or (5) if that is infeasible.
  const Status qp_status =
      qp_.solve(condition_matrix_, condition_bound_, in_acceleration ? column_ : target_);
  switch (qp_status) {
    case Status::kOk:
    case Status::kInfeasible:
    case Status::kIterationLimit:
      break;
    default:  // a row, bound or solver value overflowed
      writeFallback(target_, tau);
      ++non_finite_events_;
      return Status::kNonFiniteOutput;
  }
  if (in_acceleration) {
    // tau = tau_nom + M (a - a_nom) = tau_nom + L (L^T (a - a_nom)), with the factor used.
    column_ = qp_.solution() - column_;
    work_.noalias() = factor.matrixU() * column_;
    column_.noalias() = factor.matrixL() * work_;
    tau = target_ + column_;
  } else {
    tau = qp_.solution();
  }
  if (!tau.allFinite()) {  // overflow in tau_nom + M (a - a_nom): never output it
    writeFallback(target_, tau);
    ++non_finite_events_;
    return Status::kNonFiniteOutput;
  }
  if (qp_status == Status::kInfeasible) ++infeasible_count_;
  return model_status != Status::kOk ? model_status : qp_status;
}

void CbfQpFilter::setAccelerationRow(int row, ConstVectorRef d, double beta) noexcept {
  if (settings_.metric == CbfQpMetric::kAcceleration) {
    condition_matrix_.row(row) = d.transpose();
    condition_bound_(row) = beta;
    return;
  }
  // (3): (M^-1 d)^T tau <= beta + (M^-1 d)^T bias.
  column_ = d;
  mass_factors_[good_factor_].solveInPlace(column_);  // the factor of this filter() call
  condition_matrix_.row(row) = column_.transpose();
  condition_bound_(row) = column_.dot(bias_) + beta;
}

}  // namespace safetwist::safety

namespace safetwist::safety {

SafetyStageEntry cbfQpEntry() {
  SafetyStageEntry e;
  e.name = "cbf_qp";
  e.kind = StageKind::kTorque;
  e.summary =
      "a control-barrier-function filter: tau = argmin ||tau - tau_nom||^2 subject to h_i'' + "
      "k1 h_i' + k0 h_i >= 0 for every constraint, with h_i(q) = -(w_i^T q + b_i + "
      "tolerance_i) and q'' = M^^-1 (tau - bias^) from the controller's model. The controller "
      "tracks q_d itself";
  e.documentation =
      "Besides `constraints` it keeps the `workspace` barriers (h'' = grad h^T q'' + q'^T Hess "
      "h q'), the task-space and self-collision barriers (`collision`, `self_collision`; h' = "
      "grad h^T q' + h_t when an obstacle moves) and the joint limits of its keys, on the "
      "measured state: a velocity limit is the condition h' + k1 h >= 0 on h = v_max -+ q_i', "
      "an acceleration limit a bound on q''. With a limit, a workspace entry or a barrier it "
      "may run without `constraints`. The conditions and the relaxed QP: "
      "include/safetwist/safety/cbf_qp_filter.hpp.";
  e.schema = CbfQpSettings::schema().schema();
  e.keeps_general_constraints = true;
  e.needs_constraints = true;
  e.constraint_parameters = {"velocity_limit", "acceleration_limit"};
  e.make = [](const ParameterValues& v, const StageContext& c) {
    BuiltStage out;
    out.torque =
        std::make_unique<CbfQpFilter>(c.general, c.model.clone(), CbfQpSettings::schema().build(v));
    return out;
  };
  e.presets = {
      {"cbf_qp", "the default gains: both roots of s^2 + k1 s + k0 at -10/s, metric torque",
       "{method: cbf_qp}"},
      {"cbf_qp_acceleration",
       "the same conditions, minimising the change in acceleration instead of torque",
       "{method: cbf_qp, metric: acceleration}"},
  };
  return e;
}

}  // namespace safetwist::safety
