// MujocoPlant: mj_step of the shipped paper arm against the simulator's RK4 on the same
// dynamics (MujocoModel), and the real-time rule.

#include "safetwist/mujoco/mujoco_plant.hpp"

#include <cmath>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

#include "support/allocation_counter.hpp"

namespace safetwist::mujoco {
namespace {

const std::string kArm = std::string(SAFETWIST_SOURCE_DIR) + "/models/planar3r_paper.xml";

TEST(MujocoPlant, RK4StepsOfMujocoMatchClassicalRk4OnTheSameDynamics) {
  // planar3r_paper.xml uses MuJoCo's RK4 integrator. With tau held over each step, one
  // mj_step is the classical RK4 step of q'' = M^-1 (tau - bias) (damping included), which
  // is what the simulator does with the model: the states agree to rounding over 2 s.
  MujocoPlant plant(kArm);
  MujocoModel model(kArm);
  ASSERT_EQ(plant.mjModelRef().opt.integrator, mjINT_RK4);
  const double h = 1e-3;
  Vector q = Eigen::Vector3d(0.3, -0.2, 0.5), v = Eigen::Vector3d(0.1, 0.4, -0.3);
  Vector qr = q, vr = v;
  Vector k1q(3), k1v(3), k2q(3), k2v(3), k3q(3), k3v(3), k4q(3), k4v(3);
  for (int k = 0; k < 2000; ++k) {
    const Vector tau = Eigen::Vector3d(0.5 * std::sin(0.01 * k), -0.3, 0.1 * std::cos(0.02 * k));
    ASSERT_EQ(plant.step(h, tau, q, v), Status::kOk);
    // classical RK4 on (q, v)
    k1q = vr;
    model.forwardDynamics(qr, vr, tau, k1v);
    k2q = vr + 0.5 * h * k1v;
    model.forwardDynamics(qr + 0.5 * h * k1q, k2q, tau, k2v);
    k3q = vr + 0.5 * h * k2v;
    model.forwardDynamics(qr + 0.5 * h * k2q, k3q, tau, k3v);
    k4q = vr + h * k3v;
    model.forwardDynamics(qr + h * k3q, k4q, tau, k4v);
    qr += (h / 6.0) * (k1q + 2.0 * k2q + 2.0 * k3q + k4q);
    vr += (h / 6.0) * (k1v + 2.0 * k2v + 2.0 * k3v + k4v);
  }
  EXPECT_LT((q - qr).cwiseAbs().maxCoeff(), 1e-9);
  EXPECT_LT((v - vr).cwiseAbs().maxCoeff(), 1e-9);
  // A different torque gives a different state: the torque reaches the plant.
  Vector q2 = Eigen::Vector3d(0.3, -0.2, 0.5), v2 = Eigen::Vector3d(0.1, 0.4, -0.3);
  plant.step(h, Eigen::Vector3d(10, 0, 0), q2, v2);
  Vector q3 = Eigen::Vector3d(0.3, -0.2, 0.5), v3 = Eigen::Vector3d(0.1, 0.4, -0.3);
  plant.step(h, Eigen::Vector3d(0, 0, 0), q3, v3);
  EXPECT_GT((v2 - v3).norm(), 1e-3);
}

TEST(MujocoPlant, StepAllocatesNothingAndChecksSizes) {
  MujocoPlant plant(kArm);
  Vector q = Vector::Zero(3), v = Vector::Zero(3), tau = Vector::Constant(3, 0.1);
  plant.step(1e-3, tau, q, v);  // warm-up
  {
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < 500; ++k) plant.step(1e-3, tau, q, v);
    EXPECT_EQ(scope.count(), 0u);
  }
  Vector short_tau = Vector::Zero(2);
  EXPECT_EQ(plant.step(1e-3, short_tau, q, v), Status::kSizeMismatch);
  EXPECT_THROW(MujocoPlant("/nonexistent.xml"), ConfigError);
}

}  // namespace
}  // namespace safetwist::mujoco
