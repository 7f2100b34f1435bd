#include "safetwist/model/planar3r_lumped.hpp"

#include <cmath>
#include <numbers>
#include <random>

#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"

#include "support/random.hpp"

namespace safetwist::model {
namespace {

using safetwist::testing::uniform;

Matrix massAt(DynamicsModel& model, const Vector& q) {
  Matrix mass(model.dof(), model.dof());
  model.massMatrix(q, mass);
  return mass;
}

constexpr int kSamples = 200;

TEST(Planar3rLumped, PaperConstants) {
  const Planar3rLumped model = Planar3rLumped::paper();
  EXPECT_EQ(model.dof(), 3);
  EXPECT_EQ(model.name(), "planar3r_lumped");
  EXPECT_EQ(model.theta(), Planar3rLumped::kPaperTheta);
  EXPECT_EQ(model.theta()[0], 1.0425);
  EXPECT_EQ(model.theta()[5], 0.04047);
  EXPECT_EQ(model.viscousFriction(), Eigen::Vector3d::Constant(2.6e-4));
}

TEST(Planar3rLumped, MassMatrixMatchesClosedFormAtHandPickedConfigurations) {
  Planar3rLumped model = Planar3rLumped::paper();
  const auto& th = Planar3rLumped::kPaperTheta;
  // q = 0: c2 = c3 = c23 = 1.
  Matrix expected(3, 3);
  expected << th[0] + 2 * th[3] + 2 * th[4] + 2 * th[5], th[1] + th[3] + 2 * th[4] + th[5],
      th[2] + th[4] + th[5],                //
      0, th[1] + 2 * th[4], th[2] + th[4],  //
      0, 0, th[2];
  expected.triangularView<Eigen::StrictlyLower>() = expected.transpose();
  EXPECT_LT((massAt(model, Vector::Zero(3)) - expected).cwiseAbs().maxCoeff(), 1e-15);
  // q2 = pi/2, q3 = 0: c2 = 0, c3 = 1, c23 = 0. q1 must not matter.
  expected << th[0] + 2 * th[4], th[1] + 2 * th[4], th[2] + th[4],  //
      0, th[1] + 2 * th[4], th[2] + th[4],                          //
      0, 0, th[2];
  expected.triangularView<Eigen::StrictlyLower>() = expected.transpose();
  const Vector q = Eigen::Vector3d(1.234, std::numbers::pi / 2, 0.0);
  EXPECT_LT((massAt(model, q) - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Planar3rLumped, MassMatrixSymmetricPositiveDefinite) {
  Planar3rLumped model = Planar3rLumped::paper();
  std::mt19937 rng(1);
  double smallest = INFINITY;
  for (int s = 0; s < kSamples; ++s) {
    const Matrix mass = massAt(model, uniform(rng, 3, -std::numbers::pi, std::numbers::pi));
    EXPECT_EQ((mass - mass.transpose()).cwiseAbs().maxCoeff(), 0.0);  // exact by construction
    smallest = std::min(smallest, Eigen::SelfAdjointEigenSolver<Matrix>(mass).eigenvalues()[0]);
  }
  // Well away from zero (not just > 0 by rounding) for the paper's parameters.
  EXPECT_GT(smallest, 1e-3);
}

TEST(Planar3rLumped, InverseDynamicsIsMassTimesAccelerationPlusBias) {
  Planar3rLumped model = Planar3rLumped::paper();
  std::mt19937 rng(2);
  Vector tau(3), bias(3);
  for (int s = 0; s < kSamples; ++s) {
    const Vector q = uniform(rng, 3, -4, 4), v = uniform(rng, 3, -3, 3),
                 a = uniform(rng, 3, -10, 10);
    model.inverseDynamics(q, v, a, tau);
    model.bias(q, v, bias);
    const Vector expected = massAt(model, q) * a + bias;
    // Rounding of a handful of O(10) products: 1e-12 absolute is ~1e3 eps.
    EXPECT_LT((tau - expected).cwiseAbs().maxCoeff(), 1e-12);
  }
}

TEST(Planar3rLumped, ForwardDynamicsInvertsInverseDynamics) {
  Planar3rLumped model = Planar3rLumped::paper();
  std::mt19937 rng(3);
  Vector tau(3), a_back(3);
  for (int s = 0; s < kSamples; ++s) {
    const Vector q = uniform(rng, 3, -4, 4), v = uniform(rng, 3, -3, 3),
                 a = uniform(rng, 3, -10, 10);
    model.inverseDynamics(q, v, a, tau);
    ASSERT_EQ(model.forwardDynamics(q, v, tau, a_back), Status::kOk);
    // cond(M) is O(100) here, so eps * cond * |a| ~ 1e-12; 1e-10 leaves margin.
    EXPECT_LT((a_back - a).cwiseAbs().maxCoeff(), 1e-10);
  }
}

TEST(Planar3rLumped, MassDerivativeMinusTwoCoriolisIsSkewSymmetric) {
  Planar3rLumped model = Planar3rLumped::paper();
  std::mt19937 rng(4);
  Matrix coriolis(3, 3);
  double largest_derivative = 0.0;
  for (int s = 0; s < kSamples; ++s) {
    const Vector q = uniform(rng, 3, -4, 4), v = uniform(rng, 3, -3, 3);
    // M' = dM/dq [v] by central differences along v; error h^2/6 |M'''| ~ 1e-10 * 10 plus
    // rounding eps |M| / h ~ 1e-11, so 1e-7 is a safe bound that a wrong C still violates
    // (entries of M' are O(0.1 |v|)).
    const double h = 1e-5;
    const Matrix mass_dot = (massAt(model, q + h * v) - massAt(model, q - h * v)) / (2 * h);
    model.coriolisMatrix(q, v, coriolis);
    const Matrix n = mass_dot - 2 * coriolis;
    EXPECT_LT((n + n.transpose()).cwiseAbs().maxCoeff(), 1e-7);
    largest_derivative = std::max(largest_derivative, mass_dot.cwiseAbs().maxCoeff());
  }
  EXPECT_GT(largest_derivative, 0.1);  // the property is not tested on a trivial M'
}

TEST(Planar3rLumped, CoriolisTimesVelocityIsBiasMinusFriction) {
  Planar3rLumped model = Planar3rLumped::paper();
  std::mt19937 rng(5);
  Matrix coriolis(3, 3);
  Vector bias(3);
  for (int s = 0; s < kSamples; ++s) {
    const Vector q = uniform(rng, 3, -4, 4), v = uniform(rng, 3, -3, 3);
    model.coriolisMatrix(q, v, coriolis);
    model.bias(q, v, bias);
    const Vector friction = model.viscousFriction().cwiseProduct(Eigen::Vector3d(v));
    EXPECT_LT((coriolis * v - (bias - friction)).cwiseAbs().maxCoeff(), 1e-13);
  }
}

TEST(Planar3rLumped, CoriolisMatchesLagrangeEquations) {
  // From d/dt dT/dv - dT/dq with T = v^T M(q) v / 2:  C v = M'[v] v - (1/2) d(v^T M v)/dq.
  // This pins down C v independently of the Christoffel code.
  Planar3rLumped model = Planar3rLumped::paper();
  std::mt19937 rng(6);
  Matrix coriolis(3, 3);
  const double h = 1e-5;
  for (int s = 0; s < kSamples; ++s) {
    const Vector q = uniform(rng, 3, -4, 4), v = uniform(rng, 3, -3, 3);
    const Matrix mass_dot = (massAt(model, q + h * v) - massAt(model, q - h * v)) / (2 * h);
    Vector gradient(3);
    for (int k = 0; k < 3; ++k) {
      Vector dq = Vector::Zero(3);
      dq[k] = h;
      gradient[k] =
          0.5 * (v.dot(massAt(model, q + dq) * v) - v.dot(massAt(model, q - dq) * v)) / (2 * h);
    }
    model.coriolisMatrix(q, v, coriolis);
    // Same finite-difference error budget as the skew-symmetry test, times |v| <= 3.
    EXPECT_LT((coriolis * v - (mass_dot * v - gradient)).cwiseAbs().maxCoeff(), 1e-7);
  }
}

TEST(Planar3rLumped, ViscousFrictionAddsToBias) {
  Planar3rLumped with_friction(Planar3rLumped::kPaperTheta, Eigen::Vector3d(0.1, 0.2, 0.3));
  Planar3rLumped without(Planar3rLumped::kPaperTheta, Eigen::Vector3d::Zero());
  const Vector q = Eigen::Vector3d(0.1, 0.7, -1.1), v = Eigen::Vector3d(0.5, -2.0, 1.5);
  Vector b1(3), b0(3);
  with_friction.bias(q, v, b1);
  without.bias(q, v, b0);
  EXPECT_LT((b1 - b0 - Eigen::Vector3d(0.05, -0.4, 0.45)).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(Planar3rLumped, WithScaledInertiaScalesThetaNotFriction) {
  Planar3rLumped model = Planar3rLumped::paper();
  Planar3rLumped scaled = model.withScaledInertia(1.7);
  for (int i = 0; i < 6; ++i) EXPECT_DOUBLE_EQ(scaled.theta()[i], 1.7 * model.theta()[i]);
  EXPECT_EQ(scaled.viscousFriction(), model.viscousFriction());
  const Vector q = Eigen::Vector3d(0.3, -0.4, 2.0), v = Eigen::Vector3d(1.0, 2.0, -1.0);
  EXPECT_LT((massAt(scaled, q) - 1.7 * massAt(model, q)).cwiseAbs().maxCoeff(), 1e-14);
  Matrix c_scaled(3, 3), c(3, 3);
  scaled.coriolisMatrix(q, v, c_scaled);
  model.coriolisMatrix(q, v, c);
  EXPECT_LT((c_scaled - 1.7 * c).cwiseAbs().maxCoeff(), 1e-14);
  EXPECT_THROW(model.withScaledInertia(0.0), ConfigError);
  EXPECT_THROW(model.withScaledInertia(-1.0), ConfigError);
  EXPECT_THROW(model.withScaledInertia(NAN), ConfigError);
}

TEST(Planar3rLumped, CloneGivesIdenticalOutputs) {
  Planar3rLumped model(Planar3rLumped::kPaperTheta, Eigen::Vector3d(0.01, 0.02, 0.03));
  std::unique_ptr<DynamicsModel> copy = model.clone();
  EXPECT_EQ(copy->name(), model.name());
  std::mt19937 rng(7);
  Vector t1(3), t2(3), a1(3), a2(3);
  for (int s = 0; s < 20; ++s) {
    const Vector q = uniform(rng, 3, -4, 4), v = uniform(rng, 3, -3, 3),
                 a = uniform(rng, 3, -10, 10);
    model.inverseDynamics(q, v, a, t1);
    copy->inverseDynamics(q, v, a, t2);
    EXPECT_EQ(t1, t2);
    EXPECT_EQ(massAt(model, q), massAt(*copy, q));
    model.forwardDynamics(q, v, t1, a1);
    copy->forwardDynamics(q, v, t1, a2);
    EXPECT_EQ(a1, a2);
  }
}

TEST(Planar3rLumped, RejectsInvalidParameters) {
  const Eigen::Vector3d f = Planar3rLumped::paperViscousFriction();
  auto theta = Planar3rLumped::kPaperTheta;
  theta[0] = 0.0;
  EXPECT_THROW(Planar3rLumped(theta, f), ConfigError);
  theta = Planar3rLumped::kPaperTheta;
  theta[2] = -0.1;
  EXPECT_THROW(Planar3rLumped(theta, f), ConfigError);
  theta = Planar3rLumped::kPaperTheta;
  theta[4] = NAN;
  EXPECT_THROW(Planar3rLumped(theta, f), ConfigError);
  theta = Planar3rLumped::kPaperTheta;
  theta[5] = INFINITY;
  EXPECT_THROW(Planar3rLumped(theta, f), ConfigError);
  // Coupling th4 far larger than the diagonal: M is indefinite at q = 0 / q2 = pi.
  theta = Planar3rLumped::kPaperTheta;
  theta[3] = 10.0;
  EXPECT_THROW(Planar3rLumped(theta, f), ConfigError);
  EXPECT_THROW(Planar3rLumped(Planar3rLumped::kPaperTheta, Eigen::Vector3d(0, -1e-3, 0)),
               ConfigError);
  EXPECT_THROW(Planar3rLumped(Planar3rLumped::kPaperTheta, Eigen::Vector3d(0, 0, NAN)),
               ConfigError);
  try {
    theta = Planar3rLumped::kPaperTheta;
    theta[1] = -2.0;
    Planar3rLumped bad(theta, f);
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planar3r_lumped.theta[2] (th2)"), std::string::npos)
        << e.what();
  }
}

}  // namespace
}  // namespace safetwist::model
