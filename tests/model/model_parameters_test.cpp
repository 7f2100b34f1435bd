// The parameter interface of DynamicsModel (parameterNames, parameters, withParameters):
// round trips, the effect of each kind of parameter on M and the bias, and rejection of
// wrong sizes and invalid values with the parameter named.

#include <algorithm>
#include <array>
#include <cmath>
#include <functional>
#include <memory>
#include <random>
#include <regex>
#include <set>
#include <string>
#include <vector>

#include <Eigen/Cholesky>
#include <Eigen/Eigenvalues>
#include <gtest/gtest.h>

#include "safetwist/common/error.hpp"
#include "safetwist/model/constant_inertia_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

#include "support/diagonal_model.hpp"
#include "support/random.hpp"

namespace safetwist::model {
namespace {

using safetwist::testing::uniform;

// The physical arm of the paper's lumped parameters, moved to a vertical plane and given
// Coulomb friction, so that every kind of parameter is non-zero.
PlanarArmParameters verticalArmParameters() {
  PlanarArmParameters p =
      planarArmFromLumped(Planar3rLumped::kPaperTheta, Planar3rLumped::paperViscousFriction());
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  p.coulomb_friction = Eigen::Vector3d(0.2, 0.1, 0.05);
  return p;
}

// A full constant M0: the paper arm's M(q) at q = (0, 0.5, -0.3) (exactly symmetric).
Matrix fullCrudeMass() {
  Planar3rLumped arm = Planar3rLumped::paper();
  Matrix m(3, 3);
  arm.massMatrix(Eigen::Vector3d(0.0, 0.5, -0.3), m);
  return m;
}

// A diagonal M0: the diagonal of fullCrudeMass().
Matrix diagonalCrudeMass() { return fullCrudeMass().diagonal().asDiagonal(); }

struct NamedModel {
  std::string label;
  std::function<std::unique_ptr<DynamicsModel>()> make;
};

std::vector<NamedModel> allModels() {
  return {
      {"lumped", [] { return std::make_unique<Planar3rLumped>(Planar3rLumped::paper()); }},
      {"arm", [] { return std::make_unique<PlanarArm>(verticalArmParameters()); }},
      {"constant_diagonal_lumped",
       [] {
         return std::make_unique<ConstantInertiaModel>(
             diagonalCrudeMass(), std::make_unique<Planar3rLumped>(Planar3rLumped::paper()));
       }},
      {"constant_full_arm",
       [] {
         return std::make_unique<ConstantInertiaModel>(
             fullCrudeMass(), std::make_unique<PlanarArm>(verticalArmParameters()));
       }},
  };
}

// Everything a model computes at one state: M(q), the bias, tau = inverseDynamics(q, v, a)
// and forwardDynamics(q, v, tau) (a = 0 when not given).
struct Outputs {
  Matrix mass;
  Vector bias;
  Vector tau;
  Vector acceleration;
  Status forward_status = Status::kOk;
};

Outputs outputsAt(DynamicsModel& model, const Vector& q, const Vector& v, Vector a = Vector()) {
  const int n = model.dof();
  if (a.size() == 0) a = Vector::Zero(n);
  Outputs out{Matrix(n, n), Vector(n), Vector(n), Vector(n)};
  model.massMatrix(q, out.mass);
  model.bias(q, v, out.bias);
  model.inverseDynamics(q, v, a, out.tau);
  out.forward_status = model.forwardDynamics(q, v, out.tau, out.acceleration);
  return out;
}

// The message of the ConfigError that f throws; fails the test when f does not throw one.
std::string configErrorOf(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected a ConfigError";
  return "";
}

TEST(ModelParameters, NamesAreUniqueSimpleAndMatchTheValues) {
  const std::regex simple("[a-z][a-z0-9_.]*");
  for (const NamedModel& entry : allModels()) {
    SCOPED_TRACE(entry.label);
    const std::unique_ptr<DynamicsModel> model = entry.make();
    const std::vector<std::string> names = model->parameterNames();
    EXPECT_EQ(static_cast<Eigen::Index>(names.size()), model->parameters().size());
    EXPECT_FALSE(names.empty());
    EXPECT_EQ(std::set<std::string>(names.begin(), names.end()).size(), names.size());
    for (const std::string& name : names) EXPECT_TRUE(std::regex_match(name, simple)) << name;
  }
}

TEST(ModelParameters, NamesAndValuesPerModel) {
  const Planar3rLumped lumped = Planar3rLumped::paper();
  const std::vector<std::string> lumped_names = {"theta_1",
                                                 "theta_2",
                                                 "theta_3",
                                                 "theta_4",
                                                 "theta_5",
                                                 "theta_6",
                                                 "viscous_friction_1",
                                                 "viscous_friction_2",
                                                 "viscous_friction_3"};
  EXPECT_EQ(lumped.parameterNames(), lumped_names);
  Vector lumped_values(9);
  lumped_values << 1.0425, 0.4398, 0.1788, 0.1742, 0.02809, 0.04047, 2.6e-4, 2.6e-4, 2.6e-4;
  EXPECT_EQ(lumped.parameters(), lumped_values);

  const PlanarArmParameters p = verticalArmParameters();
  const PlanarArm arm(p);
  const std::vector<std::string> arm_names = {"mass_1",
                                              "mass_2",
                                              "mass_3",
                                              "com_distance_1",
                                              "com_distance_2",
                                              "com_distance_3",
                                              "inertia_1",
                                              "inertia_2",
                                              "inertia_3",
                                              "viscous_friction_1",
                                              "viscous_friction_2",
                                              "viscous_friction_3",
                                              "coulomb_friction_1",
                                              "coulomb_friction_2",
                                              "coulomb_friction_3"};
  EXPECT_EQ(arm.parameterNames(), arm_names);
  Vector arm_values(15);
  arm_values << p.masses, p.com_distances, p.inertias, p.viscous_friction, p.coulomb_friction;
  EXPECT_EQ(arm.parameters(), arm_values);

  const ConstantInertiaModel diagonal(diagonalCrudeMass(),
                                      std::make_unique<Planar3rLumped>(lumped));
  std::vector<std::string> diagonal_names = {"inertia_1", "inertia_2", "inertia_3"};
  for (const std::string& name : lumped_names) diagonal_names.push_back("bias." + name);
  EXPECT_EQ(diagonal.parameterNames(), diagonal_names);
  Vector diagonal_values(12);
  const Matrix d = diagonalCrudeMass();
  diagonal_values << d(0, 0), d(1, 1), d(2, 2), lumped_values;
  EXPECT_EQ(diagonal.parameters(), diagonal_values);

  const ConstantInertiaModel full(fullCrudeMass(), std::make_unique<Planar3rLumped>(lumped));
  std::vector<std::string> full_names = {"inertia_1_1", "inertia_1_2", "inertia_1_3",
                                         "inertia_2_2", "inertia_2_3", "inertia_3_3"};
  for (const std::string& name : lumped_names) full_names.push_back("bias." + name);
  EXPECT_EQ(full.parameterNames(), full_names);
  Vector full_values(15);
  const Matrix m = fullCrudeMass();
  full_values << m(0, 0), m(0, 1), m(0, 2), m(1, 1), m(1, 2), m(2, 2), lumped_values;
  EXPECT_EQ(full.parameters(), full_values);
}

TEST(ModelParameters, RoundTripIsBitIdentical) {
  std::mt19937 rng(2024);
  for (const NamedModel& entry : allModels()) {
    SCOPED_TRACE(entry.label);
    const std::unique_ptr<DynamicsModel> model = entry.make();
    const std::unique_ptr<DynamicsModel> copy = model->withParameters(model->parameters());
    ASSERT_NE(copy, nullptr);
    EXPECT_EQ(copy->name(), model->name());
    EXPECT_EQ(copy->dof(), model->dof());
    EXPECT_EQ(copy->parameterNames(), model->parameterNames());
    EXPECT_EQ(copy->parameters(), model->parameters());
    const int n = model->dof();
    for (int s = 0; s < 100; ++s) {
      const Vector q = uniform(rng, n, -3, 3), v = uniform(rng, n, -2, 2);
      const Vector a = uniform(rng, n, -5, 5);
      const Outputs expected = outputsAt(*model, q, v, a);
      const Outputs got = outputsAt(*copy, q, v, a);
      EXPECT_EQ(got.mass, expected.mass);
      EXPECT_EQ(got.bias, expected.bias);
      EXPECT_EQ(got.tau, expected.tau);
      ASSERT_EQ(expected.forward_status, Status::kOk);
      ASSERT_EQ(got.forward_status, Status::kOk);
      EXPECT_EQ(got.acceleration, expected.acceleration);
    }
  }
}

TEST(ModelParameters, DefaultInterfaceHasNoParameters) {
  const safetwist::testing::DiagonalModel model(Eigen::Vector2d(1.0, 2.0),
                                                Eigen::Vector2d(0.1, 0.2));
  EXPECT_TRUE(model.parameterNames().empty());
  EXPECT_EQ(model.parameters().size(), 0);
  const std::unique_ptr<DynamicsModel> copy = model.withParameters(Vector(0));
  EXPECT_EQ(copy->name(), "diagonal_test_model");
  const std::string message = configErrorOf([&] { (void)model.withParameters(Vector::Ones(1)); });
  EXPECT_NE(message.find("diagonal_test_model: expected 0 parameters (), got 1"), std::string::npos)
      << message;
}

TEST(ModelParameters, ScaledLumpedThetaScalesMassAndCoriolis) {
  const Planar3rLumped model = Planar3rLumped::paper();
  std::mt19937 rng(7);
  for (const double k : {0.7, 1.3, 2.0}) {
    Vector p = model.parameters();
    p.head<6>() *= k;
    std::unique_ptr<DynamicsModel> scaled = model.withParameters(p);
    auto* scaled_lumped = dynamic_cast<Planar3rLumped*>(scaled.get());
    ASSERT_NE(scaled_lumped, nullptr);
    Planar3rLumped reference = model;
    Matrix c(3, 3), c_scaled(3, 3);
    for (int s = 0; s < 50; ++s) {
      const Vector q = uniform(rng, 3, -3, 3), v = uniform(rng, 3, -2, 2);
      const Matrix m = outputsAt(reference, q, Vector::Zero(3)).mass;
      // Each entry is a sum of a few products th_i * cos: relative rounding ~ 1e-16.
      EXPECT_LT((outputsAt(*scaled, q, Vector::Zero(3)).mass - k * m).cwiseAbs().maxCoeff(),
                1e-14 * k * m.norm());
      reference.coriolisMatrix(q, v, c);
      scaled_lumped->coriolisMatrix(q, v, c_scaled);
      EXPECT_LT((c_scaled - k * c).cwiseAbs().maxCoeff(), 1e-14 * (k * c.norm() + 1e-300));
    }
  }
}

TEST(ModelParameters, LumpedFrictionParametersChangeOnlyTheFriction) {
  const Planar3rLumped model = Planar3rLumped::paper();
  Vector p = model.parameters();
  p[7] = 0.5;  // viscous_friction_2
  std::unique_ptr<DynamicsModel> changed = model.withParameters(p);
  Planar3rLumped reference = model;
  const Vector q = Eigen::Vector3d(0.1, 0.7, -0.4), v = Eigen::Vector3d(0.3, -1.2, 0.8);
  EXPECT_EQ(outputsAt(*changed, q, Vector::Zero(3)).mass,
            outputsAt(reference, q, Vector::Zero(3)).mass);
  Vector expected = outputsAt(reference, q, v).bias;
  expected[1] += (0.5 - Planar3rLumped::kPaperViscousFriction) * v[1];
  EXPECT_LT((outputsAt(*changed, q, v).bias - expected).cwiseAbs().maxCoeff(), 1e-15);
}

TEST(ModelParameters, OneLinkArmMassEntersAsMassTimesComDistanceSquaredPlusInertia) {
  PlanarArmParameters p;
  p.masses = Vector::Constant(1, 2.0);
  p.lengths = Vector::Constant(1, 0.5);
  p.com_distances = Vector::Constant(1, 0.3);
  p.inertias = Vector::Constant(1, 0.05);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  const PlanarArm arm(p);
  EXPECT_EQ(arm.parameterNames(),
            (std::vector<std::string>{"mass_1", "com_distance_1", "inertia_1", "viscous_friction_1",
                                      "coulomb_friction_1"}));
  for (const double m : {0.5, 2.0, 3.7}) {
    Vector values = arm.parameters();
    values[0] = m;
    std::unique_ptr<DynamicsModel> changed = arm.withParameters(values);
    for (const double q : {-2.0, 0.0, 1.1}) {
      const Vector qv = Vector::Constant(1, q);
      // M = m lc^2 + I whatever q; G = m g lc cos q for gravity (0, -g).
      EXPECT_NEAR(outputsAt(*changed, qv, Vector::Zero(1)).mass(0, 0), m * 0.3 * 0.3 + 0.05, 1e-15);
      EXPECT_NEAR(outputsAt(*changed, qv, Vector::Zero(1)).bias[0], m * 9.81 * 0.3 * std::cos(q),
                  1e-14);
    }
  }
  // Lengths and gravity are kept: a 2-link arm's tip does not move when masses change.
  PlanarArmParameters two = verticalArmParameters();
  const PlanarArm arm3(two);
  Vector values = arm3.parameters();
  values.head(3) *= 2.0;
  std::unique_ptr<DynamicsModel> heavier = arm3.withParameters(values);
  const auto* heavier_arm = dynamic_cast<const PlanarArm*>(heavier.get());
  ASSERT_NE(heavier_arm, nullptr);
  EXPECT_EQ(heavier_arm->armParameters().lengths, two.lengths);
  EXPECT_EQ(heavier_arm->armParameters().gravity, two.gravity);
  EXPECT_EQ(heavier_arm->armParameters().masses, 2.0 * two.masses);
}

TEST(ModelParameters, ConstantInertiaParametersChangeMassOnlyAndBiasParametersBiasOnly) {
  std::mt19937 rng(99);
  for (const bool diagonal : {true, false}) {
    SCOPED_TRACE(diagonal ? "diagonal" : "full");
    const ConstantInertiaModel model(diagonal ? diagonalCrudeMass() : fullCrudeMass(),
                                     std::make_unique<PlanarArm>(verticalArmParameters()));
    const int inertia_count = diagonal ? 3 : 6;
    ConstantInertiaModel reference = model;

    // Inertia parameters: M^ changes to the given matrix (symmetric), the bias does not.
    Vector p = model.parameters();
    Matrix expected_mass = model.constantMassMatrix();
    if (diagonal) {
      p[1] *= 1.2;  // inertia_2
      expected_mass(1, 1) = p[1];
    } else {
      p[2] *= 0.9;  // inertia_1_3, mirrored to (3, 1)
      expected_mass(0, 2) = expected_mass(2, 0) = p[2];
    }
    std::unique_ptr<DynamicsModel> new_mass = model.withParameters(p);
    // The inner PlanarArm, for the bias parameters below.
    Vector arm_values = model.biasModel().parameters();
    arm_values[1] = 1.8;   // mass_2
    arm_values[10] = 0.3;  // viscous_friction_2
    p = model.parameters();
    p.tail(15) = arm_values;
    std::unique_ptr<DynamicsModel> new_bias = model.withParameters(p);
    std::unique_ptr<DynamicsModel> expected_inner = model.biasModel().withParameters(arm_values);
    for (int s = 0; s < 20; ++s) {
      const Vector q = uniform(rng, 3, -3, 3), v = uniform(rng, 3, -2, 2);
      EXPECT_EQ(outputsAt(*new_mass, q, Vector::Zero(3)).mass, expected_mass);
      EXPECT_EQ(outputsAt(*new_mass, q, v).bias, outputsAt(reference, q, v).bias);
      EXPECT_EQ(outputsAt(*new_bias, q, Vector::Zero(3)).mass, model.constantMassMatrix());
      const Vector changed_bias = outputsAt(*new_bias, q, v).bias;
      EXPECT_EQ(changed_bias, outputsAt(*expected_inner, q, v).bias);
      EXPECT_GT((changed_bias - outputsAt(reference, q, v).bias).cwiseAbs().maxCoeff(), 1e-6);
    }
    EXPECT_EQ(new_mass->parameters().size(), inertia_count + 15);
  }
}

TEST(ModelParameters, ConstantInertiaKeepsItsLayout) {
  // A full M0 whose off-diagonal entries are set to zero keeps its upper-triangle names.
  const ConstantInertiaModel full(fullCrudeMass(),
                                  std::make_unique<Planar3rLumped>(Planar3rLumped::paper()));
  Vector p = full.parameters();
  p[1] = p[2] = p[4] = 0.0;
  const std::unique_ptr<DynamicsModel> now_diagonal = full.withParameters(p);
  EXPECT_EQ(now_diagonal->parameterNames(), full.parameterNames());
  EXPECT_EQ(now_diagonal->parameters(), p);
  // The copy constructor keeps it too.
  const ConstantInertiaModel diagonal(diagonalCrudeMass(),
                                      std::make_unique<Planar3rLumped>(Planar3rLumped::paper()));
  EXPECT_EQ(diagonal.clone()->parameterNames(), diagonal.parameterNames());
}

TEST(ModelParameters, WrongSizesAreRejectedWithTheNames) {
  for (const NamedModel& entry : allModels()) {
    SCOPED_TRACE(entry.label);
    const std::unique_ptr<DynamicsModel> model = entry.make();
    const Vector p = model->parameters();
    const std::string expected_count = "expected " + std::to_string(p.size()) + " parameters (" +
                                       model->parameterNames().front() + ", ";
    for (const Eigen::Index size : {Eigen::Index{0}, p.size() - 1, p.size() + 1}) {
      const Vector wrong = Vector::Ones(size);
      const std::string message = configErrorOf([&] { (void)model->withParameters(wrong); });
      EXPECT_NE(message.find(model->name() + ": " + expected_count), std::string::npos) << message;
      EXPECT_NE(message.find("got " + std::to_string(size)), std::string::npos) << message;
      EXPECT_NE(message.find(model->parameterNames().back() + "), got"), std::string::npos)
          << message;
    }
  }
}

struct BadValue {
  std::string model_label;
  std::string parameter;  // name in parameterNames()
  double value;
  std::string expected_message;
};

TEST(ModelParameters, InvalidValuesAreRejectedWithTheParameterNamed) {
  const std::vector<BadValue> cases = {
      {"lumped", "theta_1", 0.0, "planar3r_lumped.theta_1: expected a finite value > 0, got 0"},
      {"lumped", "theta_3", -0.1, "planar3r_lumped.theta_3: expected a finite value > 0, got -0.1"},
      {"lumped", "theta_5", NAN, "planar3r_lumped.theta_5: expected a finite value, got nan"},
      {"lumped", "viscous_friction_2", -1e-3,
       "planar3r_lumped.viscous_friction_2: expected a finite value >= 0, got -0.001"},
      {"lumped", "theta_4", 10.0, "det K > 0"},
      {"arm", "mass_2", -0.1, "planar_arm.mass_2: expected a finite value > 0, got -0.1"},
      {"arm", "inertia_3", 0.0, "planar_arm.inertia_3: expected a finite value > 0, got 0"},
      {"arm", "com_distance_1", INFINITY,
       "planar_arm.com_distance_1: expected a finite value, got inf"},
      {"arm", "coulomb_friction_1", -0.2,
       "planar_arm.coulomb_friction_1: expected a finite value >= 0, got -0.2"},
      {"arm", "viscous_friction_3", NAN,
       "planar_arm.viscous_friction_3: expected a finite value >= 0, got nan"},
      {"constant_diagonal_lumped", "inertia_2", -1.0,
       "constant_inertia.inertia_2: expected a finite value > 0, got -1"},
      {"constant_diagonal_lumped", "bias.theta_3", 0.0,
       "constant_inertia.bias: planar3r_lumped.theta_3: expected a finite value > 0, got 0"},
      {"constant_full_arm", "inertia_1_2", 5.0,
       "constant_inertia.inertia_1_1..inertia_3_3: expected a positive definite matrix"},
      {"constant_full_arm", "inertia_2_3", NAN,
       "constant_inertia.inertia_2_3: expected a finite value, got nan"},
      {"constant_full_arm", "bias.mass_1", -2.0,
       "constant_inertia.bias: planar_arm.mass_1: expected a finite value > 0, got -2"},
  };
  const std::vector<NamedModel> models = allModels();
  for (const BadValue& bad : cases) {
    SCOPED_TRACE(bad.model_label + " " + bad.parameter);
    const auto entry = std::find_if(models.begin(), models.end(), [&](const NamedModel& m) {
      return m.label == bad.model_label;
    });
    ASSERT_NE(entry, models.end());
    const std::unique_ptr<DynamicsModel> model = entry->make();
    const std::vector<std::string> names = model->parameterNames();
    const auto at = std::find(names.begin(), names.end(), bad.parameter);
    ASSERT_NE(at, names.end());
    Vector p = model->parameters();
    p[at - names.begin()] = bad.value;
    const std::string message = configErrorOf([&] { (void)model->withParameters(p); });
    EXPECT_NE(message.find(bad.expected_message), std::string::npos) << message;
  }
}

// th from K = [[th1 - th2, th4, th6], [th4, th2 - th3, th5], [th6, th5, th3]].
std::array<double, 6> thetaFromK(const Eigen::Matrix3d& k) {
  const double th3 = k(2, 2), th2 = k(1, 1) + th3, th1 = k(0, 0) + th2;
  return {th1, th2, th3, k(0, 1), k(1, 2), k(0, 2)};
}

Eigen::Matrix3d paperK() {
  const auto& th = Planar3rLumped::kPaperTheta;
  Eigen::Matrix3d k;
  k << th[0] - th[1], th[3], th[5],  //
      th[3], th[1] - th[2], th[4],   //
      th[5], th[4], th[2];
  return k;
}

TEST(ModelParameters, LumpedValidityIsExactlyKPositiveDefinite) {
  const Eigen::Vector3d f = Planar3rLumped::paperViscousFriction();
  for (int i = 0; i < 6; ++i) {  // (a - b) + b == a up to rounding
    EXPECT_NEAR(thetaFromK(paperK())[static_cast<std::size_t>(i)],
                Planar3rLumped::kPaperTheta[static_cast<std::size_t>(i)], 1e-15);
  }
  // Shift K so that its smallest eigenvalue is +-1e-6 (relative to |K| ~ 0.6).
  const double lambda_min =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(paperK()).eigenvalues().minCoeff();
  const Eigen::Matrix3d barely_pd = paperK() - (lambda_min - 1e-6) * Eigen::Matrix3d::Identity();
  const Eigen::Matrix3d barely_not = paperK() - (lambda_min + 1e-6) * Eigen::Matrix3d::Identity();
  Planar3rLumped accepted(thetaFromK(barely_pd), f);
  EXPECT_THROW(Planar3rLumped(thetaFromK(barely_not), f), ConfigError);
  // The rejected theta is really invalid: M(0) is not positive definite.
  {
    Planar3rLumped probe = Planar3rLumped::paper();
    Vector p = probe.parameters();
    const auto th = thetaFromK(barely_not);
    for (int i = 0; i < 6; ++i) p[i] = th[static_cast<std::size_t>(i)];
    EXPECT_THROW((void)probe.withParameters(p), ConfigError);
    // Rebuild M(0) = S^T K S by hand (S lower triangular of ones).
    Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
    s.triangularView<Eigen::Lower>().setOnes();
    EXPECT_NE(Eigen::LLT<Eigen::Matrix3d>(s.transpose() * barely_not * s).info(), Eigen::Success);
  }
  // th1 < th2 with th1..th3 > 0 (passes the per-value checks): K11 < 0, rejected.
  auto theta = Planar3rLumped::kPaperTheta;
  theta[0] = 0.4;
  EXPECT_THROW(Planar3rLumped(theta, f), ConfigError);

  // Random positive definite K: accepted, and M(q) positive definite at random q with
  // lambda_min(M(q)) >= lambda_min(K) lambda_min(S^T S) (the bound of the header).
  std::mt19937 rng(5);
  Eigen::Matrix3d s = Eigen::Matrix3d::Zero();
  s.triangularView<Eigen::Lower>().setOnes();
  const double s_min =
      Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(s.transpose() * s).eigenvalues().minCoeff();
  int accepted_count = 0, rejected_count = 0;
  for (int trial = 0; trial < 300; ++trial) {
    Eigen::Matrix3d a;
    for (int i = 0; i < 9; ++i) a(i / 3, i % 3) = uniform(rng, -1.0, 1.0);
    const Eigen::Matrix3d k =
        a * a.transpose() + uniform(rng, -0.3, 0.3) * Eigen::Matrix3d::Identity();
    const double k_min = Eigen::SelfAdjointEigenSolver<Eigen::Matrix3d>(k).eigenvalues().minCoeff();
    const auto th = thetaFromK(k);
    if (std::abs(k_min) < 1e-9) continue;
    const bool positive = th[0] > 0 && th[1] > 0 && th[2] > 0;
    if (k_min < 0.0) {
      if (positive) {
        EXPECT_THROW(Planar3rLumped(th, f), ConfigError) << "k_min = " << k_min;
        ++rejected_count;
      }
      continue;
    }
    Planar3rLumped model(th, f);
    ++accepted_count;
    for (int sample = 0; sample < 20; ++sample) {
      const Vector q = uniform(rng, 3, -4, 4);
      const double m_min =
          Eigen::SelfAdjointEigenSolver<Matrix>(outputsAt(model, q, Vector::Zero(3)).mass)
              .eigenvalues()
              .minCoeff();
      EXPECT_GE(m_min, k_min * s_min * (1 - 1e-9) - 1e-12);
    }
  }
  EXPECT_GT(accepted_count, 50);
  EXPECT_GT(rejected_count, 5);
}

}  // namespace
}  // namespace safetwist::model
