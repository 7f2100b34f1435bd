#include "safetwist/control/adaptive_super_twisting.hpp"

#include <cmath>

#include "safetwist/control/gain_checks.hpp"

namespace safetwist::control {

namespace {

using Gains = AdaptiveSuperTwistingGains;
using Shape = ParameterShape;
using Presence = ParameterPresence;

ParameterSpec surfaceSlopeSpec() {
  return {.key = "c",
          .shape = Shape::kPerJoint,
          .presence = Presence::kDefault,
          .default_number = 50.0,
          .range = ParameterRange::positive(),
          .unit = "1/s",
          .text = "sliding-surface slope: sigma = e' + c e (eq. 5)"};
}

ParameterSpec alphaSpec() {
  return {.key = "alpha",
          .shape = Shape::kPerJoint,
          .presence = Presence::kDefault,
          .default_number = 2.0,
          .range = ParameterRange::positive(),
          .text = "u_i = -alpha_i |sigma_i|^(1/2) sgn(sigma_i) - gamma_i xi_i (eq. 4)"};
}

}  // namespace

const StructSchema<Gains>& AdaptiveSuperTwistingGains::schema() {
  static const StructSchema<Gains> schema = [] {
    StructSchema<Gains> s;
    s.list(&Gains::c, surfaceSlopeSpec());
    s.list(&Gains::alpha, alphaSpec());
    s.list(&Gains::rho, {.key = "rho",
                         .shape = Shape::kPerJoint,
                         .presence = Presence::kDefault,
                         .default_number = 50.0,
                         .range = ParameterRange::nonNegative(),
                         .text = "adaptation rate: gamma_i' = rho_i sgn(sigma_i) xi_i while "
                                 "||sigma|| >= sigma0 (eq. 22)"});
    s.number(&Gains::kappa,
             {.key = "kappa",
              .shape = Shape::kScalar,
              .presence = Presence::kDefault,
              .default_number = 0.01,
              .range = ParameterRange::nonNegative(),
              .unit = "1/s",
              .text = "gamma_i' = -kappa gamma_i while ||sigma|| < sigma0 (eq. 22)"});
    s.number(&Gains::sigma0,
             {.key = "sigma0",
              .shape = Shape::kScalar,
              .presence = Presence::kDefault,
              .default_number = 0.2,
              .range = ParameterRange::nonNegative(),
              .unit = "rad/s",
              .text = "boundary layer on ||sigma||_2; 0 gives the pure law (eq. 9)"});
    s.list(&Gains::gamma0, {.key = "gamma0",
                            .shape = Shape::kPerJoint,
                            .presence = Presence::kDefault,
                            .default_number = 0.0,
                            .range = ParameterRange::nonNegative(),
                            .text = "gamma(0); the paper does not give it"});
    s.optionalNumber(&Gains::gamma_min,
                     {.key = "gamma_min",
                      .shape = Shape::kScalar,
                      .presence = Presence::kOptional,
                      .text = "keeps gamma_i >= gamma_min (parameter projection); not in the "
                              "paper. Absent: the law as printed, which lets gamma become "
                              "negative"});
    return s;
  }();
  return schema;
}

const StructSchema<Gains>& AdaptiveSuperTwistingGains::fixedGainSchema() {
  static const StructSchema<Gains> schema = [] {
    StructSchema<Gains> s;
    s.list(&Gains::c, surfaceSlopeSpec());
    s.list(&Gains::alpha, alphaSpec());
    s.list(&Gains::gamma0, {.key = "gamma",
                            .shape = Shape::kPerJoint,
                            .presence = Presence::kRequired,
                            .range = ParameterRange::any(),
                            .text = "the fixed integral gain gamma_i"});
    return s;
  }();
  return schema;
}

AdaptiveSuperTwistingGains AdaptiveSuperTwistingGains::defaults(int dof) {
  requireJointCount("AdaptiveSuperTwistingGains::defaults", dof);
  return schema().build(schema().schema().defaults(dof));
}

AdaptiveSuperTwisting::AdaptiveSuperTwisting(std::unique_ptr<model::DynamicsModel> model,
                                             AdaptiveSuperTwistingGains gains)
    : ComputedTorqueController(std::move(model)) {
  const int n = dof();
  const StructSchema<Gains>& schema = gains.adapt ? Gains::schema() : Gains::fixedGainSchema();
  gains_ = schema.normalized(gains, n, "controller");
  if (!gains_.adapt) {  // the adaptation's settings are not used: no state to size
    gains_.rho = Vector::Zero(n);
    gains_.kappa = gains_.sigma0 = 0.0;
    gains_.gamma_min.reset();
  }
  if (gains_.gamma_min) {
    requireJointGainsAtLeast("controller.gamma0", gains_.gamma0, *gains_.gamma_min, "gamma_min");
  }
  setSurfaceSlope(gains_.c);
  u_ = xi_ = next_xi_ = next_gamma_ = Vector::Zero(n);
  resetLaw();
}

const char* AdaptiveSuperTwisting::typeName() const noexcept {
  return gains_.adapt ? "adaptive_super_twisting" : "super_twisting";
}

void AdaptiveSuperTwisting::resetLaw() noexcept {
  u_.setZero();
  xi_.setZero();
  gamma_ = gains_.gamma0;
  gamma_used_ = gains_.gamma0;
}

void AdaptiveSuperTwisting::computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept {
  const Vector& e_dot = trackingErrorRate();
  const Vector& sigma = slidingVariable();
  const Vector& c = gains_.c;
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double s = sgn(sigma[i]);
    u_[i] = -gains_.alpha[i] * std::sqrt(std::abs(sigma[i])) * s - gamma_[i] * xi_[i];  // (4)
    a[i] = qr_ddot[i] - c[i] * e_dot[i] + u_[i];                                        // (29)
  }
}

bool AdaptiveSuperTwisting::advance(double dt) noexcept {
  // Advance xi and gamma by forward Euler with the derivatives at tick k (eq. 9 / 22), into
  // the candidates first: the state changes only if every new xi_i, gamma_i and the next
  // output's integral term gamma_i xi_i are finite.
  const Vector& sigma = slidingVariable();
  const Eigen::Index n = sigma.size();
  double sigma_norm_sq = 0.0;
  for (Eigen::Index i = 0; i < n; ++i) sigma_norm_sq += sigma[i] * sigma[i];
  const bool outside_boundary_layer = std::sqrt(sigma_norm_sq) >= gains_.sigma0;
  bool finite = true;
  for (Eigen::Index i = 0; i < n; ++i) {
    const double s = sgn(sigma[i]);
    double gamma = gamma_[i];
    if (gains_.adapt) {
      const double gamma_rate =
          outside_boundary_layer ? gains_.rho[i] * s * xi_[i] : -gains_.kappa * gamma_[i];
      gamma += dt * gamma_rate;
      if (gains_.gamma_min && gamma < *gains_.gamma_min) gamma = *gains_.gamma_min;
    }
    next_gamma_[i] = gamma;
    next_xi_[i] = xi_[i] + dt * s;
    finite = finite && std::isfinite(next_gamma_[i]) && std::isfinite(next_xi_[i]) &&
             std::isfinite(next_gamma_[i] * next_xi_[i]);
  }
  if (!finite) return false;
  gamma_used_ = gamma_;
  gamma_.swap(next_gamma_);
  xi_.swap(next_xi_);
  return true;
}

}  // namespace safetwist::control

namespace safetwist::control {

TrackingLawEntry adaptiveSuperTwistingEntry() {
  TrackingLawEntry e;
  e.name = "adaptive_super_twisting";
  e.summary =
      "the paper's controller: computed torque with the adaptive super-twisting term "
      "(eq. 3-5, 22, 29)";
  e.documentation =
      "tau = RNEA^(q, q', q_r'' - c e' + u) with u_i = -alpha_i |sigma_i|^(1/2) sgn(sigma_i) - "
      "gamma_i xi_i, xi_i' = sgn(sigma_i), and the gain gamma adapted by eq. (22). Every gain "
      "defaults to the paper's Section 5 value, so `{type: adaptive_super_twisting}` is the "
      "paper's law.";
  e.schema = Gains::schema().schema();
  e.make = [](std::unique_ptr<model::DynamicsModel> m,
              const ParameterValues& v) -> std::unique_ptr<TrackingController> {
    return std::make_unique<AdaptiveSuperTwisting>(std::move(m), Gains::schema().build(v));
  };
  const auto paper_block = [](const PresetContext& p, bool guarded) {
    std::vector<std::pair<std::string, Vector>> gains = {{"c", p.surface_slope},
                                                         {"alpha", p.alpha}};
    if (guarded) gains.emplace_back("gamma_min", Vector::Zero(1));
    return controllerBlock("adaptive_super_twisting", gains);
  };
  e.presets = {
      {"adaptive_super_twisting",
       "the paper's law as printed: the scenario's own gains without gamma_min when it uses "
       "this law, else the paper's gains on the scenario's c and alpha",
       [paper_block](const PresetContext& p) -> std::vector<std::string> {
         if (p.base_type == "adaptive_super_twisting") return {"controller.gamma_min=~"};
         return {paper_block(p, false)};
       }},
      {"adaptive_super_twisting_guarded", "the same with the guard gamma_min = 0",
       [paper_block](const PresetContext& p) -> std::vector<std::string> {
         if (p.base_type == "adaptive_super_twisting") return {"controller.gamma_min=0"};
         return {paper_block(p, true)};
       }},
  };
  return e;
}

TrackingLawEntry superTwistingEntry() {
  TrackingLawEntry e;
  e.name = "super_twisting";
  e.summary = "fixed-gain super-twisting: the paper's structure without adaptation";
  e.documentation =
      "The same structure as adaptive_super_twisting with a fixed integral gain: u_i = "
      "-alpha_i |sigma_i|^(1/2) sgn(sigma_i) - gamma_i xi_i.";
  e.schema = Gains::fixedGainSchema().schema();
  e.make = [](std::unique_ptr<model::DynamicsModel> m,
              const ParameterValues& v) -> std::unique_ptr<TrackingController> {
    Gains base;
    base.adapt = false;
    return std::make_unique<AdaptiveSuperTwisting>(std::move(m),
                                                   Gains::fixedGainSchema().build(v, base));
  };
  e.presets = {
      {"super_twisting", "gamma = 10 on the scenario's c and alpha",
       [](const PresetContext& p) -> std::vector<std::string> {
         return {controllerBlock(
             "super_twisting",
             {{"c", p.surface_slope}, {"alpha", p.alpha}, {"gamma", Vector::Constant(1, 10.0)}})};
       }}};
  return e;
}

}  // namespace safetwist::control
