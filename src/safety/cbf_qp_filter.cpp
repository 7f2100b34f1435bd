#include "safetwist/safety/cbf_qp_filter.hpp"

#include <cmath>
#include <string>
#include <utility>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

void requirePositive(const char* key, double value, const char* unit) {
  if (!(std::isfinite(value) && value > 0.0)) {
    throw ConfigError(std::string(key) + ": expected a finite value > 0 " + unit + ", got " +
                      formatNumber(value));
  }
}

const CbfQpSettings& validated(const CbfQpSettings& settings) {
  requirePositive("safety.k0", settings.k0, "[1/s^2]");
  requirePositive("safety.k1", settings.k1, "[1/s]");
  if (settings.k1 * settings.k1 < 4.0 * settings.k0) {
    throw ConfigError("safety.k1: expected k1^2 >= 4 k0 (real roots of s^2 + k1 s + k0, which "
                      "the barrier's forward invariance needs), got k1 = " +
                      formatNumber(settings.k1) + ", k0 = " + formatNumber(settings.k0) +
                      ". Hint: k1 = 2 lambda, k0 = lambda^2");
  }
  return settings;  // relaxation_weight is checked by CbfQp
}

}  // namespace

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
    : constraints_(std::move(constraints)),
      model_(std::move(model)),
      settings_(validated(settings)),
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
  gradient_ = Vector::Zero(n);
  // The initial fallback factor (see the header): M(0).
  model_->massMatrix(Vector::Zero(n), mass_);
  // compute() sizes factor 0 and the copy below factor 1. (Not `= Eigen::LLT<Matrix>(n)`:
  // Eigen 3.4's LLT(size) leaves its ComputationInfo uninitialised, and moving it is UB.)
  if (!mass_.allFinite() || mass_factors_[0].compute(mass_).info() != Eigen::Success) {
    throw ConfigError("CbfQpFilter: the model's mass matrix M(0) is not positive definite; "
                      "expected a model with M(q) symmetric positive definite");
  }
  mass_factors_[1] = mass_factors_[0];
}

CbfQpFilter::CbfQpFilter(const CbfQpFilter& other)
    : TorqueStage(other),
      constraints_(other.constraints_),
      model_(other.model_->clone()),
      settings_(other.settings_),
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
    const double barrier_terms = -settings_.k1 * normals.row(i).dot(q_dot) + settings_.k0 * barrier_(i);
    gradient_ = normals.row(i).transpose();  // a contiguous copy: no temporary in the Ref
    setAccelerationRow(row, gradient_, barrier_terms);
  }
  for (int j = 0; j < constraints_.barrierCount(); ++j, ++row) {
    const PositionBarrier& b = constraints_.barrier(j);
    const double h = b.value(q);
    barrier_(linear.size() + j) = h;
    b.gradient(q, gradient_);
    const double beta = b.curvature(q, q_dot) + settings_.k1 * gradient_.dot(q_dot) + settings_.k0 * h;
    gradient_ = -gradient_;
    setAccelerationRow(row, gradient_, beta);
  }
  for (int pass = 0; pass < 2; ++pass) {  // velocity limits, then acceleration limits
    const Vector& limits = pass == 0 ? constraints_.velocityLimits() : constraints_.accelerationLimits();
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
