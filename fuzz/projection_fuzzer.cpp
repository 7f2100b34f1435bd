// Fuzz target: the safety layer's projection (fuzz/README.md).
//
// The bytes are decoded into a problem  min ||q - q_t||^2  s.t.  w_i^T q + c_i <= 0,
// i = 0..r-1, q in R^n, with n in 1..8 and r in 0..16, whose rows are drawn to be
// degenerate often: zero rows, exact and scaled duplicates, zero-width slabs (w, -w),
// dependent sums, axis rows, nearly parallel rows, and numbers from tiny (denormal) to huge
// (1e300, DBL_MAX) plus NaN and Inf. The same problem is then given to every entry point
// that takes such raw values:
//
//   PolyhedralProjector (constructor; and setConstraints(), which also takes zero rows),
//   CbfQp (the same rows as G x <= g, with its relaxed fallback),
//   LinearConstraintSet -> ReferenceShaper, ReferenceClamp, ReferenceGovernor (a few ticks).
//
// Properties (a violation aborts, see fuzz_check.hpp):
//   - no crash, no sanitizer finding, no exception other than the documented ConfigError
//     of a constructor;
//   - the constructors reject exactly the documented inputs (non-finite entries, zero or
//     overflowing row norms);
//   - every status is one the API documents for that call;
//   - status kOk => the result is finite and feasible to a tolerance scaled to the data,
//     and (projector) satisfies the KKT conditions: q_t - q* = sum_i lambda_i w_i with
//     lambda_i >= 0, lambda_i = 0 off the working set, lambda_i s_i(q*) = 0;
//   - a target inside the set is returned bit for bit (kOk);
//   - kInfeasible => the certificate proves emptiness: y_i > 0, sum y_i w_i = 0 to rounding,
//     sum y_i c_i > 0;
//   - kOk, kInfeasible, kIterationLimit => the output is finite (never NaN);
//   - the reference stages (shaper, clamp, governor) always output finite values, whatever
//     the status;
//   - solving the same target twice on one instance gives the same result bit for bit (no
//     state leaks from one solve into the next).

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <cstring>
#include <limits>
#include <optional>
#include <vector>

#include "safetwist/common/error.hpp"
#include "safetwist/common/status.hpp"
#include "safetwist/safety/cbf_qp.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/polyhedral_projector.hpp"
#include "safetwist/safety/reference_clamp.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/reference_governor.hpp"
#include "safetwist/safety/reference_shaper.hpp"

#include "fuzz_check.hpp"

namespace {

using safetwist::ConfigError;
using safetwist::Matrix;
using safetwist::Status;
using safetwist::Vector;
namespace safety = safetwist::safety;

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();
constexpr double kMax = std::numeric_limits<double>::max();
constexpr double kDenormal = std::numeric_limits<double>::denorm_min();

/// Feasibility and KKT tolerances, relative to the rounding scale of each quantity. The
/// solver's own tests are 1e-12 (violated), 1e-10 (tight) and 1e-9 (dependent); these are
/// looser so that a failure is a real error, not rounding.
constexpr double kFeasibilityTolerance = 1e-8;
constexpr double kKktTolerance = 1e-6;

/// Reads the fuzzer's bytes; past the end every byte is 0 (so value() is 0).
class Bytes {
 public:
  Bytes(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}
  std::uint8_t byte() { return position_ < size_ ? data_[position_++] : 0; }
  int index(int bound) { return bound > 0 ? byte() % bound : 0; }

  /// A number, drawn to hit the interesting ones often:
  ///   0..95    k/8 for k in -48..47 (0 at 0: many exact ties and duplicates)
  ///   96..111  small "nice" numbers
  ///   112..127 extremes: denormals, 1e+-300, DBL_MAX, NaN, +-Inf
  ///   128..223 m * 2^e, m a 16-bit fraction, e in -48..47
  ///   224..255 the next 8 bytes as a raw double (any bit pattern)
  double value() {
    static const double kNice[16] = {0.0,   1.0, -1.0, 2.0,  -2.0,  0.5, -0.5, 1e-3,
                                     -1e-3, 1e3, -1e3, 10.0, -10.0, 3.0, -3.0, 0.1};
    static const double kExtreme[16] = {1e-300, -1e-300, kDenormal, -kDenormal, 1e300,  -1e300,
                                        kMax,   -kMax,   1e150,     -1e150,     1e-150, kNaN,
                                        kInf,   -kInf,   1e16,      1e-16};
    const int selector = byte();
    if (selector < 96) return (selector < 48 ? selector : selector - 96) * 0.125;
    if (selector < 112) return kNice[selector - 96];
    if (selector < 128) return kExtreme[selector - 112];
    if (selector < 224) {
      const auto mantissa = static_cast<std::int16_t>(byte() << 8 | byte());
      return std::ldexp(mantissa / 32768.0, selector - 128 - 48);
    }
    std::uint64_t bits = 0;
    for (int k = 0; k < 8; ++k) bits = bits << 8 | byte();
    double raw = 0.0;
    std::memcpy(&raw, &bits, sizeof raw);
    return raw;
  }

 private:
  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t position_ = 0;
};

bool allFinite(const Vector& v) {
  for (Eigen::Index i = 0; i < v.size(); ++i) {
    if (!std::isfinite(v[i])) return false;
  }
  return true;
}

/// s_i(q) = w_i^T q + c_i, summed in the solver's order.
double constraintValue(const Matrix& w, const Vector& c, int i, const Vector& q) {
  double value = c[i];
  for (Eigen::Index j = 0; j < w.cols(); ++j) value += w(i, j) * q[j];
  return value;
}

/// ||w_i|| (as Eigen computes it for a contiguous copy of the row).
double rowNorm(const Matrix& w, int i) { return Vector(w.row(i).transpose()).norm(); }

/// What ||w_i||, computed as sqrt(sum of squares) in double in any summation order, is:
/// zero (every square underflows), finite and > 0, infinite (or NaN: a non-finite entry),
/// or ambiguous (the sum of squares is so close to DBL_MAX that its rounding decides).
enum class NormClass { kZero, kFinite, kInfinite, kAmbiguous };
NormClass normClass(const Matrix& w, int i) {
  long double sum = 0.0L;
  bool all_squares_zero = true;
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    const double x = w(i, j);
    if (!std::isfinite(x)) return NormClass::kInfinite;
    const double square = x * x;
    if (!std::isfinite(square)) return NormClass::kInfinite;
    all_squares_zero &= square == 0.0;
    sum += static_cast<long double>(square);
  }
  if (all_squares_zero) return NormClass::kZero;
  const long double limit = static_cast<long double>(kMax);
  if (sum > 2.0L * limit) return NormClass::kInfinite;
  if (sum > 0.5L * limit) return NormClass::kAmbiguous;
  return NormClass::kFinite;
}

/// The rounding scale of s_i(q) where q is the projection of `target`: the solver computes
/// q = target - sum_j lambda_j w_j step by step, and every iterate lies within ||q - target||
/// of the target, so s_i is evaluated on points of norm <= ||q|| + 2 ||target||, and its
/// rounding error is relative to |c_i| + ||w_i|| (||q|| + 2 ||target||). (For a huge target
/// the cancellation leaves an error of the target's magnitude times the machine epsilon; for
/// a row with entries of very different magnitude, e.g. (2, -1e150), an error of 1e-16 in q
/// changes s_i by 1e134, which is still a distance of 1e-16 to the boundary.) The floor
/// 1e-300 stands for the points near 0 that a double cannot represent (the projection of 0
/// onto w^T q + 1e-300 <= 0 with ||w|| = 1e150 is at a distance of 1e-450).
double roundingScale(const Matrix& w, const Vector& c, int i, const Vector& q,
                     const Vector& target) {
  return std::abs(c[i]) + rowNorm(w, i) * (q.norm() + 2.0 * target.norm() + 1e-300);
}

/// A row whose squared norm is subnormal (0 < ||w_i|| < 1.5e-154): the solver's w^T z and
/// ||w||^2 then carry a few to twenty bits only, so its results for that row are accurate to
/// ~1e-6 at best (and not at all below ~1e-162, where the row counts as zero). A precision
/// limit of double, not checked (fuzz/README.md).
bool tinyRow(const Matrix& w, int i) {
  long double sum = 0.0L;
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    sum += static_cast<long double>(w(i, j)) * static_cast<long double>(w(i, j));
  }
  return sum > 0.0L && sum < static_cast<long double>(std::numeric_limits<double>::min());
}

/// Well scaled: every nonzero entry of w, c and the target has a magnitude in [1e-6, 1e6]
/// (row norms and offsets then span at most ~12 orders of magnitude) and any two rows are
/// parallel (duplicates, slabs) or at an angle of at least 1e-6. The strict checks (multiplier
/// signs, KKT, tangent projector, exactness of the certificate) apply there; outside, the solver
/// works at the limit of double precision (nearly parallel rows with entries 1e22 apart, targets of
/// 1e300) and only feasibility, finiteness and the statuses are checked (fuzz/README.md).
/// sin of the angle between rows i and k (long double: accurate far below 1e-13).
long double rowSine(const Matrix& w, int i, int k) {
  long double aa = 0.0L, bb = 0.0L, ab = 0.0L;
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    const long double a = w(i, j), b = w(k, j);
    aa += a * a, bb += b * b, ab += a * b;
  }
  if (aa == 0.0L || bb == 0.0L) return 1.0L;
  long double residual = 0.0L;  // ||a - (a.b / b.b) b||^2
  for (Eigen::Index j = 0; j < w.cols(); ++j) {
    const long double d = static_cast<long double>(w(i, j)) - ab / bb * w(k, j);
    residual += d * d;
  }
  return std::sqrt(residual / aa);
}

bool wellScaled(const Matrix& w, const Vector& c, const Vector& target) {
  // Nearly parallel rows (0 < angle < 1e-6, not duplicates): the documented limit of the
  // solver (polyhedral_projector.hpp: within 1e-9 the results are accurate to ~1e-8 only).
  for (int i = 0; i < static_cast<int>(w.rows()); ++i) {
    for (int k = 0; k < i; ++k) {
      const long double sine = rowSine(w, i, k);
      if (sine > 1e-13L && sine < 1e-6L) return false;
    }
  }
  auto ok = [](double x) { return x == 0.0 || (std::abs(x) >= 1e-6 && std::abs(x) <= 1e6); };
  for (Eigen::Index i = 0; i < w.size(); ++i) {
    if (!ok(w.data()[i])) return false;
  }
  for (Eigen::Index i = 0; i < c.size(); ++i) {
    if (!ok(c[i])) return false;
  }
  for (Eigen::Index i = 0; i < target.size(); ++i) {
    if (!ok(target[i])) return false;
  }
  return true;
}

/// Is q feasible for w q + c <= 0 to kFeasibilityTolerance times roundingScale()? If the
/// data overflows the check is skipped (true).
bool feasible(const Matrix& w, const Vector& c, const Vector& q, const Vector& target,
              int* worst = nullptr) {
  for (int i = 0; i < static_cast<int>(w.rows()); ++i) {
    if (tinyRow(w, i)) return true;  // not checked, see tinyRow()
  }
  for (int i = 0; i < static_cast<int>(w.rows()); ++i) {
    // Documented (PolyhedralProjector::setConstraints): a row whose norm evaluates to 0,
    // underflow included (every |w_ij| < ~1e-154), is a zero row: skipped when c_i <= 0.
    if (rowNorm(w, i) == 0.0 && c[i] <= 0.0) continue;
    const double value = constraintValue(w, c, i, q);
    const double scale = roundingScale(w, c, i, q, target);
    if (!std::isfinite(value) || !std::isfinite(scale)) continue;
    if (value > kFeasibilityTolerance * scale) {
      if (worst) *worst = i;
      return false;
    }
  }
  return true;
}

/// Every entry of target satisfies s_i(target) <= 0 exactly (in the solver's arithmetic).
bool strictlyInside(const Matrix& w, const Vector& c, const Vector& q) {
  for (int i = 0; i < static_cast<int>(w.rows()); ++i) {
    const double value = constraintValue(w, c, i, q);
    if (!(value <= 0.0)) return false;
  }
  return true;
}

const char* name(Status s) { return safetwist::toString(s).data(); }

/// The properties of one PolyhedralProjector::solve(target) that returned `status`.
void checkProjection(const safety::PolyhedralProjector& projector, const Matrix& w, const Vector& c,
                     const Vector& target, Status status) {
  const int n = static_cast<int>(w.cols());
  const int r = static_cast<int>(w.rows());
  const Vector& q = projector.solution();
  if (std::getenv("SAFETWIST_FUZZ_VERBOSE")) {
    std::fprintf(stderr, "  solve: status %s, %d iterations, working set {", name(status),
                 projector.iterations());
    for (int i : projector.workingSet()) std::fprintf(stderr, " %d", i);
    std::fprintf(stderr, " }, q = [");
    for (int j = 0; j < q.size(); ++j) std::fprintf(stderr, "%s%.17g", j ? ", " : "", q[j]);
    std::fprintf(stderr, "]\n");
  }
  SAFETWIST_FUZZ_CHECK(q.size() == n, "solution has %d entries, expected %d",
                       static_cast<int>(q.size()), n);
  SAFETWIST_FUZZ_CHECK(status != Status::kSizeMismatch && status != Status::kSingularMatrix,
                       "undocumented status %s", name(status));
  SAFETWIST_FUZZ_CHECK(projector.iterations() <= projector.maxIterations(),
                       "%d iterations > max %d", projector.iterations(), projector.maxIterations());
  if (status == Status::kNonFiniteInput) {
    SAFETWIST_FUZZ_CHECK(!allFinite(target), "kNonFiniteInput for a finite target");
    return;
  }
  SAFETWIST_FUZZ_CHECK(allFinite(target), "status %s for a non-finite target", name(status));
  if (status == Status::kNonFiniteOutput) return;  // documented: solution may be non-finite
  SAFETWIST_FUZZ_CHECK(allFinite(q), "status %s with a non-finite solution", name(status));

  bool has_positive_zero_row = false;
  for (int i = 0; i < r; ++i) has_positive_zero_row |= rowNorm(w, i) == 0.0 && c[i] > 0.0;
  if (strictlyInside(w, c, target) && !has_positive_zero_row) {
    SAFETWIST_FUZZ_CHECK(status == Status::kOk, "target inside the set, status %s", name(status));
    for (int j = 0; j < n; ++j) {
      SAFETWIST_FUZZ_CHECK(q[j] == target[j],
                           "target inside the set but moved: q[%d] = %.17g, "
                           "target %.17g",
                           j, q[j], target[j]);
    }
  }

  // Multipliers: r entries, finite, >= 0, zero off the working set.
  const Vector& lambda = projector.multipliers();
  SAFETWIST_FUZZ_CHECK(lambda.size() == r, "%d multipliers for %d rows",
                       static_cast<int>(lambda.size()), r);
  std::vector<char> working(static_cast<std::size_t>(r), 0);
  for (int i : projector.workingSet()) {
    SAFETWIST_FUZZ_CHECK(i >= 0 && i < r, "working-set index %d out of range", i);
    working[static_cast<std::size_t>(i)] = 1;
  }
  SAFETWIST_FUZZ_CHECK(projector.workingSetSize() <= n, "working set %d > n = %d",
                       projector.workingSetSize(), n);
  const bool strict = wellScaled(w, c, target);
  for (int i = 0; i < r; ++i) {
    SAFETWIST_FUZZ_CHECK(std::isfinite(lambda[i]) && (lambda[i] >= 0.0 || !strict),
                         "lambda[%d] = %g", i, lambda[i]);
    SAFETWIST_FUZZ_CHECK(working[static_cast<std::size_t>(i)] || lambda[i] == 0.0,
                         "lambda[%d] = %g off the working set", i, lambda[i]);
  }

  if (status == Status::kInfeasible) {
    // The certificate: y > 0, sum y_i w_i = 0 (to rounding), sum y_i c_i > 0.
    const auto indices = projector.conflictingConstraints();
    const auto weights = projector.conflictWeights();
    SAFETWIST_FUZZ_CHECK(!indices.empty(), "kInfeasible without a certificate");
    Vector combination = Vector::Zero(n);
    double constant = 0.0;
    double scale = 0.0;
    for (std::size_t k = 0; k < indices.size(); ++k) {
      const int i = indices[k];
      SAFETWIST_FUZZ_CHECK(i >= 0 && i < r, "certificate index %d out of range", i);
      SAFETWIST_FUZZ_CHECK(k == 0 || indices[k - 1] < i, "certificate indices not ascending");
      SAFETWIST_FUZZ_CHECK(std::isfinite(weights[k]) && weights[k] > 0.0, "certificate weight %g",
                           weights[k]);
      combination += weights[k] * w.row(i).transpose();
      constant += weights[k] * c[i];
      scale += weights[k] * rowNorm(w, i);
    }
    if (strict && allFinite(combination) && std::isfinite(scale) && std::isfinite(constant)) {
      SAFETWIST_FUZZ_CHECK(combination.norm() <= kKktTolerance * scale,
                           "certificate: ||sum y_i w_i|| = %g, scale %g", combination.norm(),
                           scale);
      SAFETWIST_FUZZ_CHECK(constant > 0.0, "certificate: sum y_i c_i = %g <= 0", constant);
    }
    return;
  }
  if (status != Status::kOk) return;  // kIterationLimit: finite (checked above)

  if (!strict) return;
  int worst = -1;
  SAFETWIST_FUZZ_CHECK(feasible(w, c, q, target, &worst),
                       "kOk but row %d violated: s = %g, scale %g", worst,
                       constraintValue(w, c, worst, q), roundingScale(w, c, worst, q, target));

  // KKT: q_t - q = sum_i lambda_i w_i, lambda_i s_i(q) = 0.
  Vector residual = target - q;
  double scale = target.norm() + q.norm();
  for (int i = 0; i < r; ++i) {
    if (lambda[i] == 0.0) continue;
    residual -= lambda[i] * w.row(i).transpose();
    scale += lambda[i] * rowNorm(w, i);
    const double s = constraintValue(w, c, i, q);
    const double s_scale = roundingScale(w, c, i, q, target);
    if (std::isfinite(s) && std::isfinite(s_scale)) {
      SAFETWIST_FUZZ_CHECK(std::abs(s) <= kKktTolerance * s_scale,
                           "lambda[%d] = %g > 0 but s = %g (scale %g)", i, lambda[i], s, s_scale);
    }
  }
  if (allFinite(residual) && std::isfinite(scale)) {
    SAFETWIST_FUZZ_CHECK(residual.norm() <= kKktTolerance * scale,
                         "KKT: ||q_t - q - sum lambda_i w_i|| = %g, scale %g", residual.norm(),
                         scale);
  }

  // The tangent projector: finite, and P v is orthogonal to every tight normal.
  Vector v = Vector::LinSpaced(n, 1.0, 2.0);
  Vector pv(n);
  projector.projectOntoActiveTangent(v, pv);
  SAFETWIST_FUZZ_CHECK(allFinite(pv), "projectOntoActiveTangent: non-finite output");
  for (int i : projector.tightIndices()) {
    SAFETWIST_FUZZ_CHECK(i >= 0 && i < r, "tight index %d out of range", i);
    const Vector wi = w.row(i).transpose();
    const double norm = wi.norm();
    if (!std::isfinite(norm) || norm == 0.0) continue;
    SAFETWIST_FUZZ_CHECK(std::abs(wi.dot(pv)) <= kKktTolerance * norm * v.norm(),
                         "tight row %d: w^T P v = %g", i, wi.dot(pv));
  }
}

/// Solves `target` on `projector`, checks it, then checks that another solve in between
/// does not change the result of solving `target` again.
void solveAndCheck(safety::PolyhedralProjector& projector, const Matrix& w, const Vector& c,
                   const Vector& target, const Vector& other) {
  const Status first = projector.solve(target);
  checkProjection(projector, w, c, target, first);
  const Vector first_solution = projector.solution();
  const Status between = projector.solve(other);
  checkProjection(projector, w, c, other, between);
  const Status again = projector.solve(target);
  SAFETWIST_FUZZ_CHECK(again == first, "same target, status %s then %s", name(first), name(again));
  for (Eigen::Index j = 0; j < target.size(); ++j) {
    const bool same = first_solution[j] == projector.solution()[j] ||
                      (std::isnan(first_solution[j]) && std::isnan(projector.solution()[j]));
    SAFETWIST_FUZZ_CHECK(same, "same target, q[%d] = %.17g then %.17g", static_cast<int>(j),
                         first_solution[j], projector.solution()[j]);
  }
}

/// CbfQp on G x <= g, G = w, g = -c.
void checkCbfQp(const Matrix& w, const Vector& c, const Vector& target, double rho) {
  const int n = static_cast<int>(w.cols());
  const int r = static_cast<int>(w.rows());
  std::optional<safety::CbfQp> qp;
  try {
    qp.emplace(n, r, rho);
  } catch (const ConfigError&) {
    // A denormal rho is rejected too (with r > 0): the relaxed rows -I / sqrt(rho) then have
    // a norm^2 = 1 / rho that overflows (the projector's constructor throws).
    SAFETWIST_FUZZ_CHECK(!(std::isfinite(rho) && rho > 0.0) || (r > 0 && rho < 1e-300),
                         "CbfQp rejected rho = %g", rho);
    return;
  }
  SAFETWIST_FUZZ_CHECK(std::isfinite(rho) && rho > 0.0, "CbfQp accepted rho = %g", rho);
  const Vector g = -c;
  const Status status = qp->solve(w, g, target);
  bool finite_input = allFinite(target) && allFinite(g);
  for (int i = 0; i < r; ++i) {
    const NormClass norm = normClass(w, i);
    if (norm == NormClass::kAmbiguous) return;  // accepted or not depending on rounding
    finite_input &= norm != NormClass::kInfinite;
  }
  if (!finite_input) {
    SAFETWIST_FUZZ_CHECK(status == Status::kNonFiniteInput, "CbfQp: non-finite input, status %s",
                         name(status));
    return;
  }
  SAFETWIST_FUZZ_CHECK(status == Status::kOk || status == Status::kInfeasible ||
                           status == Status::kIterationLimit || status == Status::kNonFiniteOutput,
                       "CbfQp: undocumented status %s", name(status));
  if (status == Status::kNonFiniteOutput) return;
  SAFETWIST_FUZZ_CHECK(allFinite(qp->solution()), "CbfQp: status %s, non-finite solution",
                       name(status));
  SAFETWIST_FUZZ_CHECK(allFinite(qp->multipliers()) && allFinite(qp->relaxation()),
                       "CbfQp: status %s, non-finite multipliers or relaxation", name(status));
  if (status == Status::kOk) {
    int worst = -1;
    SAFETWIST_FUZZ_CHECK(
        !wellScaled(w, c, target) || feasible(w, c, qp->solution(), target, &worst),
        "CbfQp: kOk but row %d violated", worst);
    SAFETWIST_FUZZ_CHECK(!qp->relaxed(), "CbfQp: kOk from the relaxed problem");
  } else {
    SAFETWIST_FUZZ_CHECK(qp->relaxed(), "CbfQp: %s without the relaxed problem", name(status));
  }
}

bool isStageStatus(Status s) { return s != Status::kSingularMatrix; }

/// A reference stage over a few ticks: outputs always finite; kOk => q_r in S (for the
/// projection stages, `check_feasible`).
void runStage(safety::ReferenceStage& stage, const Matrix& w, const Vector& c_tightened,
              const std::vector<Vector>& qd, const Vector& qd_dot, const Vector& qd_ddot,
              bool check_feasible) {
  const int n = stage.dof();
  Vector qr(n), qr_dot(n), qr_ddot(n);
  for (const Vector& q : qd) {
    const Status status = stage.shape(q, qd_dot, qd_ddot, qr, qr_dot, qr_ddot);
    SAFETWIST_FUZZ_CHECK(isStageStatus(status), "%s: undocumented status %s", stage.typeName(),
                         name(status));
    SAFETWIST_FUZZ_CHECK(allFinite(qr) && allFinite(qr_dot) && allFinite(qr_ddot),
                         "%s: status %s, non-finite output", stage.typeName(), name(status));
    if (check_feasible && status == Status::kOk) {
      int worst = -1;
      SAFETWIST_FUZZ_CHECK(
          !wellScaled(w, c_tightened, q) || feasible(w, c_tightened, qr, q, &worst),
          "%s: kOk but row %d violated", stage.typeName(), worst);
    }
    if (status == Status::kNonFiniteInput) {
      SAFETWIST_FUZZ_CHECK(!allFinite(q) || !allFinite(qd_dot) || !allFinite(qd_ddot),
                           "%s: kNonFiniteInput for finite inputs", stage.typeName());
    }
  }
}

void checkStages(Bytes& in, int n, const Matrix& w, const Vector& c, const Vector& target,
                 std::uint8_t flags) {
  const int r = static_cast<int>(w.rows());
  std::vector<safety::LinearConstraint> constraints;
  for (int i = 0; i < r; ++i) {
    const double tolerance = (flags & 4) ? std::abs(in.value()) : 0.0;
    // c_i = b_i + delta_i as in LinearConstraintSet.
    constraints.push_back({w.row(i).transpose(), c[i] - tolerance, tolerance});
  }
  std::optional<safety::LinearConstraintSet> set;
  try {
    set.emplace(n, constraints);
  } catch (const ConfigError&) {
    return;  // documented: bad rows, an empty tightened set, or an undecided check
  }
  const Vector c_tightened = set->tightenedOffsets();
  for (int i = 0; i < r; ++i) {
    SAFETWIST_FUZZ_CHECK(
        allFinite(set->normals().row(i).transpose()) && std::isfinite(c_tightened[i]),
        "LinearConstraintSet accepted a non-finite row %d", i);
  }
  // Desired trajectory over a few ticks: the target, then steps away from it.
  Vector step(n), qd_dot(n), qd_ddot(n);
  for (int j = 0; j < n; ++j) step[j] = in.value();
  for (int j = 0; j < n; ++j) qd_dot[j] = (flags & 8) ? in.value() : 0.0;
  for (int j = 0; j < n; ++j) qd_ddot[j] = (flags & 8) ? in.value() : 0.0;
  std::vector<Vector> qd = {target, target + step, target + 2.0 * step, target};

  try {
    safety::ReferenceShaper shaper(*set);
    SAFETWIST_FUZZ_CHECK(allFinite(shaper.heldReference()) &&
                             (!wellScaled(w, c_tightened, Vector::Zero(n)) ||
                              feasible(w, c_tightened, shaper.heldReference(), Vector::Zero(n))),
                         "ReferenceShaper: held reference not finite or not in S");
    runStage(shaper, w, c_tightened, qd, qd_dot, qd_ddot, true);
    safety::ReferenceClamp clamp(*set);
    runStage(clamp, w, c_tightened, qd, qd_dot, qd_ddot, true);
  } catch (const ConfigError&) {
    // documented: the initial held reference cannot be computed
  }

  if (!(flags & 16)) return;
  // The governor: a few ticks (each one QP), optional velocity / acceleration limits.
  try {
    safety::ReferenceConstraintSet general(*set);
    if (flags & 32) {
      Vector v_max(n);
      for (int j = 0; j < n; ++j) v_max[j] = std::abs(in.value());
      general.setVelocityLimits(v_max);
    }
    if (flags & 64) {
      Vector a_max(n);
      for (int j = 0; j < n; ++j) a_max[j] = std::abs(in.value());
      general.setAccelerationLimits(a_max);
    }
    const auto settings = safety::ReferenceGovernorSettings::defaults((flags & 128) ? 1e-2 : 1e-3);
    safety::ReferenceGovernor governor(general, settings);
    runStage(governor, w, c_tightened, qd, qd_dot, qd_ddot, false);
  } catch (const ConfigError&) {
    // documented: limits <= 0 or NaN, or settings the governor rejects
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) { return 0; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  Bytes in(data, size);
  const int n = 1 + in.index(8);
  const int r = in.index(17);
  const std::uint8_t flags = in.byte();

  // Rows, often degenerate.
  Matrix w = Matrix::Zero(r, n);
  Vector c = Vector::Zero(r);
  for (int i = 0; i < r; ++i) {
    const int kind = in.index(10);
    const int j = in.index(i);
    const int k = in.index(i);
    if (i == 0 && kind >= 1 && kind <= 6 && kind != 5) {
      for (int col = 0; col < n; ++col) w(i, col) = in.value();
      c[i] = in.value();
      continue;
    }
    switch (kind) {
      case 0:  // zero row (setConstraints accepts it; the constructors reject it)
        c[i] = in.value();
        break;
      case 1:  // exact duplicate, same or new offset
        w.row(i) = w.row(j);
        c[i] = (in.byte() & 1) ? c[j] : in.value();
        break;
      case 2: {  // scaled duplicate
        const double scale = in.value();
        w.row(i) = scale * w.row(j);
        c[i] = (in.byte() & 1) ? scale * c[j] : in.value();
        break;
      }
      case 3:  // the opposite side: a slab, of zero width when c_i = -c_j
        w.row(i) = -w.row(j);
        c[i] = (in.byte() & 1) ? -c[j] : in.value();
        break;
      case 4:  // a dependent sum of two rows
        w.row(i) = w.row(j) + w.row(k);
        c[i] = (in.byte() & 1) ? c[j] + c[k] : in.value();
        break;
      case 5:  // axis-aligned
        w(i, in.index(n)) = in.value();
        c[i] = in.value();
        break;
      case 6: {  // nearly parallel to row j
        w.row(i) = w.row(j);
        w(i, in.index(n)) += std::ldexp(w.row(j).cwiseAbs().maxCoeff(), -20 - in.index(40)) *
                             ((in.byte() & 1) ? 1.0 : -1.0);
        c[i] = (in.byte() & 1) ? c[j] : in.value();
        break;
      }
      default:
        for (int col = 0; col < n; ++col) w(i, col) = in.value();
        c[i] = in.value();
        break;
    }
  }
  Vector target(n), other(n);
  for (int col = 0; col < n; ++col) target[col] = in.value();
  for (int col = 0; col < n; ++col) other[col] = in.value();
  if (std::getenv("SAFETWIST_FUZZ_VERBOSE")) {  // prints the decoded problem (README)
    std::fprintf(stderr, "n = %d, r = %d, flags = 0x%02x\n", n, r, flags);
    for (int i = 0; i < r; ++i) {
      std::fprintf(stderr, "  w[%d] = [", i);
      for (int col = 0; col < n; ++col) std::fprintf(stderr, "%s%.17g", col ? ", " : "", w(i, col));
      std::fprintf(stderr, "], c = %.17g\n", c[i]);
    }
    for (const Vector* v : {&target, &other}) {
      std::fprintf(stderr, "  %s = [", v == &target ? "target" : "other");
      for (int col = 0; col < n; ++col) std::fprintf(stderr, "%s%.17g", col ? ", " : "", (*v)[col]);
      std::fprintf(stderr, "]\n");
    }
  }

  // 1. PolyhedralProjector(normals, offsets): rejects exactly non-finite entries and rows
  //    whose norm is 0 or overflows.
  bool rows_valid = true, rows_invalid = false;  // both false: a norm is ambiguous
  for (int i = 0; i < r; ++i) {
    const NormClass norm = normClass(w, i);
    rows_valid &= norm == NormClass::kFinite && std::isfinite(c[i]);
    rows_invalid |=
        norm == NormClass::kZero || norm == NormClass::kInfinite || !std::isfinite(c[i]);
  }
  try {
    safety::PolyhedralProjector projector(w, c);
    SAFETWIST_FUZZ_CHECK(!rows_invalid, "PolyhedralProjector accepted an invalid row");
    SAFETWIST_FUZZ_CHECK(projector.dof() == n && projector.size() == r, "projector sizes");
    solveAndCheck(projector, w, c, target, other);
  } catch (const ConfigError&) {
    SAFETWIST_FUZZ_CHECK(!rows_valid, "PolyhedralProjector rejected valid rows");
  }

  // 2. setConstraints(normals, offsets) on a projector of the same sizes: zero rows are
  //    accepted, non-finite entries or norms give kNonFiniteInput and change nothing.
  if (r > 0) {
    Matrix identity_rows = Matrix::Zero(r, n);
    for (int i = 0; i < r; ++i) identity_rows(i, i % n) = 1.0;
    const Vector minus_ones = Vector::Constant(r, -1.0);
    safety::PolyhedralProjector projector(identity_rows, minus_ones);
    bool finite_rows = true, ambiguous = false;
    for (int i = 0; i < r; ++i) {
      const NormClass norm = normClass(w, i);
      finite_rows &= std::isfinite(c[i]) && norm != NormClass::kInfinite;
      ambiguous |= norm == NormClass::kAmbiguous;
    }
    const Status status = projector.setConstraints(w, c);
    if (ambiguous) {
      // The rows are used or rejected depending on rounding: only the status is checked.
      SAFETWIST_FUZZ_CHECK(status == Status::kOk || status == Status::kNonFiniteInput,
                           "setConstraints: status %s", name(status));
    } else if (finite_rows) {
      SAFETWIST_FUZZ_CHECK(status == Status::kOk, "setConstraints: finite rows, status %s",
                           name(status));
      solveAndCheck(projector, w, c, target, other);
      for (int i = 0; i < r; ++i) {
        if (rowNorm(w, i) == 0.0 && c[i] > 0.0) {
          const Status s = projector.solve(target);
          SAFETWIST_FUZZ_CHECK(s == Status::kInfeasible || s == Status::kNonFiniteInput,
                               "zero row %d with c = %g > 0: status %s", i, c[i], name(s));
          break;
        }
      }
    } else {
      SAFETWIST_FUZZ_CHECK(status == Status::kNonFiniteInput,
                           "setConstraints: non-finite rows, status %s", name(status));
      solveAndCheck(projector, identity_rows, minus_ones, target, other);  // unchanged rows
    }
  }

  // 3. CbfQp on the same rows.
  double rho = (flags & 1) ? in.value() : 1e8;
  checkCbfQp(w, c, target, rho);

  // 4. LinearConstraintSet and the reference stages built on it.
  if (flags & 2) checkStages(in, n, w, c, target, flags);
  return 0;
}
