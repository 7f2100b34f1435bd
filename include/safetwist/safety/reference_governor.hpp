#pragma once
/// \file
/// A reference governor with a C1 reference (issue 5): a second reference-shaping stage
/// beside the paper's projection (reference_shaper.hpp, method.md section 5, eq. 30-33),
/// for the constraints of a ReferenceConstraintSet (the paper's Problem 2, eq. 26-28).
///
/// State and update. The reference is a state (q_r, q_r') (n entries each), advanced over
/// each control period dt by the exact double-integrator update with the acceleration a_r
/// held over the tick:
///
///     q_r(k+1)  = q_r(k) + dt q_r'(k) + dt^2/2 a_r(k),     q_r'(k+1) = q_r'(k) + dt a_r(k)   (G1)
///
/// with q_r(0) = q_d(0), q_r'(0) = q_d'(0) at the first shape() after construction or
/// reset(). shape() is called once per control tick (the simulator does: sim/simulator.cpp
/// calls the reference stage once per control period) and outputs q_r(k), q_r'(k) and
/// q_r''(k) = a_r(k), the acceleration applied over this tick. q_r is C1: q_r' changes by
/// dt a_r per tick; only a_r jumps.
///
/// Nominal acceleration (per joint, gains Kp, Kd >= 0):
///
///     a_nom = q_d'' + Kp (q_d - q_r) + Kd (q_d' - q_r')                                      (G2)
///
/// a_r = argmin ||a - a_nom||^2 subject to the rows (G3)-(G6) below, all linear in a, solved
/// by CbfQp (cbf_qp.hpp: PolyhedralProjector with the rows replaced in place each tick);
/// a_r == a_nom bit for bit when a_nom satisfies every row.
///
/// Position constraints, relative degree two (linear h_i = -(w_i^T q + b_i + delta_i), and
/// nonlinear PositionBarriers). At the state (q, v) = (q_r(k), q_r'(k)) let h = h(q),
/// g = grad h(q), h' = g^T v, c = v^T Hess h(q) v (0 for linear h) and u = g^T a + c, so that
/// for the update (G1), exactly for linear h,
///
///     h(k+1) = h + dt h' + dt^2/2 u,    h'(k+1) = h' + dt u.
///
/// With rates lambda (position_rate) and mu (braking_rate), define psi(k) = h'(k) +
/// lambda h(k) (the first-order barrier of a high-order CBF) and rho = (1 - lambda dt/2) /
/// (1 + lambda dt/2). Each tick requires both
///
///     psi(k+1) >= (1 - mu dt) psi(k)  <=>  u >= -(mu psi + lambda h') / (1 + lambda dt/2) (G3a)
///     h(k+1)   >= rho h(k)            <=>  u >= -(2/dt) (lambda h / (1 + lambda dt/2) + h') (G3b)
///
/// i.e. the one row  -g^T a <= min(rhs(G3a), rhs(G3b)) + c.  (G3a) is the discrete-time form
/// of h'' + (lambda + mu) h' + lambda mu h >= 0 (its limit for dt -> 0).
///
/// Why this keeps h >= 0 in discrete time. (G3b) alone: if h(0) >= 0 and (G3b) holds at
/// every tick, h(k) >= rho^k h(0) >= 0 for all k (0 <= rho < 1 for lambda dt <= 2). (G3a)
/// makes this reachable with bounded accelerations: if psi(0) >= 0, (G3a) keeps psi(k) >= 0,
/// and psi(k), psi(k+1) >= 0 imply (G3b) (from h(k+1) - h(k) = dt (h'(k) + h'(k+1))/2, exact
/// for (G1)); in that case the min is rhs(G3a) (rhs(G3b) - rhs(G3a) = psi (2/dt - mu) /
/// (1 + lambda dt/2)) and the required u is bounded by the state, not O(1/dt): with
/// h' = psi - lambda h, (G3a) reads u >= (lambda^2 h - (lambda + mu) psi) / (1 + lambda dt/2)
/// <= lambda^2 h, so q_r' changes by O(dt) per tick. If psi(0) < 0 (q_d'(0) points out of a
/// constraint that q_d(0) touches), (G3b) still holds h >= 0, at the price of an
/// acceleration of order |h'|/dt in the first ticks. The guarantee needs the QP to be
/// feasible at every tick (see "Infeasibility").
///
/// Nonlinear h: u = g^T a + c is h'' at tick k, and the prediction of h(k+1) is exact to
/// second order. With eps_k = |h(q_r(k+1)) - (h + dt h' + dt^2/2 u)| = O(dt^3) (bounded by
/// dt^3 (|D^3 h| |v|^3 / 6 + |Hess h| |v| |a| / 2) + O(dt^4)), (G3b) gives h(k+1) >= rho h(k)
/// - eps_k, hence  h(q_r(k)) >= -max_k eps_k / (1 - rho) = -max_k eps_k (1 + lambda dt/2) /
/// (lambda dt) = O(dt^2) / lambda  for all k (the stated second-order error bound; e.g.
/// dt = 1e-3, a 2 m arm at 2 rad/s: ~1e-7 m). Add a margin of that size to the barrier
/// (PlanarTipHalfPlaneBarrier's margin) for a strict guarantee.
///
/// Time-varying barriers (BarrierGroup: task-space distances, obstacles that move). With
/// h(q, t), h' = g^T v + h_t and u = g^T a + c, where c holds every term of h'' but g^T a
/// (q'^T Hess h q', 2 q'^T grad h_t, h_tt); the rows are (G3a) and (G3b) with this h' and c,
/// taken at the time of the tick (setTime()). The argument above carries over: the
/// prediction h(k+1) = h + dt h' + dt^2/2 u is exact to O(dt^3), with the path's jerk in the
/// error bound. Feasibility is not guaranteed: an obstacle that approaches faster than the
/// reference can brake (acceleration limits, or another barrier in the way) leaves no
/// admissible a, and the relaxed fallback below is used (kInfeasible, counted).
///
/// Joint velocity limits, relative degree one (discrete CBF for v_max - |q_r,i'|, rate
/// gamma_v = velocity_recovery in (0, 1]):
///
///     q_r,i'(k+1) <= v_max,i - (1 - gamma_v)(v_max,i - q_r,i'(k))  <=>  a_i <=  gamma_v (v_max,i -
///     v_i) / dt and the mirror image                                          -a_i <=  gamma_v
///     (v_max,i + v_i) / dt   (G4)
///
/// so |q_r,i'| <= v_max,i stays true once true (exactly in real arithmetic: with gamma_v = 1
/// q_r,i' reaches the limit in one tick and stays there while a_nom pushes beyond it), and
/// an initial excess shrinks by the factor (1 - gamma_v) per tick.
///
/// Joint acceleration limits, relative degree zero:  a_i <= a_max,i,  -a_i <= a_max,i.   (G5)
///
/// Following q_d exactly. To rounding, (G1)-(G2) with q_r = q_d, q_r' = q_d' integrate q_d''
/// and drift from q_d by O(dt^3) per tick. Instead, at the start of each tick the
/// integrated state (q_int, v_int) from (G1) is replaced by (q_d(k), q_d'(k)) itself when
///
///     ||q_d - q_int||_inf <= sync_position_tolerance,  ||q_d' - v_int||_inf <=
///     sync_velocity_tolerance, and (q_d, q_d') is in the safe state set: h >= 0 and psi >= 0 for
///     every position constraint, |q_d,i'| <= v_max,i for every joint (G6)
///
/// Then q_r - q_d = 0 and q_r' - q_d' = 0 exactly, a_nom = q_d'', and if no row binds,
/// a_r = q_d'': the outputs equal q_d, q_d', q_d'' bit for bit for as long as no constraint
/// is near (and q_d is smooth enough that it moves by less than the tolerances from the
/// double-integrator prediction: O(dt^3 |q_d'''|) and O(dt^2 |q_d'''|)). The snap changes
/// q_r' by at most sync_velocity_tolerance, so the per-tick velocity change is bounded by
/// dt |a_r| + sync_velocity_tolerance. Since the snapped state satisfies the barrier
/// conditions, the invariance argument above is unaffected. After a constraint released
/// the reference, (G2) brings q_r back to q_d and the snap re-engages once within tolerance.
///
/// Feasibility. For linear position constraints, if psi_i >= 0 for every i (true at the
/// start when q_d'(0) = 0, and kept by (G3a)), a = -kappa q_r' with kappa = lambda / (1 +
/// lambda dt/2) satisfies every (G3a) row: -g_i^T a = kappa h_i' <= (mu psi_i + lambda h_i')
/// / (1 + lambda dt/2) since mu psi_i >= 0. It also satisfies (G4) when kappa dt <=
/// gamma_v and |q_r'| <= v_max, and (G5) when kappa v_max,j <= a_max,j. So with linear
/// constraints, velocity limits, lambda v_max,j / (1 + lambda dt/2) <= a_max,j and a safe
/// initial state, the QP is feasible at every tick and the guarantee holds for all k. It
/// is not in general for nonlinear barriers (the curvature term), or without velocity
/// limits under acceleration limits (the approach speed is then unbounded), or with an
/// initial state outside the set.
///
/// Infeasibility fallback: the relaxed QP of CbfQp (min ||a - a_nom||^2 + rho_s ||s||^2,
/// rows relaxed by s >= 0, rho_s = relaxation_weight, default 1e8), then a clamped into the
/// acceleration box (G5); status kInfeasible. The same relaxed solution is used, with
/// status kIterationLimit, when the exact QP stops at its iteration limit: seen at about 1
/// tick in 1000 on random sets where three faces meet almost in one point of acceleration
/// space (PolyhedralProjector on degenerate vertices); the rows are then violated by
/// O(1/rho_s) (h by < 1e-11 in the tests). Never NaN. An initial state outside the set
/// (h(0) < 0, psi(0) < 0, |q_r'(0)| > v_max) is driven back by the
/// same rows ((G3b) requires h to grow towards 0 by the factor rho per tick).
///
/// Non-finite inputs. If q_d, q_d' or q_d'' holds NaN/Inf the reference brakes: a_nom =
/// -Kd q_r' under the same rows (so the constraints stay invariant), status
/// kNonFiniteInput; no snap. Before the first valid input the outputs are zero and the
/// state stays uninitialised. If a computed value overflows (huge finite inputs, a barrier
/// returning NaN), the reference holds: q_r unchanged, q_r' = a_r = 0 (a safe state),
/// status kNonFiniteOutput. Outputs are always finite. Both are counted (nonFiniteEvents()).
/// Recovery: the reference is a state, so it goes on from where the failed tick left it:
/// the next valid call advances (G1) from the outputs of the failed call (q_r, q_r', a_r),
/// then follows q_d again by (G2) and, once within the tolerances, snaps back onto it (G6)
/// exactly; the tests check both.
///
/// As a ReferenceStage (safety_stage.hpp) its typeName() is "reference_governor".
///
/// Real-time status: the constructor, clone() and the copy allocate and may throw
/// ConfigError; shape(), reset() and every accessor are noexcept and allocation-free
/// (provided the barriers' evaluations are). One instance must not be used from two threads
/// at once. Cost per tick: the barrier evaluations (O(n) each for the half-plane), one QP in
/// n variables with r = r_lin + r_barrier + 2 (finite velocity limits) + 2 (finite
/// acceleration limits) rows.

#include <vector>

#include "safetwist/common/parameters.hpp"
#include "safetwist/common/status.hpp"
#include "safetwist/common/types.hpp"
#include "safetwist/safety/cbf_qp.hpp"
#include "safetwist/safety/reference_constraint_set.hpp"
#include "safetwist/safety/safety_stage.hpp"
#include "safetwist/safety/stage_entry.hpp"

namespace safetwist::safety {

/// The governor's settings. Those a scenario sets (`safety.*` of `method:
/// reference_governor`) are declared once, with their bounds and defaults, in schema(); a
/// default-constructed struct leaves them zero (invalid): start from defaults(dt).
struct ReferenceGovernorSettings {
  /// dt (s), the control period: > 0 and finite. Required (no default that could be wrong).
  double control_period = 0.0;
  /// Kp of (G2) (1/s^2): 1 entry (all joints) or n entries, >= 0.
  Vector stiffness;
  /// Kd of (G2) (1/s): 1 or n entries, >= 0.
  Vector damping;
  /// lambda of (G3) (1/s): > 0, lambda dt <= 2.
  double position_rate = 0.0;
  /// mu of (G3a) (1/s): > 0, mu dt <= 1.
  double braking_rate = 0.0;
  /// gamma_v of (G4): in (0, 1]. 1 = the velocity limit is reached in one tick (deadbeat).
  double velocity_recovery = 0.0;
  /// rho_s of the relaxed fallback QP: > 0.
  double relaxation_weight = 0.0;
  /// |q_r,i'| <= velocity_limit_i (rad/s) and |q_r,i''| <= acceleration_limit_i (rad/s^2):
  /// empty (no limit), 1 entry (all joints) or n entries, > 0. Kept together with the
  /// constraint set's own limits (the tighter of the two per joint).
  Vector velocity_limit;
  Vector acceleration_limit;
  /// Tolerances of the snap (G6), rad and rad/s: finite, >= 0 (0 = snap only when exact).
  double sync_position_tolerance = 1e-7;
  double sync_velocity_tolerance = 1e-4;

  /// The `safety.*` keys of reference_governor: stiffness 400 and damping 40 (critically
  /// damped at 20 rad/s: Kp = 20^2, Kd = 2 * 20), position_rate 10, braking_rate 10,
  /// velocity_recovery 1, relaxation_weight 1e8, no limits.
  static const StructSchema<ReferenceGovernorSettings>& schema();
  /// schema()'s defaults with the control period dt (one-entry gains: every joint).
  static ReferenceGovernorSettings defaults(double control_period);
};

/// The registry entry of `reference_governor`.
SafetyStageEntry referenceGovernorEntry();

class ReferenceGovernor final : public ReferenceStage {
 public:
  /// Validates the settings against n = constraints.dof() (schema()'s bounds, then
  /// lambda dt <= 2 and mu dt <= 1: ParameterError naming `safety.KEY`; the control period
  /// and the snap tolerances: ConfigError), adds the settings' joint limits to the
  /// constraints and sizes every workspace.
  ReferenceGovernor(ReferenceConstraintSet constraints, const ReferenceGovernorSettings& settings);

  /// (q_d, q_d', q_d'') -> (q_r, q_r', q_r'' = a_r), all n entries; outputs may alias inputs.
  /// Advances the state by one tick first (except at the first call). Real-time safe.
  /// Returns kOk; kInfeasible / kIterationLimit (relaxed fallback, see the file comment);
  /// kNonFiniteInput (braking); kNonFiniteOutput (hold); kSizeMismatch (nothing advanced;
  /// outputs with n entries get the current q_r, q_r', 0, or zeros before the first call).
  Status shape(ConstVectorRef qd, ConstVectorRef qd_dot, ConstVectorRef qd_ddot, VectorRef qr,
               VectorRef qr_dot, VectorRef qr_ddot) noexcept override;

  /// Forgets the state and zeroes nonFiniteEvents(): the next shape() starts again at
  /// q_r = q_d, q_r' = q_d'.
  void reset() noexcept;

  /// The time of the next shape() (s): the time-varying barriers (BarrierGroup) are taken
  /// at it. The simulator sets it every tick; default 0. Real-time safe.
  void setTime(double t) noexcept override { time_ = t; }
  int dof() const noexcept override { return constraints_.dof(); }
  /// "reference_governor".
  const char* typeName() const noexcept override { return "reference_governor"; }
  /// Rows of (G3)-(G5) tight at a_r in the last shape() (0 while following q_d freely).
  int activeCount() const noexcept override { return active_count_; }
  /// shape() calls that returned kNonFiniteInput or kNonFiniteOutput since the last reset()
  /// (or construction).
  long nonFiniteEvents() const noexcept override { return non_finite_events_; }
  std::unique_ptr<ReferenceStage> clone() const override;

  /// Whether the last shape() started from the snapped state (q_d, q_d') (G6).
  bool synchronized() const noexcept { return synchronized_; }
  /// Whether the last shape() used the relaxed fallback QP.
  bool relaxed() const noexcept { return relaxed_; }
  /// The current state (q_r(k), q_r'(k)) and a_r(k) of the last shape() (n entries each).
  const Vector& position() const noexcept { return q_; }
  const Vector& velocity() const noexcept { return v_; }
  const Vector& acceleration() const noexcept { return a_; }
  /// The nominal acceleration (G2) of the last shape().
  const Vector& nominalAcceleration() const noexcept { return a_nominal_; }
  /// The constraints kept: the set given, with the settings' joint limits.
  const ReferenceConstraintSet& constraints() const noexcept { return constraints_; }
  /// The validated settings, every per-joint entry n long.
  const ReferenceGovernorSettings& settings() const noexcept { return settings_; }
  /// The QP of the last shape() (multipliers, relaxation, solver state).
  const CbfQp& qp() const noexcept { return qp_; }

 private:
  // The settings checked (schema, rates against dt, tolerances), per-joint entries n long.
  static ReferenceGovernorSettings validated(const ReferenceGovernorSettings& settings, int n);
  // The constraints with the settings' joint limits (the tighter per joint).
  static ReferenceConstraintSet withLimits(ReferenceConstraintSet constraints,
                                           const ReferenceGovernorSettings& settings);
  // (G6) without the tolerances: is (q, v) in the safe state set?
  bool isSafeState(const Vector& q, const Vector& v) noexcept;
  // Fills rows_ and bounds_ at the current state (q_, v_); false if a value is not finite.
  bool buildRows() noexcept;
  void writeState(VectorRef qr, VectorRef qr_dot, VectorRef qr_ddot) const noexcept;

  ReferenceGovernorSettings settings_;  // before constraints_: it adds its limits to them
  ReferenceConstraintSet constraints_;
  double dt_;
  Vector stiffness_;                      // n
  Vector damping_;                        // n
  std::vector<int> velocity_joints_;      // joints with a finite velocity limit
  std::vector<int> acceleration_joints_;  // joints with a finite acceleration limit
  CbfQp qp_;
  Matrix rows_;                   // r x n, G
  Vector bounds_;                 // r, g
  Vector gradient_;               // n
  BarrierTerms terms_;            // h, g, h_t, c of every position constraint
  double time_ = 0.0;             // t of this tick (setTime), for time-varying barriers
  Vector qd_, qd_dot_, qd_ddot_;  // n, copies of the inputs (outputs may alias them)
  Vector q_, v_, a_;              // n, state and acceleration of this tick
  Vector q_next_, v_next_;        // n, (G1)
  Vector a_nominal_;              // n
  int active_count_ = 0;
  long non_finite_events_ = 0;
  bool initialized_ = false;
  bool synchronized_ = false;
  bool relaxed_ = false;
};

}  // namespace safetwist::safety
