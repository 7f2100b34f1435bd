// Every model method except construction and clone() must be allocation-free. The shared
// allocation counter (tests/support) interposes the C allocator in the test program and
// counts calls while an AllocationScope is alive.

#include <cstddef>
#include <cstdlib>

#include <gtest/gtest.h>

#include "safetwist/model/constant_inertia_model.hpp"
#include "safetwist/model/planar3r_lumped.hpp"
#include "safetwist/model/planar_arm.hpp"

#include "support/allocation_counter.hpp"

namespace safetwist::model {
namespace {

using AllocationCounter = safetwist::testing::AllocationScope;

PlanarArmParameters verticalArm(int n) {
  PlanarArmParameters p;
  p.masses = Vector::Constant(n, 1.0);
  p.lengths = Vector::Constant(n, 0.4);
  p.com_distances = Vector::Constant(n, 0.2);
  p.inertias = Vector::Constant(n, 0.02);
  p.gravity = Eigen::Vector2d(0.0, -9.81);
  p.viscous_friction = Vector::Constant(n, 0.1);
  p.coulomb_friction = Vector::Constant(n, 0.05);
  return p;
}

// Runs every DynamicsModel method once with caller-owned buffers; returns allocations.
std::size_t allocationsOfInterface(DynamicsModel& model) {
  const int n = model.dof();
  const Vector q = Vector::LinSpaced(n, 0.1, 0.9), v = Vector::LinSpaced(n, -1, 1);
  const Vector a = Vector::LinSpaced(n, 2, -2);
  Vector tau(n), bias(n), a_out(n);
  Matrix mass(n, n);
  AllocationCounter counter;
  model.inverseDynamics(q, v, a, tau);
  model.massMatrix(q, mass);
  model.bias(q, v, bias);
  const Status status = model.forwardDynamics(q, v, tau, a_out);
  const std::size_t count = counter.count();
  EXPECT_EQ(status, Status::kOk);
  return count;
}

TEST(AllocationFree, CounterSeesAllocations) {
  // The counter works in this program: a malloc the optimiser cannot remove (called through
  // a volatile pointer) and the heap buffer of a dynamic Eigen vector are both counted.
  void* (*volatile allocate)(std::size_t) = &std::malloc;
  AllocationCounter counter;
  void* p = allocate(64);
  const std::size_t after_malloc = counter.count();
  Vector x = Vector::Random(100);
  volatile double sink = x.sum();
  (void)sink;
  const std::size_t after_eigen = counter.count();
  std::free(p);
  EXPECT_GE(after_malloc, 1u);
  EXPECT_GT(after_eigen, after_malloc);
}

TEST(AllocationFree, Planar3rLumped) {
  Planar3rLumped model = Planar3rLumped::paper();
  EXPECT_EQ(allocationsOfInterface(model), 0u);
  const Vector q = Eigen::Vector3d(0.1, 0.2, 0.3), v = Eigen::Vector3d(1, 2, 3);
  Matrix coriolis(3, 3);
  AllocationCounter counter;
  model.coriolisMatrix(q, v, coriolis);
  EXPECT_EQ(counter.count(), 0u);
}

TEST(AllocationFree, PlanarArm) {
  for (int n : {1, 3, 7}) {
    PlanarArm arm(verticalArm(n));
    EXPECT_EQ(allocationsOfInterface(arm), 0u) << "n = " << n;
    const Vector q = Vector::LinSpaced(n, 0.1, 0.9), v = Vector::LinSpaced(n, -1, 1);
    AllocationCounter counter;
    volatile double sink =
        arm.kineticEnergy(q, v) + arm.potentialEnergy(q) + arm.endEffectorPosition(q).x();
    (void)sink;
    EXPECT_EQ(counter.count(), 0u) << "n = " << n;
  }
}

TEST(AllocationFree, ConstantInertiaModel) {
  ConstantInertiaModel model(Matrix::Identity(4, 4) * 0.5,
                             std::make_unique<PlanarArm>(verticalArm(4)));
  EXPECT_EQ(allocationsOfInterface(model), 0u);
}

}  // namespace
}  // namespace safetwist::model
