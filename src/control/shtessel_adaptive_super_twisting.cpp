#include "safetwist/control/shtessel_adaptive_super_twisting.hpp"

#include <cmath>

#include "safetwist/control/gain_checks.hpp"

namespace safetwist::control {

namespace {

using Gains = ShtesselAdaptiveSuperTwistingGains;

ParameterSpec constant(std::string key, double fallback, std::string text, std::string unit = "") {
  return {.key = std::move(key),
          .shape = ParameterShape::kScalar,
          .presence = ParameterPresence::kDefault,
          .default_number = fallback,
          .range = ParameterRange::positive(),
          .unit = std::move(unit),
          .text = std::move(text)};
}

}  // namespace

const StructSchema<Gains>& ShtesselAdaptiveSuperTwistingGains::schema() {
  static const StructSchema<Gains> schema = [] {
    StructSchema<Gains> s;
    s.list(&Gains::c, {.key = "c",
                       .shape = ParameterShape::kPerJoint,
                       .presence = ParameterPresence::kDefault,
                       .default_number = 50.0,
                       .range = ParameterRange::positive(),
                       .unit = "1/s",
                       .text = "sliding-surface slope"});
    s.list(&Gains::alpha0, {.key = "alpha0",
                            .shape = ParameterShape::kPerJoint,
                            .presence = ParameterPresence::kDefault,
                            .default_number = 2.0,
                            .text = "alpha(0), >= alpha_m"});
    s.number(&Gains::omega1,
             constant("omega1", 20.0, "the adaptation rate is omega1 sqrt(gamma1 / 2)"));
    s.number(&Gains::gamma1,
             constant("gamma1", 2.0, "the adaptation rate is omega1 sqrt(gamma1 / 2)"));
    s.number(&Gains::mu, constant("mu", 0.05,
                                  "the band |sigma| < mu in which alpha decreases. It must be "
                                  "larger than the accuracy the sampled loop can reach (about "
                                  "the sigma excursion of one tick), or alpha grows without end",
                                  "rad/s"));
    s.number(&Gains::epsilon, constant("epsilon", 1.0, "beta = 2 epsilon alpha"));
    s.number(&Gains::alpha_m, constant("alpha_m", 1.0, "the floor of alpha"));
    s.number(&Gains::eta,
             constant("eta", 1.0, "the small rate at which alpha grows back from the floor"));
    return s;
  }();
  return schema;
}

ShtesselAdaptiveSuperTwistingGains ShtesselAdaptiveSuperTwistingGains::defaults(int dof) {
  requireJointCount("ShtesselAdaptiveSuperTwistingGains::defaults", dof);
  return schema().build(schema().schema().defaults(dof));
}

ShtesselAdaptiveSuperTwisting::ShtesselAdaptiveSuperTwisting(
    std::unique_ptr<model::DynamicsModel> model, ShtesselAdaptiveSuperTwistingGains gains)
    : ComputedTorqueController(std::move(model)),
      gains_(Gains::schema().normalized(gains, dof(), "controller")) {
  const int n = dof();
  setSurfaceSlope(gains_.c);
  requireJointGainsAtLeast("controller.alpha0", gains_.alpha0, gains_.alpha_m, "alpha_m");
  // NOLINTNEXTLINE(cppcoreguidelines-prefer-member-initializer): after the gains are checked
  alpha_rate_ = gains_.omega1 * std::sqrt(gains_.gamma1 / 2.0);
  u_ = v_ = alpha_ = beta_used_ = next_v_ = next_alpha_ = next_beta_ = Vector::Zero(n);
  resetLaw();
}

void ShtesselAdaptiveSuperTwisting::resetLaw() noexcept {
  u_.setZero();
  v_.setZero();
  alpha_ = gains_.alpha0;
  beta_used_ = 2.0 * gains_.epsilon * gains_.alpha0;
}

void ShtesselAdaptiveSuperTwisting::computeAcceleration(ConstVectorRef qr_ddot,
                                                        VectorRef a) noexcept {
  const Vector& c = surfaceSlope();
  const Vector& e_dot = trackingErrorRate();
  const Vector& sigma = slidingVariable();
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    u_[i] = -alpha_[i] * std::sqrt(std::abs(sigma[i])) * sgn(sigma[i]) + v_[i];
    a[i] = qr_ddot[i] - c[i] * e_dot[i] + u_[i];
  }
}

bool ShtesselAdaptiveSuperTwisting::advance(double dt) noexcept {
  // Into the candidates first: the state changes only if every new v_i, alpha_i and the
  // next advance's beta_i = 2 epsilon alpha_i are finite.
  const Vector& sigma = slidingVariable();
  bool finite = true;
  for (Eigen::Index i = 0; i < sigma.size(); ++i) {
    const double beta = 2.0 * gains_.epsilon * alpha_[i];
    next_beta_[i] = beta;
    next_v_[i] = v_[i] - dt * beta * sgn(sigma[i]);
    const double alpha_rate =
        alpha_[i] > gains_.alpha_m ? alpha_rate_ * sgn(std::abs(sigma[i]) - gains_.mu) : gains_.eta;
    next_alpha_[i] = alpha_[i] + dt * alpha_rate;
    finite = finite && std::isfinite(next_v_[i]) && std::isfinite(next_alpha_[i]) &&
             std::isfinite(2.0 * gains_.epsilon * next_alpha_[i]);
  }
  if (!finite) return false;
  beta_used_.swap(next_beta_);
  v_.swap(next_v_);
  alpha_.swap(next_alpha_);
  return true;
}

}  // namespace safetwist::control

namespace safetwist::control {

TrackingLawEntry shtesselAdaptiveSuperTwistingEntry() {
  TrackingLawEntry e;
  e.name = "shtessel_adaptive_super_twisting";
  e.summary =
      "the adaptive-gain super-twisting law of Shtessel, Taleb and Plestan "
      "(Automatica 48, 2012)";
  e.documentation =
      "Per joint: a = q_r'' - c e' + u, u = -alpha |sigma|^(1/2) sgn(sigma) + v, v' = -beta "
      "sgn(sigma), beta = 2 epsilon alpha, and alpha' = omega1 sqrt(gamma1 / 2) sgn(|sigma| - "
      "mu) while alpha > alpha_m, else eta. The six adaptation constants are single numbers "
      "shared by all joints (the paper's law is single-input).";
  e.schema = Gains::schema().schema();
  e.make = [](std::unique_ptr<model::DynamicsModel> m,
              const ParameterValues& v) -> std::unique_ptr<TrackingController> {
    return std::make_unique<ShtesselAdaptiveSuperTwisting>(std::move(m), Gains::schema().build(v));
  };
  e.presets = {{"shtessel_adaptive_super_twisting",
                "the law's defaults with alpha0 = the scenario's alpha, on its c",
                [](const PresetContext& p) -> std::vector<std::string> {
                  return {controllerBlock("shtessel_adaptive_super_twisting",
                                          {{"c", p.surface_slope}, {"alpha0", p.alpha}})};
                }}};
  return e;
}

}  // namespace safetwist::control
