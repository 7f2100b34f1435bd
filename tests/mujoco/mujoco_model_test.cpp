// MujocoModel against the project's closed-form models on the same arm, and its loading
// errors, clone and real-time behaviour. The MJCF files are in tests/mujoco/data: the 3R
// planar arm with the parameters of planarArm() below, without gravity, with gravity in the
// plane, and with joint damping and armature; a cart-pendulum (slide + hinge); a ball-joint
// and a free-joint model that must be rejected.

#include "safetwist/mujoco/mujoco_model.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>
#include <iostream>
#include <random>
#include <string>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

#include "support/allocation_counter.hpp"
#include "support/random.hpp"

namespace safetwist::mujoco {
namespace {

using safetwist::testing::uniform;

std::string dataFile(const std::string& name) {
  return std::string(SAFETWIST_SOURCE_DIR) + "/tests/mujoco/data/" + name;
}

// The parameters written into planar3r*.xml.
model::PlanarArmParameters planarArm(bool gravity) {
  model::PlanarArmParameters p;
  p.masses = Eigen::Vector3d(2.0, 1.2, 0.6);
  p.lengths = Eigen::Vector3d(0.5, 0.4, 0.3);
  p.com_distances = Eigen::Vector3d(0.25, 0.2, 0.15);
  p.inertias = Eigen::Vector3d(0.05, 0.02, 0.01);
  p.gravity = gravity ? Eigen::Vector2d(0.0, -9.81) : Eigen::Vector2d::Zero();
  return p;
}

double relativeDifference(const Matrix& x, const Matrix& reference) {
  const double scale = std::max(reference.cwiseAbs().maxCoeff(), 1e-300);
  return (x - reference).cwiseAbs().maxCoeff() / scale;
}

struct Agreement {
  double mass = 0.0, bias = 0.0, inverse = 0.0;
};

// Max relative differences of M, bias and inverse dynamics over random states, with the
// reference's M shifted by diag(armature) (MuJoCo adds armature to M; the closed-form
// models have none).
Agreement compare(model::DynamicsModel& mujoco, model::DynamicsModel& reference,
                  const Vector& armature, unsigned seed, int samples = 200) {
  std::mt19937 rng(seed);
  const int n = reference.dof();
  Agreement worst;
  Matrix m_mj(n, n), m_ref(n, n);
  Vector b_mj(n), b_ref(n), t_mj(n), t_ref(n);
  for (int k = 0; k < samples; ++k) {
    const Vector q = uniform(rng, n, -M_PI, M_PI);
    const Vector v = uniform(rng, n, -3.0, 3.0);
    const Vector a = uniform(rng, n, -10.0, 10.0);
    mujoco.massMatrix(q, m_mj);
    reference.massMatrix(q, m_ref);
    m_ref.diagonal() += armature;
    mujoco.bias(q, v, b_mj);
    reference.bias(q, v, b_ref);
    mujoco.inverseDynamics(q, v, a, t_mj);
    reference.inverseDynamics(q, v, a, t_ref);
    t_ref += armature.cwiseProduct(a);
    worst.mass = std::max(worst.mass, relativeDifference(m_mj, m_ref));
    worst.bias = std::max(worst.bias, relativeDifference(b_mj, b_ref));
    worst.inverse = std::max(worst.inverse, relativeDifference(t_mj, t_ref));
  }
  return worst;
}

void expectAgreement(const Agreement& agreement, const std::string& what) {
  std::cout << what << ": max relative difference M " << agreement.mass << ", bias "
            << agreement.bias << ", inverse dynamics " << agreement.inverse << "\n";
  EXPECT_LT(agreement.mass, 1e-9) << what;
  EXPECT_LT(agreement.bias, 1e-9) << what;
  EXPECT_LT(agreement.inverse, 1e-9) << what;
}

TEST(MujocoModel, LoadsThePlanarArm) {
  MujocoModel mujoco(dataFile("planar3r.xml"));
  EXPECT_EQ(mujoco.dof(), 3);
  EXPECT_EQ(mujoco.name(), "mujoco:planar3r");
  EXPECT_EQ(mujoco.file(), dataFile("planar3r.xml"));
  EXPECT_TRUE(mujoco.mjModelRef().opt.disableflags & mjDSBL_CONSTRAINT);
}

TEST(MujocoModel, AgreesWithPlanarArmWithoutGravity) {
  MujocoModel mujoco(dataFile("planar3r.xml"));
  model::PlanarArm arm(planarArm(false));
  expectAgreement(compare(mujoco, arm, Vector::Zero(3), 1), "planar_arm, no gravity");
}

TEST(MujocoModel, AgreesWithPlanarArmWithGravityInThePlane) {
  MujocoModel mujoco(dataFile("planar3r_gravity.xml"));
  model::PlanarArm arm(planarArm(true));
  expectAgreement(compare(mujoco, arm, Vector::Zero(3), 2), "planar_arm, gravity");
  // Gravity alone is visible: at rest, stretched along x, every joint holds its outboard
  // links (a wrong gravity axis or sign would fail here even if M agreed).
  Vector g(3);
  mujoco.bias(Vector::Zero(3), Vector::Zero(3), g);
  EXPECT_NEAR(g[2], 0.6 * 9.81 * 0.15, 1e-12);
}

TEST(MujocoModel, LoadsUrdfLikeMjcf) {
  MujocoModel urdf(dataFile("planar3r_urdf.xml"));
  EXPECT_EQ(urdf.name(), "mujoco:planar3r_urdf");
  model::PlanarArm arm(planarArm(false));
  expectAgreement(compare(urdf, arm, Vector::Zero(3), 8), "planar_arm, URDF load");
}

TEST(MujocoModel, AgreesWithPlanar3rLumped) {
  // The lumped model has no gravity: compare with the horizontal file.
  const auto theta = model::lumpedFromPlanarArm(planarArm(false));
  model::Planar3rLumped lumped(theta, Eigen::Vector3d::Zero());
  MujocoModel mujoco(dataFile("planar3r.xml"));
  expectAgreement(compare(mujoco, lumped, Vector::Zero(3), 3), "planar3r_lumped");
}

TEST(MujocoModel, DampingIsFrictionAndArmatureIsInTheMassMatrix) {
  // planar3r_passive.xml: damping 0.3, 0.2, 0.1 and armature 0.05, 0.03, 0.01. MuJoCo's
  // qfrc_passive = -damping v, so bias = qfrc_bias - qfrc_passive = C v + G + damping v:
  // the PlanarArm's viscous friction.
  MujocoModel mujoco(dataFile("planar3r_passive.xml"));
  model::PlanarArmParameters p = planarArm(true);
  p.viscous_friction = Eigen::Vector3d(0.3, 0.2, 0.1);
  model::PlanarArm arm(p);
  expectAgreement(compare(mujoco, arm, Eigen::Vector3d(0.05, 0.03, 0.01), 4),
                  "planar_arm, damping and armature");
}

TEST(MujocoModel, ActuatorArmatureAndDampingAreTheJointsAndServoForcesAreLeftOut) {
  // planar3r_actuator_passive.xml: planar3r_passive's damping and armature declared on
  // position servos (MuJoCo 4's actuator armature and damping, scaled by gear^2), which MuJoCo
  // puts on the joints: the model is the same PlanarArm. The servos' own forces
  // (kp (ctrl - q) - kv q', hundreds of N m at these states) are in neither bias nor inverse
  // dynamics, which must also carry the actuators' armature as M does.
  MujocoModel mujoco(dataFile("planar3r_actuator_passive.xml"));
  ASSERT_EQ(mujoco.mjModelRef().nu, 3);
  model::PlanarArmParameters p = planarArm(true);
  p.viscous_friction = Eigen::Vector3d(0.3, 0.2, 0.1);
  model::PlanarArm arm(p);
  expectAgreement(compare(mujoco, arm, Eigen::Vector3d(0.05, 0.03, 0.01), 9),
                  "planar_arm, damping and armature on the servos");
}

TEST(MujocoModel, TheServosOfAnArmFileAreNotPartOfItsDynamics) {
  // tests/mujoco/data/planar3r_servos.xml is models/planar3r_paper.xml with three position
  // servos (kp 3500, 800, 300) for its motors: M, bias and inverse dynamics are the plain
  // arm's, to the last bit (a servo's bias -kp q - kv q' would be hundreds of N m).
  MujocoModel servos(dataFile("planar3r_servos.xml"));
  MujocoModel plain(std::string(SAFETWIST_SOURCE_DIR) + "/models/planar3r_paper.xml");
  const Agreement agreement = compare(servos, plain, Vector::Zero(3), 10);
  EXPECT_EQ(agreement.mass, 0.0);
  EXPECT_EQ(agreement.bias, 0.0);
  EXPECT_EQ(agreement.inverse, 0.0);
}

TEST(MujocoModel, SlideAndHingeMatchTheCartPendulum) {
  MujocoModel mujoco(dataFile("slider_hinge.xml"));
  ASSERT_EQ(mujoco.dof(), 2);
  const double m1 = 1.5, m2 = 0.7, lc = 0.4, inertia = 0.03, g = 9.81;
  std::mt19937 rng(5);
  Matrix mass(2, 2);
  Vector b(2), tau(2);
  for (int k = 0; k < 50; ++k) {
    const Vector q = uniform(rng, 2, -2.0, 2.0), v = uniform(rng, 2, -3.0, 3.0);
    const Vector a = uniform(rng, 2, -5.0, 5.0);
    const double c = std::cos(q[1]), s = std::sin(q[1]);
    Matrix expected_mass(2, 2);
    expected_mass << m1 + m2, -m2 * lc * c, -m2 * lc * c, inertia + m2 * lc * lc;
    const Eigen::Vector2d expected_bias(m2 * lc * s * v[1] * v[1], m2 * g * lc * s);
    mujoco.massMatrix(q, mass);
    mujoco.bias(q, v, b);
    mujoco.inverseDynamics(q, v, a, tau);
    EXPECT_LT(relativeDifference(mass, expected_mass), 1e-12);
    EXPECT_LT((b - expected_bias).cwiseAbs().maxCoeff(), 1e-12);
    EXPECT_LT((tau - expected_mass * a - expected_bias).cwiseAbs().maxCoeff(), 1e-11);
  }
}

TEST(MujocoModel, MassMatrixIsSymmetricPositiveDefinite) {
  for (const char* file : {"planar3r.xml", "planar3r_passive.xml", "slider_hinge.xml"}) {
    MujocoModel mujoco(dataFile(file));
    const int n = mujoco.dof();
    std::mt19937 rng(6);
    Matrix mass(n, n);
    for (int k = 0; k < 50; ++k) {
      mujoco.massMatrix(uniform(rng, n, -M_PI, M_PI), mass);
      EXPECT_EQ((mass - mass.transpose()).cwiseAbs().maxCoeff(), 0.0) << file;
      EXPECT_GT(Eigen::SelfAdjointEigenSolver<Matrix>(mass).eigenvalues().minCoeff(), 0.0) << file;
    }
  }
}

TEST(MujocoModel, ForwardDynamicsInvertsInverseDynamics) {
  MujocoModel mujoco(dataFile("planar3r_passive.xml"));
  std::mt19937 rng(7);
  Vector tau(3), a_back(3);
  for (int k = 0; k < 100; ++k) {
    const Vector q = uniform(rng, 3, -M_PI, M_PI), v = uniform(rng, 3, -3.0, 3.0);
    const Vector a = uniform(rng, 3, -10.0, 10.0);
    mujoco.inverseDynamics(q, v, a, tau);
    ASSERT_EQ(mujoco.forwardDynamics(q, v, tau, a_back), Status::kOk);
    EXPECT_LT((a_back - a).cwiseAbs().maxCoeff(), 1e-9 * (1.0 + a.cwiseAbs().maxCoeff()));
  }
  // bias = inverseDynamics(q, v, 0).
  const Vector q = Eigen::Vector3d(0.3, -1.1, 2.0), v = Eigen::Vector3d(1.0, -2.0, 0.5);
  Vector b(3);
  mujoco.bias(q, v, b);
  mujoco.inverseDynamics(q, v, Vector::Zero(3), tau);
  EXPECT_LT((b - tau).cwiseAbs().maxCoeff(), 1e-12);
}

void expectConfigError(const std::string& file, const std::string& part1,
                       const std::string& part2) {
  try {
    MujocoModel model(file);
    ADD_FAILURE() << file << ": expected ConfigError";
  } catch (const ConfigError& error) {
    const std::string message = error.what();
    std::cout << "message: " << message << "\n";
    EXPECT_EQ(message.rfind(file + ": ", 0), 0u) << message;
    EXPECT_NE(message.find(part1), std::string::npos) << message;
    EXPECT_NE(message.find(part2), std::string::npos) << message;
    EXPECT_EQ(message.find('\n'), std::string::npos) << message;
  }
}

TEST(MujocoModel, LoadingErrorsNameTheFileAndTheProblem) {
  expectConfigError(dataFile("no_such_file.xml"), "cannot load: ", "no_such_file.xml");
  expectConfigError(dataFile("ball.xml"), "joint 'wrist' is a ball joint",
                    "only hinge and slide joints are supported");
  expectConfigError(dataFile("free.xml"), "joint 'float' is a free joint",
                    "only hinge and slide joints are supported");
}

TEST(MujocoModel, CloneIsIndependent) {
  auto original = std::make_unique<MujocoModel>(dataFile("planar3r_passive.xml"));
  const Vector q = Eigen::Vector3d(0.4, 0.9, -0.7), v = Eigen::Vector3d(-1.0, 0.5, 2.0);
  const Vector a = Eigen::Vector3d(3.0, -1.0, 0.2);
  Vector tau_before(3), tau_clone(3), tau_after(3);
  original->inverseDynamics(q, v, a, tau_before);
  std::unique_ptr<model::DynamicsModel> copy = original->clone();
  EXPECT_EQ(copy->name(), "mujoco:planar3r_passive");
  EXPECT_EQ(copy->dof(), 3);
  // The copy computes at another state; the original's results are unchanged.
  Vector scratch(3);
  copy->inverseDynamics(-q, 2 * v, -a, scratch);
  original->inverseDynamics(q, v, a, tau_after);
  EXPECT_EQ(tau_after, tau_before);
  // The copy outlives the original and gives the same numbers.
  original.reset();
  copy->inverseDynamics(q, v, a, tau_clone);
  EXPECT_EQ(tau_clone, tau_before);
}

TEST(MujocoModel, TheFourCallsDoNotAllocate) {
  MujocoModel mujoco(dataFile("planar3r_passive.xml"));
  const Vector q = Eigen::Vector3d(0.1, 0.5, 0.9), v = Eigen::Vector3d(-1.0, 0.0, 1.0);
  const Vector a = Eigen::Vector3d(2.0, 0.0, -2.0);
  Vector tau(3), b(3), a_out(3);
  Matrix mass(3, 3);
  Status status = Status::kOk;
  std::size_t count = 0;
  {
    safetwist::testing::AllocationScope scope;
    for (int k = 0; k < 10; ++k) {
      mujoco.inverseDynamics(q, v, a, tau);
      mujoco.massMatrix(q, mass);
      mujoco.bias(q, v, b);
      status = mujoco.forwardDynamics(q, v, tau, a_out);
    }
    count = scope.count();
  }
  EXPECT_EQ(count, 0u);
  EXPECT_EQ(status, Status::kOk);
  // The counter does see MuJoCo's own allocations (it interposes malloc): a clone allocates.
  std::size_t clone_count = 0;
  {
    safetwist::testing::AllocationScope scope;
    auto copy = mujoco.clone();
    clone_count = scope.count();
  }
  EXPECT_GT(clone_count, 0u);
}

}  // namespace
}  // namespace safetwist::mujoco
