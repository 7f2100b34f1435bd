// MujocoPlant: mj_step of the shipped paper arm against the simulator's RK4 on the same
// dynamics (MujocoModel), and the real-time rule.

#include "safetwist/mujoco/mujoco_plant.hpp"

#include <cmath>
#include <string>
#include <vector>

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

const std::string kServos =
    std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/planar3r_servos.xml";

// Steps `plant` 2000 times (2 s) from q = (0.3, -0.2, 0.5), q' = 0 under a torque that
// varies; returns the final q.
Vector stepTwoSeconds(MujocoPlant& plant) {
  Vector q = Eigen::Vector3d(0.3, -0.2, 0.5), v = Vector::Zero(3);
  for (int k = 0; k < 2000; ++k) {
    const Vector tau = Eigen::Vector3d(0.5 * std::sin(0.01 * k), -0.3, 0.1 * std::cos(0.02 * k));
    EXPECT_EQ(plant.step(1e-3, tau, q, v), Status::kOk);
  }
  return q;
}

TEST(MujocoPlant, TheFileActuatorsAreDisabledByDefault) {
  // planar3r_servos.xml: the paper's arm with position servos (kp 3500, 800, 300) for its
  // motors. By default MuJoCo computes no actuator force (mjDSBL_ACTUATION): the servo arm
  // moves as the plain arm, to the last bit. Kept (ctrl = 0), the servos hold it near q = 0.
  MujocoPlant servos(kServos);
  MujocoPlant plain(kArm);
  EXPECT_TRUE(servos.mjModelRef().opt.disableflags & mjDSBL_ACTUATION);
  const Vector q_plain = stepTwoSeconds(plain);
  EXPECT_EQ(stepTwoSeconds(servos), q_plain);
  MujocoPlant kept(kServos, {model::FileActuators::kKeep});
  EXPECT_FALSE(kept.mjModelRef().opt.disableflags & mjDSBL_ACTUATION);
  const Vector q_kept = stepTwoSeconds(kept);
  EXPECT_GT((q_kept - q_plain).cwiseAbs().maxCoeff(), 0.1);
  EXPECT_LT(q_kept.cwiseAbs().maxCoeff(), 0.05);  // the servos' target: q = 0
  EXPECT_GT(q_plain.cwiseAbs().maxCoeff(), 0.2);
}

TEST(MujocoPlant, NamesTheFileActuators) {
  const std::string data = std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/";
  EXPECT_EQ(MujocoPlant(kServos).fileActuators(),
            (std::vector<std::string>{"shoulder", "elbow", "wrist"}));
  // kept or disabled, the file declares them; an unnamed one by its 1-based number
  EXPECT_EQ(MujocoPlant(data + "planar3r_actuator_passive.xml", {model::FileActuators::kKeep})
                .fileActuators(),
            (std::vector<std::string>{"servo1", "servo2", "actuator 3"}));
  EXPECT_TRUE(MujocoPlant(data + "contact_full.xml").fileActuators().empty());
}

TEST(MujocoPlant, StepWithTheFileActuatorsDisabledOrKeptAllocatesNothing) {
  for (const model::FileActuators mode :
       {model::FileActuators::kDisable, model::FileActuators::kKeep}) {
    MujocoPlant plant(kServos, {mode});
    Vector q = Vector::Constant(3, 0.2), v = Vector::Zero(3), tau = Vector::Constant(3, 0.1);
    plant.step(1e-3, tau, q, v);  // warm-up
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < 500; ++k) ASSERT_EQ(plant.step(1e-3, tau, q, v), Status::kOk);
    EXPECT_EQ(scope.count(), 0u);
  }
}

}  // namespace
}  // namespace safetwist::mujoco
