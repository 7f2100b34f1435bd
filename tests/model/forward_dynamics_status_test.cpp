// forwardDynamics() reports a non-finite acceleration (dynamics_model.hpp): a NaN or Inf
// torque, state or velocity is kNonFiniteInput, an overflow from finite inputs is
// kNonFiniteOutput; it used to return kOk with a NaN. For every model that has its own
// forwardDynamics (Planar3rLumped, ConstantInertiaModel) and the base class's (PlanarArm).

#include <cmath>
#include <functional>
#include <limits>
#include <memory>
#include <string>
#include <vector>

#include <gtest/gtest.h>

#include "safetwist/model/constant_inertia_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

#include "support/allocation_counter.hpp"

namespace safetwist::model {
namespace {

PlanarArmParameters arm() {
  PlanarArmParameters p;
  p.masses = Eigen::Vector3d(2.0, 1.2, 0.6);
  p.lengths = Eigen::Vector3d(0.5, 0.4, 0.3);
  p.com_distances = Eigen::Vector3d(0.25, 0.2, 0.15);
  p.inertias = Eigen::Vector3d(0.05, 0.02, 0.01);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  return p;
}

struct Case {
  std::string name;
  std::function<std::unique_ptr<DynamicsModel>()> make;
};

std::vector<Case> models() {
  return {
      {"planar3r_lumped", [] { return std::make_unique<Planar3rLumped>(Planar3rLumped::paper()); }},
      {"planar_arm", [] { return std::make_unique<PlanarArm>(arm()); }},
      {"constant_inertia",
       [] {
         return std::make_unique<ConstantInertiaModel>(
             Eigen::Vector3d(0.8, 0.5, 0.35).asDiagonal().toDenseMatrix(),
             std::make_unique<PlanarArm>(arm()));
       }},
  };
}

TEST(ForwardDynamicsStatus, NonFiniteTorqueIsNonFiniteInputForEveryModel) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  for (const Case& c : models()) {
    auto model = c.make();
    const Vector q = Eigen::Vector3d(0.3, -0.2, 0.5), v = Eigen::Vector3d(0.1, 0.4, -0.3);
    Vector a(3);
    ASSERT_EQ(model->forwardDynamics(q, v, Vector::Constant(3, 0.5), a), Status::kOk) << c.name;
    EXPECT_TRUE(a.allFinite());
    for (double bad : {nan, inf, -inf}) {
      for (int joint = 0; joint < 3; ++joint) {
        Vector tau = Vector::Constant(3, 0.5);
        tau[joint] = bad;
        EXPECT_EQ(model->forwardDynamics(q, v, tau, a), Status::kNonFiniteInput)
            << c.name << " joint " << joint << " " << bad;
        Vector bad_v = v;
        bad_v[joint] = bad;
        EXPECT_EQ(model->forwardDynamics(q, bad_v, Vector::Constant(3, 0.5), a),
                  Status::kNonFiniteInput)
            << c.name << " v joint " << joint << " " << bad;
      }
    }
    // Finite inputs whose acceleration overflows: kNonFiniteOutput.
    EXPECT_EQ(model->forwardDynamics(q, v, Vector::Constant(3, 1e308), a), Status::kNonFiniteOutput)
        << c.name;
    EXPECT_EQ(toString(Status::kNonFiniteInput), "non_finite_input");
  }
}

TEST(ForwardDynamicsStatus, TheCheckAllocatesNothing) {
  for (const Case& c : models()) {
    auto model = c.make();
    const Vector q = Vector::Constant(3, 0.2), v = Vector::Constant(3, 0.1);
    const Vector good = Vector::Constant(3, 0.5);
    Vector bad = good, a(3);
    bad[1] = std::numeric_limits<double>::quiet_NaN();
    model->forwardDynamics(q, v, good, a);
    safetwist::testing::AllocationScope scope;
    EXPECT_EQ(model->forwardDynamics(q, v, bad, a), Status::kNonFiniteInput);
    EXPECT_EQ(model->forwardDynamics(q, v, good, a), Status::kOk);
    EXPECT_EQ(scope.count(), 0u) << c.name;
  }
}

}  // namespace
}  // namespace safetwist::model
