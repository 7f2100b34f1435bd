#include "safetwist/control/computed_torque_pd.hpp"

namespace safetwist::control {

const StructSchema<ComputedTorquePdGains>& ComputedTorquePdGains::schema() {
  using G = ComputedTorquePdGains;
  static const StructSchema<G> schema = [] {
    StructSchema<G> s;
    s.list(&G::kp, {.key = "kp",
                    .shape = ParameterShape::kPerJoint,
                    .range = ParameterRange::positive(),
                    .unit = "1/s^2",
                    .text = "position gain"});
    s.list(&G::kd, {.key = "kd",
                    .shape = ParameterShape::kPerJoint,
                    .range = ParameterRange::positive(),
                    .unit = "1/s",
                    .text = "velocity gain"});
    return s;
  }();
  return schema;
}

ComputedTorquePd::ComputedTorquePd(std::unique_ptr<model::DynamicsModel> model,
                                   ComputedTorquePdGains gains)
    : ComputedTorqueController(std::move(model)),
      gains_(ComputedTorquePdGains::schema().normalized(gains, dof(), "controller")) {
  setSurfaceSlope(gains_.kp.cwiseQuotient(gains_.kd));
  zero_ = Vector::Zero(dof());
}

void ComputedTorquePd::computeAcceleration(ConstVectorRef qr_ddot, VectorRef a) noexcept {
  const Vector& e = trackingError();
  const Vector& e_dot = trackingErrorRate();
  for (Eigen::Index i = 0; i < a.size(); ++i) {
    a[i] = qr_ddot[i] - gains_.kd[i] * e_dot[i] - gains_.kp[i] * e[i];
  }
}

}  // namespace safetwist::control

namespace safetwist::control {

TrackingLawEntry computedTorquePdEntry() {
  TrackingLawEntry e;
  e.name = "pd";
  e.summary = "computed-torque PD, the textbook baseline";
  e.documentation =
      "a = q_r'' - kd e' - kp e, so that e'' + kd e' + kp e = 0 on a perfect model. Its sigma "
      "(logged) is e' + (kp / kd) e.";
  e.schema = ComputedTorquePdGains::schema().schema();
  e.make = [](std::unique_ptr<model::DynamicsModel> m,
              const ParameterValues& v) -> std::unique_ptr<TrackingController> {
    return std::make_unique<ComputedTorquePd>(std::move(m),
                                              ComputedTorquePdGains::schema().build(v));
  };
  e.presets = {{"pd",
                "critically damped with both poles at -c (the surface's own bandwidth): kp = "
                "c^2, kd = 2 c",
                [](const PresetContext& p) -> std::vector<std::string> {
                  const Vector kp = p.surface_slope.cwiseProduct(p.surface_slope);
                  const Vector kd = 2.0 * p.surface_slope;
                  return {controllerBlock("pd", {{"kp", kp}, {"kd", kd}})};
                }}};
  return e;
}

}  // namespace safetwist::control
