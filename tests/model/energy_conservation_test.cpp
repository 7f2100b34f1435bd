// Energy of the frictionless, unforced PlanarArm (gravity on) is conserved along its exact
// flow. A small local RK4 (the simulator lives elsewhere) must keep it to high accuracy,
// while explicit Euler at the same step must not: if forwardDynamics were wrong (e.g. a
// missing or mis-signed Coriolis or gravity term), RK4 would drift as well.

#include <cmath>
#include <functional>

#include <gtest/gtest.h>

#include "safetwist/model/planar_arm.hpp"

namespace safetwist::model {
namespace {

constexpr double kG = 9.81;

PlanarArmParameters threeLinkPendulum() {
  PlanarArmParameters p;
  p.masses = Eigen::Vector3d(1.0, 0.8, 0.5);
  p.lengths = Eigen::Vector3d(0.5, 0.4, 0.3);
  p.com_distances = Eigen::Vector3d(0.25, 0.2, 0.15);
  // Uniform rods: I = m l^2 / 12.
  p.inertias = p.masses.cwiseProduct(p.lengths.cwiseAbs2()) / 12.0;
  p.gravity = Eigen::Vector2d(0.0, -kG);
  return p;
}

struct State {
  Vector q;
  Vector v;
};

// x' = f(x) for x = (q, v): q' = v, v' = forwardDynamics(q, v, tau = 0).
State derivative(PlanarArm& arm, const State& x) {
  State dx{x.v, Vector(x.q.size())};
  const Vector zero = Vector::Zero(x.q.size());
  EXPECT_EQ(arm.forwardDynamics(x.q, x.v, zero, dx.v), Status::kOk);
  return dx;
}

State axpy(const State& x, double h, const State& dx) { return {x.q + h * dx.q, x.v + h * dx.v}; }

State rk4Step(PlanarArm& arm, const State& x, double h) {
  const State k1 = derivative(arm, x);
  const State k2 = derivative(arm, axpy(x, h / 2, k1));
  const State k3 = derivative(arm, axpy(x, h / 2, k2));
  const State k4 = derivative(arm, axpy(x, h, k3));
  return {x.q + h / 6 * (k1.q + 2 * k2.q + 2 * k3.q + k4.q),
          x.v + h / 6 * (k1.v + 2 * k2.v + 2 * k3.v + k4.v)};
}

State eulerStep(PlanarArm& arm, const State& x, double h) { return axpy(x, h, derivative(arm, x)); }

// Max over the run of |E(t) - E(0)| / E_scale, where E_scale = sum_i m_i g (l_1 + .. +
// l_{i-1} + lc_i) bounds |V| (E(0) itself can be near zero, V's reference being arbitrary).
double relativeEnergyDrift(const std::function<State(PlanarArm&, const State&, double)>& step) {
  PlanarArm arm(threeLinkPendulum());
  const PlanarArmParameters& p = arm.armParameters();
  double scale = 0.0, reach = 0.0;
  for (int i = 0; i < 3; ++i) {
    scale += p.masses[i] * kG * (reach + p.com_distances[i]);
    reach += p.lengths[i];
  }
  // Released from a bent, moving configuration: a chaotic triple pendulum.
  State x{Eigen::Vector3d(0.3, -0.8, 1.2), Eigen::Vector3d(1.0, -1.5, 2.0)};
  const auto energy = [&](const State& s) {
    return arm.kineticEnergy(s.q, s.v) + arm.potentialEnergy(s.q);
  };
  const double e0 = energy(x);
  const double h = 1e-3;
  double drift = 0.0;
  for (int k = 0; k < 10000; ++k) {  // 10 s
    x = step(arm, x, h);
    drift = std::max(drift, std::abs(energy(x) - e0) / scale);
  }
  return drift;
}

TEST(EnergyConservation, Rk4ConservesEnergyAndEulerDoesNot) {
  const double rk4_drift = relativeEnergyDrift(rk4Step);
  const double euler_drift = relativeEnergyDrift(eulerStep);
  // RK4's global error is O(h^4): with time scales ~ sqrt(l / g) ~ 0.1-0.2 s and fast
  // phases when the links fold, the drift is 1.4e-7. Explicit Euler's error is O(h): 0.25
  // over 10 s. The run is deterministic: both README figures at their precision.
  EXPECT_GE(rk4_drift, 1.35e-7);
  EXPECT_LE(rk4_drift, 1.45e-7);
  EXPECT_GE(euler_drift, 0.245);
  EXPECT_LE(euler_drift, 0.255);
  EXPECT_GT(euler_drift, 1e3 * rk4_drift);
  RecordProperty("rk4_relative_drift", testing::PrintToString(rk4_drift));
  RecordProperty("euler_relative_drift", testing::PrintToString(euler_drift));
}

}  // namespace
}  // namespace safetwist::model
