#include "safetwist/control/sliding_mode_controller.hpp"

#include <algorithm>

namespace safetwist::control {

const StructSchema<SlidingModeGains>& SlidingModeGains::schema() {
  using G = SlidingModeGains;
  static const StructSchema<G> schema = [] {
    StructSchema<G> s;
    s.list(&G::c, {.key = "c",
                   .shape = ParameterShape::kPerJoint,
                   .range = ParameterRange::positive(),
                   .unit = "1/s",
                   .text = "sliding-surface slope"});
    s.list(&G::k, {.key = "k",
                   .shape = ParameterShape::kPerJoint,
                   .range = ParameterRange::positive(),
                   .unit = "rad/s^2",
                   .text = "the switching gain (an acceleration, since it passes through M^)"});
    s.list(&G::phi, {.key = "phi",
                     .shape = ParameterShape::kPerJoint,
                     .presence = ParameterPresence::kDefault,
                     .default_number = 0.0,
                     .range = ParameterRange::nonNegative(),
                     .unit = "rad/s",
                     .text = "the boundary layer; 0 is the pure sgn law"});
    return s;
  }();
  return schema;
}

SlidingModeController::SlidingModeController(std::unique_ptr<model::DynamicsModel> model,
                                             SlidingModeGains gains)
    : ComputedTorqueController(std::move(model)),
      gains_(SlidingModeGains::schema().normalized(gains, dof(), "controller")) {
  setSurfaceSlope(gains_.c);
}

void SlidingModeController::computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept {
  const Vector& c = surfaceSlope();
  const Vector& e_dot = trackingErrorRate();
  const Vector& sigma = slidingVariable();
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    const double phi = gains_.phi[i];
    const double switching = phi > 0.0 ? std::clamp(sigma[i] / phi, -1.0, 1.0) : sgn(sigma[i]);
    a[i] = qr_ddot[i] - c[i] * e_dot[i] - gains_.k[i] * switching;
  }
}

}  // namespace safetwist::control

namespace safetwist::control {

TrackingLawEntry slidingModeEntry() {
  TrackingLawEntry e;
  e.name = "sliding_mode";
  e.summary = "first-order sliding mode, the classical baseline";
  e.documentation =
      "a = q_r'' - c e' - k sgn(sigma), or with a boundary layer a = q_r'' - c e' - k "
      "sat(sigma / phi).";
  e.schema = SlidingModeGains::schema().schema();
  e.make = [](std::unique_ptr<model::DynamicsModel> m,
              const ParameterValues& v) -> std::unique_ptr<TrackingController> {
    return std::make_unique<SlidingModeController>(std::move(m),
                                                   SlidingModeGains::schema().build(v));
  };
  e.presets = {
      {"sliding_mode", "k = 5 on the scenario's c",
       [](const PresetContext& p) -> std::vector<std::string> {
         return {controllerBlock("sliding_mode",
                                 {{"c", p.surface_slope}, {"k", Vector::Constant(1, 5.0)}})};
       }},
      {"sliding_mode_boundary_layer", "k = 5, phi = 0.05 on the scenario's c",
       [](const PresetContext& p) -> std::vector<std::string> {
         return {controllerBlock("sliding_mode", {{"c", p.surface_slope},
                                                  {"k", Vector::Constant(1, 5.0)},
                                                  {"phi", Vector::Constant(1, 0.05)}})};
       }},
  };
  return e;
}

}  // namespace safetwist::control
