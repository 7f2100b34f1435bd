#include "safetwist/safety/cbf_qp.hpp"

#include <cmath>
#include <string>

#include "safetwist/common/error.hpp"

namespace safetwist::safety {

namespace {

int checkedDof(int n, int r) {
  if (n < 1 || r < 0) {
    throw ConfigError("CbfQp: expected n >= 1 variables and r >= 0 rows, got n = " +
                      std::to_string(n) + ", r = " + std::to_string(r));
  }
  return n;
}

double checkedWeight(double rho) {
  if (!(std::isfinite(rho) && rho > 0.0)) {
    throw ConfigError("safety.relaxation_weight: expected a finite value > 0, got " +
                      formatNumber(rho));
  }
  return rho;
}

// Placeholder rows for the projectors' constructors (replaced by every solve()): row i =
// e_(i mod n), then, for (5), the fixed block -I / sqrt(rho) on the right.
Matrix placeholderRows(int n, int r, int extra_columns, double relaxation_scale) {
  Matrix rows = Matrix::Zero(r, n + extra_columns);
  for (int i = 0; i < r; ++i) rows(i, i % n) = 1.0;
  if (extra_columns > 0) rows.rightCols(r) = -relaxation_scale * Matrix::Identity(r, r);
  return rows;
}

}  // namespace

CbfQp::CbfQp(int n, int r, double relaxation_weight)
    : dof_(checkedDof(n, r)),
      relaxation_weight_(checkedWeight(relaxation_weight)),
      relaxation_scale_(1.0 / std::sqrt(relaxation_weight_)),
      projector_(placeholderRows(n, r, 0, 0.0), Vector::Zero(r)),
      relaxed_projector_(placeholderRows(n, r, r, relaxation_scale_), Vector::Zero(r)),
      offsets_(Vector::Zero(r)),
      relaxed_rows_(placeholderRows(n, r, r, relaxation_scale_)),
      relaxed_target_(Vector::Zero(n + r)),
      solution_(Vector::Zero(n)),
      multipliers_(Vector::Zero(r)),
      relaxation_(Vector::Zero(r)) {}

Status CbfQp::solve(ConstMatrixRef G, ConstVectorRef g, ConstVectorRef target) noexcept {
  const int n = dof_, r = size();
  if (G.rows() != r || G.cols() != n || g.size() != r || target.size() != n) {
    return Status::kSizeMismatch;
  }
  if (!g.allFinite() || !target.allFinite()) return Status::kNonFiniteInput;
  offsets_ = -g;  // G_i x + c_i <= 0 with c_i = -g_i
  const Status rows_status = projector_.setConstraints(G, offsets_);
  if (rows_status != Status::kOk) return rows_status;

  relaxation_.setZero();
  relaxed_ = false;
  const Status status = projector_.solve(target);
  if (status == Status::kOk) {
    solution_ = projector_.solution();
    multipliers_ = projector_.multipliers();
    active_count_ = projector_.tightCount();
    return Status::kOk;
  }
  if (status != Status::kInfeasible && status != Status::kIterationLimit) {
    return Status::kNonFiniteOutput;
  }
  const Status relaxed_status = solveRelaxed(G, target);
  if (relaxed_status != Status::kOk) return relaxed_status;
  return status;
}

Status CbfQp::solveRelaxed(ConstMatrixRef G, ConstVectorRef target) noexcept {
  // y = (x, sqrt(rho) s): the projection of (x_t, 0) onto {[G, -I/sqrt(rho)] y - g <= 0}.
  const int n = dof_, r = size();
  relaxed_rows_.leftCols(n) = G;
  if (relaxed_projector_.setConstraints(relaxed_rows_, offsets_) != Status::kOk) {
    return Status::kNonFiniteOutput;
  }
  relaxed_target_.head(n) = target;
  relaxed_target_.tail(r).setZero();
  const Status status = relaxed_projector_.solve(relaxed_target_);
  const Vector& y = relaxed_projector_.solution();
  if (status == Status::kNonFiniteOutput || !y.allFinite()) return Status::kNonFiniteOutput;
  relaxed_ = true;
  solution_ = y.head(n);
  relaxation_ = y.tail(r) * relaxation_scale_;  // s = (sqrt(rho) s) / sqrt(rho)
  multipliers_ = relaxed_projector_.multipliers();
  // s or lambda beyond the range of double (rows with |g| near DBL_MAX): overflowed.
  if (!relaxation_.allFinite() || !multipliers_.allFinite()) return Status::kNonFiniteOutput;
  active_count_ = relaxed_projector_.tightCount();
  // (5) is always feasible: anything but kOk is its iteration limit (last iterate, finite).
  return status == Status::kOk ? Status::kOk : Status::kIterationLimit;
}

}  // namespace safetwist::safety
