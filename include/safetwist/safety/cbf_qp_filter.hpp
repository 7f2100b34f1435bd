#pragma once
/// \file
/// A control-barrier-function safety filter on the torque (issue 3, `safety.method:
/// cbf_qp`; Ames et al., "Control barrier functions: theory and applications", ECC 2019;
/// the exponential CBF of Nguyen and Sreenath, ACC 2016).
///
/// Barriers. For each constraint i = 0..r-1 of a LinearConstraintSet,
///
///     h_i(q) = -(w_i^T q + b_i + delta_i)  >= 0,                                  (1)
///
/// the tightened value s_i(q) of linear_constraint_set.hpp with its sign flipped: the filter
/// keeps q in the tightened set S, so the scenario's tolerance delta_i is the margin left to
/// the hard constraint phi_i <= 0 for model error and sampling. h_i has relative degree two:
/// h_i' = -w_i^T q', h_i'' = -w_i^T q''.
///
/// Condition. The exponential / high-order CBF condition
///
///     h_i'' + k1 h_i' + k0 h_i >= 0                                               (2)
///
/// with k1 = p1 + p2, k0 = p1 p2 (s^2 + k1 s + k0 = (s + p1)(s + p2), p1, p2 > 0 real, which
/// requires k1^2 >= 4 k0) keeps h_i >= 0 for all t when h_i(0) >= 0 and h_i'(0) + p1 h_i(0)
/// >= 0 (the initial state is the caller's responsibility): the impulse response of
/// 1 / ((s + p1)(s + p2)) is nonnegative. Through the controller's model, q'' = M(q)^-1
/// (tau - bias(q, q')), (2) is linear in tau:
///
///     G_i tau <= g_i,   G_i = (M^-1 w_i)^T,                                       (3)
///     g_i = (M^-1 w_i)^T bias - k1 w_i^T q' - k0 (w_i^T q + b_i + delta_i).
///
/// QP. Each tick, with G (r x n) and g (r) from (3) at the measured (q, q'),
///
///     tau = argmin ||tau - tau_nom||^2   subject to   G tau <= g,                 (4)
///
/// the Euclidean projection of tau_nom onto a polyhedron, solved exactly by CbfQp
/// (cbf_qp.hpp: PolyhedralProjector, Goldfarb-Idnani dual active set with H = I, rows
/// replaced in place each tick). If tau_nom satisfies (3), tau == tau_nom bit for bit.
/// The multipliers lambda_i >= 0 satisfy tau_nom - tau = G^T lambda.
///
/// General constraints (issue 5, the paper's Problem 2). Built on a ReferenceConstraintSet
/// the filter also keeps, for the measured state:
///   - nonlinear position barriers h(q) >= 0 (PositionBarrier): h'' = g^T q'' + c with
///     g = grad h, c = q'^T Hess h q', so (2) reads -g^T q'' <= c + k1 g^T q' + k0 h, the
///     same row form as a linear constraint (w = -g);
///   - time-varying barriers h(q, t) >= 0 (BarrierGroup: task-space and self-collision
///     distances, obstacles that move): h' = g^T q' + h_t, and c holds every term of h''
///     but g^T q'', so the row is -g^T q'' <= c + k1 (g^T q' + h_t) + k0 h;
///   - joint velocity limits |q_i'| <= v_max,i, relative degree one:
///     h = v_max,i -+ q_i' with h' + k1 h >= 0, i.e. +-q_i'' <= k1 (v_max,i -+ q_i');
///   - joint acceleration limits |q_i''| <= a_max,i (relative degree zero).
/// Every row is first written in the acceleration, d^T q'' <= beta, and then, for the torque
/// metric, through the model: (M^-1 d)^T tau <= beta + (M^-1 d)^T bias. With linear
/// constraints only this is (3) exactly (bit for bit).
///
/// Metric (`safety.metric`). (4) measures the change in torque, as the issue and most
/// CBF-QP papers write it. Its correction tau_nom - tau = G^T lambda = M^-1 W^T lambda changes
/// the acceleration by M^-2 W^T lambda, which is not along the constraint normals: with a
/// stiff nominal controller pushing outward, the filter also pushes q along the boundary,
/// away from where the tracking error would put it. The `acceleration` metric instead
/// solves, in the acceleration a = M^-1 (tau - bias),
///
///     a = argmin ||a - a_nom||^2   subject to   W a <= g_a,   g_a,i = -k1 w_i^T q' + k0 h_i,  (4a)
///
/// a projection with the constant rows W (only the bounds change per tick), and returns
/// tau = tau_nom + M (a - a_nom) = tau_nom - L L^T W^T lambda (M = L L^T). The acceleration
/// then changes only along the constraint normals, as reference shaping changes q_r''
/// (eq. 32), and the tangential tracking is untouched. (4) and (4a) enforce the same
/// conditions (2); they differ only in which admissible torque they pick. conditionMatrix()
/// and conditionBound() hold W and g_a, and multipliers() satisfy a_nom - a = W^T lambda.
///
/// Infeasible QP. For one positive-definite M and a nonempty S the rows (3) cannot conflict
/// (a Farkas weight y >= 0 with y^T G = 0 has y^T W = 0, so y^T g = -k0 y^T (b + delta) >= 0),
/// except by rounding (zero-width slabs); they can once further rows such as torque limits
/// are added. The filter never returns NaN nor an unchecked torque: CbfQp then solves
///
///     min ||tau - tau_nom||^2 + rho ||s||^2   subject to   G tau - s <= g,         (5)
///
/// (always feasible; s_i >= 0 is the violation of condition i), and the filter returns
/// kInfeasible with that tau, counts the event (infeasibleCount()) and exposes s
/// (relaxation()). If (4) stops at its iteration limit the relaxed tau is returned with
/// kIterationLimit.
///
/// Singular model (M(q) not finite or not positive definite: the LLT fails). The filter
/// solves (3)-(5) with the current bias, q and q' but with the last positive-definite factor
/// of M (from the previous tick, or M(0) from construction) and returns kSingularMatrix
/// (also when the QP then needed (5), which is still counted as infeasible). Why: tau_nom
/// would be unchecked, and the last filtered torque was checked for a state that no longer
/// holds; M changes little in one tick, so the old factor gives rows close to the true ones
/// while the barrier terms h, h' and the bias are exact. Counted by singularCount().
///
/// Non-finite input (q, q' or tau_nom): tau = tau_nom if that is finite, else 0; status
/// kNonFiniteInput (nothing can be checked without the state). A non-finite bias, row or
/// solver value: the same output, kNonFiniteOutput. Wrong sizes: kSizeMismatch, tau (if it
/// has n entries) as for kNonFiniteInput. barrierValues(), multipliers() and activeCount()
/// describe the last call that reached the QP. The kNonFiniteInput / kNonFiniteOutput calls
/// are counted (nonFiniteEvents()). Recovery: the only state a call carries to the next is
/// the fallback factor of M, which a failed call does not change, so the first valid call
/// after one gives exactly what a fresh filter (with the same last factor) gives.
///
/// Units: G tau and g are accelerations along w_i (w_i^T q''); k1 [1/s], k0 [1/s^2].
///
/// Real-time status: the constructor and clone() allocate (mass matrix, LLT, G, g, the QP);
/// filter() and every accessor are noexcept and allocation-free (the model's massMatrix()
/// and bias() are). One instance must not be used from two threads at once.

#include <memory>

#include <Eigen/Cholesky>

#include "safetwist/common/parameters.hpp"
#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/model/dynamics_model.hpp"
#include "safetwist/safety/cbf_qp.hpp"
#include "safetwist/safety/linear_constraint_set.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/safety_stage.hpp"
#include "safetwist/safety/stage_entry.hpp"

namespace safetwist::safety {

/// Which change the QP minimises (see the file comment).
enum class CbfQpMetric {
  kTorque,        ///< (4): ||tau - tau_nom||^2 (default)
  kAcceleration,  ///< (4a): ||a - a_nom||^2, a = M^-1 (tau - bias)
};

/// The filter's settings (`safety.*` of `method: cbf_qp`), each declared once, with its bound
/// and default, in schema(); a default-constructed struct leaves k0, k1 and
/// relaxation_weight zero (invalid): start from defaults().
struct CbfQpSettings {
  /// k0 > 0 [1/s^2], default lambda^2 = 100 with lambda = 10/s: (2) with the double root
  /// s = -lambda, so a barrier approaches 0 no faster than (1 + lambda t) e^{-lambda t}. 10/s
  /// is 100 ticks at 1 kHz (slow against the sampling) and fast against the paper's
  /// trajectory (omega = pi/8).
  double k0 = 0.0;
  /// k1 > 0 [1/s] with k1^2 >= 4 k0, default 2 lambda = 20.
  double k1 = 0.0;
  /// rho > 0 of the relaxed QP (5), default 1e6: violating a condition by 1 (w^T q'' units)
  /// costs as much as changing the torque by 1000 (N m).
  double relaxation_weight = 0.0;
  CbfQpMetric metric = CbfQpMetric::kTorque;
  /// |q_i'| <= velocity_limit_i [rad/s], |q_i''| <= acceleration_limit_i [rad/s^2] (see
  /// "General constraints"): empty (no limit), 1 entry (all joints) or n entries, > 0. Kept
  /// together with the constraint set's own limits (the tighter of the two per joint).
  Vector velocity_limit;
  Vector acceleration_limit;

  /// The `safety.*` keys of cbf_qp, with the defaults above (metric torque, no limits).
  static const StructSchema<CbfQpSettings>& schema();
  /// schema()'s defaults.
  static CbfQpSettings defaults();
  /// k1 = 2 lambda, k0 = lambda^2 (critically damped (2)), the other settings' defaults.
  static CbfQpSettings withRate(double lambda) {
    CbfQpSettings settings = defaults();
    settings.k0 = lambda * lambda;
    settings.k1 = 2.0 * lambda;
    return settings;
  }
};

/// The registry entry of `cbf_qp`.
SafetyStageEntry cbfQpEntry();

class CbfQpFilter final : public TorqueStage {
 public:
  /// constraints: the validated set (r >= 0 constraints on n joints); model: the
  /// controller's model, non-null, dof() == n; settings: within schema()'s bounds (for n
  /// joints) and k1^2 >= 4 k0. Throws ParameterError naming "safety.k0", "safety.k1",
  /// "safety.relaxation_weight", ..., or ConfigError naming the model (null, wrong dof, M(0)
  /// not positive definite: the initial fallback factor). Adds the settings' joint limits to
  /// the constraints. Allocates every workspace.
  CbfQpFilter(LinearConstraintSet constraints, std::unique_ptr<model::DynamicsModel> model,
              CbfQpSettings settings = CbfQpSettings::defaults());
  /// The same with barriers and velocity / acceleration limits (see "General constraints").
  CbfQpFilter(ReferenceConstraintSet constraints, std::unique_ptr<model::DynamicsModel> model,
              CbfQpSettings settings = CbfQpSettings::defaults());

  /// (q, q', tau_nom) -> tau, all n entries; tau may alias tau_nominal. Statuses as in the
  /// file comment: kOk, kInfeasible and kIterationLimit (tau from (5)), kSingularMatrix
  /// (last positive-definite factor of M), kNonFiniteInput / kNonFiniteOutput /
  /// kSizeMismatch (tau_nom if finite, else 0). tau is always finite. Real-time safe.
  Status filter(ConstVectorRef q, ConstVectorRef q_dot, ConstVectorRef tau_nominal,
                VectorRef tau) noexcept override;

  int dof() const noexcept override { return constraints_.dof(); }
  /// The time of the next filter() (s), for the time-varying barriers. Real-time safe.
  void setTime(double t) noexcept override { time_ = t; }
  /// "cbf_qp".
  const char* typeName() const noexcept override { return "cbf_qp"; }
  /// Conditions (3) tight at the last solution (of (5) when relaxed); 0 when tau = tau_nom.
  int activeCount() const noexcept override { return qp_.activeCount(); }
  /// filter() calls that returned kNonFiniteInput or kNonFiniteOutput since construction.
  long nonFiniteEvents() const noexcept override { return non_finite_events_; }
  /// An independent copy (the model is cloned). Allocates.
  std::unique_ptr<TorqueStage> clone() const override;

  /// h_i(q) of the position constraints (linear, then barriers) at the last q that reached
  /// the QP (>= 0 inside S).
  const Vector& barrierValues() const noexcept { return barrier_; }
  /// lambda_i >= 0 of the last QP, r entries: tau_nom - tau = G^T lambda.
  const Vector& multipliers() const noexcept { return qp_.multipliers(); }
  /// s of (5) after a relaxed solve (r entries, >= 0), zero otherwise.
  const Vector& relaxation() const noexcept { return qp_.relaxation(); }
  /// G and g of (3) at the last call that reached the QP: the position rows (linear, then
  /// barriers), then two rows per finite velocity limit, then two per acceleration limit.
  const Matrix& conditionMatrix() const noexcept { return condition_matrix_; }
  const Vector& conditionBound() const noexcept { return condition_bound_; }
  /// Calls whose QP (4) was infeasible (tau from (5)), and calls with a singular M, since
  /// construction.
  long infeasibleCount() const noexcept { return infeasible_count_; }
  long singularCount() const noexcept { return singular_count_; }

  /// The validated settings, every per-joint entry n long.
  const CbfQpSettings& settings() const noexcept { return settings_; }
  const LinearConstraintSet& constraints() const noexcept { return constraints_.linear(); }
  /// Every constraint kept: the set given, with the settings' joint limits.
  const ReferenceConstraintSet& allConstraints() const noexcept { return constraints_; }
  /// The QP (4)-(5) of the last call (its projectors: working sets, certificates).
  const CbfQp& qp() const noexcept { return qp_; }

 private:
  CbfQpFilter(const CbfQpFilter& other);
  // tau = tau_nom if it has n finite entries, else 0; nothing if tau does not have n.
  void writeFallback(ConstVectorRef tau_nominal, VectorRef tau) const noexcept;

  // The number of rows: position constraints, and two per finite limit.
  static int rowCount(const ReferenceConstraintSet& constraints) noexcept;
  // Writes row `row` as d^T q'' <= beta (d into condition_matrix_, beta into the bound).
  void setAccelerationRow(int row, ConstVectorRef d, double beta) noexcept;

  CbfQpSettings settings_;  // before constraints_: it adds its limits to them
  ReferenceConstraintSet constraints_;
  std::unique_ptr<model::DynamicsModel> model_;
  CbfQp qp_;

  // Workspace, sized in the constructor.
  Matrix mass_;                         // n x n, M(q)
  Eigen::LLT<Matrix> mass_factors_[2];  // the last positive-definite factor of M, and a trial
  int good_factor_ = 0;                 // index of the last positive-definite one
  Vector bias_;                         // n
  Vector column_;                       // n, M^-1 w_i; a_nom and a - a_nom (metric kAcceleration)
  Vector work_;                         // n, L^T (a - a_nom)
  Vector target_;                       // n, tau_nom (copied: tau may alias it)
  Matrix condition_matrix_;             // r x n, G
  Vector condition_bound_;              // r, g
  Vector barrier_;                      // position constraints, h
  Vector gradient_;                     // n, grad h of a barrier; a unit row of a limit
  BarrierTerms terms_;                  // h, g, h_t, c of every position constraint
  double time_ = 0.0;                   // setTime()
  long infeasible_count_ = 0;
  long singular_count_ = 0;
  long non_finite_events_ = 0;
};

}  // namespace safetwist::safety
