#include "safetwist/model/constant_inertia_model.hpp"

#include <cmath>
#include <random>

#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

#include "support/random.hpp"

namespace safetwist::model {
namespace {

using safetwist::testing::uniform;

// The authors' crude choice: M^ = a constant diagonal-dominant SPD matrix.
Matrix crudeMass() {
  Matrix m(3, 3);
  m << 1.5, 0.3, 0.1,  //
      0.3, 0.6, 0.1,   //
      0.1, 0.1, 0.2;
  return m;
}

std::unique_ptr<DynamicsModel> paperArm() {
  return std::make_unique<Planar3rLumped>(Planar3rLumped::paper());
}

// A 3-link vertical arm with friction, so the bias has C v, G and F parts.
std::unique_ptr<DynamicsModel> verticalArm() {
  PlanarArmParameters p;
  p.masses = Eigen::Vector3d(2.0, 1.0, 0.5);
  p.lengths = Eigen::Vector3d(0.5, 0.4, 0.3);
  p.com_distances = Eigen::Vector3d(0.25, 0.2, 0.15);
  p.inertias = Eigen::Vector3d(0.04, 0.015, 0.004);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  p.viscous_friction = Eigen::Vector3d(0.1, 0.1, 0.05);
  p.coulomb_friction = Eigen::Vector3d(0.2, 0.1, 0.05);
  return std::make_unique<PlanarArm>(p);
}

TEST(ConstantInertiaModel, InverseDynamicsIsConstantMassTimesAccelerationPlusInnerBias) {
  ConstantInertiaModel model(crudeMass(), verticalArm());
  std::unique_ptr<DynamicsModel> reference = verticalArm();
  EXPECT_EQ(model.dof(), 3);
  EXPECT_EQ(model.name(), "constant_inertia");
  std::mt19937 rng(41);
  Vector tau(3), inner_bias(3), bias(3);
  Matrix mass(3, 3);
  for (int s = 0; s < 100; ++s) {
    const Vector q = uniform(rng, 3, -3, 3), v = uniform(rng, 3, -2, 2), a = uniform(rng, 3, -5, 5);
    model.inverseDynamics(q, v, a, tau);
    reference->bias(q, v, inner_bias);
    // Same floating-point operations up to summation order: 1e-12 relative.
    EXPECT_LT((tau - (crudeMass() * a + inner_bias)).cwiseAbs().maxCoeff(),
              1e-12 * (1 + tau.cwiseAbs().maxCoeff()));
    model.bias(q, v, bias);
    EXPECT_EQ(bias, inner_bias);
    model.massMatrix(q, mass);
    EXPECT_EQ(mass, crudeMass());  // independent of q
  }
}

TEST(ConstantInertiaModel, ForwardDynamicsInvertsInverseDynamics) {
  ConstantInertiaModel model(crudeMass(), verticalArm());
  std::mt19937 rng(42);
  Vector tau(3), a_back(3);
  for (int s = 0; s < 100; ++s) {
    const Vector q = uniform(rng, 3, -3, 3), v = uniform(rng, 3, -2, 2), a = uniform(rng, 3, -5, 5);
    model.inverseDynamics(q, v, a, tau);
    ASSERT_EQ(model.forwardDynamics(q, v, tau, a_back), Status::kOk);
    EXPECT_LT((a_back - a).cwiseAbs().maxCoeff(), 1e-12);  // cond(M0) ~ 20
  }
}

TEST(ConstantInertiaModel, StoresAnExactlySymmetricMatrix) {
  Matrix almost = crudeMass();
  almost(0, 1) += 1e-14;  // within the 1e-12 relative tolerance
  ConstantInertiaModel model(almost, paperArm());
  const Matrix& stored = model.constantMassMatrix();
  EXPECT_EQ(stored, stored.transpose());
  EXPECT_NEAR(stored(0, 1), 0.3 + 0.5e-14, 1e-16);
}

TEST(ConstantInertiaModel, RejectsNonSymmetricMatrix) {
  Matrix m = crudeMass();
  m(0, 2) = 0.2;  // m(2, 0) stays 0.1
  EXPECT_THROW(ConstantInertiaModel(m, paperArm()), ConfigError);
}

TEST(ConstantInertiaModel, RejectsIndefiniteMatrix) {
  Matrix m = crudeMass();
  m(2, 2) = -0.2;
  EXPECT_THROW(ConstantInertiaModel(m, paperArm()), ConfigError);
}

TEST(ConstantInertiaModel, RejectsSemidefiniteMatrix) {
  Matrix m(3, 3);
  m << 1, 1, 0,  //
      1, 1, 0,   //
      0, 0, 1;   // eigenvalue 0 along (1, -1, 0)
  EXPECT_THROW(ConstantInertiaModel(m, paperArm()), ConfigError);
}

TEST(ConstantInertiaModel, RejectsWrongSize) {
  try {
    ConstantInertiaModel model(Matrix::Identity(2, 2), paperArm());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("expected a 3 x 3 matrix"), std::string::npos) << e.what();
  }
  EXPECT_THROW(ConstantInertiaModel(Matrix::Identity(3, 2), paperArm()), ConfigError);
  EXPECT_THROW(ConstantInertiaModel(Matrix::Identity(4, 4), paperArm()), ConfigError);
}

TEST(ConstantInertiaModel, RejectsNonFiniteMatrix) {
  Matrix m = crudeMass();
  m(1, 1) = NAN;
  EXPECT_THROW(ConstantInertiaModel(m, paperArm()), ConfigError);
}

TEST(ConstantInertiaModel, RejectsMissingBiasModel) {
  EXPECT_THROW(ConstantInertiaModel(crudeMass(), nullptr), ConfigError);
}

TEST(ConstantInertiaModel, CloneIsDeepAndGivesIdenticalOutputs) {
  ConstantInertiaModel model(crudeMass(), verticalArm());
  std::unique_ptr<DynamicsModel> copy = model.clone();
  auto* typed = dynamic_cast<ConstantInertiaModel*>(copy.get());
  ASSERT_NE(typed, nullptr);
  EXPECT_NE(&typed->biasModel(), &model.biasModel());  // the inner model was cloned
  std::mt19937 rng(43);
  Vector t1(3), t2(3), a1(3), a2(3);
  for (int s = 0; s < 20; ++s) {
    const Vector q = uniform(rng, 3, -3, 3), v = uniform(rng, 3, -2, 2), a = uniform(rng, 3, -5, 5);
    model.inverseDynamics(q, v, a, t1);
    copy->inverseDynamics(q, v, a, t2);
    EXPECT_EQ(t1, t2);
    model.forwardDynamics(q, v, t1, a1);
    copy->forwardDynamics(q, v, t1, a2);
    EXPECT_EQ(a1, a2);
  }
}

TEST(ConstantInertiaModel, WithScaledMassMatrixScalesOnlyTheConstantMatrix) {
  ConstantInertiaModel model(crudeMass(), verticalArm());
  ConstantInertiaModel scaled = model.withScaledMassMatrix(2.0);
  EXPECT_EQ(scaled.constantMassMatrix(), 2.0 * crudeMass());
  const Vector q = Eigen::Vector3d(0.1, 0.2, 0.3), v = Eigen::Vector3d(1, -1, 0.5);
  Vector b1(3), b2(3);
  model.bias(q, v, b1);
  scaled.bias(q, v, b2);
  EXPECT_EQ(b1, b2);
  EXPECT_THROW(model.withScaledMassMatrix(-1.0), ConfigError);
}

}  // namespace
}  // namespace safetwist::model
